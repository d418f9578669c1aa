"""Every subcommand's ``--json`` object has exactly the keys of :mod:`scara.cli.schema`, with a path and without,
and every key is documented in docs/cli.md."""

import json
import re

import pytest

from scara.cli import main
from scara.cli.schema import ANIMATE_KEYS, MOTION_KEYS, PLAN_KEYS, SCHEMAS, SIMULATE_KEYS, SWEEP_KEYS, TRAJECTORY_KEYS
from scara.paths import ROOT

def answer(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert out.count("\n") == 1, (out, err)
    return code, json.loads(out)


@pytest.mark.parametrize("command, keys", [("plan", PLAN_KEYS), ("trajectory", TRAJECTORY_KEYS)])
@pytest.mark.parametrize("space", ["hand", "joint"])
def test_plan_and_trajectory_keys_with_a_path(capsys, command, keys, space):
    code, s = answer(capsys, command, "circles", "--n", "300", "--space", space, "--rate", "200", "--json"
                     ) if command == "trajectory" else answer(capsys, command, "circles", "--n", "300", "--space",
                                                             space, "--json")
    assert code == 0 and s["found"] is True
    assert tuple(s) == keys
    assert s["command"] == command and s["space"] == space
    assert s["cost"] is not None and s["ratio_to_optimal"] is not None  # the joint trajectory's ratio can be checked


@pytest.mark.parametrize("command, keys", [("plan", PLAN_KEYS), ("trajectory", TRAJECTORY_KEYS)])
def test_no_path_has_the_same_keys_with_nulls(capsys, walled_file, command, keys):
    code, s = answer(capsys, command, walled_file, "--n", "200", "--json")
    assert code == 1 and s["found"] is False
    assert tuple(s) == keys
    for key in ("path", "path_length_m", "cost", "ratio_to_optimal", "configurations_rad", "collides"):
        assert s[key] is None, key
    assert s["reason"]


def test_animate_keys(capsys, tmp_path):
    code, s = answer(capsys, "animate", "circles", "--n", "300", "--gif", str(tmp_path / "a.gif"), "--fps", "5",
                     "--json")
    assert code == 0 and tuple(s) == ANIMATE_KEYS
    assert [tuple(m) for m in s["motions"]] == [MOTION_KEYS, MOTION_KEYS]
    assert [m["space"] for m in s["motions"]] == ["hand", "joint"]


def test_simulate_keys(capsys):
    code, s = answer(capsys, "simulate", "circles_crossing", "--n", "300", "--json")
    assert code == 0 and tuple(s) == SIMULATE_KEYS


def test_sweep_keys(capsys, tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nmaps = ["circles"]\nspaces = ["hand"]\nplanners = ["prm"]\nsamplers = ["uniform"]\n'
                    'n = [100]\nseeds = 2\nk = 10\nseed = 1\n')
    code, s = answer(capsys, "sweep", str(spec), "--json")
    assert code == 0 and tuple(s) == SWEEP_KEYS
    assert (s["runs"], s["new_runs"], s["read_runs"]) == (2, 2, 0)
    code, s = answer(capsys, "sweep", str(spec), "--json")  # resumed: everything read back
    assert (s["runs"], s["new_runs"], s["read_runs"]) == (2, 0, 2)


def test_every_key_is_documented():
    documented = set(re.findall(r"`([a-z_0-9]+)`", (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")))
    missing = {key for keys in SCHEMAS.values() for key in keys} - documented
    assert not missing, sorted(missing)


def test_units_are_in_the_key_names():
    """A key of a physical quantity names its unit; the few without one are counts, flags, names or unit keys."""
    unitless = {"command", "scenario", "space", "found", "reason", "direct", "path", "state_unit", "start_branch",
                "goal_branch", "cost", "planner", "n", "k", "k_in_effect", "sampler", "try_direct", "seed", "metric",
                "edge_check", "step", "step_unit", "edge_label", "elbow", "roadmap_nodes", "roadmap_edges",
                "edges_checked", "validity_checks", "searches", "collides", "collision_check", "optimum",
                "optimum_unit", "optimum_kind", "optimum_skipped", "ratio_to_optimal", "below_optimum", "timing",
                "samples", "gravity", "shortcut", "planned_points", "points", "limits", "active_limit",
                "share_none_active", "active_share", "columns", "frames", "motions", "static_path_found",
                "moving_obstacles", "reached_goal", "contacts", "contacts_moving", "contacts_standing", "replans",
                "waited", "evasions", "ticks", "events", "index_entries", "runs", "new_runs", "read_runs",
                "link_inside_fraction_of_time", "fps", "speed_bound_exceeded_by", "warnings",
                "contacts_between_ticks", "task", "robot", "stations", "order_rule", "order", "cycle", "order_cost",
                "legs", "target", "kind", "max_joint_error", "rms_joint_error", "joint_unit", "in_contact",
                "deepest_contact_part", "deepest_contact_obstacle", "kp", "kd", "gain_unit", "torque_max",
                "torque_unit"}
    units = ("_m", "_s", "_rad", "_hz", "_nm", "_mps", "_ms", "_radps", "_radps2", "_kg", "_file")
    for key in {key for keys in SCHEMAS.values() for key in keys} - unitless:
        assert key.endswith(units) or any(f"{u}_" in key for u in units), key
