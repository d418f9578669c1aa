"""From a planned path to joint motion and torques (paper section 4.2, Figs. 8-15).

The paper turns its PRM path into joint trajectories, speeds, accelerations
and torques but does not say how the path is timed. The choice here, and why:

* **The hand follows the checked path exactly.** Interpolating in joint space
  between the inverse kinematics of the waypoints would bend the hand's path
  away from the straight edges that the planner checked, so the hand moves
  along each straight edge in Cartesian space and the joints follow from the
  inverse kinematics (eqs. (1)-(2), corrected) at every instant.
* **It comes to rest at every corner.** A polyline has a kink at each
  waypoint; passing a kink at non-zero speed needs an infinite acceleration.
  Stopping there is the only way to keep both the path and the accelerations
  exact and finite without leaving the checked path. (Optional shortcutting,
  :func:`~scara.motion.shortcut.shortcut`, removes corners that are not needed.)
* **Each edge is a minimum-jerk (quintic) rest-to-rest motion:**
  ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``, so the hand's speed and
  acceleration are zero at both ends of every edge, and the joint speeds and
  accelerations are continuous everywhere (away from the singular arm, below).
* **Durations:** an edge of length ``L`` takes
  ``T = max(1.875 L / v_max, sqrt(5.7735 L / a_max))``, the shortest time that
  keeps the hand's peak speed at most ``v_max`` and its peak acceleration at
  most ``a_max`` (defaults :data:`HAND_SPEED_MAX_MPS` = 0.25 m/s and
  :data:`HAND_ACCEL_MAX_MPS2` = 1.0 m/s^2). If a total ``duration_s`` is
  given, all edge times are scaled by one factor to make it so.

Joint rates come from the Jacobian: ``q' = J^-1 x'`` and
``q'' = J^-1 (x'' - J' q')`` (:mod:`scara.motion.rates`). Torques come from
:func:`scara.inverse_dynamics` (eqs. (3)-(5)) under either gravity choice.

**Joint-space paths** (``time_path(JointPath.through(q, topology), arm)``).
A planner in the arm's joint space (:mod:`scara.planning.joint.space`)
certifies straight edges in joint space, so there the arm follows those
edges exactly: ``q = q_i + u (q_{i+1} - q_i)`` on edge ``i`` (on the torus
the difference is the short way round, each joint by at most pi), with the
same conventions as the hand: at rest at every corner and a quintic
``u(tau)`` per edge. Both joints then follow the same profile, joint ``j``
moving by ``|dq_j|``, so an edge takes
``T = max_j max(1.875 |dq_j| / qd_max_j, sqrt(5.7735 |dq_j| / qdd_max_j))``,
the shortest time that keeps both joints within their speed and
acceleration limits (one of the four is reached on every edge);
``duration_s`` scales all edges by one factor as for the hand. ``q'`` and
``q''`` are exact (no Jacobian is inverted, so the singular arm is no
special case), the hand follows by forward kinematics and leaves the
straight chords between its waypoints. What differs between the two kinds
of path is said by the path (:class:`~scara.motion.path.PathGeometry`):
this module times any of them the same way.

**Further axes.** A joint path may carry axes beyond the planar arm's
``(q1, q2)``: the four-axis robot's ``(q1, q2, d3)``, ``JointPath.through(q,
"box", axis_units=("rad", "rad", "m"))``. It is timed the same way, every
axis on the edge's one profile: the quintic under one speed and one
acceleration limit per axis (rad/s, rad/s^2; m/s, m/s^2 for ``d3``: a
robot's ``speed_max`` and ``accel_max``), and the time-optimal one under
speed and acceleration limits only (the torques are the planar two-link
model's, which has no prismatic axis: such a trajectory has no torques and
its table no torque columns, :func:`columns`).

The default joint limits, :data:`JOINT_SPEED_MAX_RADPS` = 1 rad/s and
:data:`JOINT_ACCEL_MAX_RADPS2` = 5 rad/s^2, are round numbers of the order
of what the hand limits above ask of the joints on the paper's maps, so
that hand- and joint-space motions are comparable. Measured (10 kHz
samples) on the hand-space plans ``plan(load_scenario(name), 1000,
seed=0)``, timed with the default hand limits, elbow down / up:

* circles (36 edges, 13.88 s): peak ``|q1'|`` 1.10 / 1.11 rad/s,
  ``|q2'|`` 0.70 / 0.70 rad/s; peak ``|q1''|`` 6.96 / 7.05 rad/s^2,
  ``|q2''|`` 5.35 / 5.35 rad/s^2;
* squares (29 edges, 11.88 s): ``|q1'|`` 0.63 / 0.47, ``|q2'|`` 0.60 /
  0.60 rad/s; ``|q1''|`` 3.10 / 3.00, ``|q2''|`` 4.55 / 4.55 rad/s^2.

Over these eight (map, elbow, joint) peaks the speeds run from 0.47 to
1.11 rad/s (median 0.67) and the accelerations from 3.0 to 7.0 rad/s^2
(median 4.95): 1 rad/s is near the largest speed, 5 rad/s^2 the median
acceleration. As for the hand, most edges are short enough to be limited
by the acceleration (an edge moving a joint by less than
``5.7735 qd_max^2 / (1.875^2 qdd_max)`` = 0.33 rad is).

**Time-optimal timing** (``time_path(..., timing="optimal", limits=...)``,
either kind of path): the same rest at every corner, but each edge as fast as
joint speed, acceleration and torque limits allow, by TOPP-RA on the edge's
exact joint geometry (:mod:`scara.motion.optimal`, which gives the default
limits and the reasons for them).

**Jerk-limited timing** (``timing="jerk"``): the same rest at every corner and
the same limits, and a joint jerk limit too, by ruckig's profile of each edge's
path parameter under bounds that keep every joint within its limits
(:mod:`scara.motion.jerk`, which proves that they do).

The pieces: a :class:`Trajectory` is a path geometry (:mod:`scara.motion.path`,
where the hand or the joints go, by arc length) and a time scaling
(:mod:`scara.motion.scaling`, when it is where) on an arm. A start or goal on
a reach circle (the arm stretched or folded, ``det J = 0``) is allowed; there
``q''`` is unbounded near the instant of rest (see :mod:`scara.motion.rates`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._arrays import as_times
from ..model.arm import Arm, Elbow
from ..model.dynamics import GRAVITY_CHOICES, Gravity, inverse_dynamics
from ._checks import points, positive_number
from .limits import Limits, check_limits  # noqa: F401  (check_limits: the discussion table names it here)
from .jerk import DEFAULT_JERK_LIMITS, jerk_scaling
from .optimal import DEFAULT_LIMITS, optimal_scaling
from .path import HandPath, PathGeometry, knots
from .scaling import (HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS, JOINT_ACCEL_MAX_RADPS2, JOINT_SPEED_MAX_RADPS,
                      TIMINGS, QuinticScaling, Timing, TimeScaling)

#: Default sampling rate of the trajectory table [Hz].
SAMPLE_RATE_HZ = 1000.0

#: Fewest samples a table must put on its shortest edge (piece), so that its
#: peaks mean something: with samples at most T/4 apart every instant of an
#: edge of duration T is within T/8 of a sample, so on a quintic edge the
#: sampled peak speed is at least 88 % of the true one (``s'(3/8) / s'(1/2)``);
#: below one sample per edge a table sees only the resting ends, peaks of 0.
MIN_SAMPLES_PER_EDGE = 4

#: Most rows a table may have: 10 million rows of 11 columns is 0.9 GB, and
#: the Jacobians and intermediate arrays take several times that.
MAX_TABLE_SAMPLES = 10_000_000

COLUMNS = ["t", "x", "y", "q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "tau1", "tau2"]


def columns(n_axes: int = 2) -> list[str]:
    """The table's columns for a path of ``n_axes`` joint axes: :data:`COLUMNS` for the planar arm's two; with
    further axes ``q3``, ``q3d``, ``q3dd``, ... follow each group, and there are no torque columns (the torques
    are the planar arm's, module docstring)."""
    if n_axes == 2:
        return list(COLUMNS)
    axes = range(1, n_axes + 1)
    return ["t", "x", "y", *(f"q{j}" for j in axes), *(f"q{j}d" for j in axes), *(f"q{j}dd" for j in axes)]


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A timed path and the joint motion that realises it: ``path`` + ``scaling`` on ``arm``.

    ``path`` (:class:`~scara.motion.path.PathGeometry`) says where, ``scaling``
    (:class:`~scara.motion.scaling.TimeScaling`) when: the motion is at
    vertex ``j`` of the path at time ``scaling.knot_times_s[j]``. ``elbow``
    chooses the inverse-kinematics branch where the path needs one (a hand
    path; a joint-space path fixes it); ``gravity`` the torque model.
    """

    path: PathGeometry
    scaling: TimeScaling
    arm: Arm
    elbow: Elbow = "down"
    gravity: Gravity = "vertical"

    def __post_init__(self) -> None:
        _check_model(self.arm, self.elbow, self.gravity)
        if not isinstance(self.path, PathGeometry):
            raise ValueError(f"path must be a scara.motion.PathGeometry (HandPath or JointPath), "
                             f"got {type(self.path).__name__}")
        if len(self.scaling.knot_times_s) != len(self.path.vertices):
            raise ValueError(f"the scaling has {len(self.scaling.knot_times_s)} knot times for a path of "
                             f"{len(self.path.vertices)} vertices")

    @property
    def duration_s(self) -> float:
        return self.scaling.duration_s

    @property
    def times_s(self) -> np.ndarray:
        """When the motion is at each vertex (at rest at every one, for both the quintic and the optimal scaling) [s]."""
        return self.scaling.knot_times_s

    @property
    def waypoints(self) -> np.ndarray:
        """The hand at each vertex [m], (m, 2) (:meth:`~scara.motion.path.PathGeometry.hand_vertices`)."""
        return self.path.hand_vertices(self.arm)

    def arc_length(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Path coordinate ``s(t)``, ``s'`` and ``s''`` at times ``t`` [s], in the path's unit (``path.unit``:
        m, m/s, m/s^2 for a hand path; rad, rad/s, rad/s^2 for a joint path)."""
        i, u, ud, udd = self.scaling.at(_times(t))
        if len(self.path.lengths) == 0:
            return u, ud, udd
        length = self.path.lengths[i]
        return knots(self.path)[i] + u * length, length * ud, length * udd

    def _path_motion(self, t):
        """The path's own coordinates (hand [m] or joints [rad]) and their first two time derivatives."""
        i, u, ud, udd = self.scaling.at(_times(t))
        p, p_u, p_uu = self.path.piece(i, u)
        pd = p_u * ud[..., None]
        pdd = p_u * udd[..., None]
        if np.any(p_uu):  # curved pieces; every piece of a polyline is straight
            pdd = pdd + p_uu * (ud * ud)[..., None]
        return p, pd, pdd

    def path_states(self, t) -> np.ndarray:
        """Where the motion is at times ``t`` [s], in the path's own coordinates (the hand [m] for a hand path, the
        joints for a joint path): the planning space's states, shape ``t.shape + (d,)``."""
        return self._path_motion(t)[0]

    def hand(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Hand position [m], velocity [m/s] and acceleration [m/s^2] at times ``t`` [s]
        (:meth:`~scara.motion.path.PathGeometry.hand_motion`: forward kinematics for a joint path)."""
        return self.path.hand_motion(*self._path_motion(t), self.arm)

    def joints(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles [rad], rates [rad/s] and accelerations [rad/s^2] at times ``t`` [s]
        (:meth:`~scara.motion.path.PathGeometry.joint_motion`).

        For a hand path: inverse kinematics (eqs. (1)-(2)), ``q' = J^-1 x'``,
        ``q'' = J^-1 (x'' - J' q')``, least squares where the arm is singular
        (:mod:`scara.motion.rates`); ``q1`` is unwrapped along ``t`` (when
        ``t`` is increasing), so it has no jumps of 2 pi.
        """
        return self.path.joint_motion(*self._path_motion(t), self.arm, self.elbow)

    @property
    def n_axes(self) -> int:
        """The number of joint axes the motion moves: 2 for the planar arm, more for a joint path with further axes."""
        return self.path.vertices.shape[1]

    def torques(self, t) -> np.ndarray:
        """Joint torques [N m] at times ``t`` [s] (eqs. (3)-(5)): the planar arm's two joints only
        (``ValueError`` for a path with further axes, whose dynamics the two-link model does not hold)."""
        if self.n_axes != 2:
            raise ValueError(f"torques are the planar two-link dynamics' (eqs. (3)-(5)); this motion has "
                             f"{self.n_axes} axes")
        q, qd, qdd = self.joints(t)
        return inverse_dynamics(q, qd, qdd, self.arm, self.gravity)

    def sample_times(self, rate_hz: float = SAMPLE_RATE_HZ) -> np.ndarray:
        """``0, 1/rate_hz, 2/rate_hz, ...`` up to the duration, the end included [s].

        Raises ``ValueError`` naming ``rate_hz`` if it is not a positive
        number, if it puts fewer than :data:`MIN_SAMPLES_PER_EDGE` samples on
        the shortest edge (the message gives that edge's duration and the
        smallest acceptable rate), or if the table would have more than
        :data:`MAX_TABLE_SAMPLES` rows.
        """
        rate_hz = positive_number("rate_hz", rate_hz, "a positive number of samples per second")
        edge_s = np.diff(self.times_s)
        shortest = float(np.min(edge_s)) if len(edge_s) else math.inf
        most_hz = (MAX_TABLE_SAMPLES - 2) / self.duration_s if self.duration_s > 0 else math.inf
        least_hz = MIN_SAMPLES_PER_EDGE / shortest
        if least_hz > most_hz:
            raise ValueError(f"no rate_hz fits this motion: its shortest edge lasts {shortest:.6g} s, which needs at "
                             f"least {_round_up(least_hz):g} Hz for {MIN_SAMPLES_PER_EDGE} samples, and its "
                             f"{self.duration_s:.6g} s allow at most {_round_down(most_hz):g} Hz for "
                             f"{MAX_TABLE_SAMPLES} rows")
        if rate_hz < least_hz:
            raise ValueError(f"rate_hz={rate_hz:g} Hz puts {shortest * rate_hz:.3g} samples on the shortest edge, "
                             f"which lasts {shortest:.6g} s; at least {MIN_SAMPLES_PER_EDGE} are needed for "
                             f"meaningful peaks, so rate_hz must be at least {_round_up(least_hz):g} Hz")
        n_float = self.duration_s * rate_hz
        if rate_hz > most_hz:
            raise ValueError(f"rate_hz={rate_hz:g} Hz gives {n_float:.3g} samples over {self.duration_s:.6g} s, "
                             f"more than {MAX_TABLE_SAMPLES}: rate_hz must be at most {_round_down(most_hz):g} Hz")
        n = int(math.floor(n_float + 1e-9)) + 1
        t = np.arange(n) / rate_hz
        if t[-1] < self.duration_s:
            t = np.append(t, self.duration_s)
        return t

    def table(self, rate_hz: float = SAMPLE_RATE_HZ):
        """Samples at a fixed rate, end included (:meth:`sample_times`): a pandas DataFrame with the columns of
        :data:`COLUMNS` (t [s], hand x, y [m], q [rad], q' [rad/s], q'' [rad/s^2], tau [N m]); with further axes,
        those of :func:`columns` (each axis in its unit, no torques)."""
        import pandas as pd  # here, not at the top: ``import scara`` should not pay for pandas

        t = self.sample_times(rate_hz)
        x, _, _ = self.hand(t)
        q, qd, qdd = self.joints(t)
        parts = [t, x, q, qd, qdd]
        if self.n_axes == 2:
            parts.append(inverse_dynamics(q, qd, qdd, self.arm, self.gravity))
        return pd.DataFrame(np.column_stack(parts), columns=columns(self.n_axes))


def time_path(path, arm: Arm, *, elbow: Elbow = "down", gravity: Gravity = "vertical",
              duration_s: float | None = None, v_max_mps: float = HAND_SPEED_MAX_MPS,
              a_max_mps2: float = HAND_ACCEL_MAX_MPS2, timing: Timing = "quintic",
              qd_max_radps=JOINT_SPEED_MAX_RADPS, qdd_max_radps2=JOINT_ACCEL_MAX_RADPS2,
              limits: Limits | None = None) -> Trajectory:
    """Time a path (the module docstring says how) and return the :class:`Trajectory`.

    ``path`` is a :class:`~scara.motion.path.PathGeometry`, or an array
    (m, 2) of hand positions [m], m >= 2, in the map frame (the default
    reading), made a :class:`~scara.motion.path.HandPath`: repeated
    consecutive points are dropped. A path whose points all coincide (start
    equals goal) gives a trajectory of zero duration, at rest at that point
    (then ``duration_s`` must be left unset).

    A hand path: with the default ``timing="quintic"``, ``v_max_mps`` and
    ``a_max_mps2`` limit the hand; ``qd_max_radps`` and ``qdd_max_radps2``
    are not used.

    A joint-space path, ``JointPath.through(configurations, topology)``
    (:class:`~scara.motion.path.JointPath`; configurations (m, 2) [rad]
    joined straight in joint space). Its topology says which straight edges
    are meant, and must be the planner's (the certified edges of a
    joint-space planner depend on it, and neither reading is safe for the
    other's paths): ``"torus"``, each joint the short way round (by at most
    pi per edge; the joint angles of the motion are then continuous and may
    leave ``[-pi, pi)``), or ``"box"``, the angles as given. Each edge takes
    the shortest quintic time within the joint limits ``qd_max_radps``
    [rad/s] and ``qdd_max_radps2`` [rad/s^2] (one number for both joints or a
    pair, defaults :data:`JOINT_SPEED_MAX_RADPS` and
    :data:`JOINT_ACCEL_MAX_RADPS2`; the module docstring gives the rule and
    the reason for the defaults); ``v_max_mps`` and ``a_max_mps2`` are not
    used, nor is ``elbow`` (the configurations fix the branch), though it is
    still checked.

    A joint path with further axes (the four-axis robot's ``(q1, q2, d3)``,
    module docstring): ``qd_max_radps`` and ``qdd_max_radps2`` take one
    number or one per axis, each in its axis's unit, and the optimal timing
    needs ``limits`` with ``qd_max`` and ``qdd_max`` per axis and no
    ``tau_max``.

    ``timing="optimal"`` (either kind of path): the shortest rest-to-rest
    motion of each edge within the joint ``limits`` (a :class:`Limits`,
    default :data:`scara.motion.optimal.DEFAULT_LIMITS`: 3 rad/s,
    20 rad/s^2, 60 and 20 N m), by TOPP-RA (:mod:`scara.motion.optimal`);
    ``duration_s``, ``v_max_mps``, ``a_max_mps2``, ``qd_max_radps`` and
    ``qdd_max_radps2`` are not used (``duration_s`` must be left unset), and
    ``limits`` is used by this timing and the next only. It raises
    :class:`~scara.motion.optimal.InfeasibleLimitsError` (a ``ValueError``)
    where holding the arm still takes more torque than ``tau_max``.

    ``timing="jerk"`` (either kind of path): the same, with the joint jerk
    limited too (``limits.qddd_max``, default
    :data:`scara.motion.jerk.DEFAULT_JERK_LIMITS`: the optimal timing's and
    400 rad/s^3), by ruckig's profile of each edge's path parameter
    (:mod:`scara.motion.jerk`).

    Raises ``ValueError`` naming the argument for fewer than two points,
    non-finite points or a wrong shape, a non-positive, non-finite or boolean
    duration or limit of the path's kind, an unknown ``elbow``, ``gravity``
    or ``timing``, and :class:`scara.UnreachableError` if any point of a hand
    path (not only a waypoint) is out of the arm's reach.
    """
    _check_timing(timing)
    limits = _joint_limits(timing, limits, duration_s)
    geometry = path if isinstance(path, PathGeometry) else HandPath.through(points("path", path))
    _check_model(arm, elbow, gravity)
    quintic_limits = geometry.quintic_limits(v_max_mps=v_max_mps, a_max_mps2=a_max_mps2, qd_max_radps=qd_max_radps,
                                             qdd_max_radps2=qdd_max_radps2)
    if duration_s is not None:
        duration_s = positive_number("duration_s", duration_s, "a positive number of seconds")
    geometry.check_arm(arm)
    if len(geometry.lengths) == 0 and duration_s is not None:
        raise ValueError(f"duration_s={duration_s!r} cannot be met: the path has no length (all its vertices "
                         f"coincide), so its trajectory has zero duration; leave duration_s unset")
    if timing == "optimal":
        return Trajectory(geometry, optimal_scaling(geometry, arm, elbow, gravity, limits), arm, elbow, gravity)
    if timing == "jerk":
        scaling = jerk_scaling(geometry, arm, elbow, gravity, limits,
                               lambda timing: Trajectory(geometry, timing, arm, elbow, gravity))
        return Trajectory(geometry, scaling, arm, elbow, gravity)
    times = geometry.quintic_knot_times(quintic_limits, duration_s)
    if not (np.all(np.isfinite(times)) and np.all(np.diff(times) > 0)):
        given = ", ".join(f"{name}={value!r}" for name, value in quintic_limits.items())
        raise ValueError(f"the timing gives an edge of zero or non-finite duration (duration_s={duration_s!r}, "
                         f"{given}): choose a longer duration_s")
    return Trajectory(geometry, QuinticScaling(times), arm, elbow, gravity)


def _check_timing(timing) -> None:
    if timing not in TIMINGS:
        raise ValueError(f"timing must be one of {TIMINGS}, got {timing!r}")


def _joint_limits(timing, limits, duration_s) -> Limits | None:
    """The joint limits of the optimal or the jerk-limited timing (:data:`DEFAULT_LIMITS`,
    :data:`~scara.motion.jerk.DEFAULT_JERK_LIMITS` unless given); ``ValueError`` for what does not apply."""
    if timing == "quintic":
        if limits is not None:
            raise ValueError("limits apply to timing='optimal' or 'jerk' only; the quintic timing takes v_max_mps "
                             "and a_max_mps2 (hand) or qd_max_radps and qdd_max_radps2 (joint space)")
        return None
    if duration_s is not None:
        raise ValueError(f"duration_s={duration_s!r} cannot be combined with timing={timing!r}, whose duration is "
                         f"the shortest the limits allow; leave duration_s unset")
    if limits is None:
        return DEFAULT_LIMITS if timing == "optimal" else DEFAULT_JERK_LIMITS
    if not isinstance(limits, Limits):
        raise ValueError(f"limits must be a scara.motion.Limits, got {type(limits).__name__}")
    if timing == "optimal" and limits.qddd_max is not None:
        raise ValueError("limits.qddd_max (a jerk limit) applies to timing='jerk' only: the time-optimal timing "
                         "leaves the jerk unbounded")
    return limits


def _check_model(arm, elbow, gravity) -> None:
    if not isinstance(arm, Arm):
        raise ValueError(f"arm must be a scara.Arm, got {type(arm).__name__}")
    if elbow not in ("up", "down"):
        raise ValueError(f"elbow must be 'up' or 'down', got {elbow!r}")
    if gravity not in GRAVITY_CHOICES:
        raise ValueError(f"gravity must be one of {GRAVITY_CHOICES}, got {gravity!r}")


def _times(t) -> np.ndarray:
    return as_times(t, "t")


def _round_down(x: float, digits: int = 4) -> float:
    """``x`` rounded down to ``digits`` significant digits (so that the rounded value still qualifies)."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.floor(x / scale) * scale


def _round_up(x: float, digits: int = 4) -> float:
    """``x`` rounded up to ``digits`` significant digits (so that the rounded value still qualifies)."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    return math.ceil(x / scale) * scale
