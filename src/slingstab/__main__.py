"""``python -m slingstab``: the command line (signal handlers before any heavy import).

Importing this module otherwise changes nothing: the handlers are installed only when it runs
as the program.
"""
if __name__ == "__main__":
    from .errors import install_signal_handlers

    install_signal_handlers()
    from .entry import main

    main()
