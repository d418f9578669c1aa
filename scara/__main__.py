"""``python -m scara``: see :mod:`scara.cli`."""

import sys

from .cli import main

sys.exit(main())
