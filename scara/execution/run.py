"""A timed plan executed in MuJoCo: the 1 kHz reference of the robot's four joints, the run, and its report.

**The reference.** A :class:`~scara.motion.trajectory.Trajectory` (or several, one after the other: a task's
legs) moves the planar arm's ``(q1, q2)`` or the cell's ``(q1, q2, d3)``; the robot has four joints. A plane map's
motion keeps the tool raised (``d3 = 0``) and every motion keeps the roll still (``q4 = 0``). The reference is
sampled every physics step (1 ms, :data:`scara.execution.mjcf.TIMESTEP_S`) with the trajectory's exact ``q``,
``q'`` and ``q''``, each trajectory's last sample its end (at rest, the step after its duration), and held at its last state for :data:`HOLD_S` after the end, so that the arm is seen settling.

**The model.** The robot is the scenario's cell's (:class:`scara.world.scenario.Cell`; a plane map gets the paper
robot, whose J1 and J2 are the paper's arm, :data:`scara.model.robot.PAPER_ROBOT`); a motion of two axes is run in
the plane map's MuJoCo model, one of three in the cell's (:mod:`scara.execution.mjcf`). Gravity is the
trajectory's: ``"vertical"`` the paper's in-plane gravity (:func:`scara.model.rrpr.paper_gravity_mps2`),
``"horizontal"`` the real SCARA's, along ``-z``; a cell motion always the real one. The motors saturate at the
robot's ``torque_max``.

**The report** (:class:`Execution`): the largest and RMS tracking error of the tool tip [m] and of each joint, the
time with a motor saturated [s], MuJoCo's contacts with the obstacles (first instant, deepest, which part, which
obstacle), the planned motion's least clearance to the obstacles [m] (the space's own
``body_clearance``, the measure its planner certified; a contact in simulation with a positive planned clearance
is a tracking error larger than that clearance, and the report puts the two side by side), and the **settling
time**: from the end of the reference until the tip stays within :data:`SETTLE_TOLERANCE_M` of its goal, so that
the tracked duration is the reference's plus it (None where it never settles within the hold).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..model import rrpr
from ..model.robot import PAPER_ROBOT, Robot
from ..planning.cell.body import PART_NAMES
from .mjcf import TIMESTEP_S, plant
from .simulate import SimulationResult, simulate

#: How long the reference holds its last state after the end [s] (module docstring).
HOLD_S = 0.3
#: The tool tip is settled within this distance of its goal [m]: 0.05 mm, of the order of a SCARA's
#: published repeatability (+-0.01 to +-0.02 mm).
SETTLE_TOLERANCE_M = 5e-5


def robot_of(scenario) -> Robot:
    """The robot a scenario's motion runs on: its cell's, or :data:`~scara.model.robot.PAPER_ROBOT` for a plane map
    (``ValueError`` if the paper robot's J1 and J2 are not the map's arm)."""
    cell = getattr(scenario, "cell", None)
    if cell is not None:
        return cell.robot
    arm = scenario.arm
    paper = PAPER_ROBOT.arm
    if not all(math.isclose(getattr(arm, f), getattr(paper, f)) for f in ("l1_m", "l2_m", "m1_kg", "m2_kg")):
        raise ValueError(f"scenario {scenario.name}'s arm is not the paper robot's J1 and J2: give the scenario a "
                         f"[cell] with its robot to run it in simulation")
    return PAPER_ROBOT


def gravity_of(trajectory) -> tuple[float, float, float]:
    """The gravity vector [m/s^2] a trajectory's motion runs under (module docstring)."""
    if trajectory.n_axes == 2 and trajectory.gravity == "vertical":
        return (0.0, -trajectory.arm.g_mps2, 0.0)
    return rrpr.GRAVITY_DOWN_MPS2


def reference(trajectories, hold_s: float = HOLD_S) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(t_s, q, qd, qdd)``: the trajectories one after the other, sampled every physics step, as the robot's four
    joints ``(q1, q2, d3, q4)``, then held for ``hold_s`` (module docstring). Each trajectory starts at rest where
    the last ended."""
    parts = []
    for traj in trajectories:
        t = np.arange(int(math.ceil(traj.duration_s / TIMESTEP_S - 1e-9)) + 1) * TIMESTEP_S
        q, qd, qdd = traj.joints(np.minimum(t, traj.duration_s))  # the last sample: the end, at rest
        parts.append((t, q, qd, qdd))
    q, qd, qdd = (np.vstack([p[k] for p in parts]) for k in (1, 2, 3))
    n_hold = int(round(hold_s / TIMESTEP_S))
    q = np.vstack([q, np.repeat(q[-1:], n_hold, axis=0)])
    qd, qdd = (np.vstack([x, np.zeros((n_hold, x.shape[1]))]) for x in (qd, qdd))
    t = np.arange(len(q)) * TIMESTEP_S  # the plant's grid exactly
    four = lambda x: np.hstack([x, np.zeros((len(x), 4 - x.shape[1]))])  # noqa: E731  (d3 = 0 raised, q4 = 0)
    return t, four(q), four(qd), four(qdd)


@dataclasses.dataclass(frozen=True)
class Execution:
    """A simulated run of a timed plan (module docstring): the simulation and what it is compared with.

    ``reference_duration_s`` is the reference's on the physics grid: each motion's duration rounded up to a step,
    one step after the other (a little above the motions' own sum, by at most a step per motion)."""

    result: SimulationResult
    robot: Robot
    reference_duration_s: float
    planned_clearance_m: float
    planned_payload_kg: float
    payload_kg: float

    @property
    def settle_time_s(self) -> float | None:
        """From the end of the reference until the tip stays within :data:`SETTLE_TOLERANCE_M` of its goal [s]."""
        r = self.result
        after = r.t_s >= self.reference_duration_s - 1e-12
        goal = r.tip_ref_xyz_m[-1]
        off = np.linalg.norm(r.tip_xyz_m - goal, axis=1) > SETTLE_TOLERANCE_M
        late = np.flatnonzero(off & after)
        if len(late) == 0:
            return 0.0
        if late[-1] == len(r.t_s) - 1:
            return None
        return float(r.t_s[late[-1] + 1] - self.reference_duration_s)

    @property
    def tracked_duration_s(self) -> float | None:
        """The reference's duration plus the settling time [s] (None where the tip never settles)."""
        settle = self.settle_time_s
        return None if settle is None else self.reference_duration_s + settle

    def summary(self) -> dict:
        """The figures of the report, by name, units in the names."""
        r = self.result
        deepest = r.deepest_contact
        return {"duration_s": self.reference_duration_s, "tracked_duration_s": self.tracked_duration_s,
                "settle_time_s": self.settle_time_s, "settle_tolerance_m": SETTLE_TOLERANCE_M,
                "max_tip_error_m": r.max_tip_error_m, "rms_tip_error_m": r.rms_tip_error_m,
                "max_joint_error": r.max_joint_error.tolist(), "rms_joint_error": r.rms_joint_error.tolist(),
                "saturation_time_s": r.saturation_time_s, "in_contact": r.in_contact,
                "first_contact_s": r.first_contact_s, "max_contact_depth_m": r.max_contact_depth_m,
                "deepest_contact_s": None if deepest is None else deepest[0],
                "deepest_contact_part": None if deepest is None else PART_NAMES[deepest[1]],
                "deepest_contact_obstacle": None if deepest is None else deepest[2],
                "planned_clearance_m": self.planned_clearance_m, "planned_payload_kg": self.planned_payload_kg,
                "payload_kg": self.payload_kg, "kp": r.kp.tolist(), "kd": r.kd.tolist(),
                "torque_max": r.torque_max.tolist()}


def planned_clearance_m(space, trajectories, samples_per_s: float = 1000.0) -> float:
    """The least clearance [m] of the planned motion to the obstacles, by the space's own measure
    (``space.body_clearance`` of ``space.body_points``) at ``samples_per_s`` along each trajectory (inf without
    obstacles)."""
    obstacles = space.scenario.obstacles
    if not obstacles:
        return math.inf
    least = math.inf
    for traj in trajectories:
        t = np.linspace(0.0, traj.duration_s, max(2, int(traj.duration_s * samples_per_s) + 1))
        states = traj.path_states(t)
        least = min(least, float(np.min(space.body_clearance(space.body_points(states), obstacles))))
    return least


def check_payload(robot: Robot, payload_kg, name: str = "payload_kg") -> float:
    """``payload_kg`` as a float, refused (``ValueError`` naming it) unless finite, at least 0 and at most the
    robot's largest payload (``payload_max_kg``: a heavier one is refused, not warned of)."""
    try:
        value = float(payload_kg)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of kg, got {payload_kg!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{name} must be a finite number >= 0 kg, got {payload_kg!r}")
    if value > robot.payload_max_kg:
        raise ValueError(f"{name} = {value:g} kg is above the {robot.name} robot's largest payload "
                         f"({robot.payload_max_kg:g} kg)")
    return value


def execute(space, trajectories, *, payload_kg: float = 0.0, planned_payload_kg: float = 0.0, kp=None, kd=None,
            hold_s: float = HOLD_S, record_bodies: bool = False) -> Execution:
    """Run ``trajectories`` (one after the other; all of one space and gravity) planned in ``space`` (a planning
    space, :mod:`scara.planning.spaces`, whose scenario gives the robot and the obstacles) in MuJoCo with
    ``payload_kg`` at the tool tip while the feed-forward assumes ``planned_payload_kg`` (module docstring).
    ``kp``, ``kd``: the gains (default :func:`scara.execution.simulate.default_gains`). Raises ValueError for a
    bad payload or gains, :class:`~scara.execution.simulate.SimulationDivergedError` where the run diverges."""
    trajectories = list(trajectories)
    if not trajectories:
        raise ValueError("trajectories must hold at least one timed motion")
    scenario = space.scenario
    robot = robot_of(scenario)
    payload = check_payload(robot, payload_kg)
    planned = check_payload(robot, planned_payload_kg, "planned_payload_kg")
    first = trajectories[0]
    model = plant(robot, scenario, gravity_mps2=gravity_of(first), payload_kg=payload, plane=first.n_axes == 2)
    t, q, qd, qdd = reference(trajectories, hold_s)
    result = simulate(model, t, q, qd, qdd, planned_payload_kg=planned, torque_max=robot.torque_max, kp=kp, kd=kd,
                      record_bodies=record_bodies)
    duration = round(float(t[-1]) - int(round(hold_s / TIMESTEP_S)) * TIMESTEP_S, 9)  # on the 1 ms grid
    return Execution(result, robot, duration, planned_clearance_m(space, trajectories), planned, payload)


#: The columns of :meth:`Execution.table`: time, the reference and the simulated joints (rad, rad, m, rad), the
#: applied control (N m, N m, N, N m), MuJoCo's tool tip and its distance from the reference's [m], the deepest
#: contact [m].
TABLE_COLUMNS = ("t_s", *(f"q{j}_ref" for j in range(1, 5)), *(f"q{j}" for j in range(1, 5)),
                 *(f"tau{j}" for j in range(1, 5)), "tip_x_m", "tip_y_m", "tip_z_m", "tip_error_m",
                 "contact_depth_m")


def execution_table(execution: Execution):
    """The run sample by sample (:data:`TABLE_COLUMNS`), a pandas DataFrame."""
    import pandas as pd

    r = execution.result
    data = np.column_stack([r.t_s, r.q_ref, r.q, r.tau, r.tip_xyz_m, r.tip_error_m, r.contact_depth_m])
    return pd.DataFrame(data, columns=list(TABLE_COLUMNS))
