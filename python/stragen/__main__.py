"""``python -m stragen``: the same as the ``stragen`` command."""

import sys

from stragen.cli import main

sys.exit(main())
