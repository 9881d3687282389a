"""``python -m fuzzysmc.cli``: the ``fuzzysmc`` command."""

import sys

from fuzzysmc.cli import main

if __name__ == "__main__":
    sys.exit(main())
