"""The command line: ``python -m scara plan|trajectory|animate|simulate SCENARIO [options]``, ``... sweep SPEC.toml``,
``... robot show|export ROBOT``, ``... task FILE``, ``... execute SCENARIO_OR_TASK``.

One module per subcommand (:mod:`~scara.cli.plan`,
:mod:`~scara.cli.trajectory`, :mod:`~scara.cli.animate`,
:mod:`~scara.cli.simulate`, :mod:`~scara.cli.sweep`, :mod:`~scara.cli.robot`, :mod:`~scara.cli.task`,
:mod:`~scara.cli.execute`), the options they share
declared once (:mod:`~scara.cli.options`), the JSON keys of each written once
(:mod:`~scara.cli.schema`), and the exit codes and the writing of outputs
(:mod:`~scara.cli.output`):

* 0 done; 1 no path (``simulate``: the goal not reached, or a contact while moving; ``execute``: the simulated
  arm touched an obstacle);
* 2 bad input: one line on stderr, ``python -m scara: error: ...``, naming
  the flag, file or field; nothing on stdout, never a traceback. Everything
  that can be checked before the work starts is checked then;
* 3 an output (stdout, a figure, a table, a GIF, a roadmap) could not be written;
* 130 interrupted (Ctrl-C): one line, no traceback;
* 141 stdout closed by its reader (``... | head``): quietly.

:func:`main` runs in process and returns the exit code; :func:`run` is the
``python -m scara`` entry point, which adds the handling of a closed or full
stdout and of Ctrl-C.
"""

from __future__ import annotations

import os
import signal
import sys

from ..world.scenario import ScenarioError
from . import animate, execute, plan, robot, simulate, sweep, task, trajectory
from .options import Parser, scenario_help
from .output import (EXIT_BROKEN_PIPE, EXIT_DONE, EXIT_INTERRUPTED, EXIT_NO_PATH, EXIT_USAGE, EXIT_WRITE_FAILED,
                     PROG, Done, UsageError, error)

__all__ = ["main", "run", "EXIT_DONE", "EXIT_NO_PATH", "EXIT_USAGE", "EXIT_WRITE_FAILED", "EXIT_INTERRUPTED",
           "EXIT_BROKEN_PIPE"]

#: The subcommands, in the order ``--help`` lists them.
COMMANDS = {"plan": plan, "trajectory": trajectory, "animate": animate, "simulate": simulate, "sweep": sweep,
            "robot": robot, "task": task, "execute": execute}


def parser() -> Parser:
    p = Parser(prog=PROG, description="Motion planning for SCARA arms: plan, time, animate and simulate motions "
                                      "on a scenario, or run a sweep of plans.",
               epilog=f"SCENARIO is {scenario_help()}. Exit codes: 0 done, 1 no path, 2 bad input, 3 an output "
                      f"could not be written, 130 interrupted.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in COMMANDS.values():
        module.add_parser(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the command line in process; returns the exit code (the module docstring)."""
    try:
        args = parser().parse_args(argv)
        return COMMANDS[args.command].run(args)
    except Done as done:
        return done.status
    except (UsageError, ScenarioError) as exc:
        error(str(exc))
        return EXIT_USAGE


def run() -> int:
    """``python -m scara``: :func:`main`, and a quiet end when stdout is closed or full, or on Ctrl-C.

    A closed pipe (``BrokenPipeError``) gives exit code 141 and no message; a
    failed write (``/dev/full``) has been reported by :func:`main` in one line
    on stderr. In both cases stdout is pointed at ``/dev/null`` so that the
    interpreter's final flush of what is still buffered cannot fail again
    ("Exception ignored ..." at shutdown). Ctrl-C gives one line and 130: the
    process ends at once, from the signal handler, without unwinding a
    computation that compiled code (the KD-tree's threads) may still be
    using; ``sweep``, which saves what it has done, takes Ctrl-C back as
    ``KeyboardInterrupt`` (:func:`scara.cli.sweep.run`).
    """
    try:
        signal.signal(signal.SIGINT, _end_at_once)
        code = main()
        try:
            sys.stdout.flush()
        except BrokenPipeError:
            raise
        except OSError as exc:  # what is still buffered (argparse's --help ignores write errors)
            _drop_stdout()
            if code != EXIT_WRITE_FAILED:  # not reported yet
                error(f"cannot write to standard output: {exc.strerror or exc}")
            return EXIT_WRITE_FAILED
    except BrokenPipeError:
        _drop_stdout()
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        error("interrupted")
        return EXIT_INTERRUPTED
    return code


def _end_at_once(signum, frame) -> None:
    os.write(sys.stderr.fileno(), f"{PROG}: error: interrupted\n".encode())
    os._exit(EXIT_INTERRUPTED)


def _drop_stdout() -> None:
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    finally:
        os.close(devnull)
