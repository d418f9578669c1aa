"""The base-placement rule of the scenario files (README, discrepancy 1), carried out by
:func:`scara.planning.hand.base_placement.place_base`.

Checked against: the bases written in both bundled scenario files; the
circles map's mirror symmetry (every candidate and its mirror image must tie
exactly, which sampled margins would not); dense sampling of each path (the
exact distance range must bracket the sampled one, within the sampling
error); a brute-force scan of the search region; and a small map whose
answer is worked out by hand.
"""

import dataclasses
import math

import numpy as np
import pytest

import scara
from scara.planning.hand.base_placement import (CLEARANCE_M, CLEARANCE_TOL_M, TIE_TOL_M, path_distance_range,
                                                place_base, reach_margin_m, search_region)
from scara.planning.hand.reference import Arc, ReferencePath, Segment


@pytest.fixture(scope="module")
def bundled():
    return {name: (scara.load_scenario(name), place_base(scara.load_scenario(name))) for name in ("circles", "squares")}


def test_rule_reproduces_the_bases_of_both_scenario_files(bundled):
    for name, (sc, placement) in bundled.items():
        assert placement.base_xy_m == sc.arm.base_xy_m, name
    assert bundled["circles"][1].base_xy_m == (-0.05, 0.4)
    assert bundled["squares"][1].base_xy_m == (0.75, 0.6)


def test_circles_tie_with_the_mirror_image_and_the_left_one_wins(bundled):
    table = bundled["circles"][1].candidates
    first, second = table.iloc[0], table.iloc[1]
    assert (first["x_m"], first["y_m"]) == (-0.05, 0.4) and (second["x_m"], second["y_m"]) == (0.85, 0.4)
    assert abs(first["margin_m"] - second["margin_m"]) <= TIE_TOL_M
    assert first["margin_m"] == pytest.approx(0.1, abs=1e-12)  # 0.15 m from the base to the circle, less 0.05 m
    assert table["ties_winner"].sum() == 2  # nobody else ties
    assert table.iloc[2]["margin_m"] < first["margin_m"] - 0.01


def _mirrored(path: ReferencePath, x0: float = 0.4) -> ReferencePath:
    """The mirror image of an exact path about the line x = x0."""
    def flip(p):
        return (2 * x0 - p[0], p[1])

    pieces = tuple(Segment(flip(q.p), flip(q.q)) if isinstance(q, Segment)
                   else Arc(flip(q.center), q.radius, math.pi - q.theta0_rad, -q.sweep_rad) for q in path.pieces)
    return ReferencePath(path.found, path.length_m, pieces)


def test_mirror_images_tie_on_the_symmetric_circles_map(bundled):
    """The circles map is symmetric about x = 0.4 m: each grid point (i/20, y) has its mirror ((16 - i)/20, y).

    Exact margins (from segments and arcs) of mirror-image paths agree to
    rounding; margins from sampled points would differ by the sampling
    error. Where they do not agree, the solver returned the same side's path
    for both bases (two equally short paths, both in reach: the module
    docstring's "equally short paths"); then the mirror image of the other
    base's path, which is just as short, must give the other margin, and
    such bases must lie far below the top.
    """
    sc, placement = bundled["circles"]
    table = placement.candidates.set_index(["x_m", "y_m"])
    winner_margin = placement.candidates.iloc[0]["margin_m"]
    agree = ambiguous = 0
    for (x, y), row in table.iterrows():
        mirror = ((16 - round(x * 20)) / 20, y)
        assert mirror in table.index, (x, y)
        other = table.loc[mirror]
        assert row["clear"] == other["clear"] and row["path_found"] == other["path_found"]
        if not row["path_found"]:
            continue
        assert abs(row["path_length_m"] - other["path_length_m"]) < 1e-12
        if abs(row["margin_m"] - other["margin_m"]) < 1e-12:
            agree += 1
            continue
        ambiguous += 1
        here = dataclasses.replace(sc, arm=sc.arm.at((x, y)))
        there = dataclasses.replace(sc, arm=sc.arm.at(mirror))
        assert reach_margin_m(_mirrored(scara.shortest_path(there)), here.arm) == pytest.approx(other["margin_m"], abs=1e-12)
        assert max(row["margin_m"], other["margin_m"]) < winner_margin / 2
    assert agree > 100 and ambiguous == 14  # 7 mirror pairs: the module docstring's count


def test_exact_distance_range_brackets_dense_sampling(bundled):
    """The exact range of each top candidate's path against points every 0.01 mm along it."""
    for sc, placement in bundled.values():
        for _, c in placement.candidates.head(6).iterrows():
            moved = dataclasses.replace(sc, arm=sc.arm.at((c["x_m"], c["y_m"])))
            ref = scara.shortest_path(moved)
            r = np.hypot(*(ref.points(step_m=1e-5) - [c["x_m"], c["y_m"]]).T)
            assert c["path_r_min_m"] <= r.min() + 1e-12 and r.min() - c["path_r_min_m"] < 1e-8
            assert c["path_r_max_m"] >= r.max() - 1e-12 and c["path_r_max_m"] - r.max() < 1e-8
            assert c["margin_m"] == pytest.approx(reach_margin_m(ref, moved.arm), abs=0)


def test_every_clear_candidate_is_clear_and_no_other_is_ranked(bundled):
    for sc, placement in bundled.values():
        table = placement.candidates
        clear = table["clear"]
        assert (table.loc[clear, "clearance_m"] >= CLEARANCE_M - CLEARANCE_TOL_M).all()
        assert (table.loc[~clear, "clearance_m"] < CLEARANCE_M - CLEARANCE_TOL_M).all()
        assert table.loc[~clear, "margin_m"].isna().all() and table.loc[~clear, "rank"].isna().all()
        ranked = table[table["rank"].notna()]
        assert list(ranked["rank"]) == list(range(1, len(ranked) + 1))  # best first
        assert (np.diff(ranked["margin_m"].to_numpy()) <= TIE_TOL_M).all()  # margins never grow down the table


def test_search_region_is_every_grid_point_that_reaches_start_and_goal(bundled):
    """Brute force over a grid far larger than the region."""
    for sc, placement in bundled.values():
        found = set(search_region(sc))
        assert found == set(zip(placement.candidates["x_m"], placement.candidates["y_m"]))
        for i in range(-40, 61):
            for j in range(-40, 61):
                base = (i / 20, j / 20)
                d = [math.dist(base, p) for p in (sc.start, sc.goal)]
                reaches = all(sc.arm.r_min_m - 1e-12 <= r <= sc.arm.r_max_m + 1e-12 for r in d)
                assert (base in found) == reaches, base


def test_grid_holds_the_exact_floats_of_the_decimal_literals(bundled):
    xs = set(bundled["circles"][1].candidates["x_m"])
    assert -0.05 in xs and 0.85 in xs and 0.4 in xs
    assert 3 * 0.05 not in xs  # 0.15000000000000002: i * 0.05 would miss the grid's floats


def test_squares_runner_up():
    placement = place_base(scara.load_scenario("squares"))
    second = placement.candidates.iloc[1]
    assert (second["x_m"], second["y_m"]) == (0.75, 0.55)
    assert placement.candidates.iloc[0]["margin_m"] - second["margin_m"] > 0.01


SYNTHETIC = """\
name = "synthetic"
description = "A straight query from (0.3, 0.4) to (0.5, 0.4) m and one small disc near the bottom edge."
start = [0.3, 0.4]
goal = [0.5, 0.4]
{no_obstacles}
[bounds]
x = [0.0, 0.8]
y = [0.0, 0.8]

[base]
position = [0.4, 0.2]
reason = "anywhere within reach: place_base ignores it"
{obstacles}
"""
DISC = """
[[obstacles]]
type = "circle"
center = [0.4, 0.0]
radius = 0.03
"""


def _synthetic(tmp_path, obstacles: str):
    path = tmp_path / "synthetic.toml"
    path.write_text(SYNTHETIC.format(obstacles=obstacles, no_obstacles="" if obstacles else "obstacles = []\n"))
    return scara.load_scenario(path)


def test_synthetic_map_known_by_hand(tmp_path):
    """Worked out by hand.

    The shortest path is the segment from (0.3, 0.4) to (0.5, 0.4). A base at
    (0.4, 0.4 +- h) is h from it and sqrt(0.01 + h^2) from its ends, so its
    margin is min(h - 0.05, 0.65 - sqrt(0.01 + h^2)), largest at h = 0.343 m;
    on the grid h = 0.35 m wins: 0.65 - sqrt(0.1325) = 0.2860 m (h = 0.30 m
    gives 0.25 m). A base off x = 0.4 m at the same h is farther from one
    end: (0.35, .) and (0.45, .) give 0.65 - sqrt(0.145) = 0.2692 m. The disc
    (centre (0.4, 0), radius 0.03 m) leaves (0.4, 0.05) 0.02 m clear and
    (0.35, 0.05), (0.45, 0.05) 0.041 m clear: none is 5 cm clear, so the
    winner is (0.4, 0.75), then (0.35, 0.75) and (0.45, 0.75) (tied, smaller
    x first).
    """
    sc = _synthetic(tmp_path, DISC)
    placement = place_base(sc)
    table = placement.candidates
    assert placement.base_xy_m == (0.4, 0.75)
    assert table.iloc[0]["margin_m"] == pytest.approx(sc.arm.r_max_m - math.sqrt(0.1325), abs=1e-12)
    assert [(r["x_m"], r["y_m"]) for _, r in table.iloc[1:3].iterrows()] == [(0.35, 0.75), (0.45, 0.75)]
    assert table.iloc[1]["margin_m"] == pytest.approx(sc.arm.r_max_m - math.sqrt(0.145), abs=1e-12)
    assert table.iloc[3]["margin_m"] < table.iloc[1]["margin_m"] - 0.01
    excluded = table.set_index(["x_m", "y_m"])
    for base in ((0.4, 0.05), (0.35, 0.05), (0.45, 0.05)):
        assert not excluded.loc[base, "clear"]
    assert excluded.loc[(0.4, 0.05), "clearance_m"] == pytest.approx(0.02)


def test_synthetic_tie_is_broken_by_the_smallest_y(tmp_path):
    """Without the disc, (0.4, 0.05) and (0.4, 0.75) are mirror images about y = 0.4 m and tie; the lower one wins."""
    sc = _synthetic(tmp_path, "")
    placement = place_base(sc)
    first, second = placement.candidates.iloc[0], placement.candidates.iloc[1]
    assert placement.base_xy_m == (0.4, 0.05)
    assert (second["x_m"], second["y_m"]) == (0.4, 0.75)
    assert abs(first["margin_m"] - second["margin_m"]) <= TIE_TOL_M and second["ties_winner"]


def test_path_distance_range_of_an_arc_and_a_segment():
    """By hand: a quarter circle of radius 0.1 m about (0.5, 0.5), seen from (0.5, 0.2)."""
    arc = Arc((0.5, 0.5), 0.1, -math.pi, math.pi / 2)  # from (0.4, 0.5) through (0.43, 0.43) to (0.5, 0.4)
    seg = Segment((0.5, 0.4), (0.7, 0.4))
    lo, hi = path_distance_range(ReferencePath(True, arc.length_m + seg.length_m, (arc, seg)), (0.5, 0.2))
    assert lo == pytest.approx(0.2)  # the arc's end (0.5, 0.4), which is also the segment's nearest point
    assert hi == pytest.approx(math.hypot(0.1, 0.3))  # the arc's start (0.4, 0.5), farther than the segment's (0.7, 0.4)
    lo, hi = path_distance_range(ReferencePath(True, arc.length_m, (arc,)), (0.5, 0.5))
    assert lo == pytest.approx(0.1) and hi == pytest.approx(0.1)  # from the centre
    with pytest.raises(ValueError):
        path_distance_range(ReferencePath(False, math.inf, ()), (0.0, 0.0))
