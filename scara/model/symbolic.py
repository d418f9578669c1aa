"""Eqs. (4)-(7) derived symbolically (sympy), from the energies of the point-mass model.

Paper section 2.3 states eqs. (4)-(5) (the Lagrange equations of the arm) and
their numeric form eqs. (6)-(7), without the derivation. Here they are derived
independently of :mod:`scara.model.dynamics`:

1. the point-mass model: mass ``m1`` at the elbow
   ``p1 = (l1 c1, l1 s1)``, mass ``m2`` at the hand
   ``p2 = p1 + (l2 c12, l2 s12)``, massless links (:class:`scara.Arm`);
2. kinetic energy ``T = m1 |p1'|^2 / 2 + m2 |p2'|^2 / 2``; potential energy
   ``V = g (m1 y1 + m2 y2)`` for ``gravity="vertical"`` (gravity along the
   map's -y axis, as in eqs. (4)-(7)) and ``V = 0`` for ``"horizontal"`` (a
   real SCARA, whose first two joints turn about vertical axes);
3. ``L = T - V`` and ``tau_i = d/dt dL/dq_i' - dL/dq_i`` (eq. (3) in
   Lagrange form): :func:`lagrange_torques`;
4. the coefficient of every term of eqs. (6)-(7) is read off the result by
   matching it, exactly, against the template of eqs. (4)-(5) with unknown
   coefficients: :func:`symbolic_coefficients` (formulas in ``l1, l2, m1,
   m2, g``) and :func:`numeric_coefficients` (the paper's numbers, or any
   :class:`scara.Arm`'s).

The matching is exact: both sides are expanded into polynomials in
``C1, S1, C2, S2`` (with ``C12 = C1 C2 - S1 S2``) and the joint rates, reduced
modulo ``S^2 + C^2 = 1``, and the template's coefficients solve the linear
system that makes the difference vanish identically. If the derived torques
had any term outside the template, :func:`symbolic_coefficients` would raise.

The derivation takes about a second; it is cached (:func:`functools.lru_cache`),
and the returned expressions are immutable sympy objects.
"""

from __future__ import annotations

import functools

import sympy as sp

from .arm import PAPER_ARM, Arm
from .dynamics import GRAVITY_CHOICES

#: The symbols of the returned expressions: joint angles [rad], rates [rad/s],
#: accelerations [rad/s^2], link lengths [m], masses [kg], gravity [m/s^2].
q1, q2, q1d, q2d, q1dd, q2dd = sp.symbols("q1 q2 q1d q2d q1dd q2dd", real=True)
l1, l2, m1, m2, g = sp.symbols("l1 l2 m1 m2 g", positive=True)
SYMBOLS = (q1, q2, q1d, q2d, q1dd, q2dd, l1, l2, m1, m2, g)

# Polynomial stand-ins for the trigonometric functions (paper notation).
_C1, _S1, _C2, _S2 = sp.symbols("C1 S1 C2 S2", real=True)
_C12 = _C1 * _C2 - _S1 * _S2

#: The terms of eqs. (6)-(7), as monomials in the paper's notation; keys as in
#: :data:`scara.model.dynamics.PAPER_PRINTED_COEFFICIENTS`.
TERMS: dict[str, sp.Expr] = {
    "tau1_q1dd": q1dd,
    "tau1_C2_q1dd": _C2 * q1dd,
    "tau1_q2dd": q2dd,
    "tau1_C2_q2dd": _C2 * q2dd,
    "tau1_S2_q1d_q2d": _S2 * q1d * q2d,
    "tau1_S2_q2d2": _S2 * q2d**2,
    "tau1_C12": _C12,
    "tau1_C1": _C1,
    "tau2_q1dd": q1dd,
    "tau2_C2_q1dd": _C2 * q1dd,
    "tau2_q2dd": q2dd,
    "tau2_S2_q1d2": _S2 * q1d**2,
    "tau2_C12": _C12,
}


def energies(gravity: str = "vertical") -> tuple[sp.Expr, sp.Expr]:
    """Kinetic and potential energy ``(T, V)`` [J] of the point-mass model.

    In the symbols :data:`SYMBOLS` (angles ``q1, q2``, rates ``q1d, q2d``).
    ``V`` is measured from the base height and is zero for ``"horizontal"``.
    """
    _check_gravity(gravity)
    t = sp.Symbol("t", real=True)
    th1, th2 = sp.Function("th1", real=True)(t), sp.Function("th2", real=True)(t)
    kin, pot = _energies_in_time(t, th1, th2, gravity)
    back = {th1.diff(t): q1d, th2.diff(t): q2d}
    kin = kin.subs(back).subs({th1: q1, th2: q2})
    pot = pot.subs({th1: q1, th2: q2})
    return sp.trigsimp(sp.expand(kin)), pot


@functools.lru_cache(maxsize=None)
def lagrange_torques(gravity: str = "vertical") -> tuple[sp.Expr, sp.Expr]:
    """``(tau1, tau2)`` [N m]: eqs. (4)-(5) by ``tau_i = d/dt dL/dq_i' - dL/dq_i``.

    Expressions in :data:`SYMBOLS` ``(q1, q2, q1d, q2d, q1dd, q2dd, l1, l2,
    m1, m2, g)``. ``gravity="vertical"``: gravity along the map's -y axis, as
    in eqs. (4)-(7); ``"horizontal"``: no gravity in the plane of motion.
    """
    _check_gravity(gravity)
    t = sp.Symbol("t", real=True)
    th1, th2 = sp.Function("th1", real=True)(t), sp.Function("th2", real=True)(t)
    kin, pot = _energies_in_time(t, th1, th2, gravity)
    lag = kin - pot
    back = {th1.diff(t, 2): q1dd, th2.diff(t, 2): q2dd, th1.diff(t): q1d, th2.diff(t): q2d}
    out = []
    for th in (th1, th2):
        tau = sp.diff(lag.diff(th.diff(t)), t) - lag.diff(th)
        tau = tau.subs(back).subs({th1: q1, th2: q2})
        out.append(sp.collect(sp.trigsimp(sp.expand(tau)), (q1dd, q2dd, g), evaluate=True))
    return out[0], out[1]


@functools.lru_cache(maxsize=None)
def symbolic_coefficients(gravity: str = "vertical") -> dict[str, sp.Expr]:
    """The coefficient of each term of eqs. (6)-(7), as formulas in ``l1, l2, m1, m2, g``.

    Keys as in :data:`scara.model.dynamics.PAPER_PRINTED_COEFFICIENTS`; for example
    ``"tau1_S2_q1d_q2d"`` maps to ``-2 l1 l2 m2``. Signs included. Raises
    ``ArithmeticError`` if the derived torques are not of the form of
    eqs. (4)-(5) (a term the template lacks).
    """
    taus = lagrange_torques(gravity)
    unknowns = {key: sp.Symbol(f"a_{key}") for key in TERMS}
    eqs = []
    for j, tau in enumerate(taus, start=1):
        keys = [key for key in TERMS if key.startswith(f"tau{j}_")]
        template = sum(unknowns[key] * TERMS[key] for key in keys)
        residual = _canonical(_as_polynomial(tau) - template)
        eqs += sp.Poly(residual, _C1, _S1, _C2, _S2, q1d, q2d, q1dd, q2dd).coeffs()
    solution = sp.solve(eqs, list(unknowns.values()), dict=True)
    if len(solution) != 1 or len(solution[0]) != len(unknowns):
        raise ArithmeticError(f"the derived torques ({gravity}) do not have the form of eqs. (4)-(5)")
    return {key: sp.factor(solution[0][sym]) for key, sym in unknowns.items()}


def numeric_coefficients(arm: Arm = PAPER_ARM, gravity: str = "vertical") -> dict[str, float]:
    """The coefficients of eqs. (6)-(7) with ``arm``'s parameters substituted.

    With :data:`scara.PAPER_ARM` (l1 = 0.35 m, l2 = 0.30 m, m1 = 7.872 kg,
    m2 = 4.277 kg, g = 9.8 m/s^2) these are the numbers eqs. (6)-(7) should
    print: compare :data:`scara.model.dynamics.PAPER_PRINTED_COEFFICIENTS`.
    """
    values = {l1: arm.l1_m, l2: arm.l2_m, m1: arm.m1_kg, m2: arm.m2_kg, g: arm.g_mps2}
    return {key: float(expr.subs(values)) for key, expr in symbolic_coefficients(gravity).items()}


def swapped_l1_l2_coefficients(arm: Arm = PAPER_ARM, gravity: str = "vertical") -> dict[str, float]:
    """The coefficients of eqs. (6)-(7) with ``l2`` written in place of ``l1``.

    A hypothesis about the misprints of eq. (6) (README,
    discrepancy 3): ``2 m2 l2^2`` and ``m2 l2^2`` (truncated: 0.769 and 0.384) are
    what the paper prints for ``2 m2 l1 l2`` and ``m2 l1 l2``.
    """
    values = {l1: arm.l2_m, l2: arm.l2_m, m1: arm.m1_kg, m2: arm.m2_kg, g: arm.g_mps2}
    return {key: float(expr.subs(values)) for key, expr in symbolic_coefficients(gravity).items()}


@functools.lru_cache(maxsize=None)
def lambdified_torques(gravity: str = "vertical"):
    """A numpy function ``f(q1, q2, q1d, q2d, q1dd, q2dd, l1, l2, m1, m2, g) -> [tau1, tau2]``
    of :func:`lagrange_torques` (broadcasts over array arguments)."""
    return sp.lambdify(SYMBOLS, list(lagrange_torques(gravity)), "numpy")


def _energies_in_time(t, th1, th2, gravity: str) -> tuple[sp.Expr, sp.Expr]:
    """``T`` and ``V`` with the angles as functions of time ``t``."""
    x1, y1 = l1 * sp.cos(th1), l1 * sp.sin(th1)
    x2, y2 = x1 + l2 * sp.cos(th1 + th2), y1 + l2 * sp.sin(th1 + th2)
    half = sp.Rational(1, 2)
    kin = half * m1 * (x1.diff(t) ** 2 + y1.diff(t) ** 2) + half * m2 * (x2.diff(t) ** 2 + y2.diff(t) ** 2)
    pot = g * (m1 * y1 + m2 * y2) if gravity == "vertical" else sp.Integer(0)
    return kin, pot


def _as_polynomial(expr: sp.Expr) -> sp.Expr:
    """``expr`` with ``cos q1, sin q1, cos q2, sin q2`` replaced by ``C1, S1, C2, S2``
    (sums of angles expanded first)."""
    expanded = sp.expand(sp.expand_trig(expr))
    return expanded.subs({sp.cos(q1): _C1, sp.sin(q1): _S1, sp.cos(q2): _C2, sp.sin(q2): _S2})


def _canonical(poly_expr: sp.Expr) -> sp.Expr:
    """Normal form modulo ``S1^2 + C1^2 = 1`` and ``S2^2 + C2^2 = 1``.

    The two relations have coprime leading terms ``S1^2``, ``S2^2`` under lex
    order, so they are a Groebner basis and the remainder is unique.
    """
    gens = (_S1, _S2, _C1, _C2, q1d, q2d, q1dd, q2dd)
    _, rem = sp.reduced(sp.expand(poly_expr), [_S1**2 + _C1**2 - 1, _S2**2 + _C2**2 - 1], *gens, order="lex")
    return sp.expand(rem)


def _check_gravity(gravity: str) -> None:
    if gravity not in GRAVITY_CHOICES:
        raise ValueError(f"gravity must be one of {GRAVITY_CHOICES}, got {gravity!r}")
