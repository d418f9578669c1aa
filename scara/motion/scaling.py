"""Time scaling: when the motion is where, along a path of pieces (:mod:`scara.motion.path`).

A time scaling maps a time ``t`` [s] to the piece ``i`` the path is on, the
fraction ``u in [0, 1]`` of that piece, and the rates ``u'`` [1/s] and
``u''`` [1/s^2]. With the piece's length ``L_i`` the arc length is
``s = s_i + u L_i``, so ``s' = L_i u'`` and ``s'' = L_i u''``.
:class:`TimeScaling` is the protocol; :class:`QuinticScaling` is the paper
replication's choice.

The time-optimal scaling under joint speed, acceleration and torque limits
(TOPP-RA, :class:`scara.motion.optimal.OptimalScaling`) fits the same
protocol: on a polyline the motion must rest at every corner, so it is one
rest-to-rest problem per piece (``u' = 0`` at both ends), solved over the
piece's joint-space geometry ``q(u), dq/du, d2q/du2``
(:func:`scara.motion.path.joint_geometry`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Literal, Protocol, runtime_checkable

import numpy as np

#: Default limit on the hand's speed along the path [m/s].
HAND_SPEED_MAX_MPS = 0.25
#: Default limit on the hand's acceleration along the path [m/s^2].
HAND_ACCEL_MAX_MPS2 = 1.0
#: Default limit on each joint's speed for a joint-space path [rad/s], of the order of the peaks that
#: the hand limits above give the paper's maps (:func:`scara.motion.trajectory.time_path` says which).
JOINT_SPEED_MAX_RADPS = 1.0
#: Default limit on each joint's acceleration for a joint-space path [rad/s^2] (likewise).
JOINT_ACCEL_MAX_RADPS2 = 5.0

#: The timings :func:`scara.motion.trajectory.time_path` offers: this module's quintic, the
#: time-optimal one under joint limits (:mod:`scara.motion.optimal`), and the jerk-limited one
#: (:mod:`scara.motion.jerk`).
Timing = Literal["quintic", "optimal", "jerk"]
TIMINGS = ("quintic", "optimal", "jerk")

#: Peak of ds/dtau and of |d2s/dtau2| for the quintic s(tau) [-].
_S1_PEAK = 1.875
_S2_PEAK = 10.0 / math.sqrt(3.0)


@runtime_checkable
class TimeScaling(Protocol):
    """When a path of pieces is where.

    ``knot_times_s`` (m,) [s]: the times at which the motion is at each
    vertex of the path, increasing, from 0 to the duration (a single 0 for a
    path of zero length).
    """

    @property
    def knot_times_s(self) -> np.ndarray: ...

    @property
    def duration_s(self) -> float: ...

    def at(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Piece index ``i`` (int), fraction ``u``, ``u'`` [1/s] and ``u''`` [1/s^2] at times ``t`` [s] (clipped to the motion)."""
        ...


def quintic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum-jerk time scaling ``s``, ``ds/dtau``, ``d2s/dtau2`` on ``tau in [0, 1]``."""
    t2 = tau * tau
    s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2)
    s1 = 30.0 * t2 * (1.0 - tau) ** 2
    s2 = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, s1, s2


def quintic_durations(lengths, speed_max: float, accel_max: float, duration_s: float | None = None) -> np.ndarray:
    """Knot times [s] for rest-to-rest quintic pieces of the given lengths.

    A piece of length ``L`` takes ``T = max(1.875 L / speed_max, sqrt(5.7735 L / accel_max))``,
    the shortest time that keeps the peak of ``|s'|`` at most ``speed_max``
    and that of ``|s''|`` at most ``accel_max`` (units of the path per s and
    per s^2). With ``duration_s``, all piece times are scaled by one factor
    so that they add up to it (the last knot is set to it exactly).
    """
    return _knot_times(quintic_piece_times(lengths, speed_max, accel_max), duration_s)


def quintic_piece_times(lengths, speed_max: float, accel_max: float) -> np.ndarray:
    """Each piece's time ``T`` [s] of :func:`quintic_durations` (before any scaling to a duration), same shape."""
    lengths = np.asarray(lengths, dtype=float)
    return np.maximum(_S1_PEAK * lengths / speed_max, np.sqrt(_S2_PEAK * lengths / accel_max))


def quintic_durations_per_axis(deltas, speed_max, accel_max, duration_s: float | None = None) -> np.ndarray:
    """Knot times [s] for rest-to-rest quintic pieces that move each axis by ``deltas`` (n, k).

    Every axis ``j`` of a piece follows the same quintic, so it moves by
    ``|d_j|`` with peak speed ``1.875 |d_j| / T`` and peak acceleration
    ``5.7735 |d_j| / T^2``. A piece takes the shortest time that keeps every
    axis within its limits, ``T = max_j max(1.875 |d_j| / speed_max_j,
    sqrt(5.7735 |d_j| / accel_max_j))``: at least one axis reaches one of
    its limits on every piece. ``speed_max``, ``accel_max``: one positive
    number or one per axis, shape (k,). ``duration_s`` scales all piece times
    by one factor, as in :func:`quintic_durations`.
    """
    return _knot_times(quintic_piece_times_per_axis(deltas, speed_max, accel_max), duration_s)


def quintic_piece_times_per_axis(deltas, speed_max, accel_max) -> np.ndarray:
    """Each piece's time ``T`` [s] of :func:`quintic_durations_per_axis` (before any scaling), shape ``deltas.shape[:-1]``."""
    d = np.abs(np.asarray(deltas, dtype=float))
    speed_max, accel_max = np.asarray(speed_max, dtype=float), np.asarray(accel_max, dtype=float)
    return np.max(np.maximum(_S1_PEAK * d / speed_max, np.sqrt(_S2_PEAK * d / accel_max)), axis=-1)


def _knot_times(seg_t: np.ndarray, duration_s: float | None) -> np.ndarray:
    """Cumulative piece times from 0; with ``duration_s`` all are scaled by one factor and the last knot set to it."""
    if duration_s is not None:
        seg_t *= duration_s / seg_t.sum()
    times = np.concatenate([[0.0], np.cumsum(seg_t)])
    if duration_s is not None:
        times[-1] = duration_s
    return times


@dataclasses.dataclass(frozen=True)
class QuinticScaling:
    """Each piece a minimum-jerk (quintic) rest-to-rest motion between its knot times.

    ``u(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` with ``tau = (t - t_i) / T_i``:
    ``u'`` and ``u''`` are zero at both ends of every piece, so the motion is
    at rest at every vertex, and ``u''`` is continuous.
    """

    knot_times_s: np.ndarray

    def __post_init__(self) -> None:
        t = np.asarray(self.knot_times_s, dtype=float)
        if t.ndim != 1 or len(t) < 1 or t[0] != 0.0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ValueError(f"knot_times_s must be finite, start at 0 and increase strictly, got {t!r}")
        object.__setattr__(self, "knot_times_s", t)

    @classmethod
    def for_path(cls, path, speed_max: float, accel_max: float, duration_s: float | None = None) -> "QuinticScaling":
        """The quickest quintic timing of ``path`` under the limits (:func:`quintic_durations`)."""
        return cls(quintic_durations(path.lengths, speed_max, accel_max, duration_s))

    @property
    def duration_s(self) -> float:
        return float(self.knot_times_s[-1])

    def at(self, t):
        times = self.knot_times_s
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        if len(times) < 2:  # a path of zero length: at rest at its one point
            z = np.zeros(t.shape)
            return np.zeros(t.shape, dtype=int), z, z.copy(), z.copy()
        i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        t0, dt = times[i], np.diff(times)[i]
        s, s1, s2 = quintic((t - t0) / dt)
        return i, s, s1 / dt, s2 / dt**2
