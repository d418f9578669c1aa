"""What the command line says and writes: exit codes, one-line errors and warnings, stdout, strict JSON, files.

Exit codes (every subcommand):

* :data:`EXIT_DONE` 0: done (a path found; ``simulate``: the goal reached with no contact while moving);
* :data:`EXIT_NO_PATH` 1: no path (``simulate``: the goal not reached, or a contact while moving);
* :data:`EXIT_USAGE` 2: bad input, one line on stderr naming the flag, file or field, nothing on stdout;
* :data:`EXIT_WRITE_FAILED` 3: an output (stdout, a figure, a table, a roadmap) could not be written;
* :data:`EXIT_INTERRUPTED` 130: interrupted (Ctrl-C), one line on stderr saying what was kept;
* :data:`EXIT_BROKEN_PIPE` 141: stdout closed by its reader (``... | head``), quietly.
"""

from __future__ import annotations

import json
import math
import sys

PROG = "python -m scara"
EXIT_DONE, EXIT_NO_PATH, EXIT_USAGE, EXIT_WRITE_FAILED = 0, 1, 2, 3
EXIT_INTERRUPTED = 128 + 2  # 128 + SIGINT, what a shell reports for a command ended by Ctrl-C
EXIT_BROKEN_PIPE = 128 + 13  # 128 + SIGPIPE


class UsageError(Exception):
    """Bad command-line input; reported in one line with exit code :data:`EXIT_USAGE`."""


class Done(Exception):
    """Leave the command with ``status`` (argparse's ``--help``, or an output that could not be written)."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


def error(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)


def warning(message: str) -> None:
    print(f"{PROG}: warning: {message}", file=sys.stderr)


_PIECE = 1 << 15  # characters per write of emit


def emit(text: str) -> bool:
    """Write ``text`` to stdout at once; False (and one line on stderr) if it cannot be written.

    A closed pipe raises ``BrokenPipeError`` (the entry point ends quietly).
    """
    try:
        # In pieces: with PYTHONUNBUFFERED, a text stdout drops the rest of a write that the pipe took only
        # in part (its reader gone); the next piece then raises BrokenPipeError instead of "succeeding".
        for i in range(0, len(text), _PIECE):
            sys.stdout.write(text[i:i + _PIECE])
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as exc:
        error(f"cannot write to standard output: {exc.strerror or exc}")
        return False
    return True


def finish(text: str, status: int) -> int:
    """Write ``text`` to stdout and return ``status``, or :data:`EXIT_WRITE_FAILED` if it cannot be written."""
    return status if emit(text) else EXIT_WRITE_FAILED


def save(flag: str, path: str, write) -> None:
    """Run ``write`` (which writes ``path``); raise :class:`Done` with :data:`EXIT_WRITE_FAILED`, after one line on
    stderr, if the system refuses."""
    try:
        write()
    except OSError as exc:  # the checks before the work passed: a full disk, a file system gone read-only, ...
        error(f"{flag}: cannot write {path!r}: {exc.strerror or exc}")
        raise Done(EXIT_WRITE_FAILED) from None


def save_figure(flag: str, path: str, draw) -> None:
    """Write the matplotlib figure that ``draw()`` returns to ``path`` as PNG (:func:`save`)."""
    save(flag, path, lambda: draw().savefig(path, dpi=150, format="png"))


def finite(value):
    """``value`` with every non-finite float replaced by None (JSON has no Infinity or NaN)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    if hasattr(value, "dtype") and hasattr(value, "tolist"):  # a numpy array or scalar
        import numpy as np

        a = np.asarray(value)
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            return finite(a.tolist())
        return a.tolist()
    return value


def as_json(summary: dict) -> str:
    """One line of strict JSON (RFC 8259, ``allow_nan=False``: a non-finite number that slipped through fails)."""
    return json.dumps(finite(summary), allow_nan=False) + "\n"
