"""Lagrangian dynamics (paper eqs. (3)-(7)) against independent references."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

import scara
from scara.model.dynamics import (
    PAPER_PRINTED_COEFFICIENTS,
    coriolis_torque,
    kinetic_energy,
    potential_energy,
    torques_from_coefficients,
)

ARM = scara.PAPER_ARM
GRAVITIES = ["vertical", "horizontal"]


@pytest.fixture(scope="module")
def lagrange_torques():
    """tau(q, q', q'') derived here with sympy from the point-mass energies.

    Independent of scara.dynamics: positions of the two point masses, then
    T and V, then tau_i = d/dt dL/dq_i' - dL/dq_i.
    """
    t = sp.symbols("t")
    l1, l2, m1, m2, g = sp.symbols("l1 l2 m1 m2 g", positive=True)
    th1, th2 = sp.Function("th1")(t), sp.Function("th2")(t)
    x1, y1 = l1 * sp.cos(th1), l1 * sp.sin(th1)
    x2, y2 = x1 + l2 * sp.cos(th1 + th2), y1 + l2 * sp.sin(th1 + th2)
    kin = sp.Rational(1, 2) * m1 * (x1.diff(t) ** 2 + y1.diff(t) ** 2) + sp.Rational(1, 2) * m2 * (
        x2.diff(t) ** 2 + y2.diff(t) ** 2
    )
    out = {}
    for gravity, pot in (("vertical", m1 * g * y1 + m2 * g * y2), ("horizontal", sp.Integer(0))):
        lag = kin - pot
        taus = [sp.diff(lag.diff(th.diff(t)), t) - lag.diff(th) for th in (th1, th2)]
        q1, q2, q1d, q2d, q1dd, q2dd = sp.symbols("q1 q2 q1d q2d q1dd q2dd")
        subs = {
            th1.diff(t, 2): q1dd, th2.diff(t, 2): q2dd,
            th1.diff(t): q1d, th2.diff(t): q2d,
        }
        taus = [tau.subs(subs).subs({th1: q1, th2: q2}) for tau in taus]
        out[gravity] = sp.lambdify((q1, q2, q1d, q2d, q1dd, q2dd, l1, l2, m1, m2, g), taus, "numpy")
    return out


states = st.lists(st.floats(-10.0, 10.0, allow_nan=False), min_size=6, max_size=6)


@settings(max_examples=200, deadline=None)
@given(s=states, gravity=st.sampled_from(GRAVITIES))
def test_inverse_dynamics_equals_sympy_euler_lagrange(lagrange_torques, s, gravity):
    q, qd, qdd = np.array(s[0:2]), np.array(s[2:4]), np.array(s[4:6])
    ours = scara.inverse_dynamics(q, qd, qdd, ARM, gravity=gravity)
    ref = np.array(lagrange_torques[gravity](*s, ARM.l1_m, ARM.l2_m, ARM.m1_kg, ARM.m2_kg, ARM.g_mps2), dtype=float)
    assert np.max(np.abs(ours - ref)) < 1e-9


@settings(max_examples=200, deadline=None)
@given(q=st.lists(st.floats(-10.0, 10.0, allow_nan=False), min_size=2, max_size=2))
def test_mass_matrix_is_symmetric_positive_definite(q):
    m = scara.mass_matrix(q, ARM)
    assert m.shape == (2, 2)
    assert m[0, 1] == m[1, 0]
    assert np.all(np.linalg.eigvalsh(m) > 0)


def test_mass_matrix_derivative_minus_2c_is_skew():
    """The Christoffel form of C: d/dt M - 2C is skew-symmetric (passivity)."""
    rng = np.random.default_rng(1)
    q, qd = rng.normal(size=(50, 2)), rng.normal(size=(50, 2))
    h = 1e-6
    mdot = (scara.mass_matrix(q + h * qd, ARM) - scara.mass_matrix(q - h * qd, ARM)) / (2 * h)
    n = mdot - 2 * scara.coriolis_matrix(q, qd, ARM)
    np.testing.assert_allclose(n, -np.swapaxes(n, -1, -2), atol=1e-8)
    np.testing.assert_allclose(
        np.einsum("...ij,...j->...i", scara.coriolis_matrix(q, qd, ARM), qd), coriolis_torque(q, qd, ARM), atol=1e-12
    )


@pytest.mark.parametrize("gravity", GRAVITIES)
def test_forward_dynamics_inverts_inverse_dynamics(gravity):
    rng = np.random.default_rng(2)
    q, qd, qdd = rng.normal(size=(3, 100, 2))
    tau = scara.inverse_dynamics(q, qd, qdd, ARM, gravity=gravity)
    assert tau.shape == (100, 2)
    np.testing.assert_allclose(scara.forward_dynamics(q, qd, tau, ARM, gravity=gravity), qdd, atol=1e-9)


def test_horizontal_gravity_gives_no_static_torque():
    q = np.random.default_rng(3).normal(size=(20, 2))
    zeros = np.zeros_like(q)
    np.testing.assert_array_equal(scara.inverse_dynamics(q, zeros, zeros, ARM, gravity="horizontal"), 0.0)
    # Vertical: holding the arm stretched horizontally takes the full static moment.
    tau = scara.inverse_dynamics([0.0, 0.0], [0, 0], [0, 0], ARM, gravity="vertical")
    g = ARM.g_mps2
    assert math.isclose(tau[0], g * (ARM.m1_kg * ARM.l1_m + ARM.m2_kg * (ARM.l1_m + ARM.l2_m)), rel_tol=1e-14)
    assert math.isclose(tau[1], g * ARM.m2_kg * ARM.l2_m, rel_tol=1e-14)


def test_unknown_gravity_choice_raises():
    with pytest.raises(ValueError, match="gravity"):
        scara.inverse_dynamics([0, 0], [0, 0], [0, 0], ARM, gravity="sideways")


@pytest.mark.parametrize("gravity", GRAVITIES)
@pytest.mark.parametrize("x0", [[0.3, 1.2, 2.0, -1.5], [-1.0, 0.1, 0.0, 4.0], [2.5, -2.9, -3.0, 3.0]])
def test_zero_torque_motion_conserves_energy(gravity, x0):
    """Relative energy drift < 1e-6 over 2 s (DOP853, rtol = atol = 1e-12)."""

    def rhs(_t, x):
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], [0.0, 0.0], ARM, gravity=gravity)])

    sol = solve_ivp(rhs, (0.0, 2.0), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=False,
                    t_eval=np.linspace(0, 2, 201))
    assert sol.success
    q, qd = sol.y[:2].T, sol.y[2:].T
    # Potential measured from the lowest reachable configuration, so that E > 0
    # and a relative drift means something.
    v0 = 0.0 if gravity == "horizontal" else ARM.g_mps2 * (ARM.m1_kg * ARM.l1_m + ARM.m2_kg * (ARM.l1_m + ARM.l2_m))
    energy = kinetic_energy(q, qd, ARM) + potential_energy(q, ARM, gravity) + v0
    assert energy[0] > 1.0
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-6
    # The motion is not trivial: the joints really moved.
    assert np.ptp(q, axis=0).max() > 0.5


def _truncate3(x):
    return math.trunc(round(x * 1000, 6)) / 1000


def test_model_gives_the_printed_coefficients_of_eqs_6_7_except_two_misprints():
    """README, discrepancy 3. The paper truncates to 3 decimals (0.38493 -> 0.384)."""
    model = scara.model_coefficients(ARM)
    misprinted = {"tau1_S2_q1d_q2d", "tau1_S2_q2d2"}
    assert set(model) == set(PAPER_PRINTED_COEFFICIENTS)
    for key, printed in PAPER_PRINTED_COEFFICIENTS.items():
        ours = math.copysign(_truncate3(abs(model[key])), model[key])
        if key in misprinted:
            assert ours != printed, key
        else:
            assert ours == printed, (key, model[key], printed)
    m2, l2 = ARM.m2_kg, ARM.l2_m
    # Pinned: what the model gives, and what the paper printed instead.
    assert math.isclose(model["tau1_S2_q1d_q2d"], -0.898170, abs_tol=1e-6)  # -2 m2 l1 l2
    assert math.isclose(model["tau1_S2_q2d2"], -0.449085, abs_tol=1e-6)  # -m2 l1 l2
    assert PAPER_PRINTED_COEFFICIENTS["tau1_S2_q1d_q2d"] == -0.769
    assert PAPER_PRINTED_COEFFICIENTS["tau1_S2_q2d2"] == -0.384
    # Both printed values are the formulas with l2 in place of l1.
    assert _truncate3(2 * m2 * l2 * l2) == 0.769 and _truncate3(m2 * l2 * l2) == 0.384


def test_numeric_form_with_model_coefficients_equals_inverse_dynamics():
    rng = np.random.default_rng(4)
    q, qd, qdd = rng.normal(size=(3, 50, 2)) * 3
    np.testing.assert_allclose(
        torques_from_coefficients(q, qd, qdd, scara.model_coefficients(ARM)),
        scara.inverse_dynamics(q, qd, qdd, ARM, gravity="vertical"),
        atol=1e-12,
    )


def test_printed_torques_differ_from_the_model_only_through_the_misprinted_terms():
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.normal(size=(3, 50, 2)) * 3
    printed = scara.paper_printed_torques(q, qd, qdd)
    model = scara.inverse_dynamics(q, qd, qdd, ARM, gravity="vertical")
    s2 = np.sin(q[:, 1])
    expected_tau1_gap = (-0.769 + 2 * 4.277 * 0.35 * 0.30) * s2 * qd[:, 0] * qd[:, 1] + (
        -0.384 + 4.277 * 0.35 * 0.30
    ) * s2 * qd[:, 1] ** 2
    # The rest of the gap is the truncation of the other printed coefficients (< 1e-3 each).
    resid = printed[:, 0] - model[:, 0] - expected_tau1_gap
    bound = 1e-3 * (np.abs(qdd).sum(1) * 2 + 2)
    assert np.all(np.abs(resid) <= bound)
    assert np.max(np.abs(expected_tau1_gap)) > 1.0  # the misprints matter
    assert np.all(np.abs(printed[:, 1] - model[:, 1]) <= 1e-3 * (np.abs(qdd).sum(1) * 2 + qd[:, 0] ** 2 + 1))
