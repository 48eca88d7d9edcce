"""The console script's entry point, kept tiny: signal handlers first, the CLI after.

:func:`main` installs the SIGINT/SIGTERM/SIGHUP handlers (:mod:`slingstab.errors`
imports only :mod:`signal`) before typer, numpy or matplotlib load, so that a
signal from then on is one line and exit 128+n.  Importing this module changes
nothing; what happens before ``main`` runs (interpreter start-up, ``site``, and
importing this package, this module and :mod:`signal`, which the handlers need)
gets Python's default handling.
"""
from .errors import install_signal_handlers


def main(argv=None):
    """Run the command line (:func:`slingstab.cli.main`), signal handlers first; the exit follows, signals held."""
    from . import errors

    install_signal_handlers()
    from .cli import main as run

    try:
        return run(argv)
    finally:
        errors.block_for_exit()  # Python's finalization resets the handlers: a signal then would kill
