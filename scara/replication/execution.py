"""Notebook 12's computations: jerk-limited timing, the plans run in MuJoCo, and the standard cycle (beyond the paper).

* :func:`smoothness_table`: per map and space, the jerk-limited duration against the time-optimal one, and the
  jerk limit at which they come within :data:`WITHIN` of each other (if any does).
* :func:`execution_table`: every bundled plan (the plane maps in the hand and the joint space, the cells in the
  cell space) under the quintic, the time-optimal and the jerk-limited timing, run in MuJoCo: duration, tracking
  error, saturation, contacts, beside the planned clearance.
* :func:`cycle_table`: the standard cycle of each bundled robot, time-optimal, jerk-limited and as tracked in
  simulation with the rated payload (known to the feed-forward), with the limit that binds, beside the published
  cycle time where one was read.

Every plan is seeded (:data:`SEED`); every simulation is deterministic.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pandas as pd

from ..execution.run import execute
from ..motion.jerk import DEFAULT_JERK_LIMITS, limit_ratios
from ..motion.limits import Limits, active_from_ratios
from ..planning.prm import plan
from ..tasks.cycle import cycle_robots, plan_cycle
from ..tasks.plan import leg_trajectories, robot_limits, time_plan
from ..world.scenario import load_scenario

#: The plans: the plane maps in these spaces, the cells in the cell space, at this size and seed.
MAPS = ("circles", "squares")
PLANE_SPACES = ("hand", "joint")
CELLS = ("circles_cell", "squares_cell")
N, SEED = 1000, 0
TIMINGS = ("quintic", "optimal", "jerk")
#: The jerk limits scanned [rad/s^3] (both joints), and the one standing for "no jerk limit".
JERK_SCAN_RADPS3 = tuple(float(x) for x in np.geomspace(25.0, 25600.0, 11))
UNBOUNDED_JERK_RADPS3 = 1e7
#: How close the jerk-limited duration must come to the time-optimal one.
WITHIN = 0.05


@functools.lru_cache(maxsize=None)
def plan_of(name: str, space: str):
    """The plan of scenario ``name`` in ``space`` (n = :data:`N`, seed :data:`SEED`), cached."""
    return plan(load_scenario(name), N, seed=SEED, space=space)


def timed(result, timing: str, limits: Limits | None = None):
    """``result``'s path timed under ``timing``: a plane plan at the default limits (or ``limits``), vertical
    gravity; a cell plan at its robot's limits (:func:`scara.tasks.plan.robot_limits`)."""
    return time_plan(result.problem, result.path, timing, limits=limits)


def _jerk_limits(jerk_radps3: float) -> Limits:
    d = DEFAULT_JERK_LIMITS
    return Limits(qd_max=d.qd_max, qdd_max=d.qdd_max, tau_max=d.tau_max, qddd_max=jerk_radps3)


def smoothness_table(maps=MAPS, spaces=PLANE_SPACES) -> pd.DataFrame:
    """Per map and space: the time-optimal and the jerk-limited duration [s] at the default limits (400 rad/s^3),
    their ratio, the ratio with no effective jerk limit (:data:`UNBOUNDED_JERK_RADPS3`: what the jerk-limited
    timing's constant bounds per edge cost by themselves), and the least scanned jerk limit
    (:data:`JERK_SCAN_RADPS3`) at which the jerk-limited duration is within :data:`WITHIN` of the optimal one
    (NaN where none is)."""
    rows = []
    for name in maps:
        for space in spaces:
            result = plan_of(name, space)
            optimal = timed(result, "optimal").duration_s
            jerk = timed(result, "jerk", DEFAULT_JERK_LIMITS).duration_s
            scan = [timed(result, "jerk", _jerk_limits(j)).duration_s / optimal for j in JERK_SCAN_RADPS3]
            within = [j for j, r in zip(JERK_SCAN_RADPS3, scan) if r <= 1.0 + WITHIN]
            rows.append({"map": name, "space": space, "edges": len(result.path) - 1, "optimal_s": optimal,
                         "jerk_s": jerk, "jerk_over_optimal": jerk / optimal,
                         "unbounded_jerk_over_optimal":
                             timed(result, "jerk", _jerk_limits(UNBOUNDED_JERK_RADPS3)).duration_s / optimal,
                         "jerk_within_5pct_radps3": within[0] if within else math.nan})
    return pd.DataFrame(rows)


def smoothness_scan(name: str, space: str) -> pd.DataFrame:
    """The jerk-limited duration over the time-optimal one at each scanned jerk limit, for one plan."""
    result = plan_of(name, space)
    optimal = timed(result, "optimal").duration_s
    return pd.DataFrame({"jerk_max_radps3": JERK_SCAN_RADPS3,
                         "jerk_over_optimal": [timed(result, "jerk", _jerk_limits(j)).duration_s / optimal
                                               for j in JERK_SCAN_RADPS3]})


def _row(run, **keys) -> dict:
    s = run.summary()
    return {**keys, "duration_s": s["duration_s"], "tracked_s": s["tracked_duration_s"],
            "max_tip_error_mm": 1e3 * s["max_tip_error_m"], "rms_tip_error_mm": 1e3 * s["rms_tip_error_m"],
            "saturation_s": s["saturation_time_s"], "contact": s["in_contact"], "first_contact_s": s["first_contact_s"],
            "max_contact_depth_mm": 1e3 * s["max_contact_depth_m"], "contact_part": s["deepest_contact_part"],
            "planned_clearance_mm": 1e3 * s["planned_clearance_m"]}


def execution_runs(maps=MAPS, spaces=PLANE_SPACES, cells=CELLS, timings=TIMINGS) -> dict:
    """Every bundled plan under every timing, run in MuJoCo: ``(scenario, space, timing) -> Execution``."""
    out = {}
    cases = [(m, s) for m in maps for s in spaces] + [(c, "cell") for c in cells]
    for name, space in cases:
        result = plan_of(name, space)
        for timing in timings:
            out[(name, space, timing)] = execute(result.problem.space, [timed(result, timing, None)])
    return out


def execution_table(runs: dict) -> pd.DataFrame:
    """One row per run of :func:`execution_runs`."""
    return pd.DataFrame([_row(run, scenario=name, space=space, timing=timing)
                         for (name, space, timing), run in runs.items()])


def binding_limit(trajectories, limits: Limits, rate_hz: float = 1000.0) -> str:
    """The limit active (within 2 %, :func:`scara.motion.limits.active_from_ratios`) for the largest share of the
    samples of ``trajectories`` ("qd3": J3's speed, "qddd1": J1's jerk), "" where none is ever active."""
    labels = []
    for traj in trajectories:
        t = traj.sample_times(rate_hz)
        labels.append(active_from_ratios(limit_ratios(traj, limits, t), len(t)))
    names, counts = np.unique(np.concatenate(labels), return_counts=True)
    active = [(c, n) for n, c in zip(names, counts) if n]
    return max(active)[1] if active else ""


def cycle_table(robots=None) -> tuple[pd.DataFrame, dict]:
    """The standard cycle of each robot (default :func:`scara.tasks.cycle.cycle_robots`): the published cycle time
    (None where none was read), ours time-optimal and jerk-limited at the robot's limits, the jerk-limited cycle as
    tracked in MuJoCo with the rated payload (which the feed-forward knows), its tracking error, saturation, and
    the limit that binds each timing most often. Returns the table and the runs (robot name -> Execution)."""
    rows, runs = [], {}
    for robot in cycle_robots() if robots is None else robots:
        cycle = plan_cycle(robot)
        problem = cycle.problem
        legs = {timing: leg_trajectories(cycle, problem, timing) for timing in ("optimal", "jerk")}
        limits = {timing: robot_limits(robot, timing)["limits"] for timing in legs}
        run = execute(problem.space, legs["jerk"], payload_kg=robot.payload_rated_kg,
                      planned_payload_kg=robot.payload_rated_kg)
        runs[robot.name] = run
        s = run.summary()
        rows.append({"robot": robot.name, "published_s": robot.cycle_time_s,
                     "optimal_s": sum(t.duration_s for t in legs["optimal"]),
                     "jerk_s": sum(t.duration_s for t in legs["jerk"]), "tracked_s": s["tracked_duration_s"],
                     "payload_kg": robot.payload_rated_kg, "max_tip_error_mm": 1e3 * s["max_tip_error_m"],
                     "saturation_s": s["saturation_time_s"],
                     "binds_optimal": binding_limit(legs["optimal"], limits["optimal"]),
                     "binds_jerk": binding_limit(legs["jerk"], limits["jerk"]),
                     "speed_max": ", ".join(f"{v:g}" for v in robot.speed_max[:3]),
                     "accel_max": ", ".join(f"{v:g}" for v in robot.accel_max[:3])})
    return pd.DataFrame(rows), runs


def payload_runs(name: str = "circles_cell", space: str = "cell", timing: str = "jerk") -> dict:
    """One plan run with no payload, and with the robot's largest payload that the plan and the feed-forward do not
    know of: ``label -> Execution``."""
    result = plan_of(name, space)
    traj = timed(result, timing)
    robot = result.problem.scenario.cell.robot
    return {"no payload": execute(result.problem.space, [traj]),
            f"{robot.payload_max_kg:g} kg unplanned": execute(result.problem.space, [traj],
                                                              payload_kg=robot.payload_max_kg)}


def task_run(name: str = "pick_place", timing: str = "jerk"):
    """The bundled task ``name`` (notebook 11's plan, :func:`scara.replication.cell.task_plan`), its legs timed
    under ``timing`` at the robot's limits, run in MuJoCo one after the other: ``(plan, problem, Execution)``."""
    from .cell import task_plan

    task_plan_, problem = task_plan(name)
    return task_plan_, problem, execute(problem.space, leg_trajectories(task_plan_, problem, timing))


def write_simulated_gif(problem, run, stem: str, title: str, rate_hz: float = 50.0) -> pd.DataFrame:
    """The simulated arm (MuJoCo's joint state, every ``1 / rate_hz`` s) as a GIF in real time,
    ``results/fig_<stem>.gif`` (:func:`scara.plots.execution.run_gif`); a table of the file, its size [MB] and its
    frames."""
    from ..paths import results_dir
    from ..plots.execution import run_gif

    gif, frames = run_gif(problem.space, run, results_dir() / f"fig_{stem}.gif", title, rate_hz=rate_hz)
    return pd.DataFrame([{"file": gif.name, "size_mb": gif.stat().st_size / 1e6, "frames": frames,
                          "motion_s": float(run.result.t_s[-1])}])


def inverse_dynamics_table(robots=None, states: int = 500, seed: int = 0) -> pd.DataFrame:
    """Per robot (default :func:`scara.tasks.cycle.cycle_robots`), gravity and payload: the largest difference
    between MuJoCo's inverse dynamics of the generated model and ours (:func:`scara.model.rrpr.inverse_dynamics`)
    over ``states`` random states within the joint ranges, speeds and accelerations, and the largest torque
    there [N m or N], for scale."""
    from ..execution.mjcf import mujoco_inverse_dynamics
    from ..model import rrpr

    rng = np.random.default_rng(seed)
    rows = []
    for robot in cycle_robots() if robots is None else robots:
        lo, hi = np.array(robot.limits).T
        speed, accel = np.array(robot.speed_max), np.array(robot.accel_max)
        q = rng.uniform(lo, hi, size=(states, 4))
        qd, qdd = rng.uniform(-speed, speed, size=(states, 4)), rng.uniform(-accel, accel, size=(states, 4))
        for gravity, g in (("down", rrpr.GRAVITY_DOWN_MPS2), ("paper", rrpr.paper_gravity_mps2(robot))):
            for payload in (0.0, robot.payload_max_kg):
                ours = rrpr.inverse_dynamics(robot, q, qd, qdd, gravity_mps2=g, payload_kg=payload)
                theirs = mujoco_inverse_dynamics(robot, q, qd, qdd, gravity_mps2=g, payload_kg=payload)
                rows.append({"robot": robot.name, "gravity": gravity, "payload_kg": payload, "states": states,
                             "largest_difference": float(np.max(np.abs(ours - theirs))),
                             "largest_torque": float(np.max(np.abs(ours)))})
    return pd.DataFrame(rows)


def jerk_limits_table(maps=MAPS, spaces=PLANE_SPACES, cells=CELLS, rate_hz: float = 1000.0) -> pd.DataFrame:
    """Per bundled plan under the jerk-limited timing: the largest ratio of each joint quantity to its limit
    (speed, acceleration, jerk, and torque on the plane maps) on a ``rate_hz`` resampling, and the repair
    rounds the torques took (:mod:`scara.motion.jerk`); its solve time is the benchmark's (``make bench``)."""
    rows = []
    cases = [(m, s) for m in maps for s in spaces] + [(c, "cell") for c in cells]
    for name, space in cases:
        traj = timed(plan_of(name, space), "jerk", DEFAULT_JERK_LIMITS)
        ratios = limit_ratios(traj, traj.scaling.limits, traj.sample_times(rate_hz))
        rows.append({"scenario": name, "space": space, "duration_s": traj.duration_s,
                     **{f"{k}_over_limit": float(np.max(v)) for k, v in ratios.items()},
                     "repair_rounds": traj.scaling.rounds})
    return pd.DataFrame(rows)


def three_timings(result) -> dict:
    """``result``'s path under the quintic, the time-optimal and the jerk-limited timing (default limits):
    ``name -> Trajectory``."""
    return {name: timed(result, name, DEFAULT_JERK_LIMITS if name == "jerk" else None) for name in TIMINGS}


def runs_by_timing(runs: dict, name: str, space: str) -> dict:
    """The runs of :func:`execution_runs` of one plan: ``timing -> Execution``."""
    return {timing: run for (n, s, timing), run in runs.items() if (n, s) == (name, space)}
