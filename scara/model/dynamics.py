"""Lagrangian dynamics of the two-link arm (paper section 2.2-2.3, eqs. (3)-(7)).

Eq. (3): ``M(q) q'' + C(q, q') q' + G(q) = tau``. The model is the point-mass
model of eqs. (4)-(5): mass ``m1`` at the elbow, ``m2`` at the hand, massless
links. With ``c2 = cos q2``, ``s2 = sin q2``, ``h = m2 l1 l2 s2``:

* ``M11 = (m1 + m2) l1^2 + m2 l2^2 + 2 m2 l1 l2 c2``
* ``M12 = M21 = m2 l2^2 + m2 l1 l2 c2``, ``M22 = m2 l2^2``
* ``C q' = (-h (2 q1' q2' + q2'^2), h q1'^2)``, with the Christoffel form
  ``C = [[-h q2', -h (q1' + q2')], [h q1', 0]]`` (so ``M' - 2C`` is skew).
* Gravity, a choice (README, discrepancy 4):

  - ``"vertical"``, as published: the arm moves in a vertical plane with
    gravity along the map's -y axis,
    ``G = ((m1 + m2) g l1 c1 + m2 g l2 c12, m2 g l2 c12)``;
  - ``"horizontal"``, a real SCARA: joints 1-2 turn about vertical axes, so
    gravity does no work in the plane of motion and ``G = 0``.

Angles in rad, rates in rad/s and rad/s^2, torques in N m. All functions are
vectorised over leading axes (time samples): ``q``, ``qd``, ``qdd`` have shape
``(..., 2)``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .._arrays import as_pairs, broadcast_pairs
from .arm import PAPER_ARM, Arm, check_arm

Gravity = Literal["vertical", "horizontal"]
GRAVITY_CHOICES = ("vertical", "horizontal")


def mass_matrix(q, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Inertia matrix ``M(q)`` of eqs. (3)-(5) [kg m^2], shape (..., 2, 2)."""
    check_arm(arm)
    q = as_pairs(q, "q")
    l1, l2, m1, m2 = arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg
    c2 = np.cos(q[..., 1])
    m11 = (m1 + m2) * l1**2 + m2 * l2**2 + 2.0 * m2 * l1 * l2 * c2
    m12 = m2 * l2**2 + m2 * l1 * l2 * c2
    m22 = np.full_like(m11, m2 * l2**2)
    return np.stack([np.stack([m11, m12], -1), np.stack([m12, m22], -1)], -2)


def coriolis_matrix(q, qd, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Christoffel-form ``C(q, q')`` of eq. (3) [kg m^2 / s], shape (..., 2, 2)."""
    check_arm(arm)
    q, qd = broadcast_pairs(q=q, qd=qd)
    h = arm.m2_kg * arm.l1_m * arm.l2_m * np.sin(q[..., 1])
    q1d, q2d = qd[..., 0], qd[..., 1]
    zero = np.zeros_like(h)
    row1 = np.stack([-h * q2d, -h * (q1d + q2d)], -1)
    row2 = np.stack([h * q1d, zero], -1)
    return np.stack([row1, row2], -2)


def coriolis_torque(q, qd, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Centripetal and Coriolis torque ``C(q, q') q'`` [N m], shape (..., 2)."""
    check_arm(arm)
    q, qd = broadcast_pairs(q=q, qd=qd)
    h = arm.m2_kg * arm.l1_m * arm.l2_m * np.sin(q[..., 1])
    q1d, q2d = qd[..., 0], qd[..., 1]
    return np.stack([-h * (2.0 * q1d * q2d + q2d**2), h * q1d**2], -1)


def gravity_torque(q, arm: Arm = PAPER_ARM, gravity: Gravity = "vertical") -> np.ndarray:
    """Gravity vector ``G(q)`` of eqs. (4)-(5) [N m], shape (..., 2).

    ``"vertical"`` is the published model (gravity along the map's -y axis);
    ``"horizontal"`` is a real SCARA, for which it is zero.
    """
    check_arm(arm)
    q = as_pairs(q, "q")
    _check_gravity(gravity)
    if gravity == "horizontal":
        return np.zeros_like(q)
    g, l1, l2, m1, m2 = arm.g_mps2, arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg
    c1 = np.cos(q[..., 0])
    c12 = np.cos(q[..., 0] + q[..., 1])
    return np.stack([(m1 + m2) * g * l1 * c1 + m2 * g * l2 * c12, m2 * g * l2 * c12], -1)


def inverse_dynamics(q, qd, qdd, arm: Arm = PAPER_ARM, gravity: Gravity = "vertical") -> np.ndarray:
    """Joint torques ``tau = M q'' + C q' + G`` [N m] (eqs. (3)-(5)), shape (..., 2)."""
    check_arm(arm)
    _check_gravity(gravity)
    q, qd, qdd = broadcast_pairs(q=q, qd=qd, qdd=qdd)
    m = mass_matrix(q, arm)
    return (
        np.einsum("...ij,...j->...i", m, qdd)
        + coriolis_torque(q, qd, arm)
        + gravity_torque(q, arm, gravity)
    )


def forward_dynamics(q, qd, tau, arm: Arm = PAPER_ARM, gravity: Gravity = "vertical") -> np.ndarray:
    """Joint accelerations ``q'' = M^-1 (tau - C q' - G)`` [rad/s^2], shape (..., 2)."""
    check_arm(arm)
    _check_gravity(gravity)
    q, qd, tau = broadcast_pairs(q=q, qd=qd, tau=tau)
    rhs = tau - coriolis_torque(q, qd, arm) - gravity_torque(q, arm, gravity)
    return np.linalg.solve(mass_matrix(q, arm), rhs[..., None])[..., 0]


def kinetic_energy(q, qd, arm: Arm = PAPER_ARM) -> np.ndarray:
    """Kinetic energy ``T = q'^T M(q) q' / 2`` [J]."""
    check_arm(arm)
    q, qd = broadcast_pairs(q=q, qd=qd)
    return 0.5 * np.einsum("...i,...ij,...j->...", qd, mass_matrix(q, arm), qd)


def potential_energy(q, arm: Arm = PAPER_ARM, gravity: Gravity = "vertical") -> np.ndarray:
    """Potential energy [J] relative to the base height; zero for ``"horizontal"``.

    ``V = m1 g y1 + m2 g y2`` with ``y1 = l1 sin q1`` and
    ``y2 = l1 sin q1 + l2 sin(q1 + q2)``, so that ``G = dV/dq``.
    """
    check_arm(arm)
    q = as_pairs(q, "q")
    _check_gravity(gravity)
    if gravity == "horizontal":
        return np.zeros(q.shape[:-1])
    y1 = arm.l1_m * np.sin(q[..., 0])
    y2 = y1 + arm.l2_m * np.sin(q[..., 0] + q[..., 1])
    return arm.g_mps2 * (arm.m1_kg * y1 + arm.m2_kg * y2)


def model_coefficients(arm: Arm = PAPER_ARM) -> dict[str, float]:
    """The numeric coefficients of eqs. (6)-(7) as they follow from eqs. (4)-(5).

    Keys name the term they multiply: for example ``"tau1_S2_q1d_q2d"`` is the
    coefficient of ``S2 q1' q2'`` in tau1 (printed as ``-0.769``; it must be
    ``-2 m2 l1 l2 = -0.898``). Signs are included.
    """
    check_arm(arm)
    l1, l2, m1, m2, g = arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg, arm.g_mps2
    return {
        "tau1_q1dd": (m1 + m2) * l1**2 + m2 * l2**2,
        "tau1_C2_q1dd": 2.0 * m2 * l1 * l2,
        "tau1_q2dd": m2 * l2**2,
        "tau1_C2_q2dd": m2 * l1 * l2,
        "tau1_S2_q1d_q2d": -2.0 * m2 * l1 * l2,
        "tau1_S2_q2d2": -m2 * l1 * l2,
        "tau1_C12": m2 * g * l2,
        "tau1_C1": (m1 + m2) * g * l1,
        "tau2_q1dd": m2 * l2**2,
        "tau2_C2_q1dd": m2 * l1 * l2,
        "tau2_q2dd": m2 * l2**2,
        "tau2_S2_q1d2": m2 * l1 * l2,
        "tau2_C12": m2 * g * l2,
    }


#: Eqs. (6)-(7) exactly as printed in the paper, same keys as
#: :func:`model_coefficients`. Two are misprinted (README, discrepancy
#: 3): ``tau1_S2_q1d_q2d`` (-0.769, must be -0.898) and ``tau1_S2_q2d2``
#: (-0.384, must be -0.449). Both printed values equal what the formulas give
#: with ``l2`` in place of ``l1`` (``2 m2 l2^2`` and ``m2 l2^2``).
PAPER_PRINTED_COEFFICIENTS: dict[str, float] = {
    "tau1_q1dd": 1.873,
    "tau1_C2_q1dd": 0.898,
    "tau1_q2dd": 0.384,
    "tau1_C2_q2dd": 0.449,
    "tau1_S2_q1d_q2d": -0.769,
    "tau1_S2_q2d2": -0.384,
    "tau1_C12": 12.574,
    "tau1_C1": 41.671,
    "tau2_q1dd": 0.384,
    "tau2_C2_q1dd": 0.449,
    "tau2_q2dd": 0.384,
    "tau2_S2_q1d2": 0.449,
    "tau2_C12": 12.574,
}


def torques_from_coefficients(q, qd, qdd, coeffs: dict[str, float]) -> np.ndarray:
    """Evaluate the numeric form of eqs. (6)-(7) with the given coefficients [N m].

    With :data:`PAPER_PRINTED_COEFFICIENTS` this is the paper's printed model;
    with :func:`model_coefficients` it equals :func:`inverse_dynamics` with
    ``gravity="vertical"``.
    """
    q, qd, qdd = as_pairs(q, "q"), as_pairs(qd, "qd"), as_pairs(qdd, "qdd")
    c = coeffs
    c1, c2, s2 = np.cos(q[..., 0]), np.cos(q[..., 1]), np.sin(q[..., 1])
    c12 = np.cos(q[..., 0] + q[..., 1])
    q1d, q2d = qd[..., 0], qd[..., 1]
    q1dd, q2dd = qdd[..., 0], qdd[..., 1]
    tau1 = (
        (c["tau1_q1dd"] + c["tau1_C2_q1dd"] * c2) * q1dd
        + (c["tau1_q2dd"] + c["tau1_C2_q2dd"] * c2) * q2dd
        + c["tau1_S2_q1d_q2d"] * s2 * q1d * q2d
        + c["tau1_S2_q2d2"] * s2 * q2d**2
        + c["tau1_C12"] * c12
        + c["tau1_C1"] * c1
    )
    tau2 = (
        (c["tau2_q1dd"] + c["tau2_C2_q1dd"] * c2) * q1dd
        + c["tau2_q2dd"] * q2dd
        + c["tau2_S2_q1d2"] * s2 * q1d**2
        + c["tau2_C12"] * c12
    )
    return np.stack([tau1, tau2], -1)


def paper_printed_torques(q, qd, qdd) -> np.ndarray:
    """Eqs. (6)-(7) exactly as printed (vertical gravity, misprints kept) [N m]."""
    return torques_from_coefficients(q, qd, qdd, PAPER_PRINTED_COEFFICIENTS)


def _check_gravity(gravity: str) -> None:
    if not isinstance(gravity, str) or gravity not in GRAVITY_CHOICES:
        raise ValueError(f"gravity must be one of {GRAVITY_CHOICES}, got {gravity!r}")
