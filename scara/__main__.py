"""``python -m scara``: see :mod:`scara.cli`."""

import sys

from .cli import run

sys.exit(run())
