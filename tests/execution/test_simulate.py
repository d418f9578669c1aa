"""Planned motions run in MuJoCo (scara.execution.simulate): tracking with the default gains, a payload the plan did
not expect, saturation, divergence, contacts against the exact separations, determinism."""

import numpy as np
import pytest

from scara.execution import mjcf
from scara.execution.simulate import SimulationDivergedError, default_gains, simulate
from scara.model import rrpr
from scara.model.robot import PAPER_ROBOT
from scara.planning.cell.validity import CellValidity
from scara.world.scenario import load_scenario

DT = mjcf.TIMESTEP_S
Q0 = np.array([0.5, -1.0, 0.02, 0.0])
Q1 = np.array([-1.0, 1.5, 0.15, 1.0])


def quintic(q0, q1, duration_s, hold_s=0.0):
    """A rest-to-rest quintic (minimum-jerk) reference from ``q0`` to ``q1``, then ``hold_s`` at ``q1``, every step."""
    t = np.arange(int(round((duration_s + hold_s) / DT)) + 1) * DT
    s = np.clip(t / duration_s, 0.0, 1.0)
    p = 10 * s**3 - 15 * s**4 + 6 * s**5
    pd = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration_s
    pdd = (60 * s - 180 * s**2 + 120 * s**3) / duration_s**2
    dq = np.subtract(q1, q0)
    return t, q0 + p[:, None] * dq, pd[:, None] * dq, pdd[:, None] * dq


@pytest.fixture(scope="module")
def free_plant():
    return mjcf.plant(PAPER_ROBOT, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2, payload_kg=0.0)


@pytest.fixture(scope="module")
def reference():
    return quintic(Q0, Q1, 1.0, hold_s=0.5)


def test_default_gains_track_a_smooth_reference(free_plant, reference):
    res = simulate(free_plant, *reference)
    assert res.q.shape == res.tau.shape == (len(reference[0]), 4) and res.tip_xyz_m.shape == (len(reference[0]), 3)
    np.testing.assert_array_equal(res.q[0], Q0)
    np.testing.assert_array_equal(res.qd[0], 0.0)
    assert res.saturation_time_s == 0.0
    assert np.all(res.max_joint_error < [1e-3, 1e-3, 1e-4, 1e-3])
    assert res.max_tip_error_m < 2e-4
    assert not res.in_contact and res.first_contact_s is None
    # the tip error is MuJoCo's site against our forward kinematics: it is the joint error seen at the tip
    fk = rrpr.tip_pose(PAPER_ROBOT, res.q)[:, :3]
    np.testing.assert_allclose(res.tip_xyz_m, fk, atol=1e-12)
    # the default gains: a 10 Hz critically damped loop on the home pose's inertia
    kp, kd = default_gains(PAPER_ROBOT)
    m = np.diag(rrpr.mass_matrix(PAPER_ROBOT, np.zeros(4)))
    np.testing.assert_allclose(kp / m, (2 * np.pi * 10) ** 2)
    np.testing.assert_allclose(kd / m, 2 * 2 * np.pi * 10)


def test_paper_gravity_tracks_too(reference):
    plant = mjcf.plant(PAPER_ROBOT, gravity_mps2=rrpr.paper_gravity_mps2(PAPER_ROBOT), payload_kg=1.0)
    res = simulate(plant, *reference)
    assert res.max_tip_error_m < 2e-4


def test_an_unplanned_payload_sags_the_shaft_by_its_weight_over_the_stiffness(reference):
    """3 kg the plan did not carry: at rest at the end, J3 holds the extra weight with its spring alone, so it sags by
    m g / Kp (static equilibrium, no feed-forward for it); the tip error grows from tenths of a millimetre to that."""
    payload = 3.0
    nominal = simulate(mjcf.plant(PAPER_ROBOT, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2, payload_kg=payload),
                       *reference)
    heavy = mjcf.plant(PAPER_ROBOT, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2, payload_kg=payload)
    res = simulate(heavy, *reference, planned_payload_kg=0.0)
    kp, _ = default_gains(PAPER_ROBOT, 0.0)
    sag = payload * 9.81 / kp[2]
    assert res.joint_error[-1, 2] == pytest.approx(-sag, rel=1e-3)  # d3 counts down: the shaft is below the plan
    assert res.max_tip_error_m > 10 * nominal.max_tip_error_m
    assert res.max_tip_error_m > 0.9 * sag


def test_torque_below_the_feed_forward_saturates(free_plant, reference):
    ff = rrpr.inverse_dynamics(PAPER_ROBOT, *reference[1:])
    # J1, J2 half their peaks, J3 just under its own (half would not hold the hand's weight up: the shaft would
    # drop), J4 ten times its (J4's torque also holds the roll against J1's and J2's accelerations)
    limit = np.array([0.5, 0.5, 0.97, 10.0]) * np.max(np.abs(ff), axis=0)
    res = simulate(free_plant, *reference, torque_max=limit)
    assert res.saturation_time_s > 0.01
    assert np.all(np.abs(res.tau) <= limit)
    np.testing.assert_array_equal(res.tau, np.clip(res.tau_demand, -limit, limit))
    assert res.max_tip_error_m > 10 * simulate(free_plant, *reference).max_tip_error_m
    with pytest.raises(SimulationDivergedError, match="saturated for"):  # the shaft drops: tracking is lost
        simulate(free_plant, *reference, torque_max=0.5 * np.max(np.abs(ff), axis=0))


def test_gains_far_too_high_diverge(free_plant, reference):
    kp, kd = default_gains(PAPER_ROBOT)
    with pytest.raises(SimulationDivergedError, match=r"diverged at t = .* s: .*kp = \(") as err:
        simulate(free_plant, *reference, kp=kp * 1e4, kd=kd * 100)
    assert "\n" not in str(err.value)
    # the discrete loop's bound: Kd dt / M above 2 is unstable even without Kp
    with pytest.raises(SimulationDivergedError):
        simulate(free_plant, *reference, kd=3.0 * np.diag(rrpr.mass_matrix(PAPER_ROBOT, np.zeros(4))) / DT)


def test_same_inputs_same_bits(free_plant, reference):
    a = simulate(free_plant, *reference, record_bodies=True)
    b = simulate(free_plant, *reference, record_bodies=True)
    for name in ("q", "qd", "tau", "tip_xyz_m", "body_xpos_m"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert a.body_xpos_m.shape == (len(reference[0]), free_plant.model.nbody, 3)
    np.testing.assert_array_equal(a.body_xpos_m[:, 0], 0.0)  # the world body


def test_contacts_in_a_run_are_the_exact_penetrations_of_the_simulated_states():
    """A joint motion that ends with link 2 4 mm into the cell's tall circle (by the exact separation): the run's
    contacts (first instant, depth, part, obstacle) are those the exact separation finds at the simulated states, and
    the obstacle does not act (a ghost): the arm reaches the planned depth, tracking as in free space."""
    sc = load_scenario("circles_cell").for_whole_arm()
    robot = sc.cell.robot
    lo, hi = np.array(robot.limits[:3]).T
    v = CellValidity(sc, robot, lo, hi)

    def depths(states):
        d_xy, gap = v.separation(states[:, :3])
        return np.where((d_xy < 0) & (gap < 0), np.minimum(-d_xy, -gap), 0.0)  # (N, P, M)

    qa, qb = np.array([1.2, -0.3, 0.0, 0.0]), np.array([-0.4, 0.6, 0.0, 0.0])
    line = qa + np.linspace(0.0, 1.0, 2001)[:, None] * (qb - qa)
    end = line[np.flatnonzero(depths(line).max(axis=(1, 2)) > 4e-3)[0]]
    t, q, qd, qdd = quintic(qa, end, 1.0, hold_s=0.3)
    res = simulate(mjcf.plant(robot, sc, gravity_mps2=rrpr.GRAVITY_DOWN_MPS2), t, q, qd, qdd)
    pen = depths(res.q)
    exact = pen.max(axis=(1, 2))
    assert res.in_contact and res.max_contact_depth_m == pytest.approx(depths(end[None]).max(), abs=2e-4)
    assert np.max(res.max_joint_error[:2]) < 1e-3
    np.testing.assert_allclose(res.contact_depth_m, np.where(exact > 1e-5, exact, 0.0), rtol=0, atol=1e-6)
    first = np.flatnonzero(exact > 1e-5)[0]
    assert res.first_contact_s == pytest.approx(t[first], abs=1.5 * DT)
    k = int(np.argmax(res.contact_depth_m))
    part, obstacle = np.unravel_index(np.argmax(pen[k]), pen[k].shape)
    assert res.deepest_contact[1:] == (part, obstacle) == (1, 1)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"t_s": np.arange(5) * 2e-3}, ValueError, "sampled every"),
    ({"q_ref": np.zeros((4, 4))}, ValueError, "q_ref must be"),
    ({"qd_ref": np.full((5, 4), np.nan)}, ValueError, "qd_ref must be"),
    ({"kp": [1.0, 2.0]}, ValueError, "kp must be"),
    ({"torque_max": -1.0}, ValueError, "torque_max must be"),
    ({"planned_payload_kg": -2.0}, ValueError, "planned_payload_kg"),
    ({"plant": "paper"}, TypeError, "plant must be"),
])
def test_bad_input_names_the_argument(free_plant, kwargs, error, match):
    args = {"plant": free_plant, "t_s": np.arange(5) * DT, "q_ref": np.zeros((5, 4)), "qd_ref": np.zeros((5, 4)),
            "qdd_ref": np.zeros((5, 4))} | kwargs
    positional = [args.pop(k) for k in ("plant", "t_s", "q_ref", "qd_ref", "qdd_ref")]
    with pytest.raises(error, match=match):
        simulate(*positional, **args)
