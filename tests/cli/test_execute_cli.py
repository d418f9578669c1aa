"""``python -m scara execute``: the JSON keys, the exit codes (1 on a contact, 2 on bad input or divergence), the
run's table against independent references (shapely for a contact, the plan for the tracking), the GIF."""

import json

import numpy as np
import pandas as pd
import pytest
import shapely
from PIL import Image

import scara
from scara.cli import main
from scara.cli.schema import EXECUTE_KEYS
from scara.model.arm import elbow_position


def answer(capsys, *argv):
    code = main(["execute", *argv])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out) if captured.out else None), captured.err


def test_a_joint_plan_runs_without_contact_and_tracks_its_reference(capsys, tmp_path):
    csv = tmp_path / "run.csv"
    code, s, err = answer(capsys, "circles", "--space", "joint", "--n", "300", "--timing", "jerk", "--csv", str(csv),
                          "--json")
    assert code == 0, err
    assert tuple(s) == EXECUTE_KEYS and s["found"] and s["kind"] == "scenario" and not s["in_contact"]
    table = pd.read_csv(csv)
    err_q = np.abs(table[["q1_ref", "q2_ref"]].to_numpy() - table[["q1", "q2"]].to_numpy())
    assert np.max(err_q) == pytest.approx(max(s["max_joint_error"][:2]), rel=1e-9)
    assert np.max(err_q) < 2e-3  # the default 10 Hz loop tracks the jerk-limited motion to a few mrad
    # the reference is the plan's: its last state is the planned goal
    r = scara.plan(scara.load_scenario("circles"), 300, seed=0, space="joint")
    np.testing.assert_allclose(table[["q1_ref", "q2_ref"]].to_numpy()[-1] % (2 * np.pi),
                               np.asarray(r.path[-1]) % (2 * np.pi), atol=1e-9)


def test_a_hand_plan_touches_with_its_links_and_exits_1(capsys, tmp_path):
    """The hand-space planner checks the hand only: MuJoCo finds link 1 inside an obstacle, and shapely agrees at
    the simulated state of the deepest contact."""
    csv = tmp_path / "run.csv"
    code, s, err = answer(capsys, "circles", "--n", "300", "--csv", str(csv), "--json")
    assert code == 1 and s["in_contact"] and s["deepest_contact_part"] in ("link 1", "link 2")
    table = pd.read_csv(csv)
    k = int(np.argmax(table["contact_depth_m"].to_numpy()))
    sc = scara.load_scenario("circles")
    q = table.loc[k, ["q1", "q2"]].to_numpy(dtype=float)
    base, elbow = np.asarray(sc.arm.base_xy_m), elbow_position(q, sc.arm)
    hand = scara.forward_kinematics(q, sc.arm)
    link = shapely.LineString([base, elbow] if s["deepest_contact_part"] == "link 1" else [elbow, hand])
    obstacle = sc.obstacles[s["deepest_contact_obstacle"]].to_shapely()
    inside = link.intersection(obstacle)
    assert not inside.is_empty
    # the deepest point of the link inside the obstacle is about as deep as MuJoCo says (capsule radius 1 mm)
    depth = max(obstacle.exterior.distance(shapely.Point(p)) for p in np.linspace(link.coords[0], link.coords[-1],
                                                                                   2001)
                if obstacle.contains(shapely.Point(p)))
    assert table.loc[k, "contact_depth_m"] == pytest.approx(depth + 1e-3, abs=2e-3)


def test_a_task_runs_leg_after_leg(capsys, tmp_path):
    gif = tmp_path / "run.gif"
    code, s, err = answer(capsys, "standard-cycle", "--timing", "optimal", "--gif", str(gif), "--json")
    assert code == 0, err
    assert s["kind"] == "task" and s["legs"] == 4 and s["space"] == "cell" and s["gravity"] == "down"
    with Image.open(gif) as im:
        assert im.n_frames > 5


def test_no_path_keeps_the_keys(capsys, walled_file):
    code, s, err = answer(capsys, walled_file, "--n", "200", "--json")
    assert code == 1 and tuple(s) == EXECUTE_KEYS and s["found"] is False and s["reason"]


@pytest.mark.parametrize("args, match", [
    (["--payload-kg", "5"], r"--payload-kg: .*above the paper robot's largest payload \(3 kg\)"),
    (["--payload-kg", "-1"], r"--payload-kg: .*>= 0"),
    (["--payload-kg", "nan"], r"--payload-kg: .*finite"),
    (["--kp", "1", "2"], r"--kp: give one gain for every joint or four"),
    (["--kd", "inf"], r"--kd: .*finite number >= 0"),
    (["--kp", "-3"], r"--kp: .*>= 0"),
    (["--timing", "jerk", "--jerk-max", "0", "400"], r"--jerk-max: .*positive finite"),
    (["--timing", "jerk", "--jerk-max", "nan", "400"], r"--jerk-max: .*got nan 400"),
    (["--order", "optimize"], r"--order: applies to a task"),
    (["--timing", "optimal", "--tau-max", "100", "20"], r"--tau-max: 100 20 N m is above the simulated robot's"),
    (["--space", "joint", "--timing", "optimal", "--payload-kg", "3"],
     r"diverged .*saturated.*the motion asks more than the motors give"),
    (["--space", "joint", "--kp", "1e9", "--kd", "1e6"], r"the simulation diverged at t = .*lower --kp or --kd"),
    (["--space", "joint", "--kd", "1e4", "48", "125", "0.0176"], r"flips sign at every step .*lower --kp or --kd"),
    (["--space", "joint", "--kp", "0", "--kd", "0"], r"the simulation diverged .*raise --kp or --kd"),
])
def test_bad_input_gives_exit_2_and_one_line(capsys, args, match):
    import re

    code, s, err = answer(capsys, "circles", "--n", "200", *args)
    assert code == 2 and s is None
    assert err.count("\n") == 1 and err.startswith("python -m scara: error: ") and re.search(match, err), err


@pytest.mark.parametrize("args, match", [
    (["--gravity", "horizontal"], r"--gravity: a motion in the cell space runs under the real gravity"),
    (["--qd-max", "1", "1"], r"--qd-max: a motion in the cell space is timed at its robot's limits"),
])
def test_the_plane_flags_are_refused_for_a_cell_motion(capsys, args, match):
    import re

    code, s, err = answer(capsys, "circles_cell", "--space", "cell", "--n", "200", *args)
    assert code == 2 and re.search(match, err), err


def test_a_name_that_is_neither_a_scenario_nor_a_task_lists_both(capsys):
    code, s, err = answer(capsys, "nonexistent")
    assert code == 2 and "unknown scenario or task 'nonexistent'" in err and "circles_stations" in err


def test_a_task_refuses_the_elbow(capsys):
    code, s, err = answer(capsys, "pick_place", "--elbow", "up")
    assert code == 2 and "--elbow: a task's stations choose their elbow branches" in err


def test_moving_obstacles_are_refused(capsys):
    code, s, err = answer(capsys, "circles_crossing", "--n", "200")
    assert code == 2 and "moving obstacles" in err
