"""``python -m axislab.cli``: the ``axislab`` command."""

import sys

from axislab.cli import main

if __name__ == "__main__":
    sys.exit(main())
