"""The symbolic derivation of eqs. (4)-(7) (scara.symbolic) against scara.dynamics and the paper."""

import math

import numpy as np
import pytest
import sympy as sp

import scara
from scara.model import symbolic
from scara.model.dynamics import PAPER_PRINTED_COEFFICIENTS, model_coefficients

GRAVITIES = ["vertical", "horizontal"]
MISPRINTS = {"tau1_S2_q1d_q2d", "tau1_S2_q2d2"}


def test_keys_match_the_printed_equations():
    assert list(symbolic.numeric_coefficients()) == list(PAPER_PRINTED_COEFFICIENTS)
    assert set(symbolic.TERMS) == set(model_coefficients())


@pytest.mark.parametrize("arm", [scara.PAPER_ARM, scara.Arm(l1_m=0.5, l2_m=0.2, m1_kg=3.0, m2_kg=1.5, g_mps2=9.81)],
                         ids=["paper", "other"])
def test_symbolic_coefficients_equal_the_model(arm):
    sym = symbolic.numeric_coefficients(arm)
    ref = model_coefficients(arm)
    for key in ref:
        assert sym[key] == pytest.approx(ref[key], abs=1e-12), key


def test_horizontal_gravity_has_no_gravity_terms():
    coeffs = symbolic.numeric_coefficients(gravity="horizontal")
    vertical = symbolic.numeric_coefficients(gravity="vertical")
    for key, value in coeffs.items():
        if key.endswith(("_C1", "_C12")):
            assert value == 0.0
        else:
            assert value == vertical[key]


def test_formulas_are_those_of_eqs_4_5():
    l1, l2, m1, m2, g = symbolic.l1, symbolic.l2, symbolic.m1, symbolic.m2, symbolic.g
    c = symbolic.symbolic_coefficients()
    expected = {
        "tau1_q1dd": (m1 + m2) * l1**2 + m2 * l2**2, "tau1_C2_q1dd": 2 * m2 * l1 * l2,
        "tau1_q2dd": m2 * l2**2, "tau1_C2_q2dd": m2 * l1 * l2,
        "tau1_S2_q1d_q2d": -2 * m2 * l1 * l2, "tau1_S2_q2d2": -m2 * l1 * l2,
        "tau1_C12": m2 * g * l2, "tau1_C1": (m1 + m2) * g * l1,
        "tau2_q1dd": m2 * l2**2, "tau2_C2_q1dd": m2 * l1 * l2, "tau2_q2dd": m2 * l2**2,
        "tau2_S2_q1d2": m2 * l1 * l2, "tau2_C12": m2 * g * l2,
    }
    for key, formula in expected.items():
        assert sp.simplify(c[key] - formula) == 0, key


@pytest.mark.parametrize("gravity", GRAVITIES)
def test_lambdified_torques_equal_inverse_dynamics(gravity):
    rng = np.random.default_rng(20240607)
    q, qd, qdd = rng.uniform(-4, 4, (3, 500, 2))
    arm = scara.PAPER_ARM
    f = symbolic.lambdified_torques(gravity)
    got = np.stack(f(q[:, 0], q[:, 1], qd[:, 0], qd[:, 1], qdd[:, 0], qdd[:, 1],
                     arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg, arm.g_mps2), -1)
    want = scara.inverse_dynamics(q, qd, qdd, arm, gravity=gravity)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)


def test_energies_give_the_mass_matrix_and_potential():
    kin, pot = symbolic.energies("vertical")
    f_kin = sp.lambdify(symbolic.SYMBOLS, kin, "numpy")
    f_pot = sp.lambdify(symbolic.SYMBOLS, pot, "numpy")
    rng = np.random.default_rng(1)
    arm = scara.PAPER_ARM
    for _ in range(20):
        q, qd = rng.uniform(-3, 3, (2, 2))
        args = (*q, *qd, 0.0, 0.0, arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg, arm.g_mps2)
        assert f_kin(*args) == pytest.approx(float(scara.model.dynamics.kinetic_energy(q, qd, arm)), abs=1e-12)
        assert f_pot(*args) == pytest.approx(float(scara.model.dynamics.potential_energy(q, arm)), abs=1e-12)
    assert symbolic.energies("horizontal")[1] == 0


def test_the_two_misprints_of_eq_6():
    ours = symbolic.numeric_coefficients()
    printed = PAPER_PRINTED_COEFFICIENTS
    assert ours["tau1_S2_q1d_q2d"] == pytest.approx(-0.89817, abs=1e-12)  # -2 m2 l1 l2
    assert ours["tau1_S2_q2d2"] == pytest.approx(-0.449085, abs=1e-12)  # -m2 l1 l2
    assert printed["tau1_S2_q1d_q2d"] == -0.769 and printed["tau1_S2_q2d2"] == -0.384
    wrong = {key for key in printed if abs(ours[key] - printed[key]) >= 1e-3}
    assert wrong == MISPRINTS
    # the other eleven are the model's values truncated (not rounded) to three decimals
    for key in set(printed) - MISPRINTS:
        assert math.trunc(ours[key] * 1000) / 1000 == pytest.approx(printed[key], abs=1e-12), key
    # and the two misprints are the formulas with l2 in place of l1, truncated
    swapped = symbolic.swapped_l1_l2_coefficients()
    for key in MISPRINTS:
        assert math.trunc(swapped[key] * 1000) / 1000 == pytest.approx(printed[key], abs=1e-12), key


def test_bad_gravity_is_rejected():
    with pytest.raises(ValueError, match="gravity"):
        symbolic.lagrange_torques("sideways")
    with pytest.raises(ValueError, match="gravity"):
        symbolic.energies("sideways")
