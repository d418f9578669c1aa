"""``execute SCENARIO_OR_TASK``: plan, time, and run the motion in MuJoCo (:mod:`scara.execution`).

A scenario is planned as ``trajectory`` plans it (the planning and timing options); a task (a bundled task name,
a task file, or ``standard-cycle``) as ``task`` plans it, each leg timed at its robot's limits. A name that is
both a bundled task and a bundled scenario is the task; give the scenario's path to run the scenario. The motion
is then run at 1 kHz under feed-forward and PD control (``--kp``, ``--kd``), with ``--payload-kg`` at the tool
tip that the plan does not know of, and reported: tracking, saturation, and MuJoCo's contacts with the
obstacles. Exit 1 where the simulated arm touches an obstacle (or no path is found); exit 2 for bad input,
including gains that make the simulation diverge and a payload above the robot's largest (refused).
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

from ..model.dynamics import GRAVITY_CHOICES
from . import options
from . import task as tasks
from . import trajectory
from .output import EXIT_DONE, EXIT_NO_PATH, UsageError, as_json, finish, save
from .schema import EXECUTE_KEYS, filled

#: The frames per second of ``--gif``.
GIF_FPS = 10


def add_parser(sub) -> None:
    p = sub.add_parser("execute", help="plan and time a scenario's motion or a task, then run it in MuJoCo: "
                                       "tracking error, saturation, contacts")
    options.add_planning_options(p, target="SCENARIO_OR_TASK",
                                 target_help="a scenario (" + options.scenario_help() + "), a task (a bundled task, "
                                             "a task file or standard-cycle)")
    trajectory.add_timing_options(p)
    p.add_argument("--gravity", choices=GRAVITY_CHOICES, default=None,
                   help="a plane map's gravity: vertical, as published (default); horizontal, a real SCARA's (a "
                        "cell's is always the real one)")
    p.add_argument("--order", choices=("given", "optimize"), default=None, help="a task's order (as `task` has it)")
    p.add_argument("--payload-kg", type=float, default=0.0,
                   help="a payload at the tool tip [kg] that the plan and the feed-forward do not know of (default "
                        "0; at most the robot's largest payload)")
    p.add_argument("--kp", type=float, nargs="+", default=None, metavar="KP",
                   help="proportional gains: one for every joint or four (N m/rad; N/m for J3; default: a 10 Hz "
                        "critically damped loop on the robot's inertia)")
    p.add_argument("--kd", type=float, nargs="+", default=None, metavar="KD",
                   help="derivative gains: one or four (N m s/rad; N s/m for J3; default as --kp)")
    p.add_argument("--csv", metavar="FILE.csv", default=None, help="write the run sample by sample to this file")
    p.add_argument("--gif", metavar="FILE.gif", default=None, help="write an animation of the simulated arm")


def _gains(flag: str, values):
    """``None`` or a tuple of four gains from one or four finite numbers >= 0; one line naming ``flag`` otherwise."""
    if values is None:
        return None
    if len(values) not in (1, 4) or not all(math.isfinite(v) and v >= 0 for v in values):
        raise UsageError(f"{flag}: give one gain for every joint or four, each a finite number >= 0, got "
                         f"{' '.join(f'{v:g}' for v in values)}")
    return tuple(values) * (4 // len(values))


def _is_task(target: str) -> bool:
    """Whether ``target`` names a task (module docstring); one line where it names neither a task nor a scenario."""
    from ..tasks.file import bundled_tasks
    from ..world.scenario import bundled_scenarios

    if target == tasks.STANDARD_CYCLE or target in bundled_tasks():
        return True
    path = Path(target)
    if path.suffix.lower() != ".toml" and target not in bundled_scenarios():
        raise UsageError(f"unknown scenario or task {target!r}: bundled scenarios {', '.join(bundled_scenarios())}; "
                         f"bundled tasks {', '.join(bundled_tasks())}, {tasks.STANDARD_CYCLE}; or a .toml file")
    if path.suffix.lower() != ".toml" or not path.is_file():
        return False
    import tomllib

    try:
        return "stations" in tomllib.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False  # the scenario loader says what is wrong with it


def _check_cell_flags(args, space) -> None:
    """A cell motion is timed at its robot's limits, under the real gravity: the plane's flags are refused."""
    if space.planar_motion:
        return
    given = [flag for flag, _, field in trajectory.LIMIT_FLAGS if getattr(args, field) is not None]
    if given:
        raise UsageError(f"{given[0]}: a motion in the {space.name} space is timed at its robot's limits (the robot "
                         f"file's speed_max and accel_max); leave {given[0]} out")
    if args.gravity is not None:
        raise UsageError(f"--gravity: a motion in the {space.name} space runs under the real gravity (along -z); "
                         f"leave --gravity out")


def _check_payload(args, space) -> None:
    """``--payload-kg`` within the robot's largest payload (refused above it), checked before any planning."""
    from ..execution.run import check_payload, robot_of

    try:
        check_payload(robot_of(space.scenario), args.payload_kg)
    except ValueError as exc:
        raise UsageError(f"--payload-kg: {exc}") from None


def _plane_limits(args, space):
    """A plane motion's joint limits (``trajectory``'s flags), their torque limits the simulated robot's
    ``torque_max`` of J1 and J2 unless given, and refused above it (the motors saturate there)."""
    from ..execution.run import robot_of

    limits = trajectory.limits(args)
    if limits is None:
        return None
    motors = tuple(robot_of(space.scenario).torque_max[:2])
    if args.tau_max is None:
        return dataclasses.replace(limits, tau_max=motors)
    if any(given > motor for given, motor in zip(limits.tau_max, motors)):
        raise UsageError(f"--tau-max: {' '.join(f'{v:g}' for v in limits.tau_max)} N m is above the simulated "
                         f"robot's torque_max of J1 and J2 ({' '.join(f'{v:g}' for v in motors)} N m), where its "
                         f"motors saturate")
    return limits


def _scenario_motion(args):
    """Plan and time a scenario (as ``trajectory`` does): ``(space, [trajectory], fields)`` or an exit code."""
    from ..planning.prm import make_planner
    from ..planning.samplers import NoFreeSpaceError
    from ..tasks.plan import time_plan

    options.fill_defaults(args)
    settings = options.settings(args)
    options.check_outputs([("--csv", args.csv, ".csv"), ("--gif", args.gif, ".gif")])
    scenario = options.scenario(args)
    if scenario.moving:
        raise UsageError(f"{args.scenario}: scenario {scenario.name!r} has moving obstacles; the simulator takes "
                         f"fixed ones only (`python -m scara simulate` replans around moving ones)")
    problem = options.problem(args, scenario, args.space, settings)
    options.warn_base(problem)
    space = problem.space
    _check_cell_flags(args, space)
    _check_payload(args, space)
    if args.order is not None:
        raise UsageError("--order: applies to a task; this is a scenario")
    args.limits = _plane_limits(args, space) if space.planar_motion else None
    try:
        result = make_planner(problem, settings, args.seed).solve()
    except NoFreeSpaceError as exc:
        return space, None, {"found": False, "reason": str(exc)}
    if not result.found:
        return space, None, {"found": False, "reason": "the roadmap holds no path from start to goal"}
    try:
        traj = time_plan(problem, result.path, args.timing, limits=args.limits, elbow=args.elbow,
                         gravity=args.gravity or "vertical")
    except ValueError as exc:
        raise UsageError(f"cannot time the path: {exc}") from None
    return space, [traj], {"found": True, "scenario": problem.scenario.name}


def _task_motion(args):
    """Plan a task (as ``task`` does) and time its legs: ``(space, [trajectory, ...], fields)``."""
    from ..planning.prm import make_planner
    from ..planning.samplers import NoFreeSpaceError
    from ..tasks.file import TaskError
    from ..tasks.plan import NoTransferError, leg_trajectories, plan_task

    task, problem, settings = tasks.prepare(args)
    _check_cell_flags(args, problem.space)
    _check_payload(args, problem.space)
    try:
        plan = plan_task(task, make_planner(problem, settings, args.seed), order=args.order, seed=args.seed)
    except (TaskError, NoFreeSpaceError) as exc:
        raise UsageError(str(exc)) from None
    except NoTransferError as exc:
        return problem.space, None, {"found": False, "reason": str(exc), "task": task.name}
    return problem.space, leg_trajectories(plan, problem, args.timing), {"found": True, "task": task.name,
                                                                         "scenario": task.scenario.name}


def run(args) -> int:
    from ..execution.run import execute, execution_table, robot_of
    from ..execution.simulate import SimulationDivergedError

    kp, kd = _gains("--kp", args.kp), _gains("--kd", args.kd)
    is_task = _is_task(args.scenario)
    space, trajectories, found = (_task_motion if is_task else _scenario_motion)(args)
    base = {"command": "execute", "target": args.scenario, "kind": "task" if is_task else "scenario",
            "space": space.name, "timing": args.timing, "payload_kg": args.payload_kg, **found}
    base["robot"] = robot_of(space.scenario).name
    if trajectories is None:
        s = filled(EXECUTE_KEYS, base)
        return finish(as_json(s) if args.json else f"no path: {s['reason']}\n", EXIT_NO_PATH)
    base["gravity"] = trajectories[0].gravity if space.planar_motion else "down"
    t0 = time.perf_counter()
    try:
        run_ = execute(space, trajectories, payload_kg=args.payload_kg, kp=kp, kd=kd,
                       record_bodies=False)
    except SimulationDivergedError as exc:
        raise UsageError(f"{exc}: {_divergence_hint(exc, space, kp, kd)}") from None
    except ValueError as exc:  # what the simulator cannot model (moving obstacles)
        raise UsageError(f"{args.scenario}: {exc}") from None
    summary = run_.summary()
    s = filled(EXECUTE_KEYS, {**base, **summary, "joint_unit": "(rad, rad, m, rad)",
                              "gain_unit": "(N m/rad, N m/rad, N/m, N m/rad); kd per s",
                              "torque_unit": "(N m, N m, N, N m)", "legs": len(trajectories),
                              "sim_time_s": time.perf_counter() - t0, "csv_file": args.csv, "gif_file": args.gif})
    if args.csv is not None:
        save("--csv", args.csv, lambda: execution_table(run_).to_csv(args.csv, index=False))
    if args.gif is not None:
        save("--gif", args.gif, lambda: _gif(space, run_, args.gif, s))
    code = EXIT_NO_PATH if summary["in_contact"] else EXIT_DONE
    return finish(as_json(s) if args.json else text(s), code)


def _divergence_hint(exc, space, kp, kd) -> str:
    """What to change after a diverged run: the motion (the motors were saturated), or the gains, lower where any is
    above the default (too high for the 1 ms step) and higher where none is (too low to hold the reference)."""
    from ..execution.run import robot_of
    from ..execution.simulate import default_gains

    if exc.saturated:
        return "the motion asks more than the motors give (a lighter --payload-kg, or a slower timing)"
    kp0, kd0 = default_gains(robot_of(space.scenario))
    high = any(g is not None and any(v > d for v, d in zip(g, g0)) for g, g0 in ((kp, kp0), (kd, kd0)))
    return "lower --kp or --kd" if high else "raise --kp or --kd (or leave them out: the defaults track)"


def _gif(space, run_, path, s) -> None:
    """The simulated arm (MuJoCo's joint state) in its cell, in real time (:func:`scara.plots.execution.run_gif`)."""
    from ..plots.execution import run_gif

    run_gif(space, run_, path, f"{s['target']}: simulated ({s['timing']})", rate_hz=2 * GIF_FPS, fps=GIF_FPS)


def text(s: dict) -> str:
    contact = ("no contact with an obstacle" if not s["in_contact"] else
               f"CONTACT with obstacle {s['deepest_contact_obstacle']} ({s['deepest_contact_part']}): first at "
               f"{s['first_contact_s']:.3f} s, deepest {1000 * s['max_contact_depth_m']:.3f} mm at "
               f"{s['deepest_contact_s']:.3f} s")
    tracked = "never settles" if s["tracked_duration_s"] is None else f"{s['tracked_duration_s']:.3f} s tracked"
    lines = [f"{s['kind']} {s['target']} in the {s['space']} space, robot {s['robot']}, timing {s['timing']}, "
             f"gravity {s['gravity']}, {s['legs']} motion(s): {s['duration_s']:.3f} s planned, {tracked} (within "
             f"{1e3 * s['settle_tolerance_m']:g} mm), simulated in {s['sim_time_s']:.2f} s",
             f"tool tip error: largest {1e3 * s['max_tip_error_m']:.3f} mm, RMS {1e3 * s['rms_tip_error_m']:.3f} mm; "
             f"joints' largest error {', '.join(f'{v:.3g}' for v in s['max_joint_error'])} {s['joint_unit']}",
             f"motors saturated for {s['saturation_time_s']:.3f} s (torque_max "
             f"{', '.join(f'{v:g}' for v in s['torque_max'])} {s['torque_unit']}); payload {s['payload_kg']:g} kg "
             f"(planned {s['planned_payload_kg']:g} kg)",
             f"{contact}; the planned motion's least clearance {1e3 * s['planned_clearance_m']:.3f} mm "
             f"(the {s['space']} space's own measure)"]
    for key, what in (("csv_file", "csv"), ("gif_file", "gif")):
        if s.get(key):
            lines.append(f"{what} written to {s[key]}")
    return "\n".join(lines) + "\n"
