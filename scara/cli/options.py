"""The options every planning subcommand shares, declared once, and the checks made before any work.

``plan``, ``trajectory``, ``animate`` and ``simulate`` take the same
planning options with the same defaults (:func:`add_planning_options`):
``--n``, ``--k``, ``--seed``, ``--metric``, ``--planner``, ``--sampler``,
``--space``, ``--edge-check``, ``--step``, ``--elbow`` and ``--json``. The
defaults and the choices come from the library (:mod:`scara.planning`), and
every value is checked by the library's own validators, so a bad one is
refused with the library's words, naming the flag.

A flag that a choice makes meaningless is refused, never ignored: ``--k``
with a planner that sets k itself, ``--elbow up`` in a space that fixes the
elbow, ``--step`` with an edge check that has no step.
"""

from __future__ import annotations

import argparse
import errno
import inspect
import os
import sys
from pathlib import Path

from .._arrays import check_positive_int, check_seed, positive_number
from ..planning.problem import ELBOWS, make_problem
from ..planning.prm import PLANNERS
from ..planning.samplers import SAMPLERS
from ..planning.settings import DEFAULT_K, DEFAULT_N, PRMSettings, SettingsError
from ..planning.spaces import SPACES, space_names
from ..model.robot import RobotError
from ..model.robot_files import bundled_robots, load_robot
from ..world.scenario import bundled_scenarios, load_scenario
from .output import Done, UsageError, emit, warning, EXIT_WRITE_FAILED

#: The planning options' defaults: the library's (:class:`~scara.planning.settings.PRMSettings`,
#: :func:`~scara.planning.problem.make_problem`). The flags default to None, so that a flag given can be told from
#: one left out; these fill them in.
_PROBLEM = inspect.signature(make_problem).parameters
DEFAULTS = {"n": DEFAULT_N, "k": DEFAULT_K, "seed": 0, "sampler": PRMSettings.sampler, "planner": PRMSettings.planner,
            "metric": _PROBLEM["metric"].default, "space": _PROBLEM["space"].default,
            "elbow": _PROBLEM["elbow"].default}
#: The command-line flag of each setting (``SettingsError.field``).
SETTING_FLAGS = {"n": "--n", "k": "--k", "planner": "--planner", "metric": "--metric", "sampler": "--sampler",
                 "edge_check": "--edge-check", "step": "--step", "elbow": "--elbow", "space": "--space",
                 "seed": "--seed"}
#: Every registered space's metrics, each once, in registration order: ``--metric``'s choices (the problem refuses
#: one its space does not take, naming ``--metric``).
METRIC_CHOICES = tuple(dict.fromkeys(name for cls in SPACES.values() for name in cls.metrics))
#: Every registered space's edge checks, each once, in registration order: ``--edge-check``'s choices.
EDGE_CHECK_CHOICES = tuple(dict.fromkeys(kind for cls in SPACES.values() for kind in cls.edge_checks))


class Parser(argparse.ArgumentParser):
    """argparse, with a bad argument raised as :class:`UsageError` (one line) and ``--help`` that returns."""

    def error(self, message):  # argparse would print the usage block too
        raise UsageError(message)

    def _print_message(self, message, file=None):  # --help: argparse would ignore a failed write
        if message and (file is None or file is sys.stdout):
            if not emit(message):
                raise Done(EXIT_WRITE_FAILED)
        else:
            super()._print_message(message, file)

    def exit(self, status=0, message=None):  # after --help: return from main(), do not end the process
        if message:
            self._print_message(message, sys.stderr)
        raise Done(status)


def _typed(parse, check, what: str):
    """An argparse type: ``parse`` the text (``int``, ``float``), then the library's ``check(value, name)``."""

    def convert(text: str):
        try:
            value = parse(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        try:
            out = check(value, "the value")
        except (TypeError, ValueError):
            raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
        return value if out is None else out

    return convert


positive_int = _typed(int, check_positive_int, "a positive integer")
seed_int = _typed(int, check_seed, "an integer >= 0")
positive_float = _typed(float, lambda value, name: positive_number(name, value), "a positive finite number")


def robot_help() -> str:
    return "a bundled robot (" + ", ".join(bundled_robots()) + "), a robot file (.toml) or a URDF (.urdf)"


def scenario_help() -> str:
    return ("a bundled scenario (" + ", ".join(bundled_scenarios()) + ") or a path to a .toml file")


def _spaces_help(what) -> str:
    return "; ".join(f"{name}: {what(cls)}" for name, cls in SPACES.items())


def add_planning_options(p: argparse.ArgumentParser, *, many_spaces: bool = False, target: str | None = None,
                         target_help: str | None = None) -> None:
    """The planning options (module docstring). ``many_spaces``: ``--space`` takes one or more spaces (default
    every one drawn in the plane, :func:`planar_spaces`), for the subcommand that draws them side by side;
    ``target`` and ``target_help``: the positional argument's name and help where it is more than a scenario."""
    p.add_argument("scenario", metavar=target, help=target_help or scenario_help())
    p.add_argument("--n", type=positive_int, default=None, help=f"roadmap samples (default {DEFAULTS['n']})")
    p.add_argument("--k", type=positive_int, default=None,
                   help=f"neighbours per sample, for the planners with a fixed k (default {DEFAULTS['k']})")
    p.add_argument("--seed", type=seed_int, default=None, help="random seed, an integer >= 0 (default 0)")
    p.add_argument("--metric", choices=METRIC_CHOICES, default=None,
                   help="distance (default euclidean): " + _spaces_help(lambda c: ", ".join(c.metrics)) +
                        "; eqs. (8)-(11), and the cell's time [s], the slowest joint's time at its top speed")
    p.add_argument("--sampler", choices=SAMPLERS, default=None, help=f"sample sequence (default {DEFAULTS['sampler']})")
    p.add_argument("--planner", choices=tuple(PLANNERS), default=None,
                   help="prm (the paper's, k fixed), prm* (k = ceil(e (1 + 1/d) ln n)), or their lazy forms, which "
                        f"check an edge only when a shortest path uses it (default {DEFAULTS['planner']})")
    spaces = _spaces_help(lambda c: c.label)
    if many_spaces:
        p.add_argument("--space", choices=space_names(), nargs="+", default=None,
                       help=f"the spaces to plan in, side by side ({spaces}; default: those drawn in the plane, "
                            f"{', '.join(planar_spaces())})")
    else:
        p.add_argument("--space", choices=space_names(), default=None,
                       help=f"the space to plan in ({spaces}; default {DEFAULTS['space']})")
    p.add_argument("--edge-check", choices=EDGE_CHECK_CHOICES, default=None,
                   help=f"local planner (default: the space's certified one: {_spaces_help(lambda c: c.edge_checks[0])})")
    p.add_argument("--step", type=positive_float, default=None,
                   help="step of the discrete edge check, in the space's unit (" +
                        _spaces_help(lambda c: f"[{c.step_unit}], default {c.default_step:g}") + ")")
    p.add_argument("--elbow", choices=ELBOWS, default=None,
                   help="elbow branch of a hand path's joint motion (default down: q2 >= 0); the joint space fixes "
                        "the elbow at every configuration")
    p.add_argument("--robot", metavar="ROBOT", default=None,
                   help=f"the robot standing at the scenario's base: {robot_help()}; its J1 and J2 are the arm's "
                        "and, in a cell, it is the cell's robot (default: the scenario's)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")


def fill_defaults(args, *, many_spaces: bool = False) -> None:
    """The planning flags left out take the library's defaults (:data:`DEFAULTS`; with ``many_spaces``, ``--space``
    every registered space whose motions are the plane's); the ones given are recorded in ``args.given``."""
    args.given = {name for name in DEFAULTS if getattr(args, name, None) is not None}
    for name, default in DEFAULTS.items():
        if getattr(args, name, None) is None:
            setattr(args, name, list(planar_spaces()) if name == "space" and many_spaces else default)


def planar_spaces() -> tuple[str, ...]:
    """The registered spaces whose motions the plane's motion code times, reports and draws."""
    return tuple(name for name, cls in SPACES.items() if cls.planar_motion)


def check_planar(command: str, spaces) -> None:
    """A one-line refusal of a space whose motions are not the plane's, for ``command``, which reports and draws
    the plane's (``python -m scara task`` times and draws the cell's)."""
    for name in [spaces] if isinstance(spaces, str) else spaces:
        if not SPACES[name].planar_motion:
            raise UsageError(f"--space: {command} times and draws motions in the plane ({', '.join(planar_spaces())}); "
                             f"the {name} space's motions are timed and drawn by `python -m scara task` (--gif)")


def settings(args) -> PRMSettings:
    """The planner's settings, checked (the machine's limits included); a bad one names its flag. ``--k`` with a
    planner that sets k itself is refused."""
    if "k" in args.given and not PLANNERS[args.planner].fixed_k:
        raise UsageError(f"--k: the {args.planner} planner sets k itself (k(n) = ceil(e (1 + 1/d) ln n)); "
                         f"leave --k out")
    try:
        return PRMSettings(args.n, args.k, args.sampler, try_direct=not getattr(args, "no_direct", False),
                           planner=args.planner)
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None


def scenario(args):
    """The scenario file or bundled name, with ``--robot`` standing in it where given
    (:meth:`~scara.world.scenario.Scenario.with_robot`); a bad file is one line naming the file and field."""
    sc = load_scenario(args.scenario)
    given = robot(args)
    return sc if given is None else sc.with_robot(given)


def robot(args):
    """The ``--robot`` flag's robot (:func:`scara.model.robot_files.load_robot`), or None where it is left out; a bad
    one is one line naming the flag and the file."""
    if getattr(args, "robot", None) is None:
        return None
    try:
        return load_robot(args.robot)
    except RobotError as exc:
        raise UsageError(f"--robot: {exc}") from None


def problem(args, scenario, space: str, settings: PRMSettings | None = None, *, check_elbow: bool = True):
    """The planning problem of ``scenario`` in ``space`` with the flags' metric, edge check, step and elbow, both
    ends checked, and the machine's limit on the roadmap's size in that space; a bad flag, a space that cannot
    stand there or an end with no valid state is one line naming the flag or the file (exit 2). ``check_elbow``:
    refuse ``--elbow up`` in a space that fixes the elbow (a subcommand drawing several spaces checks it once)."""
    cls = SPACES[space]
    if check_elbow and "elbow" in args.given and args.elbow != DEFAULTS["elbow"] and not cls.uses_elbow:
        raise UsageError(f"--elbow: a path in the {space} space fixes the elbow at every configuration; "
                         f"leave --elbow out with --space {space}")
    edge_check = args.edge_check
    if args.step is not None and (edge_check or cls.edge_checks[0]) != "discrete":
        raise UsageError(f"--step: applies to --edge-check discrete only; leave it out with --edge-check "
                         f"{edge_check or cls.edge_checks[0]}")
    try:
        made = make_problem(scenario, space, metric=args.metric, edge_check=edge_check, step=args.step,
                            elbow=args.elbow)
    except SettingsError as exc:
        raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    except ValueError as exc:  # the space cannot stand in the scenario (BaseInObstacleError)
        raise UsageError(f"{scenario.source or scenario.name}: {exc}") from None
    try:
        made.check_ends()
    except ValueError as exc:  # EndError
        raise UsageError(f"{scenario.source or scenario.name}: {exc}") from None
    if settings is not None:
        try:
            settings.check_size(made.space.dim)
        except SettingsError as exc:
            raise UsageError(f"{SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    return made


def warn_k_capped(args, k_in_effect: int) -> None:
    """A fixed ``--k`` above what the roadmap can give (n - 1 others per node): say so."""
    if PLANNERS[args.planner].fixed_k and args.k > k_in_effect:
        warning(f"--k {args.k}: a roadmap of {args.n} nodes gives each node at most {k_in_effect} neighbours; "
                f"k = {k_in_effect} in effect")


def warn_base(problem) -> None:
    """A problem whose space plans without the links (the hand's) goes on with the base inside an obstacle: say so.
    (A space that checks the links refuses such a base when the problem is made.)"""
    sc = problem.scenario
    if sc.base_obstacle is not None:
        i = sc.base_obstacle
        warning(f"the base {sc.arm.base_xy_m} of scenario {sc.name} stands inside obstacles[{i}] "
                f"({type(sc.obstacles[i]).__name__.lower()}); the {problem.name} space plans without the "
                f"links, so planning goes on, but a real arm could not stand there")


def warn_moving(scenario) -> None:
    """Plans see only the fixed obstacles: say so when the scenario has moving ones ([[moving]])."""
    if scenario.moving:
        count = len(scenario.moving)
        warning(f"scenario {scenario.name} has {count} moving obstacle{'s' if count > 1 else ''} ([[moving]]); "
                f"this command plans around the fixed obstacles only (`python -m scara simulate` replans around "
                f"the moving ones)")


def check_outputs(outputs) -> None:
    """``outputs``: (flag, value, suffix or None) of the files a command will write; each must be writable, in a
    directory that exists, and no two the same file."""
    given = [(flag, value) for flag, value, _ in outputs if value is not None]
    for flag, value, suffix in outputs:
        if value is not None:
            check_output(flag, value, suffix)
    seen = {}
    for flag, value in given:
        real = os.path.realpath(value)
        if real in seen:
            raise UsageError(f"{flag}: names the same file as {seen[real]}: {value!r}")
        seen[real] = flag


def check_output(flag: str, value: str, suffix: str | None) -> None:
    """``value`` names a file that can be written (tried, not guessed from permissions), ending in ``suffix``."""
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
