"""``python -m leobt``: the same entry point as the ``leobt`` console script."""

import sys

from leobt.cli.main import main

sys.exit(main())
