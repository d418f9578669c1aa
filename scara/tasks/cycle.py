"""The standard cycle, a built-in task: up 25 mm, across 305 mm, down 25 mm, and back.

Makers of SCARAs publish a *standard cycle time*: the tool goes up 25 mm, 300 mm across (305 mm here),
down 25 mm, and back the same way, as fast as the robot can (a Jump, the vertical moves and the transfer
each rest to rest here). The datasheets do not say where in the workspace the cycle runs, so the placement
is a choice, made here as follows:

* **Both ends at the same radius from the base**, ``R = sqrt(l1^2 + l2^2)``, where the elbow is square
  (``|q2| = 90 deg``): there ``|det J| = l1 l2 sin q2`` is largest, the arm best conditioned, and with both
  ends at one radius the elbow does not move: the transfer is J1 alone, turning by ``2 asin(0.1525 / R)``.
* **The chord symmetric about the base's x axis** (ends at ``(sqrt(R^2 - 0.1525^2), -+0.1525)`` from the
  base), so that J1 turns about 0, within any robot's range.
* **The vertical moves at the top of the stroke**: the working height 25 mm below the highest tip, the
  approach and retreat heights at it (``d3`` from 25 mm to 0 mm).
* **An empty cell**, the table at the lowest tip, elbow down at both ends (the plan's first branch).

The duration is the plan's (:func:`scara.tasks.plan.plan_task`): the quintic and the time-optimal timing at
the robot's ``speed_max`` and ``accel_max``, without a payload's effect (the timings limit speeds and
accelerations, not torques). :func:`standard_cycle_table` puts each robot's published ``cycle_time_s``
beside them.
"""

from __future__ import annotations

import math

from ..model.robot import PAPER_ROBOT, Robot
from ..model.robot_files import bundled_robots, load_robot
from ..planning.prm import make_planner
from ..planning.problem import make_problem
from ..planning.settings import PRMSettings
from ..world.scenario import Bounds, Cell, Scenario
from .file import Station, Task
from .plan import TaskPlan, plan_task

#: The cycle's vertical move [m] and its horizontal chord [m].
LIFT_M = 0.025
CHORD_M = 0.305
#: The roadmap the cycle's transfers are planned on: an empty cell, where the direct edge is the answer, so a
#: small one does.
CYCLE_SAMPLES = 100


def cycle_radius_m(robot: Robot) -> float:
    """The radius [m] from the base at which both ends stand (module docstring): ``sqrt(l1^2 + l2^2)``."""
    return math.hypot(robot.arm.l1_m, robot.arm.l2_m)


def standard_cycle(robot: Robot = PAPER_ROBOT, *, chord_m: float = CHORD_M, lift_m: float = LIFT_M) -> Task:
    """The standard cycle for ``robot`` as a task (module docstring): two stations ``chord_m`` apart, each
    worked ``lift_m`` below the top of the stroke, a cycle."""
    if not isinstance(robot, Robot):
        raise TypeError(f"robot must be a scara.model.robot.Robot, got {type(robot).__name__}")
    radius = cycle_radius_m(robot)
    half = chord_m / 2.0
    if not (0 < chord_m < 2 * radius and 0 < lift_m <= robot.stroke_m):
        raise ValueError(f"chord_m={chord_m!r} must be in (0, {2 * radius:.4g}) m and lift_m={lift_m!r} in (0, "
                         f"{robot.stroke_m:g}] m for the {robot.name} robot")
    x = math.sqrt(radius * radius - half * half)
    top = robot.tip_z_m(0.0)
    stations = (Station("A", x, -half, top - lift_m, lift_m, lift_m), Station("B", x, half, top - lift_m, lift_m,
                                                                            lift_m))
    reach = robot.arm.l1_m + robot.arm.l2_m
    cell = Cell(robot.tip_z_m(robot.stroke_m), top, top, robot)
    scenario = Scenario(
        name="standard cycle", description=f"the standard cycle's empty cell for the {robot.name} robot",
        bounds=Bounds(-reach, reach, -reach, reach), start=(x, -half), goal=(x, half),
        arm=robot.arm.at((0.0, 0.0)), base_reason="the base at the origin", obstacles=(), cell=cell)
    return Task("standard cycle", f"up {lift_m * 1000:g} mm, across {chord_m * 1000:g} mm, down "
                                  f"{lift_m * 1000:g} mm, and back", scenario, stations, "given", True)


def plan_cycle(robot: Robot = PAPER_ROBOT, *, seed: int = 0, **kwargs) -> TaskPlan:
    """The standard cycle of ``robot`` planned and timed (``kwargs``: :func:`standard_cycle`'s); its problem is
    the plan's ``problem``."""
    task = standard_cycle(robot, **kwargs)
    problem = make_problem(task.scenario, "cell", metric="time")
    planner = make_planner(problem, PRMSettings(n=CYCLE_SAMPLES), seed)
    return plan_task(task, planner)


def cycle_robots() -> list[Robot]:
    """The robots the table covers: :data:`~scara.model.robot.PAPER_ROBOT` and every bundled robot file
    (the paper's own file is the same robot, and is not repeated)."""
    robots = [PAPER_ROBOT]
    for name in bundled_robots():
        robot = load_robot(name)
        if robot != PAPER_ROBOT and robot.name not in [r.name for r in robots]:
            robots.append(robot)
    return robots


def standard_cycle_table(robots=None, *, seed: int = 0):
    """One row per robot (default :func:`cycle_robots`): its published standard cycle time beside the quintic
    and the time-optimal durations of the cycle planned here [s] (module docstring), never in its place."""
    import pandas as pd

    rows = []
    for robot in cycle_robots() if robots is None else robots:
        plan = plan_cycle(robot, seed=seed)
        quintic, optimal = plan.duration_s("quintic"), plan.duration_s("optimal")
        published = robot.cycle_time_s
        rows.append({"robot": robot.name, "published_cycle_time_s": published,
                     "published_payload_kg": robot.cycle_payload_kg, "quintic_s": quintic, "optimal_s": optimal,
                     "optimal_to_published": None if published is None else optimal / published,
                     "radius_m": cycle_radius_m(robot)})
    return pd.DataFrame(rows)
