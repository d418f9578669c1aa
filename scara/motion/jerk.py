"""Jerk-limited timing of a path: ruckig's rest-to-rest profile of each piece's path parameter.

The time-optimal timing (:mod:`scara.motion.optimal`) switches the joint
accelerations instantly: its jerk is unbounded, and no servo tracks it. Here
every joint ``j`` also keeps ``|q_j'''| <= qddd_max_j``, beside the speed,
acceleration and (planar arm) torque limits of :class:`~scara.motion.limits.Limits`.
The motion still rests at every corner (a polyline's kink needs it), and
each piece (edge) is timed on its own.

**One profile per piece.** On piece ``i`` the path is ``q(u)``, ``u in
[0, 1]`` (:func:`scara.motion.path.joint_geometry`). The piece's timing is a
one-dimensional rest-to-rest motion of ``u`` from 0 to 1 within bounds
``|u'| <= V``, ``|u''| <= A``, ``|u'''| <= J``, computed by ruckig (Berscheid
and Kroeger, *Jerk-limited real-time trajectory generation with arbitrary
target states*, RSS 2021): the time-optimal such motion, made of at most seven
phases of constant ``u'''``, which this module keeps exactly
(:class:`JerkScaling`; nothing is sampled or fitted).

**The bounds, and why they are conservative.** The chain rule gives, at
every point ``u`` of the piece,

* ``q' = q_u u'``,
* ``q'' = q_u u'' + q_uu u'^2``,
* ``q''' = q_u u''' + 3 q_uu u' u'' + q_uuu u'^3``,

so by the triangle inequality, wherever ``|u'| <= V``, ``|u''| <= A`` and
``|u'''| <= J``: ``|q_j'| <= Q1_j V``, ``|q_j''| <= Q1_j A + Q2_j V^2`` and
``|q_j'''| <= Q1_j J + 3 Q2_j V A + Q3_j V^3``, with ``Q1_j``, ``Q2_j``,
``Q3_j`` the values of ``|dq_j/du|``, ``|d2q_j/du2|``, ``|d3q_j/du3|`` at that
point. So every joint limit holds if, at every point and for every ``j``,

* (1) ``Q1_j V <= v_j``, (2) ``Q1_j A + Q2_j V^2 <= a_j``,
* (3) ``Q1_j J + 3 Q2_j V A + Q3_j V^3 <= j_j``.

:func:`piece_bounds` takes the least over the points and the joints of:
``V = min(v/Q1, sqrt(a / (2 Q2)), cbrt(j / (3 Q3)))``, so that ``Q2 V^2 <=
a/2`` and ``Q3 V^3 <= j/3`` everywhere; then ``A = min((a - Q2 V^2) / Q1,
j / (9 Q2 V))``, positive by the first and making ``3 Q2 V A <= j/3``; then
``J = min (j - 3 Q2 V A - Q3 V^3) / Q1``, at least ``min j / (3 Q1) > 0``.
Each of (1)-(3) then holds at every point by construction. On a **straight
joint edge** (a joint-space or cell path) ``q_uu = q_uuu = 0`` and ``Q1_j =
|q_j(1) - q_j(0)|``, so ``V = min_j v_j / Q1_j`` and likewise ``A`` and
``J``: exactly the bounds under which every joint moves on the one profile,
the straight line kept (ruckig's phase synchronisation; a test checks that
ruckig's own multi-axis phase-synchronised profile is the same motion, where
ruckig can phase-synchronise), and nothing is given away. On a **hand-space
edge**, a curve in joint space, the bounds are constant along the edge while
what the joints allow varies along it, which costs time: on the paper's
circles map (n = 1000, seed 0) with a jerk limit of 1e7 rad/s^3 and no
torque limit the hand path takes 6.04 s against TOPP-RA's 5.08 s, the joint
path 3.94 s against 3.94 s.

The points are the time-optimal timing's grid of the piece
(:func:`scara.motion.optimal.grid_sizes`, at least 20 intervals, 0.005 rad
apart), with ``q_u`` and ``q_uu`` exact and ``|q_uuu|`` the larger
difference quotient of the exact ``q_uu`` beside each point. A grid can miss
a peak between its points, so the timing is then **checked**: every piece at
:data:`CHECK_RATE_HZ` and at :data:`CHECK_POINTS_PER_PIECE` points at least,
with ``q'`` and ``q''`` exact and ``q'''`` by a central difference of the
exact ``q''`` (:func:`joint_jerk`), and, where the planar arm has torque
limits, ``tau`` from the inverse dynamics (eqs. (3)-(5)).

**Torques, and why the repair terminates.** Slowing a piece's profile down by
a factor ``c >= 1`` (bounds ``V / c``, ``A / c^2``, ``J / c^3``) gives the
same motion along the path in time ``c t``: ruckig's time-optimal profile is
homogeneous in time. At each point of the path ``q'`` is then divided by
``c``, ``q''`` by ``c^2``, ``q'''`` by ``c^3``, and the torque
``tau = M q'' + C q' + G`` becomes ``I / c^2 + G`` (``I`` its inertial part,
``G`` the gravity torque, which does not change). A piece whose check fails
is slowed by the least ``c`` that repairs every sample it saw: ``c >= r_v``,
``c >= sqrt(r_a)``, ``c >= cbrt(r_j)`` for the largest ratios of speed,
acceleration and jerk to their limits, and ``c^2 >= |I_j| / (tau_j - |G_j|)``
for torque, times :data:`REPAIR_MARGIN`. Where ``|G_j| < tau_j`` on the whole
piece (checked beforehand: holding the arm still must be possible,
:func:`scara.motion.optimal.check_static_torque`), each such ``c`` is finite,
the samples move along the path between rounds but each round multiplies
the piece's time by at least ``REPAIR_MARGIN``, and ``I / c^2 -> 0``, so
the loop ends after finitely many rounds; :data:`MAX_REPAIR_ROUNDS` is a
guard against a numerical failure, reported as
:class:`~scara.motion.optimal.InfeasibleLimitsError`, never a wrong timing.

**Default limits** (:data:`DEFAULT_JERK_LIMITS`): the time-optimal timing's
(:data:`scara.motion.optimal.DEFAULT_LIMITS`) and a jerk limit of
``qdd_max / ACCEL_RAMP_S``, the acceleration built up from zero to its limit
in :data:`ACCEL_RAMP_S` = 50 ms (400 rad/s^3). That ramp is our assumption,
an order of magnitude of what industrial servo drives use, not a measured
figure.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from ..model.arm import Arm, Elbow
from ..model.dynamics import Gravity, gravity_torque, inverse_dynamics
from .limits import Limits
from .optimal import (DEFAULT_LIMITS, MIN_TIME_UNIT_S, InfeasibleLimitsError, check_axes, check_static_torque,
                      grid_sizes, limits_text)
from .path import joint_geometry

#: The time the default jerk limit takes to build the acceleration from 0 to its limit [s] (module docstring).
ACCEL_RAMP_S = 0.05

#: The jerk-limited timing's default limits: the time-optimal timing's, and ``qddd_max = qdd_max / ACCEL_RAMP_S``.
DEFAULT_JERK_LIMITS = Limits(qd_max=DEFAULT_LIMITS.qd_max, qdd_max=DEFAULT_LIMITS.qdd_max,
                             tau_max=DEFAULT_LIMITS.tau_max,
                             qddd_max=tuple(a / ACCEL_RAMP_S for a in DEFAULT_LIMITS.qdd_max))

#: The check of every piece (module docstring): samples at this rate at least [Hz] ...
CHECK_RATE_HZ = 1000.0
#: ... and at least this many per piece.
CHECK_POINTS_PER_PIECE = 64
#: The step of the central difference that gives the jerk from the exact acceleration [s]: small against the
#: phases of a profile at the limits timed here, large against rounding.
JERK_STEP_S = 1e-5
#: The largest path-parameter bound handed to ruckig in a piece's time unit (:func:`_profile`).
MAX_SCALED_BOUND = 1e6
#: The most samples the check takes (a motion longer than this at CHECK_RATE_HZ is refused, not checked less).
MAX_CHECK_SAMPLES = 10_000_000
#: The largest excess over a limit, relative, that the check accepts.
CHECK_TOLERANCE = 1e-9
#: Each repair round slows a failing piece by at least this factor (module docstring).
REPAIR_MARGIN = 1.001
#: Rounds after which the repair gives up (InfeasibleLimitsError): a guard, not a tuning.
MAX_REPAIR_ROUNDS = 50


@dataclasses.dataclass(frozen=True)
class JerkScaling:
    """A jerk-limited rest-to-rest timing of each piece of a path (module docstring).

    Satisfies :class:`~scara.motion.scaling.TimeScaling`. Each piece's
    fraction ``u`` follows ruckig's profile, phases of constant ``u'''``; the
    arrays hold every phase of every piece in order:

    * ``phase_piece`` (K,): the piece the phase is on;
    * ``phase_t0_s`` (K,): its start [s];
    * ``phase_u0``, ``phase_ud0`` [1/s], ``phase_udd0`` [1/s^2] (K,): ``u`` and
      its rates at its start, and ``phase_uddd`` [1/s^3], the constant jerk;
    * ``knot_times_s`` (m,): when the motion rests at each vertex;
    * ``bounds`` (m - 1, 3): each piece's ``V`` [1/s], ``A`` [1/s^2], ``J``
      [1/s^3] as finally used; ``rounds``: the check-and-repair rounds run.

    ``solve_time_s`` is the wall time of the whole timing.
    """

    knot_times_s: np.ndarray
    phase_piece: np.ndarray
    phase_t0_s: np.ndarray
    phase_u0: np.ndarray
    phase_ud0: np.ndarray
    phase_udd0: np.ndarray
    phase_uddd: np.ndarray
    lengths: np.ndarray
    limits: Limits
    bounds: np.ndarray
    rounds: int = 0
    solve_time_s: float = 0.0

    @property
    def duration_s(self) -> float:
        return float(self.knot_times_s[-1])

    def _phase(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        k = np.clip(np.searchsorted(self.phase_t0_s, t, side="right") - 1, 0, len(self.phase_t0_s) - 1)
        return k, t - self.phase_t0_s[k]

    def at(self, t):
        if len(self.knot_times_s) < 2:  # a path of zero length: at rest at its one point
            z = np.zeros(np.shape(t))
            return np.zeros(z.shape, dtype=int), z, z.copy(), z.copy()
        k, tau = self._phase(t)
        j, a, v = self.phase_uddd[k], self.phase_udd0[k], self.phase_ud0[k]
        u = np.clip(self.phase_u0[k] + tau * (v + tau * (a / 2.0 + tau * j / 6.0)), 0.0, 1.0)
        return self.phase_piece[k], u, np.maximum(v + tau * (a + tau * j / 2.0), 0.0), a + tau * j

    def path_jerk(self, t) -> np.ndarray:
        """``u'''`` [1/s^3] at times ``t`` [s]: the constant jerk of the phase each is in."""
        if len(self.knot_times_s) < 2:
            return np.zeros(np.shape(t))
        return self.phase_uddd[self._phase(t)[0]]


def jerk_scaling(path, arm: Arm, elbow: Elbow, gravity: Gravity, limits: Limits, motion) -> JerkScaling:
    """The jerk-limited rest-to-rest timing of each piece of ``path`` under ``limits`` (module docstring).

    ``motion(scaling)`` gives the motion of ``path`` under a scaling, which the
    check samples (:func:`scara.motion.trajectory.time_path` passes
    :class:`~scara.motion.trajectory.Trajectory` on the arm).

    ``limits`` must have ``qd_max``, ``qdd_max`` and ``qddd_max`` (one per
    axis); ``tau_max`` is optional (the planar arm's two joints). Raises
    :class:`~scara.motion.optimal.InfeasibleLimitsError` where holding the
    arm still takes more torque than the limit, where ruckig finds no
    profile, or where the repair does not end; ``ValueError`` for missing
    limits or a joint geometry that is not finite.
    """
    import ruckig  # here: ``import scara`` should not pay for it

    missing = [name for name in ("qd_max", "qdd_max", "qddd_max") if getattr(limits, name) is None]
    if missing:
        raise ValueError(f"the jerk-limited timing needs limits {', '.join(missing)} (speed, acceleration and jerk "
                         f"limits, one per axis)")
    check_axes(path, limits)
    t_start = time.perf_counter()
    n = len(path.lengths)
    if n == 0:
        z = np.zeros(0)
        return JerkScaling(np.zeros(1), z.astype(int), z, z, z, z, z, np.asarray(path.lengths), limits,
                           np.zeros((0, 3)))
    bounds = piece_bounds(path, arm, elbow, gravity, limits)
    profiles = [_profile(ruckig, *b, i, n, limits) for i, b in enumerate(bounds)]
    rounds = 0
    while True:
        scaling = _assemble(profiles, path, limits, bounds)
        slow = repair_factors(motion(scaling), limits)
        if not np.any(slow > 1.0):
            break
        rounds += 1
        if rounds > MAX_REPAIR_ROUNDS:
            i = int(np.argmax(slow))
            raise InfeasibleLimitsError(f"the jerk-limited timing of piece {i} of {n} still breaks a limit after "
                                        f"{MAX_REPAIR_ROUNDS} rounds of slowing it down under {limits_text(limits)}")
        for i in np.flatnonzero(slow > 1.0):
            c = float(slow[i])
            bounds[i] = bounds[i] / np.array([c, c * c, c**3])
            profiles[i] = _profile(ruckig, *bounds[i], int(i), n, limits)
    return dataclasses.replace(scaling, rounds=rounds, solve_time_s=time.perf_counter() - t_start)


def piece_bounds(path, arm: Arm, elbow: Elbow, gravity: Gravity, limits: Limits) -> np.ndarray:
    """(n, 3): each piece's bounds ``V``, ``A``, ``J`` on ``u'``, ``u''``, ``u'''`` (module docstring): the least,
    over the piece's grid points and the joints, of what conditions (1)-(3) allow at each point.
    ``InfeasibleLimitsError`` where holding the arm still breaks a torque limit."""
    sizes = grid_sizes(path, arm, elbow)
    n = len(path.lengths)
    pieces = np.repeat(np.arange(n), sizes + 1)
    u = np.concatenate([np.linspace(0.0, 1.0, k + 1) for k in sizes])
    q, q_u, q_uu = joint_geometry(path, arm, elbow, pieces, u)
    if not (np.all(np.isfinite(q_u)) and np.all(np.isfinite(q_uu))):
        k = int(np.flatnonzero(~np.all(np.isfinite(q_u) & np.isfinite(q_uu), axis=1))[0])
        raise ValueError(f"the joint geometry dq/du, d2q/du2 is not finite on piece {pieces[k]} at u = {u[k]:.3g}: "
                         f"no jerk-limited timing is defined there")
    # |d3q/du3| at a point: the larger difference quotient of the exact d2q/du2 over the grid intervals beside it.
    slope = np.abs(np.diff(q_uu, axis=0)) / np.maximum(np.diff(u), 1e-300)[:, None]
    slope[pieces[1:] != pieces[:-1]] = 0.0
    zero = np.zeros((1, q.shape[1]))
    q1, q2, q3 = np.abs(q_u), np.abs(q_uu), np.maximum(np.vstack([slope, zero]), np.vstack([zero, slope]))
    v, a, j = (np.array(getattr(limits, name)) for name in ("qd_max", "qdd_max", "qddd_max"))
    starts = np.flatnonzero(np.r_[True, np.diff(pieces) != 0])

    def least(x):  # per piece, over its points and the joints
        return np.minimum.reduceat(np.min(x, axis=1), starts)

    if limits.tau_max is not None:  # the torques are repaired after (module docstring); holding still must be possible
        check_static_torque(gravity_torque(q, arm, gravity), q, pieces, u, arm, limits, path)
    with np.errstate(divide="ignore", invalid="ignore"):
        V = least(np.minimum.reduce([v / q1, np.sqrt(a / (2.0 * q2)), np.cbrt(j / (3.0 * q3))]))
        Vp = V[pieces][:, None]
        A = least(np.minimum((a - q2 * Vp**2) / q1, j / (9.0 * q2 * Vp)))
        J = least((j - 3.0 * q2 * Vp * A[pieces][:, None] - q3 * Vp**3) / q1)
    bounds = np.column_stack([V, A, J])
    if not np.all(np.isfinite(bounds) & (bounds > 0)):
        i = int(np.flatnonzero(~np.all(np.isfinite(bounds) & (bounds > 0), axis=1))[0])
        raise InfeasibleLimitsError(f"no jerk-limited timing of piece {i} of {n}: its path-parameter bounds are "
                                    f"{bounds[i].tolist()} under {limits_text(limits)}")
    return bounds


def _profile(ruckig, V: float, A: float, J: float, piece: int, n: int, limits: Limits):
    """Ruckig's rest-to-rest profile of ``u`` from 0 to 1 within ``V``, ``A``, ``J``, solved in the time unit
    ``T`` (the longest of the least durations each bound alone allows, so the numbers given to ruckig are of order
    one whatever the limits): ``(durations, jerks, u0, ud0, udd0)`` of its phases of non-zero duration [s, SI]."""
    T = max(1.0 / V, 2.0 * math.sqrt(1.0 / A), 2.0 * (1.0 / J) ** (1.0 / 3.0))
    if not MIN_TIME_UNIT_S <= T <= 1.0 / MIN_TIME_UNIT_S:
        raise InfeasibleLimitsError(f"no time scale can be set for piece {piece} of {n} under {limits_text(limits)} "
                                    f"(its least duration is {T:.3g} s): the limits are beyond what double precision "
                                    f"can time")
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [1.0]
    # In the time unit T the binding bound is of order one; a bound far above it never binds, and lowering it to
    # MAX_SCALED_BOUND keeps ruckig's numbers in range and the motion within every limit (a lower bound is safe).
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (
        [min(x, MAX_SCALED_BOUND)] for x in (V * T, A * T * T, J * T**3))
    trajectory = ruckig.Trajectory(1)
    try:
        result = ruckig.Ruckig(1).calculate(inp, trajectory)
    except ruckig.RuckigError as exc:
        raise InfeasibleLimitsError(f"ruckig found no profile for piece {piece} of {n} ({exc}) under "
                                    f"{limits_text(limits)}") from None
    if result != ruckig.Result.Working:
        raise InfeasibleLimitsError(f"ruckig found no profile for piece {piece} of {n} ({result}) under "
                                    f"{limits_text(limits)}")
    p = trajectory.profiles[0][0]
    if p.brake.duration > 0 or p.accel.duration > 0:  # from rest within the limits ruckig never brakes first
        raise InfeasibleLimitsError(f"ruckig's profile for piece {piece} of {n} starts with a braking phase")
    t = np.array(p.t[:7]) * T
    keep = t > 0
    return (t[keep], np.array(p.j[:7])[keep] / T**3, np.array(p.p[:7])[keep], np.array(p.v[:7])[keep] / T,
            np.array(p.a[:7])[keep] / T**2)


def _assemble(profiles, path, limits: Limits, bounds) -> JerkScaling:
    """The :class:`JerkScaling` of the pieces' profiles laid end to end."""
    starts, knot = [], [0.0]
    for durations, *_ in profiles:
        starts.append(knot[-1] + np.concatenate([[0.0], np.cumsum(durations)[:-1]]))
        knot.append(knot[-1] + float(np.sum(durations)))
    cat = lambda k: np.concatenate([p[k] for p in profiles])  # noqa: E731
    return JerkScaling(knot_times_s=np.array(knot), phase_piece=np.repeat(np.arange(len(profiles)),
                                                                          [len(p[0]) for p in profiles]),
                       phase_t0_s=np.concatenate(starts), phase_u0=cat(2), phase_ud0=cat(3), phase_udd0=cat(4),
                       phase_uddd=cat(1), lengths=np.asarray(path.lengths, dtype=float), limits=limits,
                       bounds=np.array(bounds, dtype=float))


def check_times(knot_times_s) -> tuple[np.ndarray, np.ndarray]:
    """The check's sample times [s] and the piece of each (module docstring): every piece at
    :data:`CHECK_RATE_HZ` and at :data:`CHECK_POINTS_PER_PIECE` points at least, both ends included."""
    spans = np.diff(knot_times_s)
    samples = spans * CHECK_RATE_HZ
    if not (np.all(np.isfinite(samples)) and np.sum(samples) <= MAX_CHECK_SAMPLES):
        raise InfeasibleLimitsError(f"the jerk-limited motion lasts {float(np.sum(spans)):.6g} s, more than "
                                    f"{MAX_CHECK_SAMPLES} samples at {CHECK_RATE_HZ:g} Hz: too slow to check")
    counts = np.maximum(np.ceil(samples).astype(int), CHECK_POINTS_PER_PIECE) + 1
    piece = np.repeat(np.arange(len(spans)), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    share = (np.arange(len(piece)) - first) / (counts[piece] - 1)
    return knot_times_s[piece] + share * spans[piece], piece


def joint_jerk(trajectory, t) -> np.ndarray:
    """``q'''`` at times ``t`` [s], (N, d) [rad/s^3; m/s^3 for a length axis]: the central difference of the exact
    ``q''`` (:meth:`~scara.motion.trajectory.Trajectory.joints`) over ``t +- h``, ``h`` = :data:`JERK_STEP_S`,
    one-sided at the motion's ends. It averages ``q'''`` over ``2 h``, so it never exceeds the largest ``|q'''|``
    near ``t``."""
    t = np.asarray(t, dtype=float)
    lo = np.clip(t - JERK_STEP_S, 0.0, trajectory.duration_s)
    hi = np.clip(t + JERK_STEP_S, 0.0, trajectory.duration_s)
    span = np.where(hi > lo, hi - lo, 1.0)
    return (trajectory.joints(hi)[2] - trajectory.joints(lo)[2]) / span[:, None]


def limit_ratios(trajectory, limits: Limits, t) -> dict[str, np.ndarray]:
    """Each limit's ratio ``|value| / limit`` at times ``t`` [s]: keys ``"qd"``, ``"qdd"``, ``"qddd"`` and, with a
    torque limit, ``"tau"``, each (N, d) (d the axes; 2 for the torques). A key is left out where ``limits`` does not
    set that limit."""
    q, qd, qdd = trajectory.joints(t)
    out = {}
    for name, value in (("qd", qd), ("qdd", qdd)):
        if getattr(limits, f"{name}_max") is not None:
            out[name] = np.abs(value) / np.array(getattr(limits, f"{name}_max"))
    if limits.qddd_max is not None:
        out["qddd"] = np.abs(joint_jerk(trajectory, t)) / np.array(limits.qddd_max)
    if limits.tau_max is not None:
        out["tau"] = np.abs(inverse_dynamics(q, qd, qdd, trajectory.arm, trajectory.gravity)) / np.array(limits.tau_max)
    return out


def repair_factors(trajectory, limits: Limits) -> np.ndarray:
    """(n,): per piece of ``trajectory`` (a :class:`~scara.motion.trajectory.Trajectory` under a
    :class:`JerkScaling`), 1 where the check passes, else the factor ``c > 1`` to slow it down by (module
    docstring)."""
    arm, gravity = trajectory.arm, trajectory.gravity
    t, piece = check_times(trajectory.scaling.knot_times_s)
    q, qd, qdd = trajectory.joints(t)
    need = [np.abs(qd) / np.array(limits.qd_max), np.sqrt(np.abs(qdd) / np.array(limits.qdd_max)),
            np.cbrt(np.abs(joint_jerk(trajectory, t)) / np.array(limits.qddd_max))]
    if limits.tau_max is not None:
        g = gravity_torque(q, arm, gravity)
        inertial = inverse_dynamics(q, qd, qdd, arm, gravity) - g
        room = np.array(limits.tau_max) - np.abs(g)
        if np.any(room <= 0):  # between the bounds' grid points, holding the arm still breaks a limit
            k, j = np.unravel_index(int(np.argmin(room)), room.shape)
            raise InfeasibleLimitsError(f"tau_max for joint {j + 1} is {limits.tau_max[j]:g} N m, but holding the "
                                        f"arm still at q = ({q[k, 0]:.4f}, {q[k, 1]:.4f}) rad on piece {piece[k]} "
                                        f"takes {abs(g[k, j]):.4g} N m against gravity: no timing can pass there")
        over = np.abs(inertial + g) > np.array(limits.tau_max) * (1.0 + CHECK_TOLERANCE)
        need.append(np.where(over, np.sqrt(np.abs(inertial) / room), 0.0))
    stacked = np.column_stack([np.max(x, axis=1) for x in need])
    worst = np.where(np.all(np.isfinite(stacked), axis=1), np.max(stacked, axis=1), np.inf)
    per_piece = np.zeros(len(trajectory.path.lengths))
    np.maximum.at(per_piece, piece, worst)
    if not np.all(np.isfinite(per_piece)):
        i = int(np.flatnonzero(~np.isfinite(per_piece))[0])
        raise InfeasibleLimitsError(f"the jerk-limited timing of piece {i} is not finite at its check")
    return np.where(per_piece > 1.0 + CHECK_TOLERANCE, np.maximum(per_piece, 1.0) * REPAIR_MARGIN, 1.0)
