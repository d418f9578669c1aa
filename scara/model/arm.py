"""The two-link SCARA arm: parameters, reach, forward and inverse kinematics.

Paper section 2 and section 2.1, eqs. (1)-(2). The arm moves in the map's XY
plane; ``q = (q1, q2)`` are the shoulder and elbow angles in radians, q1
measured counter-clockwise from the map's +x axis at the base, q2 measured
from link 1. Positions are in metres in the map frame. Arrays of points or
configurations have shape ``(..., 2)``.

Corrections to the paper (README, discrepancies 1-2):

* Eq. (1) as printed has ``- Py L2 sin(q2)`` in the denominator and a
  one-argument arctangent. The correct relation, used here, is
  ``q1 = atan2(Py k1 - Px k2, Px k1 + Py k2)`` with ``k1 = L1 + L2 cos q2``
  and ``k2 = L2 sin q2``, where ``(Px, Py)`` is the point relative to the base.
* Eq. (2) takes ``arccos`` of a number outside ``[-1, 1]`` for points out of
  reach (MATLAB then silently returns a complex angle). Here such points raise
  :class:`UnreachableError`; no NaN and no complex number leaves this module.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Literal

import numpy as np

from .._arrays import as_pairs, as_point, broadcast_pairs, is_real, positive_number

Elbow = Literal["up", "down"]

#: Slack on the reach interval [m], to absorb rounding in points that were
#: computed to lie exactly on the reach circles (for example by forward
#: kinematics at a fully stretched or fully folded arm).
REACH_TOL_M = 1e-12


class UnreachableError(ValueError):
    """A point lies outside the annulus that the arm can reach."""


@dataclasses.dataclass(frozen=True)
class Arm:
    """Physical parameters of the two-link arm (paper section 2.3).

    The dynamics use the point-mass model of eqs. (4)-(5): ``m1_kg`` sits at
    the elbow (the far end of link 1) and ``m2_kg`` at the hand (the far end
    of link 2); the links themselves are massless.
    """

    l1_m: float = 0.35
    l2_m: float = 0.30
    m1_kg: float = 7.872
    m2_kg: float = 4.277
    g_mps2: float = 9.8
    base_xy_m: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("l1_m", "l2_m", "m1_kg", "m2_kg"):
            value = getattr(self, name)
            object.__setattr__(self, name, positive_number(f"Arm.{name}", value, "a positive finite number"))
        if not (is_real(self.g_mps2) and math.isfinite(self.g_mps2) and self.g_mps2 >= 0):
            raise ValueError(f"Arm.g_mps2 must be a finite number >= 0, got {self.g_mps2!r}")
        object.__setattr__(self, "base_xy_m", as_point(self.base_xy_m, "Arm.base_xy_m"))

    @property
    def r_min_m(self) -> float:
        """Inner radius of the reachable annulus, ``|L1 - L2|`` [m]."""
        return abs(self.l1_m - self.l2_m)

    @property
    def r_max_m(self) -> float:
        """Outer radius of the reachable annulus, ``L1 + L2`` [m]."""
        return self.l1_m + self.l2_m

    def at(self, base_xy_m) -> "Arm":
        """The same arm with its base moved to ``base_xy_m`` (map frame) [m]."""
        return dataclasses.replace(self, base_xy_m=tuple(base_xy_m))


#: The paper's arm (section 2.1 and 2.3), base at the map origin.
PAPER_ARM = Arm()


def check_arm(arm, name: str = "arm") -> Arm:
    """``arm`` itself, or a ``TypeError`` naming ``name`` unless it is an :class:`Arm` (e.g. a scenario's
    ``scenario.arm``, or :data:`PAPER_ARM`)."""
    if not isinstance(arm, Arm):
        raise TypeError(f"{name} must be a scara.Arm (for example scara.PAPER_ARM or a scenario's .arm), got "
                        f"{type(arm).__name__} {arm!r}")
    return arm


def distance_from_base(xy, arm: Arm) -> np.ndarray:
    """Distance [m] of points ``xy`` (shape (..., 2), map frame) from the base."""
    check_arm(arm)
    p = as_pairs(xy, "xy")
    return np.hypot(p[..., 0] - arm.base_xy_m[0], p[..., 1] - arm.base_xy_m[1])


def is_reachable(xy, arm: Arm) -> np.ndarray:
    """Boolean mask: is each point within the reachable annulus (closed)?"""
    r = distance_from_base(xy, arm)
    return (r >= arm.r_min_m - REACH_TOL_M) & (r <= arm.r_max_m + REACH_TOL_M)


def forward_kinematics(q, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Hand position [m] in the map frame for joint angles ``q`` [rad].

    ``x = bx + L1 cos q1 + L2 cos(q1 + q2)``, ``y = by + L1 sin q1 + L2 sin(q1 + q2)``.
    """
    check_arm(arm)
    q = as_pairs(q, "q")
    q1, q2 = q[..., 0], q[..., 1]
    x = arm.base_xy_m[0] + arm.l1_m * np.cos(q1) + arm.l2_m * np.cos(q1 + q2)
    y = arm.base_xy_m[1] + arm.l1_m * np.sin(q1) + arm.l2_m * np.sin(q1 + q2)
    return np.stack([x, y], axis=-1)


def elbow_position(q, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Elbow position [m] in the map frame (end of link 1)."""
    check_arm(arm)
    q = as_pairs(q, "q")
    x = arm.base_xy_m[0] + arm.l1_m * np.cos(q[..., 0])
    y = arm.base_xy_m[1] + arm.l1_m * np.sin(q[..., 0])
    return np.stack([x, y], axis=-1)


def inverse_kinematics(xy, arm: Arm = PAPER_ARM, elbow: Elbow = "down") -> np.ndarray:
    """Joint angles [rad] that put the hand at ``xy`` (eqs. (1)-(2), corrected).

    ``elbow="down"`` gives ``q2 in [0, pi]``: the branch of eq. (2), whose
    arccos is non-negative (Spong et al.'s "elbow down", the positive root).
    ``elbow="up"`` gives ``q2 in [-pi, 0]``. ``q1`` is in ``(-pi, pi]``.

    Raises :class:`UnreachableError` if any point is farther than ``L1 + L2``
    or nearer than ``|L1 - L2|`` to the base; the message gives the first such
    point, its distance from the base and the reachable interval.
    """
    check_arm(arm)
    if not isinstance(elbow, str) or elbow not in ("up", "down"):
        raise ValueError(f"elbow must be 'up' or 'down', got {elbow!r}")
    p = as_pairs(xy, "xy")
    px = p[..., 0] - arm.base_xy_m[0]
    py = p[..., 1] - arm.base_xy_m[1]
    r = np.hypot(px, py)
    bad = ~((r >= arm.r_min_m - REACH_TOL_M) & (r <= arm.r_max_m + REACH_TOL_M))
    if np.any(bad):
        i = np.unravel_index(int(np.argmax(bad)), bad.shape)
        point = tuple(float(v) for v in p[i])
        raise UnreachableError(
            f"point ({point[0]:.6g}, {point[1]:.6g}) m is {float(r[i]):.6g} m from the base at "
            f"({arm.base_xy_m[0]:.6g}, {arm.base_xy_m[1]:.6g}) m; the arm reaches only "
            f"[{arm.r_min_m:.6g}, {arm.r_max_m:.6g}] m"
            + (f" ({int(bad.sum())} of {bad.size} points out of reach)" if bad.size > 1 else "")
        )
    l1, l2 = arm.l1_m, arm.l2_m
    # Eq. (2); clipped because points on the reach circles can round just past +-1.
    c2 = np.clip((px * px + py * py - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0)
    q2 = np.arccos(c2)
    if elbow == "up":
        q2 = -q2
    k1 = l1 + l2 * np.cos(q2)
    k2 = l2 * np.sin(q2)
    # Eq. (1), with the sign of the denominator corrected and the quadrant kept.
    q1 = np.arctan2(py * k1 - px * k2, px * k1 + py * k2)
    return np.stack([q1, q2], axis=-1)


def jacobian(q, arm: Arm) -> np.ndarray:
    """Hand Jacobian ``dx/dq`` [m/rad], shape (..., 2, 2); ``det J = l1 l2 sin q2``."""
    check_arm(arm)
    q = as_pairs(q, "q")
    s1, c1 = np.sin(q[..., 0]), np.cos(q[..., 0])
    s12, c12 = np.sin(q[..., 0] + q[..., 1]), np.cos(q[..., 0] + q[..., 1])
    l1, l2 = arm.l1_m, arm.l2_m
    row_x = np.stack([-l1 * s1 - l2 * s12, -l2 * s12], -1)
    row_y = np.stack([l1 * c1 + l2 * c12, l2 * c12], -1)
    return np.stack([row_x, row_y], -2)


def jacobian_dot_qd(q, qd, arm: Arm) -> np.ndarray:
    """``J'(q, q') q'`` [m/s^2], the hand acceleration at zero joint acceleration."""
    check_arm(arm)
    q, qd = broadcast_pairs(q=q, qd=qd)
    w1, w12 = qd[..., 0], qd[..., 0] + qd[..., 1]
    c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
    c12, s12 = np.cos(q[..., 0] + q[..., 1]), np.sin(q[..., 0] + q[..., 1])
    l1, l2 = arm.l1_m, arm.l2_m
    return np.stack([-l1 * c1 * w1**2 - l2 * c12 * w12**2, -l1 * s1 * w1**2 - l2 * s12 * w12**2], -1)


def paper_eq1_q1(xy, q2, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Eq. (1) exactly as printed: one-argument arctan, ``- Py k2`` below.

    Kept only to show the misprint (README, discrepancy 2); never
    used for planning. ``xy`` is relative to the base.
    """
    check_arm(arm)
    p = as_pairs(xy, "xy")
    px, py = p[..., 0], p[..., 1]
    k1 = arm.l1_m + arm.l2_m * np.cos(q2)
    k2 = arm.l2_m * np.sin(q2)
    with np.errstate(divide="ignore"):
        return np.arctan((py * k1 - px * k2) / (px * k1 - py * k2))
