"""Command line: ``python -m scara plan|trajectory|animate|simulate SCENARIO [options]``, ``... sweep SPEC.toml``.

``--space`` takes any registered space (:mod:`scara.planning.spaces`):
``hand`` (the default, the paper's) plans for the hand as a point; ``joint``
plans for the whole arm in joint space, with the scenario's whole-arm base
(``[base.whole_arm]``) where the file names one. ``plan`` and
``trajectory`` take ``--save-roadmap FILE.npz`` (write the roadmap after the
query) and ``--roadmap FILE.npz`` (query a saved roadmap instead of building
one; it must have been built on the same map, arm, space, metric and edge
check, and sets n, k, the planner, the sampler and the seed itself).
``animate SCENARIO --gif FILE.gif`` plans, times and draws the motion (the
plans of every space side by side by default).
``simulate SCENARIO`` runs one online episode (:func:`scara.online.simulate.simulate`):
the scenario's moving obstacles ([[moving]]) move, the roadmap is updated and
the arm replans, waits or moves away at every tick; plan, trajectory and
animate see the fixed obstacles only.

Exit codes:

* 0: a path was found (``simulate``: the arm reached the goal, with no
  contact while moving);
* 1: no path was found (one line or one JSON object on stdout; ``simulate``:
  the goal was not reached within ``--max-time``, or a contact while moving,
  which passive safety rules out, happened after all), or an output
  (stdout, ``--plot``, ``--csv``, ``--gif``) could not be written (one line on stderr);
* 2: bad arguments or a bad scenario: one line on stderr,
  ``python -m scara: error: ...`` naming the argument, file or field, nothing
  on stdout, never a traceback. Everything that can be checked before the
  work starts is checked then (settings, seed, output paths, scenario);
  ``trajectory --rate`` can only be checked against the timed path.

A closed pipe on stdout (``... | head``) ends the run quietly with exit code
141 (128 + SIGPIPE, what a shell reports for a command killed by SIGPIPE).

JSON output is strict (RFC 8259): every non-finite number is ``null``.
``main()`` runs in process and returns the exit code; ``run()`` is the
``python -m scara`` entry point, which adds the handling of a closed or full
stdout.
"""

from __future__ import annotations

import argparse
import errno
import json
import math
import os
import sys
import time
from pathlib import Path

from .model.dynamics import GRAVITY_CHOICES
from .planning.metrics import METRICS
from .planning.problem import make_problem
from .planning.prm import DEFAULT_K, PLANNERS, PRMSettings, SettingsError, load_planner, make_planner
from .planning.samplers import SAMPLERS, NoFreeSpaceError
from .planning.spaces import SPACES, space_names
from .world.scenario import ScenarioError, load_scenario

PROG = "python -m scara"
EXIT_FOUND, EXIT_NOT_FOUND, EXIT_USAGE = 0, 1, 2
EXIT_WRITE_FAILED = 1  # an output could not be written (full disk, ...): one line on stderr
EXIT_BROKEN_PIPE = 128 + 13  # 128 + SIGPIPE

#: Default sampling rate of ``trajectory`` tables [Hz]: the value of
#: ``scara.motion.SAMPLE_RATE_HZ`` (tests/test_cli.py checks that they
#: agree), written here so that building the parser does not import the motion code.
DEFAULT_RATE_HZ = 1000.0

#: ``trajectory --timing optimal``'s limit flags, what they limit, and their defaults: the values of
#: ``scara.motion.optimal.DEFAULT_LIMITS`` (tests/test_cli_timing.py checks that they agree).
LIMIT_FLAGS = (("--qd-max", "speed limits [rad/s]", (3.0, 3.0)),
               ("--qdd-max", "acceleration limits [rad/s^2]", (20.0, 20.0)),
               ("--tau-max", "torque limits [N m]", (60.0, 20.0)))

#: The command-line flag of each setting of :class:`PRMSettings` and of the problem (``SettingsError.field``).
SETTING_FLAGS = {"n": "--n", "k": "--k", "planner": "--planner", "metric": "--metric", "sampler": "--sampler",
                 "edge_check": "--edge-check", "step": "--step", "elbow": "--elbow", "space": "--space",
                 "seed": "--seed"}
#: Every registered space's edge checks, each once, in registration order: ``--edge-check``'s choices.
EDGE_CHECK_CHOICES = tuple(dict.fromkeys(kind for cls in SPACES.values() for kind in cls.edge_checks))
#: The roadmap's own settings: with ``--roadmap`` the file sets them, and these flags are refused.
ROADMAP_FLAGS = ("--n", "--k", "--seed", "--sampler", "--planner")
#: Their defaults (the flags default to None, so that a flag given can be told from one left out).
PLAN_DEFAULTS = {"n": 100, "k": DEFAULT_K, "seed": 0, "sampler": "uniform", "planner": "prm"}
#: ``simulate``'s flag of each :class:`scara.online.simulate.OnlineSettings` field it sets, and its default (the
#: field's default: tests/test_cli_simulate.py checks that they agree).
ONLINE_FLAGS = (("--rate", "rate_hz", 100.0, "ticks per second [Hz]"),
                ("--horizon", "horizon_s", 0.5, "planning horizon [s]: edges within the obstacles' speed bound times "
                                                "this of an obstacle are blocked for the search"),
                ("--max-time", "max_time_s", 60.0, "the episode stops here if the goal is not reached [s]"))
#: At most this many ticks (``--max-time`` times ``--rate``) per episode: the log holds one row per tick.
MAX_TICKS = 1_000_000


class UsageError(Exception):
    """Bad command-line input; reported in one line with exit code 2."""


class _Exit(Exception):
    """argparse is done (``--help``): leave :func:`main` with this status instead of ``sys.exit``."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would print the usage block too
        raise UsageError(message)

    def _print_message(self, message, file=None):  # --help: argparse would ignore a failed write
        if message and (file is None or file is sys.stdout):
            if not _emit(message):
                raise _Exit(EXIT_WRITE_FAILED)
        else:
            super()._print_message(message, file)

    def exit(self, status=0, message=None):  # after --help: return from main(), do not end the process
        if message:
            self._print_message(message, sys.stderr)
        raise _Exit(status)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _space_help(what: str) -> str:
    """The registered spaces, each with ``what(cls)``."""
    return "; ".join(f"{name}: {what(cls)}" for name, cls in SPACES.items())


def _add_plan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="a bundled scenario name (circles, squares) or a path to a .toml file")
    p.add_argument("--n", type=_positive_int, default=None, help=f"number of roadmap samples (default {PLAN_DEFAULTS['n']})")
    p.add_argument("--k", type=_positive_int, default=None, help=f"neighbours per sample (default {DEFAULT_K})")
    p.add_argument("--seed", type=_seed, default=None, help="random seed, an integer >= 0 (default 0)")
    p.add_argument("--metric", choices=METRICS, default="euclidean", help="distance, eqs. (8)-(11) (default euclidean)")
    p.add_argument("--sampler", choices=SAMPLERS, default=None, help="sample sequence (default uniform)")
    p.add_argument("--planner", choices=PLANNERS, default=None,
                   help="prm (the paper's, k fixed), prm* (k = ceil(e (1 + 1/d) ln n)), or their lazy forms, which "
                        "check an edge only when a shortest path uses it (default prm)")
    p.add_argument("--space", choices=space_names(), default="hand",
                   help="hand: the hand as a point, as in the paper (default); joint: the whole arm, in joint space")
    p.add_argument("--edge-check", choices=EDGE_CHECK_CHOICES, default=None,
                   help=f"local planner (default: the space's certified one: {_space_help(lambda c: c.edge_checks[0])})")
    p.add_argument("--step", type=_positive_float, default=None,
                   help="step of the discrete edge check, in the space's unit (" +
                        _space_help(lambda c: f"[{c.step_unit}], default {c.default_step:g}") + ")")
    p.add_argument("--roadmap", metavar="FILE.npz", default=None,
                   help="query this saved roadmap (--save-roadmap) instead of building one; it sets n, k, the "
                        "planner, the sampler and the seed, and must have been built on the same map, arm, space, "
                        "metric and edge check")
    p.add_argument("--save-roadmap", metavar="FILE.npz", default=None,
                   help="write the roadmap to this file after the query (what a lazy planner learned included)")
    p.add_argument("--no-direct", action="store_true",
                   help="do not try the straight start-goal edge first (the paper's setting: start and goal join "
                        "the roadmap only)")
    p.add_argument("--no-optimum", action="store_true",
                   help="skip the exact shortest path (optimal_length and ratio_to_optimal are then null)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--plot", metavar="FILE.png", help="also draw a figure to this file")


def _parser() -> _Parser:
    parser = _Parser(prog=PROG, description="SCARA + PRM replication: plan collision-free hand paths.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("plan", help="build a PRM on a scenario and find a path from its start to its goal")
    _add_plan_options(p)
    t = sub.add_parser("trajectory", help="plan, then time the path and compute joint motion and torques")
    _add_plan_options(t)
    t.add_argument("--duration", type=_positive_float, default=None,
                   help="total duration [s] (default: from the hand limits 0.25 m/s and 1 m/s^2; quintic only)")
    t.add_argument("--timing", choices=("quintic", "optimal"), default="quintic",
                   help="quintic: minimum jerk per edge under the hand (or joint) limits, the paper replication's "
                        "(default); optimal: the shortest motion within joint speed, acceleration and torque "
                        "limits (TOPP-RA), at rest at every corner")
    for flag, what, default in LIMIT_FLAGS:
        t.add_argument(flag, nargs=2, type=float, metavar=("J1", "J2"), default=None,
                       help=f"--timing optimal: {what} of joints 1 and 2 (default {default[0]:g} {default[1]:g})")
    t.add_argument("--gravity", choices=GRAVITY_CHOICES, default="vertical",
                   help="vertical: as published (default); horizontal: a real SCARA")
    t.add_argument("--elbow", choices=("down", "up"), default="down", help="elbow branch (default down: q2 >= 0)")
    t.add_argument("--shortcut", action="store_true", help="shortcut the path (exactly checked) before timing")
    t.add_argument("--rate", type=_positive_float, default=DEFAULT_RATE_HZ,
                   help=f"sampling rate of the table [Hz] (default {DEFAULT_RATE_HZ:g})")
    t.add_argument("--csv", metavar="FILE", help="write the table (t, x, y, q, q', q'', tau) to this CSV file")
    a = sub.add_parser("animate", help="plan and time the motion, then write a GIF of the arm moving "
                                          "(hand-only plan and whole-arm plan side by side by default)")
    a.add_argument("scenario", help="a bundled scenario name (circles, squares) or a path to a .toml file")
    a.add_argument("--space", choices=space_names() + ("all",), default="all",
                   help="hand: the hand-only plan; joint: the whole-arm plan; all: every space's side by side (default)")
    a.add_argument("--gif", metavar="FILE.gif", required=True, help="the GIF file to write")
    a.add_argument("--fps", type=_positive_float, default=20.0, help="frames per second (default 20)")
    a.add_argument("--n", type=_positive_int, default=1000, help="number of roadmap samples (default 1000)")
    a.add_argument("--k", type=_positive_int, default=DEFAULT_K, help=f"neighbours per sample (default {DEFAULT_K})")
    a.add_argument("--seed", type=_seed, default=0, help="random seed, an integer >= 0 (default 0)")
    a.add_argument("--metric", choices=METRICS, default="euclidean", help="distance, eqs. (8)-(11) (default euclidean)")
    a.add_argument("--elbow", choices=("down", "up"), default="down",
                   help="elbow branch of the hand-only motion (default down: q2 >= 0)")
    s = sub.add_parser("simulate", help="one online episode: the moving obstacles move, the roadmap is updated and "
                                         "the arm replans, waits or moves away at every tick")
    s.add_argument("scenario", help="a bundled scenario name (circles_crossing, circles_parked, ...) or a path to a "
                                    ".toml file; one without moving obstacles is allowed (the arm follows its plan)")
    s.add_argument("--space", choices=space_names(), default="hand",
                   help="hand: the hand as a point (default); joint: the whole arm, in joint space")
    s.add_argument("--n", type=_positive_int, default=1000, help="number of roadmap samples (default 1000)")
    s.add_argument("--k", type=_positive_int, default=DEFAULT_K, help=f"neighbours per sample (default {DEFAULT_K})")
    s.add_argument("--seed", type=_seed, default=0, help="random seed of the roadmap, an integer >= 0 (default 0)")
    for flag, _, default, what in ONLINE_FLAGS:
        s.add_argument(flag, type=float, default=default, help=f"{what} (default {default:g})")
    s.add_argument("--csv", metavar="FILE", help="write the log, one row per tick, to this CSV file")
    s.add_argument("--gif", metavar="FILE.gif", help="write an animation of the episode to this GIF file")
    s.add_argument("--json", action="store_true", help="print one JSON object (the episode's summary) instead of text")
    w = sub.add_parser("sweep", help="run a grid of plans described by a TOML spec (scara.study.sweep), "
                                      "in parallel, into a Parquet table (resumable)")
    w.add_argument("spec", metavar="SPEC.toml", help="the sweep spec (format: scara.study.sweep, README \"Sweeps\")")
    w.add_argument("--jobs", type=_positive_int, default=1, help="worker processes (default 1: in this process)")
    w.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on a dask.distributed cluster, e.g. tcp://host:8786 (--jobs is then ignored)")
    w.add_argument("--out", metavar="FILE.parquet", default=None,
                   help="the table to write, and to resume from (default: the spec's path with .parquet); "
                        "a CSV with the same stem is written beside it")
    return parser


# ---- the entry points -----------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    """Run the command line in process; returns the exit code (see the module docstring)."""
    try:
        args = _parser().parse_args(argv)
        if args.command == "animate":
            return _animate(args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "simulate":
            return _simulate(args)
        settings = _settings(args)
        if args.command == "trajectory":
            args.limits = _limits(args)
        _check_outputs(args)
        scenario = load_scenario(args.scenario)
        problem = _problem(args, scenario)
        _check_size(settings, problem)
        _check_against_problem(args, problem)
    except _Exit as done:
        return done.status
    except (UsageError, ScenarioError) as exc:
        _error(str(exc))
        return EXIT_USAGE
    if args.step is not None and args.edge_check != "discrete":
        _warning(f"--step applies to --edge-check discrete only; ignored with --edge-check {args.edge_check}")
    _warn_base(problem)
    _warn_moving(scenario)
    run_command = _plan if args.command == "plan" else _trajectory
    return run_command(args, problem, settings)


def run() -> int:
    """``python -m scara``: :func:`main`, and a quiet end when stdout is closed or full.

    A closed pipe (``BrokenPipeError``) gives exit code 141 and no message; a
    failed write (``/dev/full``) has been reported by :func:`main` in one line
    on stderr. In both cases stdout is pointed at ``/dev/null`` so that the
    interpreter's final flush of what is still buffered cannot fail again
    ("Exception ignored ..." at shutdown).
    """
    try:
        code = main()
        try:
            sys.stdout.flush()
        except BrokenPipeError:
            raise
        except OSError as exc:  # what is still buffered (argparse's --help ignores write errors)
            _drop_stdout()
            if code != EXIT_WRITE_FAILED:  # not reported yet
                _error(f"cannot write to standard output: {exc.strerror or exc}")
            return EXIT_WRITE_FAILED
    except BrokenPipeError:
        _drop_stdout()
        return EXIT_BROKEN_PIPE
    return code


def _drop_stdout() -> None:
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    finally:
        os.close(devnull)


def _error(message: str) -> None:
    print(f"{PROG}: error: {message}", file=sys.stderr)


def _warning(message: str) -> None:
    print(f"{PROG}: warning: {message}", file=sys.stderr)


_PIECE = 1 << 15  # characters per write of _emit


def _emit(text: str) -> bool:
    """Write ``text`` to stdout at once; False (and one line on stderr) if it cannot be written.

    A closed pipe raises ``BrokenPipeError`` (:func:`run` ends quietly).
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
        _error(f"cannot write to standard output: {exc.strerror or exc}")
        return False
    return True


# ---- checks before any work -------------------------------------------------------------


def _settings(args) -> PRMSettings | None:
    """The planner's settings, validated (limits of the machine included); a bad one names its flag. With
    ``--roadmap`` the file sets them (None here), and a flag that would set them is refused."""
    given = [flag for flag in ROADMAP_FLAGS if getattr(args, _dest(flag)) is not None]
    if args.roadmap is not None:
        if given:
            raise UsageError(f"{given[0]}: the roadmap file ({args.roadmap}) sets n, k, the planner, the sampler and "
                             f"the seed; leave {given[0]} out with --roadmap")
        return None
    for name, default in PLAN_DEFAULTS.items():
        if getattr(args, name) is None:
            setattr(args, name, default)
    try:
        return PRMSettings(args.n, args.k, args.sampler, try_direct=not args.no_direct, planner=args.planner)
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None


def _check_size(settings: PRMSettings | None, problem) -> None:
    """The machine's limit on n k(n) in the problem's space (its dimension sets PRM*'s k), before any work."""
    if settings is not None:
        try:
            settings.check_size(problem.space.dim)
        except SettingsError as exc:
            raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None


def _problem(args, scenario, space: str | None = None):
    """The planning problem of ``scenario`` in ``--space`` (or ``space``) with the flags' metric, edge check, step and
    elbow, both ends checked; a bad flag, a space that cannot stand there or an end with no valid state is one line
    naming the flag or the file (exit 2)."""
    space = args.space if space is None else space
    edge_check = getattr(args, "edge_check", None)
    step = getattr(args, "step", None) if edge_check == "discrete" else None
    try:
        problem = make_problem(scenario, space, metric=getattr(args, "metric", "euclidean"), edge_check=edge_check, step=step,
                               elbow=getattr(args, "elbow", "down"))
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    except ValueError as exc:  # the space cannot stand in the scenario (BaseInObstacleError)
        raise UsageError(f"{scenario.source or scenario.name}: {exc}") from None
    if edge_check is None and hasattr(args, "edge_check"):
        args.edge_check = problem.edge_check
    try:
        problem.check_ends()
    except ValueError as exc:  # EndError
        raise UsageError(f"{scenario.source or scenario.name}: {exc}") from None
    return problem


def _limits(args):
    """``--timing optimal``'s joint limits (a ``Limits``), or ``None`` for the quintic timing. A bad value names
    its flag, as does a limit given with ``--timing quintic`` or ``--duration`` with ``--timing optimal``."""
    given = [flag for flag, _, _ in LIMIT_FLAGS if getattr(args, _dest(flag)) is not None]
    if args.timing != "optimal":
        if given:
            raise UsageError(f"{given[0]}: applies to --timing optimal only (the quintic timing limits the hand)")
        return None
    if args.duration is not None:
        raise UsageError("--duration: applies to --timing quintic only; the optimal timing's duration is the "
                         "shortest the joint limits allow")
    from .motion.limits import Limits  # here: building the parser does not import the motion code

    values = {}
    for (flag, what, default), field in zip(LIMIT_FLAGS, ("qd_max", "qdd_max", "tau_max")):
        pair = tuple(getattr(args, _dest(flag)) or default)
        try:
            Limits(**{field: pair})  # the library's rule: positive and finite
        except ValueError:
            raise UsageError(f"{flag}: {what} must be positive finite numbers, got "
                             f"{' '.join(f'{v:g}' for v in pair)}") from None
        values[field] = pair
    return Limits(**values)


def _dest(flag: str) -> str:
    return flag.lstrip("-").replace("-", "_")


def _warn_base(problem) -> None:
    """A problem whose space plans without the links (the hand's) goes on with the base inside an obstacle: say so.
    (A space that checks the links refuses such a base when the problem is made.)"""
    scenario = problem.scenario
    if scenario.base_obstacle is not None:
        i = scenario.base_obstacle
        _warning(f"the base {scenario.arm.base_xy_m} of scenario {scenario.name} stands inside obstacles[{i}] "
                 f"({type(scenario.obstacles[i]).__name__.lower()}); the {problem.name} space plans without the "
                 f"links, so planning goes on, but a real arm could not stand there")


def _warn_moving(scenario) -> None:
    """Plans see only the fixed obstacles: say so when the scenario has moving ones ([[moving]])."""
    if scenario.moving:
        count = len(scenario.moving)
        _warning(f"scenario {scenario.name} has {count} moving obstacle{'s' if count > 1 else ''} ([[moving]]); "
                 f"this command plans around the fixed obstacles only (`python -m scara simulate` replans around "
                 f"the moving ones)")


def _check_outputs(args) -> None:
    """``--plot``, ``--csv`` and ``--save-roadmap`` must name files that can be written, in directories that exist;
    ``--roadmap`` one that can be read."""
    if args.roadmap is not None and not os.path.isfile(args.roadmap):
        raise UsageError(f"--roadmap: no such file: {args.roadmap!r}")
    if args.save_roadmap is not None:
        _check_output("--save-roadmap", args.save_roadmap, ".npz")
    outputs = [("--plot", args.plot, ".png"), ("--csv", getattr(args, "csv", None), None)]
    given = [(flag, value) for flag, value, _ in outputs if value is not None]
    for flag, value, suffix in outputs:
        if value is not None:
            _check_output(flag, value, suffix)
    if len(given) == 2 and os.path.realpath(given[0][1]) == os.path.realpath(given[1][1]):
        raise UsageError(f"{given[1][0]}: names the same file as {given[0][0]}: {given[1][1]!r}")


def _check_output(flag: str, value: str, suffix: str | None) -> None:
    if value == "":
        raise UsageError(f"{flag}: the file name is empty")
    path = Path(value)
    if value.endswith(("/", os.sep)) or path.is_dir():
        raise UsageError(f"{flag}: {value!r} is a directory; give a file name")
    if suffix is not None:
        if not value.lower().endswith(suffix):
            raise UsageError(f"{flag}: the file name must end in {suffix}, got {value!r}")
        if path.suffix.lower() != suffix:  # "cases/.png": a name that is all suffix
            raise UsageError(f"{flag}: the file name has no name before {suffix}, got {value!r}")
    parent = path.parent
    if not parent.exists():
        raise UsageError(f"{flag}: the directory {str(parent)!r} does not exist (for {value!r})")
    if not parent.is_dir():
        raise UsageError(f"{flag}: {str(parent)!r} is not a directory (for {value!r})")
    try:  # really try: permissions alone do not tell (root, read-only file systems, /sys)
        if path.exists():
            os.close(os.open(path, os.O_WRONLY | os.O_APPEND | os.O_NONBLOCK))
        else:
            os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            os.unlink(path)
    except FileExistsError:  # appeared meanwhile, or a dangling symbolic link: leave it to the writer
        pass
    except OSError as exc:
        if exc.errno != errno.ENXIO:  # ENXIO: a FIFO with no reader yet, which may have one when we write
            raise UsageError(f"{flag}: cannot write {value!r}: {exc.strerror}") from None


def _check_against_problem(args, problem) -> None:
    """What the problem's space cannot do with the flags given: a shortcut, an elbow branch; a ``--duration`` for a
    path that has no length."""
    space, scenario = problem.space, problem.scenario
    if args.command == "trajectory":
        if args.shortcut and not space.shortcuts:
            raise UsageError(f"--shortcut: shortcutting is exact for straight hand edges only; leave it out with "
                             f"--space {space.name}")
        if args.elbow != "down" and not space.uses_elbow:
            raise UsageError(f"--elbow: a path in the {space.name} space fixes the elbow at every configuration; "
                             f"leave --elbow out with --space {space.name}")
    if args.command == "trajectory" and args.duration is not None and tuple(scenario.start) == tuple(scenario.goal):
        raise UsageError(f"--duration: the start equals the goal in scenario {scenario.name}, so the path has no "
                         f"length and its trajectory lasts zero seconds; leave --duration unset")


# ---- the commands -----------------------------------------------------------------------


def _planner(args, problem, settings):
    """The planner: loaded from ``--roadmap``, or built on the problem to the settings' size. A roadmap file that does
    not fit the problem, or is not one, is a usage error naming the file."""
    if args.roadmap is None:
        return make_planner(problem, settings, args.seed)
    try:
        planner = load_planner(args.roadmap, problem)
    except ValueError as exc:
        raise UsageError(f"--roadmap: {exc}") from None
    rm = planner.roadmap
    args.n, args.k, args.seed = rm.n_nodes, planner.k, planner.seed
    args.sampler, args.planner = planner.sampler, planner.name
    return planner


def _solve(args, problem, settings):
    """Build (or load) the roadmap and query it; write ``--save-roadmap``. Returns the result, or an exit code."""
    planner = _planner(args, problem, settings)
    result = planner.solve()
    if args.save_roadmap is not None and not _save("--save-roadmap", args.save_roadmap,
                                                   lambda: planner.save(args.save_roadmap)):
        return EXIT_WRITE_FAILED
    return result


def _optimum(args, problem):
    """The problem's optimum (its space's oracle), or None with ``--no-optimum``."""
    return None if args.no_optimum else problem.optimum


def _optimum_fields(problem, optimum, *, length_m: float | None = None, cost: float | None = None) -> dict:
    """The optimum's fields (:class:`~scara.planning.interfaces.Optimum`): its value and unit, what it is (``"exact"``,
    or the grid reference's description), and a path's measure over it where that compares."""
    unit = problem.space.optimum_unit
    if optimum is None:
        return {"optimal_length": None, "optimal_unit": unit, "ratio_to_optimal": None, "optimum_kind": None,
                "optimum_skipped": True}
    ratio = None if length_m is None else optimum.ratio_of(length_m=length_m, cost=cost, metric=problem.metric_name)
    return {"optimal_length": optimum.value, "optimal_unit": unit, "ratio_to_optimal": ratio,
            "optimum_kind": optimum.description, "optimum_skipped": False}


def _optimum_text(s: dict) -> str:
    if s["optimum_skipped"]:
        return "shortest possible: not computed (--no-optimum)"
    exact = s["optimum_kind"] == "exact"
    if s["optimal_length"] is None:
        return "no collision-free path exists" + ("" if exact else f" ({s['optimum_kind']})")
    if exact:
        return f"shortest possible {s['optimal_length']:.6f} {s['optimal_unit']}"
    return f"reference {s['optimal_length']:.6f} {s['optimal_unit']} ({s['optimum_kind']})"


def _plan(args, problem, settings: PRMSettings) -> int:
    scenario = problem.scenario
    try:
        result = _solve(args, problem, settings)
    except NoFreeSpaceError as exc:
        return _no_free_space(args, problem, exc, _optimum(args, problem))
    except UsageError as exc:
        _error(str(exc))
        return EXIT_USAGE
    if isinstance(result, int):
        return result
    optimum = _optimum(args, problem)
    summary = result.summary()
    summary["scenario"] = scenario.name
    summary["base"] = list(scenario.arm.base_xy_m)
    summary["configurations"] = problem.configurations(result.path).tolist() if result.found else []
    summary.update(_optimum_fields(problem, optimum, length_m=result.length_m if result.found else None,
                                   cost=result.cost))
    if args.roadmap is not None:
        summary["roadmap"] = args.roadmap
    if args.save_roadmap is not None:
        summary["saved_roadmap"] = args.save_roadmap
    if args.plot:
        title = f"{scenario.name}: n = {args.n}, k = {args.k}, seed {args.seed}, {args.edge_check}"

        def draw():
            from .plots.arm import plan_figure_of  # matplotlib only when a figure is asked for

            return plan_figure_of(result, optimum, title, pyplot=False)

        if not _save("--plot", args.plot, draw):
            return EXIT_WRITE_FAILED
        summary["plot"] = args.plot
    if not _emit(_json(summary) if args.json else _plan_text(summary, problem)):
        return EXIT_WRITE_FAILED
    return EXIT_FOUND if result.found else EXIT_NOT_FOUND


def _no_free_space(args, problem, exc: NoFreeSpaceError, optimum) -> int:
    """Sampling found no valid point: no roadmap, no path (exit 1), in one line or one JSON object."""
    scenario = problem.scenario
    reason = f"sampling found no free point: {exc}"
    if args.json:
        summary = {"found": False, "scenario": scenario.name, "reason": reason, "path": [], "length": None,
                   "n_nodes": 0, "n_edges": 0, "seed": args.seed}
        if args.command == "plan":
            summary.update(_optimum_fields(problem, optimum))
        text = _json(summary)
    else:
        detail = "" if args.command != "plan" else f"; {_optimum_text(_optimum_fields(problem, optimum))}"
        text = f"scenario {scenario.name}: no path found ({reason}){detail}\n"
    return EXIT_NOT_FOUND if _emit(text) else EXIT_WRITE_FAILED


def _trajectory(args, problem, settings: PRMSettings) -> int:
    from .motion import report, time_path  # imported here: only this command needs it

    scenario = problem.scenario
    try:
        result = _solve(args, problem, settings)
    except NoFreeSpaceError as exc:
        return _no_free_space(args, problem, exc, None)
    except UsageError as exc:
        _error(str(exc))
        return EXIT_USAGE
    if isinstance(result, int):
        return result
    if not result.found:
        msg = {"found": False, "scenario": scenario.name, "n_nodes": result.n_nodes, "n_edges": result.n_edges}
        text = _json(msg) if args.json else f"scenario {scenario.name}: no path found\n"
        return EXIT_NOT_FOUND if _emit(text) else EXIT_WRITE_FAILED
    path = problem.space.shortcut(result.path) if args.shortcut else result.path
    timing = dict(elbow=args.elbow, gravity=args.gravity, duration_s=args.duration, timing=args.timing,
                  limits=args.limits)
    try:
        traj = time_path(problem.geometric_path(path), scenario.arm, **timing)
    except ValueError as exc:  # e.g. a nodes-only path that crosses the unreachable disc
        _error(f"cannot time the path: {exc}")
        return EXIT_USAGE
    try:
        table = traj.table(args.rate)
    except ValueError as exc:  # too few samples on the shortest edge, or too many rows
        _error(f"--rate: {exc}")
        return EXIT_USAGE
    figures = report(traj, table, scenario).as_dict()  # with link_inside_fraction_of_time, link_inside_max_length_m
    summary = {"found": True, "scenario": scenario.name, "space": problem.name, "base": list(scenario.arm.base_xy_m),
               "start_branch": result.start_branch, "goal_branch": result.goal_branch, "shortcut": args.shortcut,
               "gravity": args.gravity, "elbow": args.elbow if problem.space.uses_elbow else None,
               "planned_length_m": result.length_m, "planned_points": len(result.path),
               **figures, "points": len(path),
               **_optimum_fields(problem, _optimum(args, problem), length_m=figures["path_length_m"], cost=result.cost),
               "configurations": problem.configurations(result.path).tolist(), **_timing_fields(traj, table)}
    if args.roadmap is not None:
        summary["roadmap"] = args.roadmap
    if args.save_roadmap is not None:
        summary["saved_roadmap"] = args.save_roadmap
    if args.shortcut:  # what the shortcut saved: time the planned path the same way
        try:
            summary["planned_duration_s"] = result.trajectory(**timing).duration_s
        except ValueError:  # the planned path itself cannot be timed (a nodes-only path out of reach)
            summary["planned_duration_s"] = None
    if args.csv:
        if not _save("--csv", args.csv, lambda: table.to_csv(args.csv, index=False)):
            return EXIT_WRITE_FAILED
        summary["csv"] = args.csv
    if args.plot:
        title = f"{scenario.name}: n = {args.n}, seed {args.seed}, gravity {args.gravity}"
        if not _save("--plot", args.plot, lambda: _figure().trajectory_figure(table, title, pyplot=False)):
            return EXIT_WRITE_FAILED
        summary["plot"] = args.plot
    if args.json:
        text = _json({**summary, "columns": {c: table[c].to_numpy() for c in table.columns}})
    else:
        text = _trajectory_text(summary, args, len(table))
    return EXIT_FOUND if _emit(text) else EXIT_WRITE_FAILED


def _timing_fields(traj, table) -> dict:
    """The timing, and for the optimal one its limits, its solve time, which limit is active at each sample of
    the table (``""``: none within 2 %), the share of the samples at which each is, and the share of the time
    at which none is."""
    from .motion.optimal import OptimalScaling

    if not isinstance(traj.scaling, OptimalScaling):
        return {"timing": "quintic", "limits": None, "solve_time_s": None, "active_limit": None,
                "share_none_active": None, "active_share": None}
    import numpy as np

    from .motion.limits import active_limits, share_none_active

    limits = traj.scaling.limits
    active = active_limits(table, limits)
    names, counts = np.unique(active, return_counts=True)
    return {"timing": "optimal",
            "limits": {"qd_max_radps": list(limits.qd_max), "qdd_max_radps2": list(limits.qdd_max),
                       "tau_max_nm": list(limits.tau_max)},
            "solve_time_s": traj.scaling.solve_time_s, "active_limit": active.tolist(),
            "share_none_active": share_none_active(table, limits),
            "active_share": {str(k): int(c) / len(active) for k, c in zip(names, counts) if k}}


def _animate(args) -> int:
    """``animate``: plan in the chosen space (every space's, side by side, for ``all``), time the motions, write the GIF."""
    _check_output("--gif", args.gif, ".gif")
    try:  # the machine's limits, before any work
        settings = PRMSettings(args.n, args.k)
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    scenario = load_scenario(args.scenario)
    _warn_moving(scenario)
    spaces = space_names() if args.space == "all" else (args.space,)
    problems = [_problem(args, scenario, space) for space in spaces]
    for problem in problems:
        _check_size(settings, problem)
    from .plots.animation import animate_arms, motion_panel  # here: building the parser does not import matplotlib
    from .motion import link_intrusion

    try:
        results = [make_planner(problem, settings, args.seed).solve() for problem in problems]
    except NoFreeSpaceError as exc:
        _error(f"sampling found no free configuration: {exc}")
        return EXIT_NOT_FOUND
    missing = [r.space for r in results if not r.found]
    if missing:
        text = f"scenario {scenario.name}: no path found in the {' and '.join(missing)} space (n = {args.n}, seed {args.seed})\n"
        return EXIT_NOT_FOUND if _emit(text) else EXIT_WRITE_FAILED
    motions = []
    for r in results:
        trajectory = r.trajectory(elbow=args.elbow)
        motions.append((r.problem, trajectory, link_intrusion(trajectory, r.problem.scenario)))
    panels = [motion_panel(p.space.label, traj, intrusion, p.scenario) for p, traj, intrusion in motions]
    try:
        path, frames = animate_arms(scenario, panels, args.gif, fps=args.fps)
    except OSError as exc:
        _error(f"--gif: cannot write {args.gif!r}: {exc.strerror or exc}")
        return EXIT_WRITE_FAILED
    lines = [f"{p.space.label}: {traj.duration_s:.3f} s, a link inside an obstacle for "
             f"{100 * intrusion.fraction_of_time:.1f} % of the time" for p, traj, intrusion in motions]
    return EXIT_FOUND if _emit("\n".join(lines + [f"{frames} frames written to {path}"]) + "\n") else EXIT_WRITE_FAILED


def _sweep(args) -> int:
    """``sweep``: check the spec and the outputs, run the grid (resuming from ``--out``), write the table.

    Exit codes: 0 every run done and written; 1 the table could not be
    written; 2 a bad spec, output path or unreachable scheduler; 130 interrupted
    (the runs so far are written; run the same command again to resume).
    """
    from .study.sweep import (KEY_COLUMNS, SchedulerError, SpecError, TableWriteError, csv_path, load_spec, read_table,
                              run_sweep)

    try:
        spec = load_spec(args.spec)
    except SpecError as exc:
        raise UsageError(str(exc)) from None
    if args.out is None:
        spec_path = Path(args.spec)
        args.out = str(spec_path.with_name(spec_path.stem + ".parquet"))
    _check_output("--out", args.out, ".parquet")
    _check_output("--out", str(csv_path(args.out)), ".csv")
    try:
        old = read_table(args.out)
    except ValueError as exc:
        raise UsageError(f"--out: {exc}") from None
    if old is not None:
        keys = {run.key for run in spec.runs()}
        stray = sum(key not in keys for key in zip(*(old[c].tolist() for c in KEY_COLUMNS)))
        if stray:
            _warning(f"--out {args.out} holds {stray} rows that are not runs of {args.spec}: the table written "
                     f"in their place leaves them out")
    t0 = time.perf_counter()
    try:
        table = run_sweep(spec, jobs=args.jobs, scheduler=args.scheduler, out=args.out)
    except SchedulerError as exc:
        raise UsageError(str(exc)) from None
    except KeyboardInterrupt:
        _error(f"interrupted; the runs done so far are in {args.out}: run the same command again to resume")
        return 130
    except TableWriteError as exc:
        _error(f"--out: {exc}")
        return EXIT_WRITE_FAILED
    found = int(table["found"].sum())
    text = (f"{len(table)} runs ({found} found a path) in {time.perf_counter() - t0:.1f} s; "
            f"written to {args.out} and {csv_path(args.out)}\n")
    return EXIT_FOUND if _emit(text) else EXIT_WRITE_FAILED


def _online_settings(args):
    """``simulate``'s :class:`~scara.online.simulate.OnlineSettings`, checked by its own rule; a bad value names its
    flag, as does an episode of more than :data:`MAX_TICKS` ticks."""
    from .online.simulate import OnlineSettings

    for flag, field, _, _ in ONLINE_FLAGS:
        try:
            OnlineSettings(**{field: getattr(args, _dest(flag))})
        except ValueError as exc:
            raise UsageError(f"{flag}: {exc}") from None
    settings = OnlineSettings(**{field: getattr(args, _dest(flag)) for flag, field, _, _ in ONLINE_FLAGS})
    ticks = math.floor(settings.max_time_s * settings.rate_hz + 1e-9) + 1
    if ticks > MAX_TICKS:
        raise UsageError(f"--max-time: {settings.max_time_s:g} s at --rate {settings.rate_hz:g} Hz is {ticks:.3g} "
                         f"ticks; at most {MAX_TICKS} (the log holds one row per tick)")
    return settings


def _simulate(args) -> int:
    """``simulate``: check everything, build the roadmap, run one online episode, report it (text or JSON)."""
    settings = _online_settings(args)
    try:  # the machine's limits, before any work
        PRMSettings(args.n, args.k)
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    for flag, value, suffix in (("--csv", args.csv, None), ("--gif", args.gif, ".gif")):
        if value is not None:
            _check_output(flag, value, suffix)
    if args.csv is not None and args.gif is not None and os.path.realpath(args.csv) == os.path.realpath(args.gif):
        raise UsageError(f"--gif: names the same file as --csv: {args.gif!r}")
    scenario = load_scenario(args.scenario)
    _warn_base(_problem(args, scenario))
    from .online.simulate import MotionlessObstacleError, simulate  # here: the parser does not import online code

    t0 = time.perf_counter()
    try:
        episode = simulate(scenario, settings.rate_hz, space=args.space, n=args.n, k=args.k, seed=args.seed,
                           settings=settings)
    except NoFreeSpaceError as exc:
        _error(f"sampling found no free configuration: {exc}")
        return EXIT_NOT_FOUND
    except MotionlessObstacleError as exc:
        _error(f"{scenario.source or scenario.name}: {exc}")
        return EXIT_USAGE
    seconds = time.perf_counter() - t0
    summary = episode.summary()
    summary.update(moving_obstacles=len(scenario.moving), static_path_found=bool(episode.static.found), n=args.n,
                   k=args.k, seed=args.seed, horizon_s=settings.horizon_s, max_time_s=settings.max_time_s,
                   seconds=seconds)
    if args.csv:
        if not _save("--csv", args.csv, lambda: episode.log.to_csv(args.csv, index=False)):
            return EXIT_WRITE_FAILED
        summary["csv"] = args.csv
    if args.gif:
        from .plots.online import online_gif  # written beside this command; matplotlib only when a GIF is asked for

        def write_gif():
            online_gif(episode, args.gif)

        if not _save("--gif", args.gif, write_gif):
            return EXIT_WRITE_FAILED
        summary["gif"] = args.gif
    for text in summary["warnings"]:
        _warning(text)
    if summary["contacts_moving"]:
        _warning(f"{summary['contacts_moving']} ticks with a contact while the arm was moving: passive safety "
                 f"should rule that out (a bug)")
    if not _emit(_json(summary) if args.json else _simulate_text(summary)):
        return EXIT_WRITE_FAILED
    return EXIT_FOUND if summary["reached_goal"] and not summary["contacts_moving"] else EXIT_NOT_FOUND


def _save(flag: str, path: str, write) -> bool:
    """Run ``write`` (which writes ``path``); False, with one line on stderr, if the system refuses."""
    try:
        figure = write()
        if figure is not None:
            figure.savefig(path, dpi=150, format="png")
    except OSError as exc:  # the checks before the work passed: a full disk, a file system gone read-only, ...
        _error(f"{flag}: cannot write {path!r}: {exc.strerror or exc}")
        return False
    return True


# ---- output ------------------------------------------------------------------------------


def _finite(value):
    """``value`` with every non-finite float replaced by None (JSON has no Infinity or NaN)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if hasattr(value, "dtype") and hasattr(value, "tolist"):  # a numpy array or scalar
        import numpy as np

        a = np.asarray(value)
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            return _finite(a.tolist())
        return a.tolist()
    return value


def _json(summary: dict) -> str:
    """One line of strict JSON (``allow_nan=False``: a non-finite number that slipped through fails loudly)."""
    return json.dumps(_finite(summary), allow_nan=False) + "\n"


def _plan_text(s: dict, problem) -> str:
    st = s["settings"]
    lines = [f"scenario {s['scenario']}: n = {st['n']}, k = {st['k']}, seed {s['seed']}, metric {st['metric']}, "
             f"sampler {st['sampler']}, edge check {st['edge_check']}",
             f"roadmap: {s['n_nodes']} nodes, {s['n_edges']} edges; planner {st['planner']} (k = {s['k_used']} in effect), "
             f"{s['edges_checked']} edges checked, {s['searches']} {'search' if s['searches'] == 1 else 'searches'}"]
    optimum = _optimum_text(s)
    if s["found"]:
        ratio = "" if s["ratio_to_optimal"] is None else f" (ratio {s['ratio_to_optimal']:.4f})"
        direct = " (the direct edge from start to goal)" if s["direct"] else ""
        space = problem.space
        branches = f", {s['start_branch']} to {s['goal_branch']}" if space.branched else ""
        lines.append(f"path: {len(s['path'])} {space.state_word}s{direct}{branches}, cost {s['cost']:.6f} "
                     f"(metric {st['metric']}), hand length {s['length']:.6f} m; {optimum}{ratio}")
    else:
        lines.append(f"no path found; {optimum}")
    phases = ", ".join(f"{k} {1e3 * v:.2f}" for k, v in s["seconds_by_phase"].items())
    lines.append(f"time: {1e3 * s['seconds']:.2f} ms ({phases} ms)")
    if "plot" in s:
        lines.append(f"plot written to {s['plot']}")
    return "\n".join(lines) + "\n"


def _trajectory_text(s: dict, args, n_rows: int) -> str:
    samples = "1 sample" if n_rows == 1 else f"{n_rows} samples"
    lines = [f"scenario {s['scenario']}: path {s['path_length_m']:.4f} m, {s['points']} points, "
             f"{s['duration_s']:.3f} s, {samples} at {args.rate:g} Hz, gravity {args.gravity}, timing {s['timing']}"]
    if s["timing"] == "optimal":
        lim = s["limits"]
        shares = ", ".join(f"{k} {100 * v:.1f} %" for k, v in sorted(s["active_share"].items(), key=lambda kv: -kv[1]))
        lines.append(f"time-optimal (TOPP-RA, {1000 * s['solve_time_s']:.0f} ms) within |q'| <= "
                     f"{lim['qd_max_radps'][0]:g}, {lim['qd_max_radps'][1]:g} rad/s, |q''| <= "
                     f"{lim['qdd_max_radps2'][0]:g}, {lim['qdd_max_radps2'][1]:g} rad/s^2, |tau| <= "
                     f"{lim['tau_max_nm'][0]:g}, {lim['tau_max_nm'][1]:g} N m; active: {shares}; none within 2 % "
                     f"for {100 * s['share_none_active']:.1f} % of the time")
    if args.shortcut:
        planned = "" if s["planned_duration_s"] is None else f", {s['planned_duration_s']:.3f} s"
        lines.append(f"shortcut from {s['planned_length_m']:.4f} m, {s['planned_points']} points{planned} as planned")
    ratio = "" if s["ratio_to_optimal"] is None else f" (ratio {s['ratio_to_optimal']:.4f})"
    lines.append(f"{_optimum_text(s)}{ratio}")
    clearance = s["min_obstacle_clearance_m"]
    clearance = "no obstacles" if not math.isfinite(clearance) else f"clearance {clearance:.4f} m to obstacles"
    lines.append(f"hand off the straight chords between waypoints by at most {s['hand_chord_deviation_m']:.2e} m; "
                 f"{clearance}, {s['min_reach_margin_m']:.4f} m to the reach limits")
    lines.append(f"a link inside an obstacle for {100 * s['link_inside_fraction_of_time']:.1f} % of the motion time "
                 f"(at worst {s['link_inside_max_length_m']:.4f} m of link inside)")
    for key, unit in (("peak_qd_radps", "rad/s"), ("peak_qdd_radps2", "rad/s^2"), ("peak_tau_nm", "N m")):
        lines.append(f"{key}: joint 1 {s[key][0]:.4g}, joint 2 {s[key][1]:.4g} {unit}")
    for key in ("csv", "plot"):
        if key in s:
            lines.append(f"{key} written to {s[key]}")
    return "\n".join(lines) + "\n"


def _simulate_text(s: dict) -> str:
    count = s["moving_obstacles"]
    moving = (f"{count} moving obstacle{'s' if count > 1 else ''}, speed bound {s['speed_bound_mps']:.3g} m/s"
              if count else "no moving obstacles ([[moving]]): the arm follows its plan on the fixed obstacles")
    lines = [f"scenario {s['scenario']}, {s['space']} space: {moving}",
             f"roadmap n = {s['n']}, k = {s['k']}, seed {s['seed']}: {s['roadmap_nodes']} nodes, {s['roadmap_edges']} "
             f"edges; {s['ticks']} ticks at {s['rate_hz']:g} Hz, horizon {s['horizon_s']:g} s; "
             f"built and run in {s['seconds']:.2f} s"]
    if not s["static_path_found"]:
        lines.append("the roadmap has no path from start to goal even on the fixed obstacles alone (there may be "
                     "none; else try a larger --n or another --seed)")
    if s["reached_goal"]:
        lines.append(f"reached the goal at t = {s['time_to_goal_s']:.2f} s")
    else:
        lines.append(f"did not reach the goal within {s['max_time_s']:g} s")
    dt = 1.0 / s["rate_hz"]
    standing = s["contacts_standing"]
    ok = "and is" if s["contacts_moving"] == 0 else "and is NOT: a bug"
    lines.append(f"contacts while moving: {s['contacts_moving']} ticks (must be 0, {ok}: an edge is started only "
                 f"when no obstacle can reach it before the arm is at rest at its end)")
    lines.append(f"contacts while standing: {standing} ticks" + (
        f" ({standing * dt:.2f} s: an obstacle ran into the arm at rest)" if standing else ""))
    waits = [text for _, kind, text in s["events"] if kind == "wait"]
    wait_t = [t for t, kind, _ in s["events"] if kind == "wait"]
    if s["waited"] and waits:
        reason = waits[0].removeprefix("waiting: ")
        wait = f"waited {s['wait_time_s']:.2f} s in all, first at t = {wait_t[0]:.2f} s: {reason}"
    else:
        wait = "never waited"
    lines.append(f"replans: {s['replans']}; evasions: {s['evasions']}; {wait}")
    u, ph = s["update_ms"], s["phase_ms_median"]
    searched = s["search_ms_when_searched"]
    searched = "" if searched is None else f" (search {searched:.3f} ms when it ran)"
    lines.append(f"update time per tick: p50 {u['p50']:.3f}, p99 {u['p99']:.3f}, max {u['max']:.3f} ms; median per "
                 f"phase: lookup {ph['lookup']:.3f}, re-check {ph['recheck']:.3f}, search {ph['search']:.3f}, "
                 f"evasion {ph['evade']:.3f} ms{searched}")
    clearance = s["min_clearance_m"]
    if math.isfinite(clearance):
        lines.append(f"least clearance to any obstacle: {clearance:.4f} m")
    for key in ("csv", "gif"):
        if key in s:
            lines.append(f"{key} written to {s[key]}")
    return "\n".join(lines) + "\n"


def _figure():
    """:mod:`scara.plots.maps`, imported only when a figure is asked for (matplotlib takes 0.3 s to load).

    Its figures are drawn with ``pyplot=False``: a bare Figure needs no
    backend, so the command line chooses none for the process.
    """
    from .plots import maps as plotting

    return plotting
