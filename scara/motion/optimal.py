"""Time-optimal timing of a path under joint speed, acceleration and torque limits (TOPP-RA).

The quintic timing (:class:`~scara.motion.scaling.QuinticScaling`) limits
the hand and leaves the torques to follow. Here the limits are on the joints
and the motors: ``|q'_j| <= qd_max_j``, ``|q''_j| <= qdd_max_j`` and
``|tau_j| <= tau_max_j``, with ``tau`` from the model's inverse dynamics
(eqs. (3)-(5), either gravity choice). The shortest motion along the path
within them is found by TOPP-RA (Pham & Pham 2018), from the ``toppra``
package with its Seidel solver; nothing of the parameterization is written
here.

**What toppra is given.** The path is the checked one, exactly: on each
piece (edge) ``i`` the path coordinate is the arc length ``s in [0, L_i]``
within the piece (in m for a hand path, rad for a joint path), and the
joint geometry ``q(s)``, ``dq/ds``, ``d2q/ds2`` is evaluated exactly at
each grid point (the path's own
:func:`~scara.motion.path.joint_geometry`: inverse kinematics
and its rates for a hand path, the straight joint edge for a joint path). No spline is fitted through the waypoints (a cubic spline
overshoots the checked edges). With
``q' = q_s s'`` and ``q'' = q_s s'' + q_ss s'^2``, eq. (3) becomes
``tau = a(s) s'' + b(s) s'^2 + c(s)`` with ``a = M q_s``,
``b = M q_ss + C(q, q_s) q_s`` and ``c = G`` (toppra's
``JointTorqueConstraint``; :func:`torque_coefficients` computes the same
three terms from :func:`scara.inverse_dynamics` over all grid points of all
pieces at once, instead of three calls per point).

**Rest at every corner.** A polyline has a kink at each vertex, which no
finite acceleration can pass at speed, so each piece is its own
rest-to-rest problem (``s' = 0`` at both ends), exact on its straight edge.
The motion stops where the quintic timing stops; only the profile between
corners changes. Blended corners are not offered: a blend leaves the
checked edges, and would need its own exact (hand) or certified (joint)
check.

**Time scale.** Each piece is solved in a normalised form: path coordinate
``u = s / L_i in [0, 1]`` and time in units of ``T_i``
(:func:`piece_time_units`, the largest of the least durations each limit
alone allows), so that the limits become ``qd_max T``, ``qdd_max T^2`` and
``tau_max T^2`` (and gravity ``c T^2``), the squared path speeds toppra
works with are of order one whatever the limits, and the time is scaled
back after. Without gravity in the plane the equations are homogeneous in
time, and speed limits x c with acceleration and torque limits x c^2 give
the same normalised problem, hence exactly the duration / c (a test checks
c from 1e-3 to 1e4). Each piece's solution is then checked at its grid
points (:func:`_check_grid_limits`): a limit broken there by more than
:data:`GRID_LIMIT_TOLERANCE` means the solver failed, and the timing is
refused (:class:`InfeasibleLimitsError`) rather than returned.

**Discretization.** TOPP-RA enforces the limits at grid points and holds
``s''`` constant between them. Each piece gets equal intervals, at least
:data:`GRID_INTERVALS_PER_EDGE` and enough that none moves the joints by
more than :data:`GRID_STEP_RAD` or turns their direction by more than
:data:`GRID_TURN` (:func:`grid_sizes`), with toppra's
first-order interpolation discretization (the limits hold at both ends of
every interval for that interval's ``s''``). Between grid points a limit
can be exceeded a little, or left a little below; the tests check that on a
1 kHz resampling none is exceeded by more than 1 %, and that the time
during which no limit is within 2 % is under 3 % of the motion.

**The default limits** (:data:`DEFAULT_LIMITS`): joint speed 3 rad/s, joint
acceleration 20 rad/s^2, torques 60 N m (joint 1) and 20 N m (joint 2).
With vertical gravity, holding the paper's arm still takes up to 54.3 N m
at joint 1 (stretched out horizontally, ``g (m1 l1 + m2 (l1 + l2))``) and
12.6 N m at joint 2, so the torque limits leave little to accelerate with
where the arm reaches out sideways, and they bind; the speed and
acceleration limits are three to four times the peaks that the quintic
hand timing asks of the joints on the paper's maps (about 1.1 rad/s and
7 rad/s^2, :mod:`scara.motion.trajectory`), so the motion can be faster
than the quintic one where the torques allow.

**Further axes.** A joint path with more axes than the planar arm's two
(:class:`~scara.motion.path.JointPath`: the four-axis robot's
``(q1, q2, d3)``, units rad, rad, m) is timed under speed and acceleration
limits only, one per axis in its unit (m/s and m/s^2 for ``d3``): the
torques are the planar two-link model's (eqs. (3)-(5)), which has no
prismatic axis, so ``tau_max`` is refused there. The grid's step
:data:`GRID_STEP_RAD` then measures the Euclidean move in ``(q1, q2, d3)``
as plain numbers (a 5 mm move of ``d3`` counts as 0.005).

**When no timing exists.** If holding the arm still somewhere on the path
takes more torque than the limit (gravity alone, ``c(s)``), no timing can
pass that point: :class:`InfeasibleLimitsError` names the joint, the limit,
the torque needed, and where (the piece, ``s``, the hand and the joints).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..model.arm import Arm, Elbow, forward_kinematics
from ..model.dynamics import Gravity, inverse_dynamics
from .limits import Limits
from .path import joint_geometry

#: Default joint limits of the time-optimal timing (the module docstring gives the reasons):
#: 3 rad/s, 20 rad/s^2, 60 N m at joint 1 and 20 N m at joint 2.
DEFAULT_LIMITS = Limits(qd_max=3.0, qdd_max=20.0, tau_max=(60.0, 20.0))

#: The grid TOPP-RA runs on: each piece (edge) gets equal intervals, at least GRID_INTERVALS_PER_EDGE,
#: and enough that within one interval the joints move by at most GRID_STEP_RAD (Euclidean in (q1, q2))
#: and the joint direction dq/du changes by at most GRID_TURN of its length (both measured on a probe grid
#: of GRID_PROBE_INTERVALS per piece). With constant s'' between grid points, q'' and tau drift off their
#: limits inside an interval, so a finer grid leaves fewer instants with no limit active, at the cost of
#: time (toppra's Python loops cost about 50 us per interval). Measured on 16 paper plans (n = 1000, seeds
#: 0-7, both maps, vertical gravity; median / largest share of time with no limit within 2 %, median
#: intervals per plan, median time on a busy machine):
#:
#: * 30 per piece and 0.0025 rad, no turn rule: 1.2 % / 1.5 %, 1465 intervals, 142 ms;
#: * 30 per piece and 0.005 rad, no turn rule: 2.1 % / 4.3 %, 1023 intervals, 120 ms;
#: * these values: 1.9 % / 2.1 %, 903 intervals, 78 ms.
#:
#: The durations differ by less than 0.01 % between the three, and no limit is exceeded by more than 3e-5
#: (relative) on a 1 kHz resampling with any of them. On ``plan(squares, 300, seed=2)`` (edges of up to
#: 1.05 rad, limits 3 rad/s, 20 rad/s^2 and (58, 18) N m) the shares are 1.3 %, 5.6 % and 2.3 %.
GRID_INTERVALS_PER_EDGE = 20
GRID_STEP_RAD = 0.005
GRID_TURN = 0.005
GRID_PROBE_INTERVALS = 30


class InfeasibleLimitsError(ValueError):
    """The limits admit no motion along the path (``ValueError``: the command line gives exit 2)."""


@dataclasses.dataclass(frozen=True)
class OptimalScaling:
    """A time-optimal rest-to-rest timing of each piece of a path (the module docstring).

    Satisfies :class:`~scara.motion.scaling.TimeScaling`. On piece ``i``, TOPP-RA's
    grid of fractions ``u_k`` carries path speeds ``u'_k`` [1/s] (0 at both
    ends), and ``u''`` [1/s^2] is constant on each grid interval, so
    ``u(t) = u_k + u'_k tau + u'' tau^2 / 2`` for ``tau = t - t_k``. Arrays
    hold every interval of every piece in order:

    * ``interval_piece`` (K,): the piece each interval is on;
    * ``interval_t0_s``, ``interval_u0``, ``interval_ud0`` and
      ``interval_udd`` (K,): its start time [s], fraction, ``u'`` [1/s] and
      its constant ``u''`` [1/s^2];
    * ``knot_times_s`` (m,): when the motion is at (and rests at) each vertex.

    ``solve_time_s`` is the wall time of the whole timing (the joint
    geometry, the torque coefficients and toppra); ``speed_limit`` (per
    piece, the largest feasible ``s'`` [path unit/s] at each grid point, the
    speed limit curve; ``None`` unless asked for) serves the phase plane.
    """

    knot_times_s: np.ndarray
    interval_piece: np.ndarray
    interval_t0_s: np.ndarray
    interval_u0: np.ndarray
    interval_ud0: np.ndarray
    interval_udd: np.ndarray
    lengths: np.ndarray
    limits: Limits
    solve_time_s: float = 0.0
    speed_limit: tuple | None = None

    @property
    def duration_s(self) -> float:
        return float(self.knot_times_s[-1])

    def at(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        if len(self.knot_times_s) < 2:  # a path of zero length: at rest at its one point
            z = np.zeros(t.shape)
            return np.zeros(t.shape, dtype=int), z, z.copy(), z.copy()
        k = np.clip(np.searchsorted(self.interval_t0_s, t, side="right") - 1, 0, len(self.interval_t0_s) - 1)
        tau = t - self.interval_t0_s[k]
        udd = self.interval_udd[k]
        ud = np.maximum(self.interval_ud0[k] + udd * tau, 0.0)
        u = np.clip(self.interval_u0[k] + self.interval_ud0[k] * tau + 0.5 * udd * tau * tau, 0.0, 1.0)
        return self.interval_piece[k], u, ud, udd

    def phase_plane(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray | None]]:
        """Per piece: the grid's arc lengths ``s`` [path unit], the path speed ``s'`` on them [unit/s], and the
        speed limit curve (``None`` unless the scaling was made with ``speed_limit=True``)."""
        out = []
        for i, length in enumerate(self.lengths):
            on = self.interval_piece == i
            u = np.append(self.interval_u0[on], 1.0)
            ud = np.append(self.interval_ud0[on], 0.0)
            out.append((u * length, ud * length, None if self.speed_limit is None else self.speed_limit[i]))
        return out


def optimal_scaling(path, arm: Arm, elbow: Elbow, gravity: Gravity, limits: Limits, *,
                    grid_intervals: int = GRID_INTERVALS_PER_EDGE, speed_limit: bool = False) -> OptimalScaling:
    """The time-optimal rest-to-rest timing of each piece of ``path`` under ``limits`` (module docstring).

    ``path`` is a :class:`~scara.motion.path.PathGeometry` (a hand or a joint
    path); ``limits`` a :class:`Limits` with an acceleration or a torque limit
    (without either, nothing bounds how fast a piece starts). With
    ``speed_limit=True`` the speed limit curve is computed too (for the phase
    plane; it costs about as much again). Raises
    :class:`InfeasibleLimitsError` where no timing exists, where the limits
    put a piece's time unit beyond double precision, or where the solver's
    timing breaks a limit at its own grid points (never a wrong timing), and ``ValueError``
    if the joint geometry is not finite on the grid. A hand path may start or
    end on a reach circle (the singular arm, where ``dq/ds`` is infinite and
    :mod:`scara.motion.rates` takes the least-squares rate): from rest at
    constant ``s''`` the joints then move like ``t``, at finite speed and
    acceleration, and the limits hold (a test checks it at 20 kHz).
    """
    import toppra  # here: toppra imports matplotlib.pyplot, which ``import scara`` should not pay for
    import toppra.algorithm
    import toppra.constraint as tc

    if limits.qdd_max is None and limits.tau_max is None:
        raise ValueError("limits must include qdd_max or tau_max: with neither, nothing bounds how fast the motion "
                         "can start")
    check_axes(path, limits)
    t_start = time.perf_counter()
    n_pieces = len(path.lengths)
    if n_pieces == 0:
        z = np.zeros(0)
        return OptimalScaling(np.zeros(1), z.astype(int), z, z, z, z, np.asarray(path.lengths), limits)
    sizes = grid_sizes(path, arm, elbow, grid_intervals)
    pieces = np.repeat(np.arange(n_pieces), sizes + 1)
    u = np.concatenate([np.linspace(0.0, 1.0, k + 1) for k in sizes])
    q, q_u, q_uu = joint_geometry(path, arm, elbow, pieces, u)
    length = path.lengths[pieces][:, None]
    q_s, q_ss = q_u / length, q_uu / length**2
    if not (np.all(np.isfinite(q_s)) and np.all(np.isfinite(q_ss))):
        j = int(np.flatnonzero(~np.all(np.isfinite(q_s) & np.isfinite(q_ss), axis=1))[0])
        raise ValueError(f"the joint geometry dq/ds, d2q/ds2 is not finite on piece {pieces[j]} at u = {u[j]:.3g}: "
                         f"no time-optimal timing is defined there")
    tau_rows = limits.tau_max is not None
    coefficients = torque_coefficients(q, q_s, q_ss, arm, gravity) if tau_rows else None
    if tau_rows:
        check_static_torque(coefficients[2], q, pieces, u, arm, limits, path)
    time_units = piece_time_units(q_s * length, coefficients[0] * length if tau_rows else None, limits, pieces,
                                  n_pieces)

    interp = tc.DiscretizationType.Interpolation
    offsets = np.concatenate([[0], np.cumsum(sizes + 1)])
    knot_times = [0.0]
    t0s, u0s, ud0s, udds, limits_curve = [], [], [], [], []
    for i in range(n_pieces):
        rows = slice(offsets[i], offsets[i + 1])
        L, T = float(path.lengths[i]), float(time_units[i])
        grid_u = u[rows]
        # The piece in its normalised form (module docstring): path coordinate u in [0, 1], time in units of T.
        q_u_i, q_uu_i = q_s[rows] * L, q_ss[rows] * L**2
        constraints = []
        if limits.qd_max is not None:
            v = np.array(limits.qd_max) * T
            constraints.append(tc.JointVelocityConstraint(np.column_stack([-v, v])))
        if limits.qdd_max is not None:
            acc = np.array(limits.qdd_max) * T**2
            constraints.append(tc.JointAccelerationConstraint(np.column_stack([-acc, acc]),
                                                              discretization_scheme=interp))
        if tau_rows:
            a, b, c = (x[rows] for x in coefficients)
            tau = np.array(limits.tau_max) * T**2
            constraints.append(_torque_constraint(tc)((a * L, b * L**2, c * T**2), np.column_stack([-tau, tau])))
        piece = _piece_class(toppra)(1.0, grid_u, q[rows], q_u_i, q_uu_i)
        problem = toppra.algorithm.TOPPRA(constraints, piece, gridpoints=grid_u, solver_wrapper="seidel")
        _, ud_n, _ = problem.compute_parameterization(0.0, 0.0)
        if ud_n is None or not np.all(np.isfinite(ud_n)):
            raise InfeasibleLimitsError(
                f"TOPP-RA found no timing of piece {i} of {n_pieces} (return code "
                f"{problem.problem_data.return_code}) under {limits_text(limits)}")
        ud_n = np.array(ud_n, dtype=float)  # toppra's sqrt of the squared speeds: >= 0, or NaN (refused above)
        ud_n[0] = ud_n[-1] = 0.0  # rest at both corners, as asked
        du = np.diff(grid_u)
        moving = ud_n[1:] + ud_n[:-1]
        if np.any(moving <= 0.0):
            k = int(np.flatnonzero(moving <= 0.0)[0])
            raise InfeasibleLimitsError(f"the limits allow no motion on piece {i} of {n_pieces} near s = "
                                        f"{grid_u[k] * L:.6g} of {L:.6g} (the path speed is zero there) under "
                                        f"{limits_text(limits)}")
        dt = T * (2.0 * du / moving)
        udd_n = (ud_n[1:] ** 2 - ud_n[:-1] ** 2) / (2.0 * du)
        ud, udd = ud_n / T, udd_n / T**2
        _check_grid_limits(ud_n, udd_n, q_u_i, q_uu_i, [a * L, b * L**2, c * T**2] if tau_rows else None,
                           limits, T, i, n_pieces, grid_u * L, L)
        start = knot_times[-1]
        t0s.append(start + np.concatenate([[0.0], np.cumsum(dt)[:-1]]))
        u0s.append(grid_u[:-1])
        ud0s.append(ud[:-1])
        udds.append(udd)
        knot_times.append(start + float(np.sum(dt)))
        if speed_limit:
            feasible = problem.compute_feasible_sets()
            limits_curve.append(np.sqrt(np.maximum(feasible[:, 1], 0.0)) * L / T)
    solve_s = time.perf_counter() - t_start
    return OptimalScaling(
        knot_times_s=np.array(knot_times), interval_piece=np.repeat(np.arange(n_pieces), sizes),
        interval_t0_s=np.concatenate(t0s), interval_u0=np.concatenate(u0s), interval_ud0=np.concatenate(ud0s),
        interval_udd=np.concatenate(udds), lengths=np.asarray(path.lengths, dtype=float), limits=limits,
        solve_time_s=solve_s, speed_limit=tuple(limits_curve) if speed_limit else None)


#: The largest excess over a limit, relative, that :func:`optimal_scaling` accepts at the grid points of its
#: own solution, where TOPP-RA enforces the limits (between grid points the tests allow 1 %). Beyond it the
#: solver has failed numerically, and the timing is refused rather than returned.
GRID_LIMIT_TOLERANCE = 1e-6


#: The shortest time unit a piece may be solved in [s] (its inverse the longest): squared, it and its inverse stay
#: far from double precision's overflow and underflow (1e-308).
MIN_TIME_UNIT_S = 1e-100


def piece_time_units(q_u, a_u, limits: Limits, pieces, n_pieces: int) -> np.ndarray:
    """The time unit ``T_i`` [s] each piece is solved in (module docstring, "Time scale"), (n_pieces,).

    ``q_u`` (N, d) is ``dq/du`` and ``a_u`` (N, 2) the inertial torque per unit of ``u''`` (``M dq/du``; ``None``
    without a torque limit) at every grid point of every piece (``pieces`` (N,) names each one's piece). ``T_i`` is the largest of the
    least durations that each limit alone would allow: ``max |dq_j/du| / qd_max_j`` and the bang-bang
    rest-to-rest ``2 sqrt(max |dq_j/du| / qdd_max_j)`` and ``2 sqrt(max |a_j| / tau_max_j)``. Each is of degree
    -1 in a time scale ``c`` (speeds x c, accelerations and torques x c^2), so the normalised problem is the
    same for every ``c`` up to rounding, and its squared path speeds are of order one.
    """
    starts = np.flatnonzero(np.r_[True, np.diff(pieces) != 0])
    peak_q_u = np.maximum.reduceat(np.abs(q_u), starts, axis=0)
    units = []
    if limits.qd_max is not None:
        units.append(np.max(peak_q_u / np.array(limits.qd_max), axis=1))
    if limits.qdd_max is not None:
        units.append(2.0 * np.sqrt(np.max(peak_q_u / np.array(limits.qdd_max), axis=1)))
    if limits.tau_max is not None:
        peak_a = np.maximum.reduceat(np.abs(a_u), starts, axis=0)
        units.append(2.0 * np.sqrt(np.max(peak_a / np.array(limits.tau_max), axis=1)))
    T = np.max(units, axis=0)
    bad = ~((T >= MIN_TIME_UNIT_S) & (T <= 1.0 / MIN_TIME_UNIT_S))
    if len(T) != n_pieces or np.any(bad):
        i = int(np.flatnonzero(bad)[0]) if np.any(bad) else 0
        raise InfeasibleLimitsError(f"no time scale can be set for piece {i} of {n_pieces} under "
                                    f"{limits_text(limits)} (its least duration is {T[i]:.3g} s): the limits are "
                                    f"beyond what double precision can time (a least duration from "
                                    f"{MIN_TIME_UNIT_S:g} s to {1 / MIN_TIME_UNIT_S:g} s)")
    return T


def _check_grid_limits(ud_n, udd_n, q_u, q_uu, torque, limits: Limits, T: float, piece: int, n_pieces: int,
                       grid_s, length: float) -> None:
    """``InfeasibleLimitsError`` unless the normalised solution of one piece keeps every limit within
    :data:`GRID_LIMIT_TOLERANCE` at both ends of every grid interval (with that interval's constant ``u''``).

    ``ud_n`` (K+1,) and ``udd_n`` (K,) are the path speed and acceleration in the time unit ``T`` [s], ``q_u``
    and ``q_uu`` (K+1, 2) the joint geometry in ``u``, ``torque`` the normalised ``(a, b, c)`` or ``None``."""
    checks = []
    for end in (slice(None, -1), slice(1, None)):
        ud, qu = ud_n[end, None], q_u[end]
        if limits.qd_max is not None:
            checks.append(("qd_max", "rad/s", np.abs(qu * ud), np.array(limits.qd_max) * T, 1.0 / T))
        if limits.qdd_max is not None:
            checks.append(("qdd_max", "rad/s^2", np.abs(qu * udd_n[:, None] + q_uu[end] * ud**2),
                           np.array(limits.qdd_max) * T**2, 1.0 / T**2))
        if torque is not None:
            a, b, c = (x[end] for x in torque)
            checks.append(("tau_max", "N m", np.abs(a * udd_n[:, None] + b * ud**2 + c),
                           np.array(limits.tau_max) * T**2, 1.0 / T**2))
    for name, unit, value, limit, to_si in checks:
        ratio = value / limit
        if not np.all(ratio <= 1.0 + GRID_LIMIT_TOLERANCE):
            k, j = np.unravel_index(int(np.nanargmax(np.where(np.isfinite(ratio), ratio, np.inf))), ratio.shape)
            raise InfeasibleLimitsError(
                f"the time-optimal timing of piece {piece} of {n_pieces} breaks {name} for joint {j + 1} near "
                f"s = {grid_s[k]:.6g} of {length:.6g} ({value[k, j] * to_si:.6g} {unit} against "
                f"{limit[j] * to_si:.6g}): TOPP-RA did not converge under {limits_text(limits)}, "
                f"so no timing is returned")


def grid_sizes(path, arm: Arm, elbow: Elbow, min_intervals: int = GRID_INTERVALS_PER_EDGE) -> np.ndarray:
    """Grid intervals per piece: at least ``min_intervals``, and enough that within one interval the joints move
    by at most :data:`GRID_STEP_RAD` and ``dq/du`` turns or stretches by at most :data:`GRID_TURN` of its length
    (the sums of ``|dq|`` and of ``|d(dq/du)| / |dq/du|`` over a probe grid of :data:`GRID_PROBE_INTERVALS`)."""
    if not (isinstance(min_intervals, (int, np.integer)) and min_intervals >= 1):
        raise ValueError(f"grid_intervals must be a positive integer, got {min_intervals!r}")
    m, k = len(path.lengths), GRID_PROBE_INTERVALS + 1
    q, q_u, _ = joint_geometry(path, arm, elbow, np.repeat(np.arange(m), k), np.tile(np.linspace(0.0, 1.0, k), m))
    q, q_u = q.reshape(m, k, -1), q_u.reshape(m, k, -1)
    joint_length = np.sum(np.linalg.norm(np.diff(q, axis=1), axis=2), axis=1)
    rate = np.linalg.norm(q_u, axis=2)
    turn = np.sum(np.linalg.norm(np.diff(q_u, axis=1), axis=2) / np.maximum(rate[:, :-1], 1e-300), axis=1)
    return np.maximum.reduce([np.full(m, min_intervals), np.ceil(joint_length / GRID_STEP_RAD),
                              np.ceil(turn / GRID_TURN)]).astype(int)


def torque_coefficients(q, q_s, q_ss, arm: Arm, gravity: Gravity) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``a``, ``b``, ``c`` of ``tau = a s'' + b s'^2 + c`` along a path (eq. (3) with ``q' = q_s s'``,
    ``q'' = q_s s'' + q_ss s'^2``), each (N, 2) [N m per unit of s'', s'^2, 1], as toppra's
    ``JointTorqueConstraint`` defines them from the inverse dynamics ``ID``: ``c = ID(q, 0, 0)`` (gravity),
    ``a = ID(q, 0, q_s) - c`` (``M q_s``) and ``b = ID(q, q_s, q_ss) - c`` (``M q_ss + C(q, q_s) q_s``)."""
    zero = np.zeros_like(q)
    c = inverse_dynamics(q, zero, zero, arm, gravity)
    a = inverse_dynamics(q, zero, q_s, arm, gravity) - c
    b = inverse_dynamics(q, q_s, q_ss, arm, gravity) - c
    return a, b, c


def check_static_torque(static, q, pieces, u, arm, limits, path) -> None:
    """``InfeasibleLimitsError`` where holding the arm still (``static`` torque, (N, 2) [N m]) takes more torque than
    the limit: no timing passes there."""
    if limits.tau_max is None:
        return
    over = np.abs(static) / np.array(limits.tau_max)
    if np.max(over) <= 1.0:
        return
    row, joint = np.unravel_index(int(np.argmax(over)), over.shape)
    i = int(pieces[row])
    hand = forward_kinematics(q[row], arm)
    unit = path.unit
    raise InfeasibleLimitsError(
        f"tau_max for joint {joint + 1} is {limits.tau_max[joint]:g} N m, but holding the arm still on piece {i} "
        f"of {len(path.lengths)} at s = {u[row] * path.lengths[i]:.6g} {unit} of {path.lengths[i]:.6g} (hand at "
        f"({hand[0]:.4f}, {hand[1]:.4f}) m, q = ({q[row, 0]:.4f}, {q[row, 1]:.4f}) rad) takes "
        f"{abs(static[row, joint]):.4g} N m against gravity: no timing can pass there")


def check_axes(path, limits: Limits) -> None:
    """``ValueError`` unless every limit has one value per axis of ``path``, and a torque limit is asked of the
    planar arm's two axes only (module docstring, "Further axes")."""
    dim = path.vertices.shape[1]
    if limits.tau_max is not None and dim != 2:
        raise ValueError(f"limits.tau_max applies to the planar arm's paths (q1, q2) only: the torques are the "
                         f"two-link dynamics', and this path has {dim} axes ({path.unit}); give qd_max and qdd_max "
                         f"only")
    for name in ("qd_max", "qdd_max", "qddd_max"):
        value = getattr(limits, name)
        if value is not None and len(value) != dim:
            raise ValueError(f"limits.{name} has {len(value)} values for a path of {dim} axes ({path.unit}): give "
                             f"one per axis")


def limits_text(limits: Limits) -> str:
    return ", ".join(f"{f.name} = {getattr(limits, f.name)}" for f in dataclasses.fields(limits)
                     if getattr(limits, f.name) is not None)


_CLASSES: dict = {}


def _piece_class(toppra):
    """toppra's ``AbstractGeometricPath`` for one piece, known only at the grid (defined once toppra is imported)."""
    if "piece" not in _CLASSES:
        class _Piece(toppra.interpolator.AbstractGeometricPath):
            """One piece of the path on ``s in [0, L]``, exact at the grid points it is built with.

            TOPP-RA evaluates the path at its grid only; anywhere else this raises,
            so that nothing is interpolated by accident.
            """

            def __init__(self, length, grid_s, q, q_s, q_ss):
                self._length, self._grid = length, grid_s
                self._values = (q, q_s, q_ss)

            @property
            def dof(self):
                return self._values[0].shape[1]

            @property
            def path_interval(self):
                return np.array([0.0, self._length])

            def __call__(self, path_positions, order=0):
                s = np.asarray(path_positions, dtype=float)
                if s.shape != self._grid.shape or np.any(s != self._grid):
                    raise ValueError("this path is known only at its grid points")
                return self._values[order]

        _CLASSES["piece"] = _Piece
    return _CLASSES["piece"]


def _torque_constraint(tc):
    """toppra's ``JointTorqueConstraint`` on coefficients computed beforehand (:func:`torque_coefficients`, for
    every piece at once), instead of three calls of the inverse dynamics per grid point."""
    if "torque" not in _CLASSES:
        from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

        class _Torque(tc.JointTorqueConstraint):
            """The torque limits ``tau_lim`` (2, 2) [N m] on one piece, whose ``(a, b, c)`` at its grid are given;
            no friction, toppra's interpolation discretization."""

            def __init__(self, coefficients, tau_lim):
                super().__init__(None, tau_lim, np.zeros(2), discretization_scheme=tc.DiscretizationType.Interpolation)
                self.coefficients = coefficients

            def compute_constraint_params(self, path, gridpoints):
                a, b, c = self.coefficients
                if len(gridpoints) != len(a):
                    raise ValueError("the torque coefficients were computed on another grid")
                dof = path.dof
                F = np.vstack([np.eye(dof), -np.eye(dof)])
                g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
                return canlinear_colloc_to_interpolate(a, b, c, F, g, None, None, gridpoints, identical=True)

        _CLASSES["torque"] = _Torque
    return _CLASSES["torque"]
