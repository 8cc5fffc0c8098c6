"""``python -m localbalance``: the command line, with whatever interpreter runs it."""

import sys

from .cli import main

sys.exit(main())
