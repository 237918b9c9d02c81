"""``python -m distorder``: the ``distorder`` command (:func:`distorder.cli.main`)."""

import sys

from .cli import main

if __name__ == "__main__":  # (imported, as the doctests import every module, it runs nothing)
    sys.exit(main())
