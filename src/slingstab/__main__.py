"""``python -m slingstab``: the same as the ``slingstab`` command."""
from .cli import main

if __name__ == "__main__":
    main()
