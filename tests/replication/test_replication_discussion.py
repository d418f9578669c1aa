"""The tables of notebook 6 (:mod:`scara.replication.discussion`), against hand-made inputs and second derivations."""

import importlib
import math
import re

import numpy as np
import pandas as pd
import pytest

import scara
from scara.model.dynamics import PAPER_PRINTED_COEFFICIENTS, model_coefficients
from scara.planning.hand.base_placement import place_base
from scara.replication import discussion

MAPS = {name: scara.load_scenario(name) for name in ("circles", "squares")}


def test_reach_table_against_the_annulus():
    """The arccos argument of eq. (2) exceeds 1 exactly where the point lies beyond L1 + L2 from the origin."""
    reach = discussion.reach_table(MAPS)
    assert len(reach) == 4
    for _, row in reach.iterrows():
        r = math.hypot(row["x [m]"], row["y [m]"])
        assert row["r from origin [m]"] == round(r, 4)
        assert (row["eq. (2) arccos argument"] > 1) == (r > scara.PAPER_ARM.r_max_m)
        assert row["reachable from origin"] == (scara.PAPER_ARM.r_min_m <= r <= scara.PAPER_ARM.r_max_m)


def test_obvious_bases_and_their_verdicts():
    bases = discussion.obvious_bases(MAPS["squares"])
    assert len(bases) == 8 and bases[-1] == ("our base", MAPS["squares"].arm.base_xy_m)
    placements = discussion.base_placement_table(MAPS)
    assert len(placements) == 15  # the circles' midpoint of start and goal is the centre of the map: dropped once
    inside = placements[placements["base in obstacle"]]
    for _, row in inside.iterrows():
        assert MAPS[row["map"]].clearance(np.array(row["base [m]"])) < 0
    ok = placements[placements["verdict"] == "ok"]
    assert (ok["path with reach limits [m]"] == ok["optimum without limits [m]"]).all()


def test_base_search_table_lists_the_rule_s_top_candidates():
    placements = {name: place_base(sc) for name, sc in MAPS.items()}
    table = discussion.base_search_table(placements, top=3)
    assert len(table) == 6 and list(table["rank"]) == [1, 2, 3] * 2
    for name, placement in placements.items():
        rows = table[table["map"] == name]
        assert rows.iloc[0]["base [m]"] == placement.base_xy_m == MAPS[name].arm.base_xy_m
        assert (rows["grid points searched"] == len(placement.candidates)).all()


def test_eq1_statistics_are_seeded_and_ours_is_exact():
    a = discussion.eq1_error_statistics(n_configs=2000, seed=1)
    b = discussion.eq1_error_statistics(n_configs=2000, seed=1)
    assert a.table.equals(b.table) and np.array_equal(a.hand_error_m, b.hand_error_m)
    assert a.table.loc[2, "max error [rad]"] < 1e-9
    assert a.table.loc[1, "correct (< 1e-9 rad) %"] + a.table.loc[1, "off by pi %"] == pytest.approx(100)
    assert a.hand_error_over_1mm_pct == pytest.approx(100 * np.mean(a.hand_error_m > 1e-3))


def test_eq1_example_by_hand():
    """t = (0.7, 0.9) rad: printed eq. (1) gives 1.50 rad (README, discrepancy 2); the hand from plain trigonometry."""
    ex = discussion.eq1_example()
    l1, l2 = scara.PAPER_ARM.l1_m, scara.PAPER_ARM.l2_m
    hand = (l1 * math.cos(0.7) + l2 * math.cos(1.6), l1 * math.sin(0.7) + l2 * math.sin(1.6))
    assert ex.hand_xy_m == pytest.approx(hand, abs=1e-12)
    assert ex.ours_q1_rad == pytest.approx(0.7, abs=1e-12) and round(ex.printed_q1_rad, 2) == 1.50
    g1, g2, err = discussion.eq1_error_grid()
    assert g1.shape == g2.shape == err.shape == (181, 361) and (err >= 0).all() and (err <= math.pi + 1e-12).all()


def test_coefficient_table_marks_exactly_the_two_misprints():
    table = discussion.coefficient_table()
    model = model_coefficients(scara.PAPER_ARM)  # hand-written, independent of the sympy derivation
    expected = [k for k, v in PAPER_PRINTED_COEFFICIENTS.items() if abs(v - model[k]) >= 1e-3]
    assert list(table.loc[table["misprint"], "term"]) == expected == ["tau1_S2_q1d_q2d", "tau1_S2_q2d2"]


def test_misprint_speed_ratios_from_a_hand_made_table():
    rows = [{"map": m, "timing": t, "torque": "two misprints only", "joint": 1, "max error [N m]": e}
            for m, t, e in (("circles", "as timed", 0.5), ("circles", "4x faster", 8.0),
                            ("squares", "as timed", 0.25), ("squares", "4x faster", 3.0))]
    rows.append({"map": "circles", "timing": "as timed", "torque": "truncation only", "joint": 1, "max error [N m]": 9.0})
    assert list(discussion.misprint_speed_ratios(pd.DataFrame(rows))) == [16.0, 12.0]


def test_circle_overlap_by_hand():
    """Radius 0.2 m, centres 0.2 m apart: the circles cross at x = 0.4 m, y = 0.4 +- sqrt(0.2^2 - 0.1^2) m."""
    ov = discussion.circle_overlap(*MAPS["circles"].obstacles)
    assert ov.centre_distance_m == pytest.approx(0.2) and ov.radius_sum_m == pytest.approx(0.4)
    assert ov.half_chord_m == pytest.approx(math.sqrt(0.03)) and ov.lens_in_both
    assert ov.union_x_m == pytest.approx((0.1, 0.7))
    apart = discussion.circle_overlap(scara.Circle((0.0, 0.0), 0.1), scara.Circle((0.15, 0.0), 0.1))
    assert apart.half_chord_m == pytest.approx(math.sqrt(0.01 - 0.075**2)) and apart.lens_in_both


def test_paper_lengths_below_the_optimum_must_collide():
    optimum = {name: scara.shortest_path(sc) for name, sc in MAPS.items()}
    table = discussion.paper_length_table(MAPS, optimum)
    assert list(table["shorter than optimum: must collide"]) == [True, True, False, False]
    assert table.loc[0, "straight line [m]"] == pytest.approx(0.6)  # (0.4, 0.7) to (0.4, 0.1)


def _runs(rows):
    cols = ["map", "n", "k", "edge_check", "seed", "found", "length_m", "colliding", "depth_m", "shorter_than_optimum",
            "path"]
    return pd.DataFrame([dict(zip(cols, r)) for r in rows])


HAND_RUNS = _runs([
    ("circles", 100, 10, "exact", 0, True, 1.0, False, 0.0, False, None),
    ("circles", 100, 10, "exact", 1, True, 0.95, False, 0.0, False, None),
    ("circles", 100, 10, "exact", 2, False, math.inf, False, math.nan, False, None),
    ("circles", 100, 10, "nodes-only", 0, True, 0.9, True, 0.004, False, None),
    ("circles", 100, 10, "nodes-only", 1, True, 0.8, True, 0.010, True, None),
    ("circles", 100, 10, "nodes-only", 2, True, 0.97, False, 0.0, False, None),
])


def test_prm_length_table_from_hand_made_runs():
    optimum = {"circles": scara.shortest_path(MAPS["circles"])}
    table = discussion.prm_length_table(HAND_RUNS, optimum)
    assert list(table["found"]) == [2, 3] and list(table["colliding"]) == [0, 2]
    assert list(table["shortest_m"]) == [0.95, 0.8] and list(table["mean_m"]) == pytest.approx([0.975, 0.89])
    assert math.isnan(table.loc[0, "shortest colliding [m]"]) and table.loc[1, "shortest colliding [m]"] == 0.8
    rates = scara.replication.experiments.summarize_collision_runs(HAND_RUNS)
    assert list(rates["runs"]) == [3, 3] and list(rates["found"]) == [2, 3]
    assert rates.loc[1, "colliding_%"] == pytest.approx(200 / 3) and rates.loc[1, "median_depth_mm"] == pytest.approx(7.0)
    assert list(rates["shorter_than_optimum"]) == [0, 1]


def test_long_edge_table_from_hand_made_runs():
    runs = HAND_RUNS[HAND_RUNS["found"]]
    table = discussion.long_edge_table(runs)
    assert list(table["edge_check"]) == ["exact", "nodes-only"] and list(table["runs"]) == [2, 3]
    assert list(table["colliding"]) == [0, 2] and list(table["shortest [m]"]) == [0.95, 0.8]
    assert list(table["median [m]"]) == [0.975, 0.9] and list(table["deepest penetration [mm]"]) == [0.0, 10.0]


def test_thin_circles_by_hand():
    """Radius 0.1 m: the circles touch at (0.4, 0.4) only, so the straight line from (0.4, 0.7) to (0.4, 0.1) is free."""
    opt = discussion.thin_circle_optima(MAPS["circles"], radii_m=(0.1, 0.1001))
    assert opt[0.1] == pytest.approx(0.6, abs=1e-12)
    assert 0.6 < opt[0.1001] < scara.shortest_path(MAPS["circles"]).length_m


def test_gap_and_paths_through_it():
    gap = discussion.gap_between(MAPS["squares"].obstacles[0], MAPS["squares"].obstacles[2])
    assert gap.x_m == pytest.approx((0.34841, 0.366255)) and round(gap.width_mm, 3) == 17.845
    assert gap.y_m == pytest.approx((0.45, 0.7))
    mouth = gap.across(0.55)
    assert (mouth.from_xy_m, mouth.to_xy_m) == (MAPS["squares"].passage.from_xy_m, MAPS["squares"].passage.to_xy_m)
    mid = sum(gap.x_m) / 2
    assert mouth.crosses([[mid, 0.8], [mid, 0.3]])  # straight down through it
    assert not mouth.crosses([[0.2, 0.8], [0.2, 0.3]])  # down to its left
    assert not mouth.crosses([[mid, 0.8], [mid, 0.6]])  # stops above y = 0.55
    assert not mouth.crosses([[0.1, 0.55], [0.3, 0.55]])  # along the line, left of the gap
    assert mouth.crosses([[0.1, 0.8], [mid, 0.55], [0.6, 0.2]])  # a vertex on the line, inside the gap
    with pytest.raises(ValueError, match="y_m"):
        gap.across(0.3)


def test_gap_usage_counts_the_paths_through_the_passage():
    """Two of three found exact runs at n = 100 go through (one touches the passage's end), the nodes-only run and
    the run at n = 1000 are not counted: the counts and mean lengths by hand."""
    mouth = MAPS["squares"].passage
    x0, x1 = mouth.from_xy_m[0], mouth.to_xy_m[0]
    through, touching, around = [[0.36, 0.8], [0.36, 0.3]], [[x0, 0.8], [x0, 0.55], [0.2, 0.2]], [[0.2, 0.8], [0.2, 0.3]]
    rows = [("squares", "exact", 100, True, through, 0.5), ("squares", "exact", 100, True, touching, 0.7),
            ("squares", "exact", 100, True, around, 0.9), ("squares", "exact", 100, False, None, np.nan),
            ("squares", "nodes-only", 100, True, through, 0.1), ("squares", "exact", 1000, True, around, 0.8)]
    runs = pd.DataFrame(rows, columns=["map", "edge_check", "n", "found", "path", "length_m"])
    table = discussion.gap_usage_table(runs, mouth, n_values=(100,))
    assert table.to_dict("records") == [{"n": 100, "runs": 4, "found": 3, "through the gap": 2,
                                         "through the gap [%]": 66.67, "mean length through the gap [m]": 0.6,
                                         "mean length around [m]": 0.9}]
    assert x1 > 0.36 > x0


def test_collision_examples_pick_the_shortest_colliding_run_and_its_exact_twin():
    runs = _runs([
        ("squares", 1000, 10, "exact", 0, True, 0.85, False, 0.0, False, "e0"),
        ("squares", 1000, 10, "exact", 1, True, 0.84, False, 0.0, False, "e1"),
        ("squares", 1000, 10, "nodes-only", 0, True, 0.83, True, 0.001, False, "n0"),
        ("squares", 1000, 10, "nodes-only", 1, True, 0.82, True, 0.002, False, "n1"),
        ("squares", 1000, 10, "nodes-only", 2, True, 0.80, False, 0.0, True, "n2"),
    ])
    ok, hit = discussion.collision_examples(runs)["squares"]
    assert hit["path"] == "n1" and ok["path"] == "e1"


def test_open_choices_name_real_places():
    """Every dotted name in "where it is set" exists: a module, or an attribute of one."""
    table = discussion.open_choices_table(MAPS["circles"], MAPS["squares"])
    names = {m for cell in table["where it is set"] for m in re.findall(r"scara(?:\.\w+)+", cell)}
    assert len(names) >= 8
    for name in names:
        parts = name.split(".")
        for cut in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:cut]))
            except ModuleNotFoundError:
                continue
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
            break
        else:  # pragma: no cover - would mean not even "scara" imports
            raise AssertionError(name)
        assert obj is not None, name
    for cell in table["where it is set"]:
        for path in re.findall(r"data/scenarios/\S+", cell):
            assert list(scara.paths.ROOT.glob(path)), path
