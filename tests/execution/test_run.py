"""A timed plan as the robot's 1 kHz reference (:func:`scara.execution.run.reference`), the settling time, the
payload refusals: against the trajectories themselves and hand-made runs."""

import numpy as np
import pytest

import scara
from scara.execution.mjcf import TIMESTEP_S
from scara.execution.run import HOLD_S, check_payload, execute, reference
from scara.model.robot import PAPER_ROBOT
from scara.motion import JointPath
from scara.motion.trajectory import time_path

ARM = scara.load_scenario("circles").arm


def test_two_motions_are_laid_end_to_end_on_the_physics_grid_and_held():
    a = time_path(JointPath.through(np.array([[0.1, 0.2], [0.5, -0.3]]), "box"), ARM, timing="jerk")
    b = time_path(JointPath.through(np.array([[0.5, -0.3], [0.2, 0.4]]), "box"), ARM, timing="jerk")
    t, q, qd, qdd = reference([a, b])
    assert np.allclose(np.diff(t), TIMESTEP_S) and t[0] == 0.0
    n_a = int(np.ceil(a.duration_s / TIMESTEP_S)) + 1
    np.testing.assert_allclose(q[:n_a - 1, :2], a.joints(np.arange(n_a - 1) * TIMESTEP_S)[0], atol=1e-12)
    np.testing.assert_allclose(q[n_a - 1, :2], a.joints(a.duration_s)[0], atol=1e-12)  # a's end, exactly
    np.testing.assert_allclose(q[n_a, :2], b.joints(0.0)[0], atol=1e-12)  # b starts where a ended
    np.testing.assert_allclose(q[:, 2:], 0.0)  # a plane motion: d3 = 0 (raised), q4 = 0
    hold = int(round(HOLD_S / TIMESTEP_S))
    np.testing.assert_allclose(q[-hold:], np.repeat(q[-hold - 1][None], hold, axis=0))  # held at the last state
    np.testing.assert_allclose(q[-1, :2], b.joints(b.duration_s)[0], atol=1e-12)  # b's end, exactly
    assert np.all(qd[-hold:] == 0) and np.all(qdd[-hold:] == 0)


def test_a_motion_run_alone_settles_and_reports_its_duration():
    result = scara.plan(scara.load_scenario("circles_cell"), 200, seed=1, space="cell")
    from scara.tasks.plan import robot_limits

    traj = time_path(result.problem.geometric_path(result.path), result.problem.scenario.arm,
                     **robot_limits(PAPER_ROBOT, "jerk"))
    run = execute(result.problem.space, [traj])
    assert run.reference_duration_s == pytest.approx(np.ceil(traj.duration_s / TIMESTEP_S) * TIMESTEP_S)
    assert run.settle_time_s is not None and 0 <= run.settle_time_s < HOLD_S
    r = run.result
    after = r.t_s >= run.reference_duration_s + run.settle_time_s
    assert np.all(np.linalg.norm(r.tip_xyz_m[after] - r.tip_ref_xyz_m[-1], axis=1) <= 5e-5)


@pytest.mark.parametrize("bad, match", [(-0.1, ">= 0"), (float("nan"), "finite"), (float("inf"), "finite"),
                                        (3.5, "above the paper robot's largest payload"), ("two", "a number")])
def test_bad_payloads_are_refused_by_name(bad, match):
    with pytest.raises(ValueError, match=match):
        check_payload(PAPER_ROBOT, bad)
