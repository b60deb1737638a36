"""python -m evbook: the command line (see evbook.cli)."""

from .cli import main

if __name__ == "__main__":  # pragma: no cover
    main()
