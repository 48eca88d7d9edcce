"""The console script's entry point, kept tiny: signal handlers first, the CLI after.

Importing this module installs the SIGINT/SIGTERM/SIGHUP handlers
(:mod:`slingstab.errors` imports only :mod:`signal`) before typer, numpy or
matplotlib load, so that a signal from then on is one line and exit 128+n.
What happens before (interpreter start-up, ``site``) is outside slingstab.
"""
from .errors import install_signal_handlers

install_signal_handlers()


def main(argv=None):
    """Run the command line (:func:`slingstab.cli.main`); the process's exit follows, signals held."""
    from . import errors
    from .cli import main as run

    try:
        return run(argv)
    finally:
        errors.block_for_exit()  # Python's finalization resets the handlers: a signal then would kill
