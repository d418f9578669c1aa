"""Bad arguments to the public API: a ValueError or TypeError that names the argument, never numpy's or
Python's own error (an AttributeError, a broadcast error, a silent acceptance)."""

import math

import numpy as np
import pytest

import scara
from scara.motion import Limits

SC = scara.load_scenario("circles")
CROSSING = scara.load_scenario("circles_crossing")
ARM = SC.arm
Z = np.zeros((3, 2))

def _trajectory():
    return scara.plan(SC, 100, seed=0).trajectory()


# (call, the argument's name in the message, the accepted error types)
BAD = {
    "ik arm as text": (lambda: scara.inverse_kinematics([0.4, 0.7], "paper"), "arm", TypeError),
    "ik booleans": (lambda: scara.inverse_kinematics([True, False], ARM), "xy", TypeError),
    "ik text": (lambda: scara.inverse_kinematics("0.4", ARM), "xy", TypeError),
    "ik NaN": (lambda: scara.inverse_kinematics([math.nan, 0.7], ARM), "xy", ValueError),
    "ik inf": (lambda: scara.inverse_kinematics([math.inf, 0.7], ARM), "xy", ValueError),
    "ik shape": (lambda: scara.inverse_kinematics([0.4, 0.7, 0.1], ARM), "xy", ValueError),
    "ik elbow": (lambda: scara.inverse_kinematics([0.4, 0.7], ARM, elbow=["up"]), "elbow", ValueError),
    "fk arm None": (lambda: scara.forward_kinematics([0.1, 0.2], None), "arm", TypeError),
    "fk bool": (lambda: scara.forward_kinematics(np.array([True, False])), "q", TypeError),
    "is_reachable arm": (lambda: scara.is_reachable([0.1, 0.2], "paper"), "arm", TypeError),
    "id shapes": (lambda: scara.inverse_dynamics(Z, np.zeros((2, 2)), Z, ARM), "qd", ValueError),
    "id qdd shape": (lambda: scara.inverse_dynamics(Z, Z, np.zeros((4, 2)), ARM), "qdd", ValueError),
    "id NaN": (lambda: scara.inverse_dynamics([0, 0], [math.nan, 0], [0, 0], ARM), "qd", ValueError),
    "id arm": (lambda: scara.inverse_dynamics([0, 0], [0, 0], [0, 0], {"l1": 1}), "arm", TypeError),
    "id gravity": (lambda: scara.inverse_dynamics([0, 0], [0, 0], [0, 0], ARM, ["vertical"]), "gravity", ValueError),
    "fd shapes": (lambda: scara.forward_dynamics(Z, Z, np.zeros((2, 2)), ARM), "tau", ValueError),
    "mass matrix arm": (lambda: scara.mass_matrix([0, 0], 3), "arm", TypeError),
    "coriolis shapes": (lambda: scara.coriolis_matrix(Z, np.zeros((2, 2)), ARM), "qd", ValueError),
    "gravity torque inf": (lambda: scara.gravity_torque([math.inf, 0], ARM), "q", ValueError),
    "model coefficients arm": (lambda: scara.model_coefficients("paper"), "arm", TypeError),
    "obstacles_at NaN": (lambda: CROSSING.obstacles_at(math.nan), "t_s", ValueError),
    "obstacles_at inf": (lambda: CROSSING.obstacles_at(math.inf), "t_s", ValueError),
    "obstacles_at text": (lambda: CROSSING.obstacles_at("1"), "t_s", TypeError),
    "obstacles_at bool": (lambda: CROSSING.obstacles_at(True), "t_s", TypeError),
    "moving at text": (lambda: CROSSING.moving[0].at("1"), "t_s", TypeError),
    "plan scenario int": (lambda: scara.plan(3, 50), "scenario", TypeError),
    "plan unknown name": (lambda: scara.plan("no-such-map", 50), "no-such-map", ValueError),
    "plan n NaN": (lambda: scara.plan(SC, math.nan), "n", ValueError),
    "plan n bool": (lambda: scara.plan(SC, True), "n", ValueError),
    "plan k inf": (lambda: scara.plan(SC, 50, math.inf), "k", ValueError),
    "shortest_path scenario": (lambda: scara.shortest_path(None), "scenario", TypeError),
    "shortest_path start NaN": (lambda: scara.shortest_path(SC, [math.nan, 0.1]), "start", ValueError),
    "shortest_path start bool": (lambda: scara.shortest_path(SC, [True, False]), "start", TypeError),
    "shortest_path goal shape": (lambda: scara.shortest_path(SC, goal=[[0.4, 0.1]]), "goal", ValueError),
    "make_problem scenario": (lambda: scara.make_problem(1.5), "scenario", TypeError),
    "make_planner problem": (lambda: scara.make_planner("circles", scara.PRMSettings(50)), "problem", TypeError),
    "make_planner settings": (lambda: scara.make_planner(scara.make_problem(SC), 50), "settings", TypeError),
    "load_planner problem": (lambda: scara.load_planner("roadmap.npz", SC), "problem", TypeError),
    "trajectory times text": (lambda: _trajectory().hand("1"), "t", TypeError),
    "trajectory times NaN": (lambda: _trajectory().joints([0.0, math.nan]), "t", ValueError),
    "trajectory rate bool": (lambda: _trajectory().table(True), "rate_hz", ValueError),
    "CartesianSpace scenario": (lambda: scara.CartesianSpace(3), "scenario", TypeError),
    "JointSpace scenario": (lambda: scara.JointSpace([1, 2]), "scenario", TypeError),
    "Circle radius NaN": (lambda: scara.Circle((0, 0), math.nan), "radius", ValueError),
    "Circle radius bool": (lambda: scara.Circle((0, 0), True), "radius", ValueError),
    "Circle center text": (lambda: scara.Circle("ab", 1.0), "center", TypeError),
    "Rectangle size inf": (lambda: scara.Rectangle((0, 0), (math.inf, 1)), "size", ValueError),
    "Arm length bool": (lambda: scara.Arm(l1_m=True), "l1_m", ValueError),
    "Arm base NaN": (lambda: scara.Arm(base_xy_m=(math.nan, 0)), "base_xy_m", ValueError),
    "load_scenario int": (lambda: scara.load_scenario(3), "name_or_path", TypeError),
    "Limits text": (lambda: Limits(qd_max="3"), "qd_max", ValueError),
    "Limits NaN": (lambda: Limits(qdd_max=math.nan), "qdd_max", ValueError),
    "Limits negative": (lambda: Limits(tau_max=(-1.0, 1.0)), "tau_max", ValueError),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_a_bad_argument_is_refused_by_name(case):
    call, name, kind = BAD[case]
    with pytest.raises((ValueError, TypeError)) as info:
        call()
    assert isinstance(info.value, kind), (type(info.value), info.value)
    assert name in str(info.value)


def test_the_cases_cover_the_public_functions_that_take_arrays_an_arm_or_a_scenario():
    """Every public function of the model, and every public entry point that takes a scenario, has a case."""
    covered = " ".join(BAD)
    for short in ("ik", "fk", "is_reachable", "id", "fd", "mass matrix", "coriolis", "gravity torque",
                  "model coefficients", "obstacles_at", "plan", "shortest_path", "make_problem", "make_planner",
                  "load_planner", "trajectory", "CartesianSpace",
                  "JointSpace", "Circle", "Rectangle", "Arm", "load_scenario", "Limits"):
        assert short in covered


def test_a_bundled_name_is_a_scenario():
    """``plan`` and ``shortest_path`` take a bundled scenario's name for the scenario itself."""
    by_name, by_value = scara.plan("circles", n=50, seed=1), scara.plan(SC, n=50, seed=1)
    assert by_name.found == by_value.found and by_name.cost == by_value.cost
    assert scara.shortest_path("circles").length_m == scara.shortest_path(SC).length_m


def test_numbers_of_the_right_kind_are_still_accepted():
    """The checks refuse booleans and text, not integers or numpy scalars."""
    np.testing.assert_allclose(scara.forward_kinematics(np.array([0, 0]), ARM),
                               np.add(ARM.base_xy_m, [ARM.l1_m + ARM.l2_m, 0.0]))
    assert len(CROSSING.obstacles_at(np.float64(1.0))) == len(CROSSING.obstacles_at(1))
    scara.inverse_dynamics(np.zeros((3, 2)), np.zeros((1, 2)), np.zeros(2), ARM)  # broadcasting shapes
