"""``python -m slingstab``: the command line (signal handlers before any heavy import)."""
from .errors import install_signal_handlers

install_signal_handlers()

from .entry import main  # noqa: E402  (the console script's, signals held at the end)

if __name__ == "__main__":
    main()
