"""Flags that a choice makes meaningless are refused, a capped k is said, and a path the certified check rejects is
flagged: nothing the command line ignores or gets wrong goes without a word."""

import json

import numpy as np
import pytest

import scara
from scara.cli import main
from scara.planning.prm import PRMSettings, make_planner


def cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("args, words", [
    (["plan", "circles", "--planner", "prm*", "--k", "5"], "--k: the prm* planner sets k itself"),
    (["trajectory", "circles", "--planner", "lazy-prm*", "--k", "5"], "--k: the lazy-prm* planner sets k itself"),
    (["animate", "circles", "--space", "joint", "--elbow", "up", "--gif", "{tmp}/a.gif"],
     "--elbow: a path in the joint space fixes the elbow"),
    (["plan", "circles", "--space", "joint", "--elbow", "up"], "--elbow: a path in the joint space fixes the elbow"),
    (["simulate", "circles_crossing", "--space", "joint", "--elbow", "up"], "--elbow: a path in the joint space"),
    (["plan", "circles", "--step", "0.01"], "--step: applies to --edge-check discrete only"),
    (["simulate", "circles_crossing", "--planner", "lazy-prm"], "--planner: the online update re-checks every"),
    (["animate", "circles", "--fps", "60", "--gif", "{tmp}/a.gif"], "--fps: a GIF's frame delays are whole"),
    (["plan", "circles", "--roadmap", "/dev/null"], "--roadmap: not a regular file"),
    (["plan", "circles", "--roadmap", "{tmp}/none.npz"], "--roadmap: no such file"),
])
def test_meaningless_flags_are_refused(capsys, tmp_path, args, words):
    code, out, err = cli(capsys, *[a.format(tmp=tmp_path) for a in args])
    assert (code, out) == (2, ""), err
    assert err.startswith("python -m scara: error: ") and words in err and err.count("\n") == 1


@pytest.mark.parametrize("command", ["plan", "simulate"])
def test_a_k_above_n_is_capped_with_a_word_and_reported(capsys, command):
    scenario = "circles" if command == "plan" else "circles_crossing"
    code, out, err = cli(capsys, command, scenario, "--n", "100", "--k", "100000000", "--json")
    s = json.loads(out)
    assert (s["k"], s["k_in_effect"]) == (100000000, 99)
    assert "warning: --k 100000000: a roadmap of 100 nodes gives each node at most 99 neighbours" in err
    # k in effect is what a node really tries: the roadmap with that k is the same one.
    problem = scara.make_problem(scara.load_scenario("circles"), "hand")
    big = make_planner(problem, PRMSettings(100, 100000000), 0).solve()
    same = make_planner(problem, PRMSettings(100, 99), 0).solve()
    assert big.n_edges == same.n_edges and np.array_equal(big.path, same.path)


@pytest.mark.parametrize("args", [["--edge-check", "nodes-only"], ["--edge-check", "discrete", "--step", "100"]])
@pytest.mark.parametrize("space", ["hand", "joint"])
def test_a_path_through_an_obstacle_is_flagged(capsys, args, space):
    code, out, err = cli(capsys, "plan", "circles", "--space", space, *args, "--json")
    s = json.loads(out)
    assert s["found"] and s["direct"]  # the straight start-goal edge, through both circles
    assert s["collides"] is True and s["collision_depth_m"] > 0.05
    # The independent check: dense states along the path, against the obstacles' signed distances.
    problem = scara.make_problem(scara.load_scenario("circles"), space)
    path = np.array(s["path"])
    t = np.linspace(0, 1, 2001)
    states = np.concatenate([problem.space.interpolate(np.repeat(a[None], len(t), 0), np.repeat(b[None], len(t), 0), t)
                             for a, b in zip(path[:-1], path[1:])])
    assert not problem.validity.valid(states).all()
    assert "warning: the path found crosses an obstacle" in err
    if space == "hand":
        assert s["below_optimum"] is True and s["ratio_to_optimal"] < 1
        assert "warning: the path is shorter than the exact optimum" in err
    code, out, err = cli(capsys, "plan", "circles", "--space", space, *args)
    assert "COLLIDES: the certified" in out


def test_a_certified_path_is_said_to_be_free(capsys):
    code, out, err = cli(capsys, "plan", "circles", "--json")
    s = json.loads(out)
    assert s["collides"] is False and s["collision_depth_m"] == 0.0 and s["below_optimum"] is False
    assert err == ""
