"""The console script's entry point, kept tiny: signal handlers first, the CLI after.

:func:`main` installs the SIGINT/SIGTERM/SIGHUP handlers (:mod:`slingstab.errors`
imports only :mod:`signal`) before typer, numpy or matplotlib load, so that a
signal from then on is one line and exit 128+n.  Importing this module changes
nothing; what happens before ``main`` runs (interpreter start-up, ``site``) is
outside slingstab.
"""
from .errors import install_signal_handlers


def main(argv=None):
    """Run the command line (:func:`slingstab.cli.main`), signal handlers first."""
    install_signal_handlers()
    from .cli import main as run

    return run(argv)
