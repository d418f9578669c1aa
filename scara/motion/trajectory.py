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
  :func:`shortcut`, removes corners that are not needed.)
* **Each edge is a minimum-jerk (quintic) rest-to-rest motion:**
  ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``, so the hand's speed and
  acceleration are zero at both ends of every edge, and the joint speeds and
  accelerations are continuous everywhere.
* **Durations:** an edge of length ``L`` takes
  ``T = max(1.875 L / v_max, sqrt(5.7735 L / a_max))``, the shortest time that
  keeps the hand's peak speed at most ``v_max`` and its peak acceleration at
  most ``a_max`` (defaults :data:`HAND_SPEED_MAX_MPS` = 0.25 m/s and
  :data:`HAND_ACCEL_MAX_MPS2` = 1.0 m/s^2). If a total ``duration_s`` is
  given, all edge times are scaled by one factor to make it so.

Joint rates come from the Jacobian: ``q' = J^-1 x'`` and
``q'' = J^-1 (x'' - J' q')``. Torques come from :func:`scara.inverse_dynamics`
under either gravity choice.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from ..model.arm import (Arm, Elbow, UnreachableError, distance_from_base, forward_kinematics, inverse_kinematics,
                         is_reachable, jacobian, jacobian_dot_qd)
from ..geometry.segments import segments_free
from ..model.dynamics import Gravity, inverse_dynamics

#: Default limit on the hand's speed along the path [m/s].
HAND_SPEED_MAX_MPS = 0.25
#: Default limit on the hand's acceleration along the path [m/s^2].
HAND_ACCEL_MAX_MPS2 = 1.0
#: Default sampling rate of the trajectory table [Hz].
SAMPLE_RATE_HZ = 1000.0

#: Peak of ds/dtau and of |d2s/dtau2| for the quintic s(tau) [-].
_S1_PEAK = 1.875
_S2_PEAK = 10.0 / math.sqrt(3.0)

COLUMNS = ["t", "x", "y", "q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "tau1", "tau2"]


def quintic(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum-jerk time scaling ``s``, ``ds/dtau``, ``d2s/dtau2`` on ``tau in [0, 1]``."""
    t2 = tau * tau
    s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2)
    s1 = 30.0 * t2 * (1.0 - tau) ** 2
    s2 = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, s1, s2


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A timed hand path and the joint motion that realises it.

    ``waypoints`` (m, 2) [m] and ``times_s`` (m,) [s]: the hand is at rest at
    ``waypoints[i]`` at time ``times_s[i]`` and moves straight to the next.
    """

    waypoints: np.ndarray
    times_s: np.ndarray
    arm: Arm
    elbow: Elbow
    gravity: Gravity

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def hand(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Hand position [m], velocity [m/s] and acceleration [m/s^2] at times ``t`` [s]."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        i = np.clip(np.searchsorted(self.times_s, t, side="right") - 1, 0, len(self.times_s) - 2)
        t0, dt = self.times_s[i], np.diff(self.times_s)[i]
        s, s1, s2 = quintic((t - t0) / dt)
        p0 = self.waypoints[i]
        delta = self.waypoints[i + 1] - p0
        x = p0 + s[..., None] * delta
        xd = (s1 / dt)[..., None] * delta
        xdd = (s2 / dt**2)[..., None] * delta
        return x, xd, xdd

    def joints(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles [rad], rates [rad/s] and accelerations [rad/s^2] at times ``t`` [s].

        ``q1`` is unwrapped along ``t`` (when ``t`` is increasing), so it has
        no jumps of 2 pi.
        """
        x, xd, xdd = self.hand(t)
        q = inverse_kinematics(x, self.arm, self.elbow)
        if q.ndim == 2:
            q[:, 0] = np.unwrap(q[:, 0])
        jac = jacobian(q, self.arm)
        qd = np.linalg.solve(jac, xd[..., None])[..., 0]
        qdd = np.linalg.solve(jac, (xdd - jacobian_dot_qd(q, qd, self.arm))[..., None])[..., 0]
        return q, qd, qdd

    def torques(self, t) -> np.ndarray:
        """Joint torques [N m] at times ``t`` [s] (eqs. (3)-(5))."""
        q, qd, qdd = self.joints(t)
        return inverse_dynamics(q, qd, qdd, self.arm, self.gravity)

    def table(self, rate_hz: float = SAMPLE_RATE_HZ) -> pd.DataFrame:
        """Samples at a fixed rate, end included: the columns of :data:`COLUMNS`."""
        if not (rate_hz > 0 and math.isfinite(rate_hz)):
            raise ValueError(f"rate_hz must be a positive number, got {rate_hz!r}")
        n = int(math.floor(self.duration_s * rate_hz + 1e-9)) + 1
        t = np.arange(n) / rate_hz
        if t[-1] < self.duration_s:
            t = np.append(t, self.duration_s)
        x, _, _ = self.hand(t)
        q, qd, qdd = self.joints(t)
        tau = inverse_dynamics(q, qd, qdd, self.arm, self.gravity)
        cols = np.column_stack([t, x, q, qd, qdd, tau])
        return pd.DataFrame(cols, columns=COLUMNS)


def time_path(path, arm: Arm, *, elbow: Elbow = "down", gravity: Gravity = "vertical",
              duration_s: float | None = None, v_max_mps: float = HAND_SPEED_MAX_MPS,
              a_max_mps2: float = HAND_ACCEL_MAX_MPS2) -> Trajectory:
    """Time a polyline path (the module docstring says how) and return the :class:`Trajectory`.

    Raises ``ValueError`` for fewer than two points, non-finite points, a
    non-positive duration or limit, and :class:`scara.UnreachableError` if
    any point of the path (not only a waypoint) is out of the arm's reach.
    """
    pts = _check_path(path)
    for name, value in (("v_max_mps", v_max_mps), ("a_max_mps2", a_max_mps2)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, got {value!r}")
    if duration_s is not None and not (isinstance(duration_s, (int, float)) and math.isfinite(duration_s)
                                       and duration_s > 0):
        raise ValueError(f"duration_s must be a positive number of seconds, got {duration_s!r}")
    _check_reach(pts, arm)
    lengths = np.hypot(*np.diff(pts, axis=0).T)
    keep = np.concatenate([[True], lengths > 0])  # drop repeated points: nothing to time
    pts, lengths = pts[keep], lengths[lengths > 0]
    if len(pts) < 2:
        raise ValueError("the path has no length: all its points coincide")
    seg_t = np.maximum(_S1_PEAK * lengths / v_max_mps, np.sqrt(_S2_PEAK * lengths / a_max_mps2))
    if duration_s is not None:
        seg_t *= duration_s / seg_t.sum()
    times = np.concatenate([[0.0], np.cumsum(seg_t)])
    if duration_s is not None:
        times[-1] = duration_s
    return Trajectory(pts, times, arm, elbow, gravity)


def shortcut(path, scenario) -> np.ndarray:
    """Greedy shortcutting: from each kept point, jump to the farthest later point
    that a straight edge reaches exactly free (:func:`scara.collision.segments_free`,
    obstacles and reach). Deterministic; never longer than the input; start and
    goal kept."""
    pts = _check_path(path)
    out = [0]
    i = 0
    while i < len(pts) - 1:
        later = np.arange(i + 1, len(pts))
        ok = segments_free(np.repeat(pts[i : i + 1], len(later), axis=0), pts[later], scenario.obstacles, scenario.arm)
        ok[0] = True  # the original edge was checked by the planner
        i = int(later[np.flatnonzero(ok)[-1]])
        out.append(i)
    return pts[out]


@dataclasses.dataclass(frozen=True)
class MotionReport:
    """Checks the trajectory can report about itself (all from dense samples)."""

    max_path_deviation_m: float  # largest distance of FK(q(t)) from the planned polyline
    min_obstacle_clearance_m: float  # smallest distance to any obstacle (inf with none)
    min_reach_margin_m: float  # smallest distance to either reach circle
    peak_qd_radps: tuple[float, float]
    peak_qdd_radps2: tuple[float, float]
    peak_tau_nm: tuple[float, float]
    duration_s: float
    path_length_m: float

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    def rounded(self, digits: int = 4) -> pd.Series:
        """The figures as a Series for display: pairs to ``digits`` decimals, scalars to ``digits`` significant."""
        return pd.Series({k: tuple(round(x, digits) for x in v) if isinstance(v, tuple) else float(f"{v:.{digits}g}")
                          for k, v in self.as_dict().items()})


def report(traj: Trajectory, table: pd.DataFrame, scenario=None) -> MotionReport:
    """Summary figures of a sampled trajectory: tracking, clearance, peaks."""
    q = table[["q1", "q2"]].to_numpy()
    hand = forward_kinematics(q, traj.arm)
    r = distance_from_base(hand, traj.arm)
    clearance = float(np.min(scenario.clearance(hand))) if scenario is not None and scenario.obstacles else math.inf
    peak = lambda cols: tuple(float(v) for v in table[cols].abs().max().to_numpy())  # noqa: E731
    return MotionReport(
        max_path_deviation_m=float(np.max(distance_to_polyline(hand, traj.waypoints))),
        min_obstacle_clearance_m=clearance,
        min_reach_margin_m=float(np.min(np.minimum(r - traj.arm.r_min_m, traj.arm.r_max_m - r))),
        peak_qd_radps=peak(["q1d", "q2d"]),
        peak_qdd_radps2=peak(["q1dd", "q2dd"]),
        peak_tau_nm=peak(["tau1", "tau2"]),
        duration_s=traj.duration_s,
        path_length_m=float(np.sum(np.hypot(*np.diff(traj.waypoints, axis=0).T))),
    )


@dataclasses.dataclass(frozen=True)
class LimitViolation:
    quantity: str  # "qd", "qdd" or "tau"
    joint: int  # 1 or 2
    limit: float
    peak: float
    first_t_s: float
    last_t_s: float
    fraction_of_samples: float


def check_limits(table: pd.DataFrame, qd_max=None, qdd_max=None, tau_max=None) -> list[LimitViolation]:
    """Which joint limits the sampled trajectory exceeds, and where.

    Each limit is ``None`` (unchecked), one number for both joints, or a pair
    (joint 1, joint 2), in rad/s, rad/s^2 and N m. Returns one
    :class:`LimitViolation` per exceeded limit; an empty list means all hold.
    """
    out = []
    t = table["t"].to_numpy()
    for quantity, limit, cols in (("qd", qd_max, ("q1d", "q2d")), ("qdd", qdd_max, ("q1dd", "q2dd")),
                                  ("tau", tau_max, ("tau1", "tau2"))):
        if limit is None:
            continue
        limits = np.broadcast_to(np.asarray(limit, dtype=float), (2,))
        if not np.all(limits > 0):
            raise ValueError(f"{quantity} limits must be positive, got {limit!r}")
        for j, (col, lim) in enumerate(zip(cols, limits), start=1):
            over = np.abs(table[col].to_numpy()) > lim
            if np.any(over):
                idx = np.flatnonzero(over)
                out.append(LimitViolation(quantity, j, float(lim), float(np.max(np.abs(table[col]))),
                                          float(t[idx[0]]), float(t[idx[-1]]), float(over.mean())))
    return out


def distance_to_polyline(points, polyline) -> np.ndarray:
    """Distance [m] of each point (N, 2) from a polyline (m, 2)."""
    p = np.asarray(points, dtype=float)
    a, b = polyline[:-1], polyline[1:]
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    rel = p[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("nij,ij->ni", rel, d) / dd, 0.0, 1.0)
    return np.min(np.linalg.norm(rel - t[..., None] * d, axis=-1), axis=1)


def _check_path(path) -> np.ndarray:
    pts = np.asarray(path, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise ValueError(f"a path must have shape (m, 2), got shape {pts.shape}")
    if len(pts) < 2:
        raise ValueError(f"a path needs at least two points (start and goal), got {len(pts)}")
    if not np.all(np.isfinite(pts)):
        raise ValueError("the path contains non-finite points")
    return pts


def _check_reach(pts: np.ndarray, arm: Arm) -> None:
    """Every point of every edge must be reachable, not only the waypoints."""
    if not np.all(is_reachable(pts, arm)):
        inverse_kinematics(pts, arm)  # raises with the point, its distance and the interval
    ok = segments_free(pts[:-1], pts[1:], (), arm)
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        raise UnreachableError(
            f"the edge from {tuple(pts[i])} to {tuple(pts[i + 1])} m passes within {arm.r_min_m:.6g} m of the "
            f"base at {arm.base_xy_m}: the arm cannot reach that part of it"
        )
