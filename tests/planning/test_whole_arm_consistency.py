"""Hand-space and joint-space answers, where they differ: the joint-space grid reference says why.

The map: the base at the origin between two thin walls along the x axis,
from 0.05 m to the reach limit on both sides, with a 2 cm hole in the right
wall. The hand, a point, passes through the hole. The whole arm cannot: at
the start the elbow is above the walls and at the goal below them (both
inverse-kinematics branches), and link 1 runs from the base, so the elbow
can only change sides with link 1 lying along the x axis, inside a wall.
"""

import dataclasses
import math

import numpy as np
import pytest

import scara
from scara.geometry.obstacles import Rectangle
from scara.planning.hand.reference import shortest_path
from scara.planning.joint.space import JointSpace
from scara.planning.joint.validity import ArmValidity
from scara.planning.prm import plan

HOLE_X_M = (0.45, 0.47)


def walled_map():
    sc = scara.load_scenario("circles")
    t = 0.01  # wall thickness [m]
    walls = (Rectangle(((-0.05 - 0.7) / 2, 0.0), (0.65, t)),  # x from -0.7 to -0.05
             Rectangle(((0.05 + HOLE_X_M[0]) / 2, 0.0), (HOLE_X_M[0] - 0.05, t)),
             Rectangle(((HOLE_X_M[1] + 0.7) / 2, 0.0), (0.7 - HOLE_X_M[1], t)))
    return dataclasses.replace(sc, arm=sc.arm.at((0.0, 0.0)), obstacles=walls, start=(0.5, 0.3), goal=(0.5, -0.3),
                               bounds=dataclasses.replace(sc.bounds, xmin=-0.7, xmax=0.7, ymin=-0.7, ymax=0.7),
                               whole_arm_base_xy_m=None)


def test_the_hand_has_a_path_through_the_hole():
    sc = walled_map()
    assert shortest_path(sc).found
    r = plan(sc, 2000, seed=0)
    assert r.found
    # The PRM's hand path (exact edges) crosses the walls' line inside the hole.
    a, b = r.path[:-1], r.path[1:]
    cross = np.flatnonzero(np.sign(a[:, 1]) != np.sign(b[:, 1]))
    assert cross.size
    for i in cross:
        x = a[i, 0] + (b[i, 0] - a[i, 0]) * (0 - a[i, 1]) / (b[i, 1] - a[i, 1])
        assert HOLE_X_M[0] <= x <= HOLE_X_M[1]


def test_the_whole_arm_has_none_and_the_reference_says_why():
    sc = walled_map()
    ref = JointSpace(sc).reference(512)
    assert not ref.found
    # Every start and goal configuration is valid, and they lie in different components of the free grid.
    assert len(ref.start_configs) == 2 and len(ref.goal_configs) == 2
    assert not set(ref.start_components) & set(ref.goal_components)
    # The geometric reason, checked directly: at both ends the elbow is on the far side from the other end's.
    for q in ref.start_configs:
        assert scara.model.arm.elbow_position(q, sc.arm)[1] > 0.005
    for q in ref.goal_configs:
        assert scara.model.arm.elbow_position(q, sc.arm)[1] < -0.005
    # ... and the elbow can cross y = 0 only with link 1 along the x axis, inside a wall on either side.
    valid = sc_valid = ArmValidity(sc)
    assert not valid.valid(np.array([[0.0, a] for a in np.linspace(-math.pi, math.pi, 721)])).any()
    assert not sc_valid.valid(np.array([[math.pi - 1e-9, a] for a in np.linspace(-math.pi, math.pi, 721)])).any()


@pytest.mark.parametrize("seed", range(3))
def test_the_joint_prm_returns_no_path_where_the_reference_finds_none(seed):
    result = plan(walled_map(), 3000, seed=seed, space="joint")
    assert not result.found and result.n_edges > 0


WALLED_TOML = """\
name = "walled"
description = "two thin walls along the x axis with a 2 cm hole: the hand passes, the whole arm cannot"
start = [0.5, 0.3]
goal = [0.5, -0.3]

[bounds]
x = [-0.7, 0.7]
y = [-0.7, 0.7]

[base]
position = [0.0, 0.0]
reason = "between the walls"

[[obstacles]]
type = "rectangle"
center = [-0.375, 0.0]
size = [0.65, 0.01]

[[obstacles]]
type = "rectangle"
center = [0.25, 0.0]
size = [0.4, 0.01]

[[obstacles]]
type = "rectangle"
center = [0.585, 0.0]
size = [0.23, 0.01]
"""


def test_cli_no_whole_arm_path_is_exit_1_and_the_hand_path_exit_0(tmp_path, capsys):
    import json

    from scara.cli import main

    path = tmp_path / "walled.toml"
    path.write_text(WALLED_TOML)
    code = main(["plan", str(path), "--space", "joint", "--n", "1000", "--json"])
    s = json.loads(capsys.readouterr().out)
    assert code == 1 and not s["found"] and s["optimum"] is None and s["optimum_unit"] == "rad"
    code = main(["plan", str(path), "--n", "2000", "--json"])
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["found"] and s["optimum"] is not None
