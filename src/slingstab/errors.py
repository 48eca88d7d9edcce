"""The one exception the CLI turns into a one-line message and exit code 2."""


class InputError(ValueError):
    """Bad user input; the message is shown as is, without a traceback."""
