"""``python -m scara``: see :mod:`scara.cli`."""

import sys

try:
    from .cli import run
except KeyboardInterrupt:  # Ctrl-C while the command line loads: the same one line as during the work
    print("python -m scara: error: interrupted", file=sys.stderr)
    sys.exit(130)

sys.exit(run())
