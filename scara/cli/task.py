"""``task FILE``: plan a pick-and-place task in its cell (:mod:`scara.tasks`) and report its legs and times.

``FILE`` is a task file (a bundled name or a path) or ``standard-cycle``, the built-in standard cycle of the
robot (``--robot``, default the paper's). The planning options are the other subcommands' (the cell space,
whose metric defaults to ``time`` here); ``--order`` overrides the file's order; ``--json`` prints one object
with :data:`~scara.cli.schema.TASK_KEYS`, ``--csv`` writes the legs' table, ``--gif`` an animation of the task.
"""

from __future__ import annotations

import dataclasses

from . import options
from ..motion.scaling import TIMINGS
from .output import EXIT_DONE, EXIT_NO_PATH, UsageError, as_json, finish, save
from .schema import TASK_KEYS, filled

#: The name that stands for the built-in standard cycle instead of a task file.
STANDARD_CYCLE = "standard-cycle"
#: The sampling rate of the GIF's motion [Hz].
GIF_RATE_HZ = 100.0


def add_parser(sub) -> None:
    p = sub.add_parser("task", help="plan a task's stations in its cell: vertical moves at each, transfers "
                                    "between them on one roadmap, the visiting order, the durations")
    options.add_planning_options(p)
    p.add_argument("--order", choices=("given", "optimize"), default=None,
                   help="visit the stations as listed, or in the order that makes the transfers cheapest "
                        "(default: the task file's)")
    p.add_argument("--csv", metavar="FILE.csv", default=None, help="write the legs' table to this file")
    p.add_argument("--gif", metavar="FILE.gif", default=None, help="write an animation of the task to this file")


def load(args):
    """The task the positional argument names (a bundled name, a file or ``standard-cycle``), with ``--robot``
    standing in its cell where given; a bad one is one line."""
    from ..model.robot import PAPER_ROBOT
    from ..tasks.cycle import standard_cycle
    from ..tasks.file import TaskError, load_task

    robot = options.robot(args)
    if args.scenario == STANDARD_CYCLE:
        return standard_cycle(robot or PAPER_ROBOT)
    try:
        task = load_task(args.scenario)
    except (TaskError, TypeError) as exc:
        raise UsageError(str(exc)) from None
    if robot is not None:
        task = dataclasses.replace(task, scenario=task.scenario.with_robot(robot))
    return task


def prepare(args):
    """Everything checked before a task is planned, for ``task`` and ``execute``: the flags (``--space`` and
    ``--elbow`` are the cell's and the stations' to choose), the settings, the output files, the task and its cell
    problem. Returns ``(task, problem, settings)``."""
    from ..planning.problem import make_problem
    from ..planning.settings import SettingsError

    options.fill_defaults(args)
    if "space" in args.given:
        raise UsageError(f"--space: a task is planned in the cell space, always; leave --space out (got "
                         f"{args.space})")
    if "elbow" in args.given:
        raise UsageError(f"--elbow: a task's stations choose their elbow branches (the cheapest); leave --elbow "
                         f"out (got {args.elbow})")
    if "metric" not in args.given:
        args.metric = "time"
    settings = options.settings(args)
    options.check_outputs([("--csv", args.csv, ".csv"), ("--gif", args.gif, ".gif")])
    task = load(args)
    try:
        problem = make_problem(task.scenario, "cell", metric=args.metric, edge_check=args.edge_check,
                               step=args.step)
        settings.check_size(problem.space.dim)
    except SettingsError as exc:
        raise UsageError(f"{options.SETTING_FLAGS.get(exc.field, exc.field)}: {exc}") from None
    except ValueError as exc:
        raise UsageError(f"{task.source or task.name}: {exc}") from None
    return task, problem, settings


def run(args) -> int:
    from ..planning.prm import make_planner
    from ..planning.samplers import NoFreeSpaceError
    from ..tasks.file import TaskError
    from ..tasks.plan import NoTransferError, plan_task

    task, problem, settings = prepare(args)
    try:
        planner = make_planner(problem, settings, args.seed)
        plan = plan_task(task, planner, order=args.order, seed=args.seed)
    except (TaskError, NoFreeSpaceError) as exc:
        raise UsageError(str(exc)) from None
    except NoTransferError as exc:
        out = filled(TASK_KEYS, {"command": "task", "task": task.name, "task_file": _text(task.source),
                                 "found": False, "reason": str(exc)})
        return finish(as_json(out) if args.json else f"no plan: {exc}\n", EXIT_NO_PATH)
    table = plan.table()
    if args.csv is not None:
        save("--csv", args.csv, lambda: table.to_csv(args.csv, index=False))
    if args.gif is not None:
        save("--gif", args.gif, lambda: _gif(plan, problem, args.gif))
    out = fields(plan, problem, args)
    if args.json:
        return finish(as_json(out), EXIT_DONE)
    lines = [f"task {task.name!r}: {len(task.stations)} stations, order {out['order_rule']} "
             f"({' -> '.join(out['order'])}{' -> ' + out['order'][0] if task.cycle else ''}), robot {out['robot']}",
             table.to_string(index=False),
             f"cost {plan.cost:.6g} ({args.metric}); duration {out['duration_quintic_s']:.4g} s quintic, "
             f"{out['duration_optimal_s']:.4g} s time-optimal, {out['duration_jerk_s']:.4g} s jerk-limited (at the "
             f"robot's speed_max and accel_max, and a jerk of accel_max / 50 ms)"]
    if out["published_cycle_time_s"] is not None and args.scenario == STANDARD_CYCLE:
        lines.append(f"published standard cycle time: {out['published_cycle_time_s']:g} s")
    return finish("\n".join(lines) + "\n", EXIT_DONE)


def _text(path):
    return None if path is None else str(path)


def fields(plan, problem, args) -> dict:
    """The task's answer in :data:`TASK_KEYS`."""
    task = plan.task
    robot = problem.scenario.cell.robot
    legs = [{"kind": leg.kind, "start": leg.start, "end": leg.end, "branch": leg.branch,
             "states": leg.path.tolist(), "cost": leg.cost,
             **{f"duration_{t}_s": leg.durations_s.get(t) for t in TIMINGS}} for leg in plan.legs]
    return filled(TASK_KEYS, {
        "command": "task", "task": task.name, "task_file": _text(task.source), "scenario": task.scenario.name,
        "robot": robot.name, "found": True, "reason": None, "stations": [s.name for s in task.stations],
        "order_rule": plan.order_rule, "order": [task.stations[i].name for i in plan.order], "cycle": task.cycle,
        "metric": args.metric, "state_unit": "(rad, rad, m)", "cost": plan.cost, "order_cost": plan.order_cost,
        **{f"duration_{t}_s": plan.duration_s(t) for t in TIMINGS},
        "published_cycle_time_s": robot.cycle_time_s, "legs": legs, "n": args.n, "k": args.k,
        "planner": args.planner, "sampler": args.sampler, "seed": args.seed, "edge_check": problem.edge_check,
        "plan_time_s": plan.seconds["total"], "csv_file": args.csv, "gif_file": args.gif})


def _gif(plan, problem, path):
    """The task's motion, leg after leg, at the time-optimal timing's samples (:func:`scara.plots.cell.task_gif`)."""
    from ..plots.cell import task_gif
    from ..tasks.plan import task_motion

    states, times = task_motion(plan, problem, GIF_RATE_HZ)
    task_gif(problem.scenario, states, times, path, title=plan.task.name)
