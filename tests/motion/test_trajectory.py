"""From path to motion: tracking, derivatives, closed loop, symmetry, and bad input."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import scara
from scara.geometry.polyline import distance_to_polyline
from scara.model.arm import jacobian
from scara.motion import COLUMNS, check_limits, report, shortcut, time_path
from scara.motion.scaling import quintic

CIRCLES = scara.load_scenario("circles")
SQUARES = scara.load_scenario("squares")


@pytest.fixture(scope="module", params=["circles", "squares"])
def planned(request):
    sc = scara.load_scenario(request.param)
    r = scara.plan(sc, 100, seed=1)
    assert r.found
    return sc, r


def test_table_has_the_columns_and_a_fixed_rate(planned):
    sc, r = planned
    traj = time_path(r.path, sc.arm)
    tab = traj.table(rate_hz=500.0)
    assert list(tab.columns) == COLUMNS
    dt = np.diff(tab["t"].to_numpy())
    np.testing.assert_allclose(dt[:-1], 1 / 500.0, rtol=1e-9)
    assert 0 < dt[-1] <= 1 / 500.0 + 1e-12 and tab["t"].iloc[-1] == traj.duration_s
    assert np.all(np.isfinite(tab.to_numpy()))


def test_hand_stays_on_the_planned_polyline(planned):
    """Forward kinematics of q(t) lies within 1e-9 m of the checked polyline."""
    sc, r = planned
    traj = time_path(r.path, sc.arm)
    tab = traj.table()
    hand = scara.forward_kinematics(tab[["q1", "q2"]].to_numpy(), sc.arm)
    assert np.max(distance_to_polyline(hand, r.path)) < 1e-9
    np.testing.assert_allclose(hand, tab[["x", "y"]].to_numpy(), atol=1e-9)
    rep = report(traj, tab, sc)
    assert rep.hand_chord_deviation_m < 1e-9 and rep.min_obstacle_clearance_m >= 0 and rep.min_reach_margin_m >= 0


def test_hand_stays_on_random_polylines():
    rng = np.random.default_rng(0)
    arm = CIRCLES.arm
    for _ in range(20):
        r = rng.uniform(0.2, 0.55, 6)
        phi = np.sort(rng.uniform(-1.0, 1.0, 6))  # a fan in front of the base, away from the inner disc
        pts = np.asarray(arm.base_xy_m) + np.c_[r * np.cos(phi), r * np.sin(phi)]
        if not np.all(scara.geometry.segments.segments_in_reach(pts[:-1], pts[1:], arm)):
            continue
        traj = time_path(pts, arm, elbow="up")
        tab = traj.table(200.0)
        hand = scara.forward_kinematics(tab[["q1", "q2"]].to_numpy(), arm)
        assert np.max(distance_to_polyline(hand, pts)) < 1e-9
        assert np.all(tab["q2"] <= 0)  # the elbow branch never flips


def test_rates_match_numerical_differentiation(planned):
    """Central differences at 1 kHz: error O(dt^2 q''') and O(dt^2 q''''), well under 1e-3 of the peak."""
    sc, r = planned
    traj = time_path(r.path, sc.arm)
    t = np.linspace(0.0, traj.duration_s, 20001)
    q, qd, qdd = traj.joints(t)
    h = t[1] - t[0]
    num_qd = (q[2:] - q[:-2]) / (2 * h)
    num_qdd = (q[2:] - 2 * q[1:-1] + q[:-2]) / h**2
    assert np.max(np.abs(num_qd - qd[1:-1])) < 1e-3 * np.max(np.abs(qd))
    assert np.max(np.abs(num_qdd - qdd[1:-1])) < 2e-3 * np.max(np.abs(qdd))
    # And the hand rates against differences of the hand positions.
    x, xd, xdd = traj.hand(t)
    assert np.max(np.abs((x[2:] - x[:-2]) / (2 * h) - xd[1:-1])) < 1e-4 * np.max(np.abs(xd))


def test_starts_and_ends_at_rest_and_is_continuous(planned):
    sc, r = planned
    traj = time_path(r.path, sc.arm)
    tab = traj.table()
    for col in ("q1d", "q2d", "q1dd", "q2dd"):
        assert abs(tab[col].iloc[0]) < 1e-9 and abs(tab[col].iloc[-1]) < 1e-9
    # No jumps: the largest step between samples is small against the peak (1 ms steps).
    for col in ("q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "tau1", "tau2"):
        v = tab[col].to_numpy()
        assert np.max(np.abs(np.diff(v))) < 0.05 * max(np.max(np.abs(v)), 1e-9) + 1e-12, col
    # At rest at every waypoint (the corners).
    q, qd, qdd = traj.joints(traj.times_s)
    assert np.max(np.abs(qd)) < 1e-9
    np.testing.assert_allclose(scara.forward_kinematics(q, sc.arm), traj.waypoints, atol=1e-12)


@pytest.mark.parametrize("gravity", ["vertical", "horizontal"])
def test_forward_dynamics_under_the_torques_reproduces_the_motion(gravity):
    """Integrate q'' = M^-1 (tau(t) - C q' - G) from the initial state.

    The vertical arm is an unstable double pendulum, so integration errors
    grow along the motion (over the whole 8.5 s path they reach radians); a
    tolerance of 1e-6 rad holds over each edge of the path, restarting from the
    planned state at every corner, where the arm is at rest.
    """
    sc = CIRCLES
    r = scara.plan(sc, 100, seed=1)
    traj = time_path(r.path, sc.arm, gravity=gravity)
    arm = sc.arm

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, arm, gravity=gravity)])

    worst = 0.0
    for t0, t1 in zip(traj.times_s[:-1], traj.times_s[1:]):
        q0, qd0, _ = traj.joints(np.array([t0, t1]))
        ts = np.linspace(t0, t1, 50)
        sol = solve_ivp(rhs, (t0, t1), np.concatenate([q0[0], qd0[0]]), method="DOP853", rtol=1e-11,
                        atol=1e-11, t_eval=ts)
        assert sol.success
        q_ref, _, _ = traj.joints(ts)
        err = np.angle(np.exp(1j * (sol.y[:2].T - q_ref)))  # compare modulo 2 pi
        worst = max(worst, float(np.max(np.abs(err))))
    assert worst < 1e-6


def test_horizontal_arm_follows_the_torques_over_the_whole_path():
    """Without gravity the open-loop motion is not unstable: 1e-7 rad over the whole path."""
    sc = CIRCLES
    r = scara.plan(sc, 100, seed=1)
    traj = time_path(r.path, sc.arm, gravity="horizontal")

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, sc.arm, gravity="horizontal")])

    ts = np.linspace(0.0, traj.duration_s, 400)
    q0, qd0, _ = traj.joints(np.array([0.0, 1.0]))
    sol = solve_ivp(rhs, (0.0, traj.duration_s), np.concatenate([q0[0], qd0[0]]), method="DOP853", rtol=1e-11,
                    atol=1e-11, t_eval=ts)
    q_ref, _, _ = traj.joints(ts)
    assert sol.success and np.max(np.abs(np.angle(np.exp(1j * (sol.y[:2].T - q_ref))))) < 1e-7


def test_straight_path_has_a_symmetric_speed_profile():
    arm = CIRCLES.arm
    a, b = np.array([0.2, 0.25]), np.array([0.35, 0.65])
    traj = time_path([a, b], arm)
    t = np.linspace(0.0, traj.duration_s, 2001)
    _, xd, xdd = traj.hand(t)
    speed = np.hypot(*xd.T)
    np.testing.assert_allclose(speed, speed[::-1], atol=1e-12)
    assert speed[0] == 0 and speed[-1] == 0 and np.argmax(speed) == 1000
    L = np.hypot(*(b - a))
    # The limits: peak speed <= 0.25 m/s, peak acceleration <= 1 m/s^2, one of them reached.
    assert np.max(speed) <= 0.25 + 1e-12 and np.max(np.hypot(*xdd.T)) <= 1.0 + 1e-9
    assert math.isclose(traj.duration_s, max(1.875 * L / 0.25, math.sqrt(10 / math.sqrt(3) * L / 1.0)))
    q, qd, _ = traj.joints(t)
    assert np.all(np.abs(qd[[0, -1]]) < 1e-12)


def test_duration_rescales_the_timing():
    traj = time_path(SQUARES_PATH, SQUARES.arm, duration_s=12.5)
    assert traj.duration_s == 12.5
    slow = time_path(SQUARES_PATH, SQUARES.arm)
    np.testing.assert_allclose(np.diff(traj.times_s) / np.diff(slow.times_s), 12.5 / slow.duration_s)


SQUARES_PATH = np.array([SQUARES.start, [0.34841, 0.7], [0.366255, 0.45], [0.54671, 0.3], SQUARES.goal])


def test_quintic_scaling_is_rest_to_rest():
    s, s1, s2 = quintic(np.array([0.0, 0.5, 1.0]))
    np.testing.assert_allclose(s, [0, 0.5, 1])
    np.testing.assert_allclose(s1, [0, 1.875, 0])
    np.testing.assert_allclose(s2, [0, 0, 0], atol=1e-12)


def test_jacobian_matches_finite_differences():
    q = np.array([0.3, 1.1])
    h = 1e-7
    num = np.column_stack([(scara.forward_kinematics(q + h * e) - scara.forward_kinematics(q - h * e)) / (2 * h)
                           for e in np.eye(2)])
    np.testing.assert_allclose(jacobian(q, scara.PAPER_ARM), num, atol=1e-8)


def test_shortcut_is_free_no_longer_and_keeps_the_ends():
    for sc in (CIRCLES, SQUARES):
        for seed in range(5):
            r = scara.plan(sc, 300, seed=seed)
            assert r.found  # 300 samples find a path on both paper maps, for every one of these seeds
            short = shortcut(r.path, sc)
            assert np.array_equal(short[0], r.path[0]) and np.array_equal(short[-1], r.path[-1])
            assert np.all(scara.geometry.segments.segments_free(short[:-1], short[1:], sc.obstacles, sc.arm))
            length = np.sum(np.hypot(*np.diff(short, axis=0).T))
            assert length <= r.length_m + 1e-12
            assert length >= scara.shortest_path(sc).length_m - 1e-9
            assert len(short) <= len(r.path)


def test_check_limits_reports_where():
    traj = time_path(SQUARES_PATH, SQUARES.arm)
    tab = traj.table()
    rep = report(traj, tab, SQUARES)
    assert check_limits(tab, qd_max=10 * max(rep.peak_qd_radps), qdd_max=1e6, tau_max=(1e3, 1e3)) == []
    v = check_limits(tab, tau_max=(0.9 * rep.peak_tau_nm[0], 2 * rep.peak_tau_nm[1]))
    assert len(v) == 1 and v[0].quantity == "tau" and v[0].joint == 1
    assert v[0].peak == pytest.approx(rep.peak_tau_nm[0]) and 0 < v[0].fraction_of_samples < 1
    assert 0 <= v[0].first_t_s <= v[0].last_t_s <= traj.duration_s
    with pytest.raises(ValueError, match="positive"):
        check_limits(tab, qd_max=-1)


def test_horizontal_gravity_needs_no_torque_at_rest():
    traj = time_path(SQUARES_PATH, SQUARES.arm, gravity="horizontal")
    np.testing.assert_allclose(traj.torques(traj.times_s), 0.0, atol=1e-12)
    vertical = time_path(SQUARES_PATH, SQUARES.arm, gravity="vertical").torques(traj.times_s)
    assert np.min(np.abs(vertical[:, 0])) > 1.0  # holding the arm up costs torque


@pytest.mark.parametrize(
    "path, kwargs, err, fragment",
    [
        (np.empty((0, 2)), {}, ValueError, "at least two points"),
        ([[0.3, 0.4]], {}, ValueError, "at least two points"),
        # Start equal to goal is a motion of zero duration (tests/motion/test_motion_crashes.py); a duration cannot be met.
        ([[0.3, 0.4], [0.3, 0.4]], {"duration_s": 2.0}, ValueError, "duration_s=2.0 cannot be met"),
        ([[0.3, 0.4], [np.nan, 0.4]], {}, ValueError, "non-finite"),
        ([0.3, 0.4, 0.5], {}, ValueError, "shape"),
        ([[0.3, 0.4], [0.9, 0.4]], {}, scara.UnreachableError, "out of reach"),
        ([[-0.05, 0.6], [-0.05, 0.2]], {}, scara.UnreachableError, "passes within 0.05 m of the base"),
        ([[0.3, 0.4], [0.3, 0.5]], {"duration_s": 0.0}, ValueError, "duration_s must be a positive"),
        ([[0.3, 0.4], [0.3, 0.5]], {"duration_s": -2.0}, ValueError, "duration_s must be a positive"),
        ([[0.3, 0.4], [0.3, 0.5]], {"v_max_mps": 0.0}, ValueError, "v_max_mps"),
    ],
)
def test_bad_input_gets_a_clear_error(path, kwargs, err, fragment):
    with pytest.raises(err, match=fragment):
        time_path(path, CIRCLES.arm, **kwargs)


def test_cli_trajectory_json_and_csv(tmp_path):
    csv = tmp_path / "t.csv"
    p = subprocess.run([sys.executable, "-m", "scara", "trajectory", "circles", "--n", "150", "--shortcut",
                        "--gravity", "horizontal", "--duration", "4", "--json", "--csv", str(csv)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    assert s["duration_s"] == 4.0 and s["gravity"] == "horizontal" and s["hand_chord_deviation_m"] < 1e-9
    assert set(COLUMNS) <= set(s["columns"]) and len(s["columns"]["t"]) == 4001
    assert s["planned_duration_s"] == 4.0 and s["points"] <= s["planned_points"]
    assert s["path_length_m"] <= s["planned_length_m"] + 1e-12
    assert csv.read_text().splitlines()[0] == ",".join(COLUMNS)


@pytest.mark.parametrize("args, fragment", [(["--duration", "0"], "--duration: must be a positive finite number"),
                                            (["--gravity", "up"], "--gravity: invalid choice")])
def test_cli_trajectory_bad_arguments(args, fragment):
    p = subprocess.run([sys.executable, "-m", "scara", "trajectory", "circles", *args], capture_output=True, text=True)
    assert p.returncode == 2 and fragment in p.stderr and len(p.stderr.strip().splitlines()) == 1
