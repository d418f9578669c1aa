"""The joint-space grid reference and the whole-arm base rule, against independent arguments.

* the returned path is free under dense sampling with the exact validity
  test, and its ends are valid IK configurations of the start and the goal;
* with no obstacles its cost is the straight torus distance of the best end
  pair, within the 16-connected factor (a wrapping case included);
* a map where the hand's free plane falls in two pieces (walls across the
  reach annulus) has no motion, whatever the grid says of its cells; with one
  wall removed it has one;
* box limits: the path never leaves them (and the torus path of the same
  query does cross q1 = +-pi);
* the base study on a tiny window: consistent rows, and the rule picks the
  minimum.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from scara.geometry.obstacles import Circle, Rectangle
from scara.planning.joint import reference as joint_reference_module
from scara.planning.joint.base_placement import (COLUMNS, base_grid, base_study, place_whole_arm_base,
                                                 rank_whole_arm)
from scara.planning.joint.edges import motion_bounds
from scara.planning.joint.reference import MOVES, JointReference, grid_moves, move_factor
from scara.planning.joint.space import JointSpace
from scara.planning.joint.validity import ArmValidity, BaseInObstacleError
from scara.planning.problem import make_problem
from scara.world.scenario import load_scenario

SAMPLES_PER_MOVE = 2001


def joint_reference(sc, cells):
    """The grid reference of ``sc``'s query in its joint space (the arm at the whole-arm base, if ``sc`` names one)."""
    return joint_reference_module.joint_reference(JointSpace(JointSpace.placed(sc)), cells)


def at_base(sc, base):
    """``sc`` with the arm at ``base`` for the hand and the whole arm alike."""
    return dataclasses.replace(sc, arm=sc.arm.at(base), whole_arm_base_xy_m=None)


def hand_at(base, angle_deg, r=0.5):
    a = math.radians(angle_deg)
    return (base[0] + r * math.cos(a), base[1] + r * math.sin(a))


def empty_map(base=(0.0, 0.0), start=None, goal=None, limits=None, obstacles=()):
    sc = load_scenario("circles")
    return dataclasses.replace(at_base(sc, base), obstacles=tuple(obstacles), start=start or sc.start,
                               goal=goal or sc.goal, joint_limits_rad=limits)


def assert_path_free(sc, ref: JointReference):
    """Every move sampled at SAMPLES_PER_MOVE configurations, all valid (exact test); ends are IK configurations."""
    assert ref.found and ref.path.shape[0] >= 2
    sc = sc.for_whole_arm()  # where the joint space stands the arm
    space, validity = JointSpace(sc), ArmValidity(sc)
    t = np.linspace(0.0, 1.0, SAMPLES_PER_MOVE)
    for a, b in zip(ref.path[:-1], ref.path[1:]):
        q = space.interpolate(np.repeat(a[None], t.size, axis=0), np.repeat(b[None], t.size, axis=0), t)
        assert validity.valid(q).all(), f"the move {a} -> {b} collides"
    for q, point, name, branch in ((ref.path[0], sc.start, "start", ref.start_branch),
                                   (ref.path[-1], sc.goal, "goal", ref.goal_branch)):
        configs, branches = space.end_states(point, name)
        assert np.allclose(q, configs[branches.index(branch)], atol=1e-12, rtol=0)
        assert validity.valid(q[None])[0]
    lengths = space.edge_length(ref.path[:-1], ref.path[1:])
    assert ref.cost_rad == pytest.approx(float(lengths.sum()), rel=1e-9)


def best_straight(sc, ref: JointReference) -> float:
    space = JointSpace(sc)
    return min(float(space.edge_length(s[None], g[None])[0]) for s in ref.start_configs for g in ref.goal_configs)


# ---- the path ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name, whole", [("circles", False), ("circles", True), ("squares", True)])
def test_path_is_free_under_dense_sampling(name, whole):
    sc = load_scenario(name)
    sc = JointSpace.placed(sc) if whole else at_base(sc, sc.arm.base_xy_m)  # whole-arm problems' base, or the hand's
    ref = joint_reference(sc, 256)
    assert JointSpace(sc).arm.base_xy_m == (load_scenario(name).whole_arm_base_xy_m if whole else sc.arm.base_xy_m)
    assert_path_free(sc, ref)
    assert ref.joined and ref.reason == ""
    assert ref.reached()[tuple(np.floor((ref.path[1] - ref.lower_rad) / ref.resolution_rad).astype(int))]


def test_grid_moves_are_certified_by_the_two_sided_bound():
    """Every grid move of a returned path satisfies c(a) + c(b) > B for both links (the docstring's condition)."""
    sc = load_scenario("squares").for_whole_arm()
    ref = joint_reference(sc, 128)
    assert ref.cost_rad == JointSpace(JointSpace.placed(load_scenario("squares"))).reference(128).cost_rad  # same base
    inner = ref.path[1:-1]
    c1, c2, _, _ = ArmValidity(sc).clearance(inner)
    dq = JointSpace(sc).displacement(inner[:-1], inner[1:])
    b1, b2 = motion_bounds(dq, sc.arm.l1_m, sc.arm.l2_m)
    assert np.all(c1[:-1] + c1[1:] > b1) and np.all(c2[:-1] + c2[1:] > b2)
    steps = np.rint(dq / np.array(ref.resolution_rad)).astype(int)
    assert {tuple(s) for s in steps} <= {tuple(m) for m in MOVES}


@pytest.mark.parametrize("name, cells, limits", [("squares", 20, None), ("circles", 17, None),
                                                  ("circles", 16, ((-2.5, 3.0), (-1.0, 2.9)))])
def test_grid_moves_match_a_brute_force_loop(name, cells, limits):
    """The vectorised move table against a loop over every cell and move: both centres free, and for each link
    c(a) + c(b) > B(dq), with dq the short-way displacement of the two centres (not the offset times h)."""
    sc = dataclasses.replace(load_scenario(name).for_whole_arm(), joint_limits_rad=limits)
    space, validity = JointSpace(sc), ArmValidity(sc)
    h = (space.upper - space.lower) / cells
    axes = [space.lower[j] + (np.arange(cells) + 0.5) * h[j] for j in range(2)]
    q = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
    c1, c2, _, _ = validity.clearance(q)
    free = validity.valid(q) & (c1 > 0) & (c2 > 0)
    nbr, ok = grid_moves(free.reshape(cells, cells), c1.reshape(cells, cells), c2.reshape(cells, cells), h,
                         sc.arm.l1_m, sc.arm.l2_m, space.periodic)
    expected = np.zeros_like(ok)
    for i in range(cells):
        for j in range(cells):
            a = i * cells + j
            for k, (di, dj) in enumerate(MOVES):
                ti, tj = i + di, j + dj
                if space.periodic:
                    ti, tj = ti % cells, tj % cells
                elif not (0 <= ti < cells and 0 <= tj < cells):
                    continue
                b = ti * cells + tj
                assert nbr[a, k] == b
                b1, b2 = motion_bounds(space.displacement(q[a], q[b]), sc.arm.l1_m, sc.arm.l2_m)
                expected[a, k] = free[a] and free[b] and c1[a] + c1[b] > b1 and c2[a] + c2[b] > b2
    assert 0 < expected.sum() < expected.size
    assert np.array_equal(ok, expected)


def test_the_two_sided_bound_holds_along_moves():
    """The lemma the certificate rests on: along q_a + t dq, link i's clearance >= (c_i(a) + c_i(b) - B_i) / 2."""
    sc = load_scenario("squares").for_whole_arm()
    space, validity = JointSpace(sc), ArmValidity(sc)
    rng = np.random.default_rng(11)
    a = space.sample_uniform(rng, 200)
    b = space.interpolate(a, a + rng.normal(scale=0.3, size=a.shape), np.ones(len(a)))
    dq = space.displacement(a, b)
    bounds = motion_bounds(dq, sc.arm.l1_m, sc.arm.l2_m)
    ca, cb = validity.clearance(a), validity.clearance(b)
    t = np.linspace(0.0, 1.0, 2001)
    for e in range(len(a)):
        qt = space.interpolate(np.repeat(a[e][None], t.size, 0), np.repeat(b[e][None], t.size, 0), t)
        ct = validity.clearance(qt)
        for link in range(2):
            assert ct[link].min() >= (ca[link][e] + cb[link][e] - bounds[link][e]) / 2 - 1e-12


# ---- cost in free space ------------------------------------------------------------------------


def test_move_factor_of_square_cells():
    assert move_factor((0.1, 0.1)) == pytest.approx(1.0 / math.cos(math.atan(0.5) / 2.0), rel=1e-12)
    assert move_factor((0.1, 0.1)) == pytest.approx(1.0275, abs=5e-5)
    assert move_factor((0.1, 0.3)) > move_factor((0.1, 0.1))  # unequal sides widen the gaps


def hand_of(q):
    from scara.geometry.links import link_points

    return tuple(float(v) for v in link_points(np.array(q, dtype=float), empty_map().arm)[2])


@pytest.mark.parametrize("start, goal", [
    (hand_at((0, 0), 90.0, 0.5), hand_at((0, 0), -30.0, 0.3)),
    (hand_at((0, 0), 10.0, 0.5), hand_at((0, 0), 200.0, 0.3)),
    (hand_of((0.3, 1.0)), hand_of((2.9, 2.077))),  # a move at 22.5 deg, where an 8-connected grid is 8 % long
    (hand_of((-2.0, 0.5)), hand_of((0.6, 1.577))),
])
def test_free_space_cost_is_the_straight_torus_distance_within_the_factor(start, goal):
    sc = empty_map(start=start, goal=goal)
    ref = joint_reference(sc, 256)
    straight = best_straight(sc, ref)
    h = max(ref.resolution_rad)
    assert ref.found and ref.free.all()
    # Lower bound: no path is shorter than the flat torus geodesic. Upper: the factor, plus a cell at each end.
    assert straight - 1e-12 <= ref.cost_rad <= ref.factor * straight + (1 + ref.factor) * math.sqrt(2) * h
    assert_path_free(sc, ref)


def test_wrap_around_the_shortest_path_crosses_q1_pi():
    """Elbow-down configurations at q1 = 170 deg and -170 deg: the short way crosses q1 = +-pi."""
    start, goal = wrap_query()
    sc = empty_map(start=start, goal=goal)
    ref = joint_reference(sc, 128)
    straight = best_straight(sc, ref)
    assert straight < math.radians(25.0)  # the short way round; the long way is over 6 rad
    assert ref.cost_rad <= ref.factor * straight + 4 * max(ref.resolution_rad)
    jumps = np.abs(np.diff(ref.path[:, 0]))
    assert jumps.max() > math.pi  # a move across q1 = +-pi, written in [-pi, pi)
    assert_path_free(sc, ref)


def wrap_query():
    """Hand positions whose elbow-down q1 is 170 deg and -170 deg (r = 0.5 m; q1 = theta - 36.2 deg)."""
    sc = empty_map()
    l1, l2, r = sc.arm.l1_m, sc.arm.l2_m, 0.5
    q2 = math.acos((r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2))
    off = math.degrees(math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2)))
    return hand_at((0, 0), 170.0 + off, r), hand_at((0, 0), -170.0 + off, r)


# ---- box limits --------------------------------------------------------------------------------


def test_box_limits_the_path_never_leaves_them():
    start, goal = wrap_query()
    limits = ((math.radians(-175.0), math.radians(175.0)), (0.0, math.radians(175.0)))
    sc = empty_map(start=start, goal=goal, limits=limits)
    ref = joint_reference(sc, 128)
    assert ref.topology == "box" and ref.found
    lo, hi = np.array(limits).T
    assert np.all(ref.path >= lo) and np.all(ref.path <= hi)
    assert np.abs(np.diff(ref.path, axis=0)).max() < 3 * max(ref.resolution_rad)  # no jump across +-pi
    assert ref.cost_rad > math.radians(330.0)  # the long way round: the short one leaves the limits
    assert_path_free(sc, ref)  # validity includes the limits


# ---- no motion ---------------------------------------------------------------------------------


def walls(both=True):
    """Walls 2 mm thick along the x axis, from 0.03 m to 0.7 m each side of a base at the origin (r_min = 0.05,
    r_max = 0.65). Thin, so that a grid move that skipped the certificate could jump them (it does)."""
    right = Rectangle((0.365, 0.0), (0.67, 0.002))
    left = Rectangle((-0.365, 0.0), (0.67, 0.002))
    return (right, left) if both else (right,)


def test_separated_hand_space_has_no_motion():
    """The hand is a point of the arm, always 0.05 to 0.65 m from the base. The two walls cover the x axis over
    that whole range, so the hand's free set falls in two pieces (y > 0, y < 0), and no motion joins a start
    above to a goal below, whatever the grid. The reference must agree (a wrongly certified move would cross)."""
    sc = empty_map(start=(0.0, 0.4), goal=(0.1, -0.4), obstacles=walls())
    ref = joint_reference(sc, 64)
    assert len(ref.start_configs) == 2 and len(ref.goal_configs) == 2  # the ends are fine: it is the space
    assert not ref.found and not ref.joined and ref.cost_rad == math.inf
    assert ref.path.shape == (0, 2) and "no certified path" in ref.reason
    assert ref.free.any()


def test_one_wall_leaves_a_motion():
    """The control: with one wall the free hand set is one piece, and the reference finds a motion."""
    sc = empty_map(start=(0.0, 0.4), goal=(0.1, -0.4), obstacles=walls(both=False))
    ref = joint_reference(sc, 64)
    assert_path_free(sc, ref)


def test_no_valid_end_configuration_is_not_found_with_a_reason():
    """Squares at the hand-space base: both branches of the start put a link through square 3."""
    sc = load_scenario("squares")
    sc = at_base(sc, sc.arm.base_xy_m)
    ref = joint_reference(sc, 16)
    assert not ref.found and ref.cost_rad == math.inf and len(ref.start_configs) == 0
    assert "no configuration of the start" in ref.reason


# ---- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize("cells", [7, 0, -8, 16.0, True, "64", None])
def test_bad_cells(cells):
    with pytest.raises(ValueError, match="cells"):
        joint_reference(load_scenario("circles"), cells)
    with pytest.raises(ValueError, match="cells"):
        JointSpace(load_scenario("circles")).reference(cells)


def test_base_in_an_obstacle():
    sc = empty_map(obstacles=(Circle((0.0, 0.0), 0.1),))
    with pytest.raises(BaseInObstacleError):  # refused when the space is made
        JointSpace(sc)


# ---- the base study and the rule ---------------------------------------------------------------

WINDOW = ((0.0, 0.1), (0.35, 0.45))


@pytest.fixture(scope="module")
def tiny_study():
    sc = load_scenario("circles")
    return sc, base_study(sc, cells=32, window_m=WINDOW)


def test_study_rows_are_consistent(tiny_study):
    sc, table = tiny_study
    assert list(table.columns) == COLUMNS and len(table) == 5 * 5
    assert np.allclose(table[["x_m", "y_m"]].to_numpy(), base_grid(WINDOW))
    ends = np.array([sc.start, sc.goal])
    for _, row in table.iterrows():
        r = np.hypot(*(ends - [row.x_m, row.y_m]).T)
        assert row.reachable == bool(np.all((r >= 0.05 - 1e-12) & (r <= 0.65 + 1e-12)))
        assert row.clear == bool(sc.clearance(np.array([row.x_m, row.y_m])) >= 0.05 - 1e-9)
        if not (row.reachable and row.clear):
            assert not row.found and math.isnan(row.cost_rad)
            continue
        again = joint_reference(at_base(sc, (row.x_m, row.y_m)), 32)
        assert row.found == again.found and row.cost_rad == again.cost_rad
        assert math.isfinite(row.cost_rad) == row.found
    assert table.clear.any() and (~table.clear).any() and table.found.any()


@pytest.mark.parametrize("name, bases", [("circles", ((0.05, 0.45), (0.2, 0.15))),  # found, and not
                                         ("squares", ((0.75, 0.45), (0.8, 0.7)))])
def test_a_base_is_evaluated_where_it_stands(name, bases):
    """A study row's reference is the one from its base, even on a map whose file names a whole-arm base elsewhere."""
    from scara.planning.joint.base_placement import evaluate_base

    sc = load_scenario(name)
    assert sc.whole_arm_base_xy_m is not None
    for base in bases:
        row = evaluate_base(sc, base, cells=32)
        assert row["reachable"] and row["clear"]
        ref = joint_reference(at_base(sc, base), 32)
        assert row["found"] == ref.found and row["cost_rad"] == ref.cost_rad
        assert row["cost_rad"] != joint_reference(sc, 32).cost_rad  # not the named whole-arm base's


def test_rule_picks_the_minimum(tiny_study):
    sc, table = tiny_study
    chosen = place_whole_arm_base(sc, coarse_cells=32, full_cells=64, window_m=WINDOW, table=table)
    factor = move_factor((2 * math.pi / 32,) * 2)
    order = rank_whole_arm(table, sc.arm.base_xy_m, factor)
    cand = table[table.clear & table.found]
    first = table.loc[order[0]]
    # The first choice is within the grid's resolution of the cheapest, and the nearest such to the hand base.
    assert first.cost_rad <= cand.cost_rad.min() * factor
    near = cand[cand.cost_rad <= cand.cost_rad.min() * factor]
    d = np.hypot(near.x_m - sc.arm.base_xy_m[0], near.y_m - sc.arm.base_xy_m[1])
    assert math.isclose(math.hypot(first.x_m - sc.arm.base_xy_m[0], first.y_m - sc.arm.base_xy_m[1]), d.min(),
                        abs_tol=1e-9)
    taken = table.loc[order[len(chosen.rejected)]]
    assert chosen.base_xy_m == (taken.x_m, taken.y_m)
    assert chosen.coarse_cost_rad == taken.cost_rad and chosen.reference.found
    assert f"({taken.x_m:g}, {taken.y_m:g}) m" in chosen.reason and f"{chosen.full_cost_rad:.4f} rad" in chosen.reason


def test_rule_ties_go_to_the_nearest_then_x_then_y():
    rows = [(0.0, 0.0, 1.0), (0.3, 0.0, 1.0), (0.1, 0.1, 1.0 + 1e-12), (0.1, -0.1, 1.0), (0.5, 0.5, 0.9),
            (0.9, 0.9, math.inf)]
    table = pd.DataFrame([dict(x_m=x, y_m=y, reachable=True, clear=True, found=math.isfinite(c), cost_rad=c)
                          for x, y, c in rows])
    table.loc[len(table)] = dict(x_m=0.2, y_m=0.2, reachable=True, clear=False, found=True, cost_rad=0.1)
    order = [tuple(table.loc[i, ["x_m", "y_m"]]) for i in rank_whole_arm(table, (0.1, 0.0), 1.0 + 1e-9)]
    # Cost 0.9 first (inf: no motion; the cheap unclear base: never). Then the cost-1 tie (1 + 1e-12 within it):
    # (0, 0), (0.1, -0.1) and (0.1, 0.1) are 0.1 m from the hand-space base, (0.3, 0) 0.2 m; then x, then y.
    assert order == [(0.5, 0.5), (0.0, 0.0), (0.1, -0.1), (0.1, 0.1), (0.3, 0.0)]
    # With a 20 % resolution, 0.9 and 1.0 tie: the nearest to the hand-space base goes first.
    order = [tuple(table.loc[i, ["x_m", "y_m"]]) for i in rank_whole_arm(table, (0.1, 0.0), 1.2)]
    assert order[:2] == [(0.0, 0.0), (0.1, -0.1)] and (0.5, 0.5) in order


def test_a_map_with_no_whole_arm_base_says_so():
    """The walls map, one base (the origin, 3 cm from the walls: clear for a 1 cm clearance), no motion from it
    (the separation argument above): the result says so, with the counts."""
    sc = empty_map(start=(0.0, 0.4), goal=(0.1, -0.4), obstacles=walls())
    result = place_whole_arm_base(sc, coarse_cells=32, full_cells=64, window_m=((-0.01, 0.01), (-0.01, 0.01)),
                                  clearance_m=0.01)
    assert len(result.table) == 1 and bool(result.table.clear.iloc[0]) and not result.table.found.iloc[0]
    assert result.base_xy_m is None and math.isnan(result.full_cost_rad) and result.reference is None
    assert "Of the 1 bases in reach of start and goal, 1 are clear and from 0 the 32-cell reference" in result.reason
    assert "admits no whole-arm base" in result.reason


@pytest.mark.parametrize("name", ["circles", "squares"])
def test_scenario_files_whole_arm_reason_states_the_references_costs(name):
    """The files' [base.whole_arm] reason quotes the costs that the references give at that base today."""
    from scara.planning.joint.base_placement import COARSE_CELLS, FULL_CELLS

    sc = load_scenario(name)
    assert sc.whole_arm_base_xy_m is not None
    moved = sc.for_whole_arm()
    coarse, full = joint_reference(moved, COARSE_CELLS), joint_reference(moved, FULL_CELLS)
    assert coarse.found and full.found
    assert make_problem(sc, "joint").optimum.value == full.cost_rad  # the joint problem's optimum oracle
    assert f"picks ({sc.whole_arm_base_xy_m[0]:g}, {sc.whole_arm_base_xy_m[1]:g}) m" in sc.whole_arm_reason
    assert f"{coarse.cost_rad:.4f} rad on {COARSE_CELLS} cells" in sc.whole_arm_reason
    assert f"{full.cost_rad:.4f} rad on {FULL_CELLS}" in sc.whole_arm_reason
