"""``python -m slingstab``: the command line (signal handlers before any heavy import)."""
from .errors import install_signal_handlers

install_signal_handlers()

from .cli import main  # noqa: E402

if __name__ == "__main__":
    main()
