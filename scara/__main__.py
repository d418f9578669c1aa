"""``python -m scara``: see :mod:`scara.cli`.

After Ctrl-C the process ends at once (``os._exit``) once its one line is
written: a computation interrupted inside a compiled library (the KD-tree's
threads, BLAS) may still hold threads that the interpreter's normal
shutdown would wait on or crash in.
"""

import os
import sys

try:
    from .cli import EXIT_INTERRUPTED, run
except KeyboardInterrupt:  # Ctrl-C while the command line loads: the same one line as during the work
    print("python -m scara: error: interrupted", file=sys.stderr)
    sys.exit(130)

code = run()
if code == EXIT_INTERRUPTED:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)
sys.exit(code)
