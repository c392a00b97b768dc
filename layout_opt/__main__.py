"""``python -m layout_opt`` = the ``layout-opt`` command."""

import sys

from .cli.main import main

sys.exit(main())
