"""Rates between the hand and the joints, including at the singular arm.

From the hand: ``q`` by inverse kinematics (eqs. (1)-(2), corrected),
``q' = J^-1 x'`` and ``q'' = J^-1 (x'' - J' q')``, with the Jacobian ``J``
of :func:`scara.model.arm.jacobian` (``det J = l1 l2 sin q2``). From the
joints: ``x`` by forward kinematics, ``x' = J q'``, ``x'' = J q'' + J' q'``.

**The singular arm.** On the outer reach circle (fully stretched,
``q2 = 0``) and on the inner one (fully folded, ``q2 = pi``), ``J`` has rank
one: the hand can move only tangentially, at first order. There the
solution used is the least-squares one of least norm (the pseudo-inverse of
``J``'s rank-one part). On a rest-to-rest move the hand is at rest at such a
point, so ``x' = 0`` and ``q' = 0``: the consistent answer. Close to it,
``J^-1`` is exact and large: leaving the stretched arm by a quintic, the
hand's distance from the circle grows like ``t^3`` and ``q2`` like its square
root, ``t^(3/2)``, so ``q2'`` goes like ``t^(1/2)`` (finite, zero at the
start) and ``q2''`` like ``t^(-1/2)``: **unbounded as t -> 0**, and the
torques with it (an integrable singularity; ``q'`` stays finite). A table
shows it as a spike at its second sample that grows with the rate (27 rad/s^2
at 1 kHz, 86 at 10 kHz for the move in ``tests/motion/test_motion_singular.py``,
against 3.2 for the same move started 1 mm inside). In the first tens of
microseconds, where ``|sin q2| < SINGULAR_SIN_Q2``, the hand's distance from
the circle is below the rounding of its coordinates; there only the
tangential part is resolved and ``q''`` comes out small instead.

An edge that touches the inner circle between its ends (the reach check
allows contact) passes the folded arm at speed; with the elbow branch fixed,
``q2`` reflects at pi there and ``q'`` jumps (``q''`` is an impulse that no
table can show). Not handled here.
"""

from __future__ import annotations

import numpy as np

from ..model.arm import Arm, Elbow, forward_kinematics, inverse_kinematics, jacobian, jacobian_dot_qd

#: Below this ``|sin q2|`` the Jacobian counts as singular. Inverse
#: kinematics finds ``q2 = arccos(c2)``; near ``c2 = +-1`` one rounding of
#: ``c2`` (1.1e-16) moves ``q2`` by ``sqrt(2 * 1.1e-16) = 1.5e-8`` rad, so
#: below about 1e-7 the computed ``q2`` (and the direction that ``J^-1``
#: amplifies) is rounding noise: ``J`` is singular to working precision.
SINGULAR_SIN_Q2 = 1e-7


def singular(q) -> np.ndarray:
    """Where the arm is singular to working precision: ``|sin q2| < SINGULAR_SIN_Q2`` (stretched or folded)."""
    return np.abs(np.sin(np.asarray(q, dtype=float)[..., 1])) < SINGULAR_SIN_Q2


def solve_jacobian(jac: np.ndarray, rhs: np.ndarray, singular_mask: np.ndarray) -> np.ndarray:
    """``J^-1 rhs`` (shapes (..., 2, 2) and (..., 2)); where ``singular_mask``, the least-norm
    least-squares solution against ``J``'s rank-one part (its larger singular value only)."""
    if not np.any(singular_mask):
        return np.linalg.solve(jac, rhs[..., None])[..., 0]
    mask = np.broadcast_to(singular_mask, jac.shape[:-2])
    safe = np.where(mask[..., None, None], np.eye(2), jac)
    out = np.linalg.solve(safe, rhs[..., None])[..., 0]
    u, sv, vt = np.linalg.svd(jac[mask])
    coef = np.einsum("ni,ni->n", u[:, :, 0], rhs[mask]) / sv[:, 0]
    out[mask] = coef[:, None] * vt[:, 0, :]
    return out


def joints_from_hand(x, xd, xdd, arm: Arm, elbow: Elbow) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint angles [rad], rates [rad/s] and accelerations [rad/s^2] for hand motion ``x, x', x''`` [m, m/s, m/s^2].

    ``q1`` is unwrapped along the first axis (samples in time order), so it
    has no jumps of 2 pi.
    """
    q = inverse_kinematics(x, arm, elbow)
    if q.ndim == 2:
        q[:, 0] = np.unwrap(q[:, 0])
    jac = jacobian(q, arm)
    sing = singular(q)
    qd = solve_jacobian(jac, xd, sing)
    qdd = solve_jacobian(jac, xdd - jacobian_dot_qd(q, qd, arm), sing)
    return q, qd, qdd


def hand_from_joints(q, qd, qdd, arm: Arm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Hand position [m], velocity [m/s] and acceleration [m/s^2] for joint motion ``q, q', q''``."""
    jac = jacobian(q, arm)
    xd = np.einsum("...ij,...j->...i", jac, qd)
    xdd = np.einsum("...ij,...j->...i", jac, qdd) + jacobian_dot_qd(q, qd, arm)
    return forward_kinematics(q, arm), xd, xdd
