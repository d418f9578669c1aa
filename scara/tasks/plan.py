"""A task's motion: vertical moves at each station, roadmap transfers between them, one roadmap for all.

* **At a station** the tool moves straight down from its approach height to its working height and straight
  up to its retreat height, ``d3`` alone with ``q1``, ``q2`` fixed: a controller's pick move (Epson SPEL+'s
  ``Jump``, an arch motion, with its arch corners left square: the motion rests at the top and bottom of each
  vertical move). That is a *jump* leg, ``[approach, work, retreat]``, certified by the cell's edge check
  (:func:`scara.tasks.file.check_stations`).
* **Between stations** a *transfer* leg from the retreat state of one to the approach state of the next is
  the roadmap's shortest path (:func:`scara.planning.query.query_states`). One roadmap is built on the cell
  problem and answers every transfer, and the cost matrix the order is optimized on
  (:mod:`scara.tasks.order`).
* **Elbow branches.** A station may be workable on both branches. The cost between two stations is the least
  over their branches (the order is chosen on these); the plan then fixes the branches in visiting order:
  the first transfer leaves from the best branch of the first station, and each transfer arrives on the best
  branch of the next, from which the jump and the next transfer leave (a cycle's last transfer arrives on the
  first station's branch). The plan's cost may therefore be a little above the order's cost in the matrix.
* **Timing.** Each leg is timed on its own, rest to rest (:func:`scara.motion.trajectory.time_path` of the
  leg's :class:`~scara.motion.path.JointPath` in ``(q1, q2, d3)``) at the robot's ``speed_max`` and
  ``accel_max`` (joints 1-3), by the quintic, the time-optimal and the jerk-limited timing (speed and
  acceleration limits, and a jerk limit for the last: :func:`robot_limits`; no torque limits: the torques are
  the planar arm's model). The task's duration is the sum of its legs'. The roll J4 is
  not timed: a round tool does not change the body, and the roll moves during a transfer.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..motion.limits import Limits
from ..motion.scaling import TIMINGS
from ..planning.query import query_states
from .file import StationStates, Task, check_stations
from .order import optimize_order, tour_cost


class NoTransferError(ValueError):
    """The roadmap holds no path between two stations: grow it (more samples) or move a station."""


@dataclasses.dataclass(frozen=True)
class Leg:
    """One move of a task: ``kind`` ``"jump"`` (at a station) or ``"transfer"`` (between two), from station
    ``start`` to station ``end`` (names; the same for a jump), its states ``path`` (m, 3) ``(q1, q2, d3)``
    [rad, rad, m], its cost under the plan's metric, and its duration [s] per timing (empty until timed)."""

    kind: str
    start: str
    end: str
    path: np.ndarray
    cost: float
    durations_s: dict = dataclasses.field(default_factory=dict)
    branch: str = ""


@dataclasses.dataclass(frozen=True)
class TaskPlan:
    """A planned task: its legs in order, the stations' visiting order (indices into ``task.stations``), the
    cost matrix the order was chosen on, the times spent [s], and the cell problem it was planned on."""

    task: Task
    legs: tuple[Leg, ...]
    order: tuple[int, ...]
    costs: np.ndarray
    order_rule: str
    seconds: dict
    problem: object = None

    @property
    def cost(self) -> float:
        """The sum of the legs' costs (the plan's metric: [s] for ``"time"``)."""
        return float(sum(leg.cost for leg in self.legs))

    def duration_s(self, timing: str) -> float | None:
        """The task's duration [s] under ``timing`` (the legs' sum), None where the legs were not so timed."""
        if not all(timing in leg.durations_s for leg in self.legs):
            return None
        return float(sum(leg.durations_s[timing] for leg in self.legs))

    @property
    def order_cost(self) -> float:
        """The order's cost in the cost matrix (transfers only)."""
        return tour_cost(self.costs, self.order, self.task.cycle)

    def table(self):
        """The legs as a pandas DataFrame: kind, start, end, branch, states, cost, and a duration column per
        timing (``quintic_s``, ``optimal_s``)."""
        import pandas as pd

        rows = []
        for i, leg in enumerate(self.legs):
            row = {"leg": i, "kind": leg.kind, "start": leg.start, "end": leg.end, "branch": leg.branch,
                   "states": len(leg.path), "cost": leg.cost}
            row.update({f"{t}_s": leg.durations_s.get(t) for t in TIMINGS})
            rows.append(row)
        return pd.DataFrame(rows)


def cost_matrix(planner, stations: tuple[StationStates, ...]) -> np.ndarray:
    """``costs[i, j]``: the roadmap's cheapest transfer from station ``i``'s retreat states to station ``j``'s
    approach states, over their branches (``inf`` where the roadmap joins none); 0 on the diagonal."""
    m = len(stations)
    costs = np.zeros((m, m))
    for i in range(m):
        for j in range(m):
            if i != j:
                a, b = stations[i], stations[j]
                r = query_states(planner.roadmap, a.retreat, a.branches, b.approach, b.branches, planner.search)
                costs[i, j] = r.cost
    return costs


def plan_task(task: Task, planner, *, order: str | None = None, timings=TIMINGS, seed: int = 0) -> TaskPlan:
    """The task's motion (module docstring) on ``planner``'s roadmap (grown, on the cell problem of
    ``task.scenario``), in the ``order`` (default: the task's, ``"given"`` or ``"optimize"``), each leg timed by
    ``timings``. Raises :class:`scara.tasks.file.TaskError` for a station the robot cannot work at and
    :class:`NoTransferError` where the roadmap joins two stations by no path."""
    t0 = time.perf_counter()
    rule = task.order if order is None else order
    if rule not in ("given", "optimize"):
        raise ValueError(f"order must be 'given' or 'optimize', got {order!r}")
    problem = planner.problem
    stations = check_stations(task, problem)
    t1 = time.perf_counter()
    m = len(stations)
    if rule == "optimize" and m > 2:
        costs = cost_matrix(planner, stations)
        bad = ~np.isfinite(costs)
        if np.any(bad):
            i, j = np.argwhere(bad)[0]
            raise NoTransferError(f"the roadmap holds no transfer from station {task.stations[i].name!r} to "
                                  f"{task.stations[j].name!r}: grow it (--n) or move a station")
        visit = optimize_order(costs, task.cycle, seed)
    else:
        costs = np.full((m, m), np.nan)
        visit = list(range(m))
    t2 = time.perf_counter()
    legs = _legs(task, planner, stations, visit, costs)
    t3 = time.perf_counter()
    legs = tuple(_timed(leg, problem, timings) for leg in legs)
    t4 = time.perf_counter()
    seconds = {"stations": t1 - t0, "order": t2 - t1, "transfers": t3 - t2, "timing": t4 - t3, "total": t4 - t0}
    return TaskPlan(task, legs, tuple(visit), costs, rule, seconds, problem)


def _legs(task, planner, stations, visit, costs) -> list[Leg]:
    """The jumps and transfers in visiting order, the branches fixed as they come (module docstring)."""
    metric = planner.roadmap.metric
    names = [s.name for s in task.stations]
    hops = list(zip(visit[:-1], visit[1:])) + ([(visit[-1], visit[0])] if task.cycle else [])
    branch = {}  # station index -> row of its StationStates
    legs = []
    for i, j in hops:
        a, b = stations[i], stations[j]
        rows_a = [branch[i]] if i in branch else list(range(len(a.branches)))
        rows_b = [branch[j]] if j in branch else list(range(len(b.branches)))
        r = query_states(planner.roadmap, a.retreat[rows_a], tuple(a.branches[k] for k in rows_a),
                         b.approach[rows_b], tuple(b.branches[k] for k in rows_b), planner.search)
        if not r.found:
            raise NoTransferError(f"the roadmap holds no transfer from station {names[i]!r} to {names[j]!r}"
                                  f"{' on the branches the plan fixed' if i in branch or j in branch else ''}: grow "
                                  f"it (--n) or move a station")
        branch.setdefault(i, a.branches.index(r.start_branch))
        branch.setdefault(j, b.branches.index(r.goal_branch))
        legs.append(Leg("transfer", names[i], names[j], r.path, float(r.cost), branch=f"{r.start_branch} -> "
                                                                                      f"{r.goal_branch}"))
    if not hops:  # one station: its branch the first usable
        branch[visit[0]] = 0
    out = []
    for n, i in enumerate(visit):
        s = stations[i]
        k = branch[i]
        path = np.vstack([s.approach[k], s.work[k], s.retreat[k]])
        emb = metric.embed(path)
        cost = float(np.sum(metric.distance(emb[1:], emb[:-1])))
        out.append(Leg("jump", names[i], names[i], path, cost, branch=s.branches[k]))
        if n < len(legs):
            out.append(legs[n])
    return out


def robot_limits(robot, timing: str = "optimal") -> dict:
    """The keyword arguments of :func:`scara.motion.trajectory.time_path` that time a cell path of ``robot``
    under ``timing`` at its limits of J1-J3: speed ``speed_max`` [rad/s, rad/s, m/s] and acceleration ``accel_max``
    [rad/s^2, rad/s^2, m/s^2] (the quintic's per-axis limits, or the optimal timing's :class:`Limits`), and for
    the jerk-limited timing a jerk limit of ``accel_max / ACCEL_RAMP_S`` (:data:`scara.motion.jerk.ACCEL_RAMP_S`,
    the acceleration built up in 50 ms; the robot files give no jerk)."""
    from ..motion.jerk import ACCEL_RAMP_S

    speed, accel = tuple(robot.speed_max[:3]), tuple(robot.accel_max[:3])
    if timing == "quintic":
        return {"qd_max_radps": speed, "qdd_max_radps2": accel}
    jerk = tuple(a / ACCEL_RAMP_S for a in accel) if timing == "jerk" else None
    return {"timing": timing, "limits": Limits(qd_max=speed, qdd_max=accel, qddd_max=jerk)}


def time_plan(problem, path, timing: str, *, limits: Limits | None = None, elbow: str = "down",
              gravity: str = "vertical"):
    """``path`` (states of ``problem``'s space) timed under ``timing``
    (:func:`scara.motion.trajectory.time_path`): a motion in the plane with ``limits`` (None: the timing's
    defaults; the quintic takes none), ``elbow`` and ``gravity``; a cell motion at its robot's limits
    (:func:`robot_limits`), where those three do not apply."""
    from ..motion.trajectory import time_path

    geometry = problem.geometric_path(path)
    if problem.space.planar_motion:
        return time_path(geometry, problem.scenario.arm, timing=timing, elbow=elbow, gravity=gravity,
                         limits=limits if timing != "quintic" else None)
    return time_path(geometry, problem.scenario.arm, **robot_limits(problem.scenario.cell.robot, timing))


def _timed(leg: Leg, problem, timings) -> Leg:
    """``leg`` with its duration under each of ``timings`` at the robot's limits (module docstring)."""
    moves = len(problem.geometric_path(leg.path).lengths) > 0
    durations = {timing: time_plan(problem, leg.path, timing).duration_s if moves else 0.0 for timing in timings}
    return dataclasses.replace(leg, durations_s=durations)


def leg_trajectories(plan: TaskPlan, problem, timing: str = "optimal") -> list:
    """The task's legs that move, each timed under ``timing`` at the robot's limits (:func:`robot_limits`), in order:
    :class:`~scara.motion.trajectory.Trajectory` objects, each from rest to rest."""
    return [time_plan(problem, leg.path, timing) for leg in plan.legs
            if len(problem.geometric_path(leg.path).lengths)]


def task_motion(plan: TaskPlan, problem, rate_hz: float = 100.0) -> tuple[np.ndarray, np.ndarray]:
    """The task's whole motion, leg after leg, each timed time-optimally at the robot's limits
    (:func:`leg_trajectories`): ``(states (T, 3) [rad, rad, m], times_s (T,))``, sampled at ``rate_hz`` [Hz] within
    each leg (its first and last instants included), for drawings and animations."""
    states, times, start = [], [], 0.0
    for traj in leg_trajectories(plan, problem, "optimal"):
        t = np.linspace(0.0, traj.duration_s, max(2, int(traj.duration_s * rate_hz) + 1))
        states.append(traj.joints(t)[0])
        times.append(start + t)
        start += traj.duration_s
    return np.vstack(states), np.concatenate(times)
