"""Experiment helpers: the dense collision verdict, the tables, the results index."""

import math

import numpy as np
import pandas as pd
import pytest

import scara
from scara.replication.experiments import (EDGE_CHECKS, FIGURE_RUNS, PAPER_TABLES, collides, collision_rates,
                                           dense_points, edge_check_panels, figure_plans, figure_runs_table, growth_table,
                                           timed_figure_run, paper_table_files, path_penetration_m, scenario_reach_table,
                                           shortest_path_reach_table, summarize_collision_runs, summarize_timings,
                                           timing_runs, torque_summary)

CIRCLES = scara.load_scenario("circles")


def test_dense_points_keep_vertices_and_spacing():
    path = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.05]])
    pts = dense_points(path, step_m=0.01)
    assert np.all(np.linalg.norm(np.diff(pts, axis=0), axis=1) <= 0.01 + 1e-15)
    for v in path:
        assert np.min(np.linalg.norm(pts - v, axis=1)) == 0.0


def test_penetration_of_a_chord_is_known():
    """A horizontal chord at height h through a circle of radius r is r - |h - cy| deep at its middle."""
    c = CIRCLES.obstacles[0]
    assert c.center == (0.3, 0.4) and c.radius == 0.2
    path = np.array([[0.05, 0.55], [0.3, 0.55]])  # 0.15 above the centre: 0.05 m deep at x = 0.3
    assert path_penetration_m(CIRCLES, path) == pytest.approx(0.05, abs=1e-9)
    assert collides(CIRCLES, path)
    # The exact shortest path touches the circle but does not enter it.
    ref = scara.shortest_path(CIRCLES)
    assert path_penetration_m(CIRCLES, ref.waypoints()) > 0  # straight joins of the arc cut it ...
    assert not collides(CIRCLES, ref.points(step_m=1e-5))  # ... the arc itself does not
    assert math.isclose(path_penetration_m(CIRCLES, [[0.4, 0.7], [0.45, 0.75]]), 0.0)


def test_leaving_the_reach_counts_as_a_collision():
    base = np.asarray(CIRCLES.arm.base_xy_m)
    path = np.array([base + [0.0, 0.2], base + [0.0, -0.2]])  # straight through the base
    assert path_penetration_m(CIRCLES, path) == pytest.approx(CIRCLES.arm.r_min_m, abs=1e-4)


def test_collision_rates_has_one_row_per_run_and_timing_tables_have_their_columns():
    sc = scara.load_scenario("squares")
    runs = collision_rates([sc], n_values=(100,), seeds=range(5), progress=False)
    assert len(runs) == 3 * 5
    assert list(runs["edge_check"].unique()) == ["exact", "discrete 5 cm", "nodes-only"]
    assert list(runs["seed"]) == list(range(5)) * 3
    assert {"map", "n", "k", "edge_check", "seed", "found", "length_m", "colliding", "depth_m", "path"} <= set(runs.columns)
    assert not runs.loc[runs["edge_check"] == "exact", "colliding"].any()
    for _, r in runs[runs["found"]].iterrows():  # each row's verdict is the dense check of its own path
        assert r["colliding"] == collides(sc, r["path"])
        assert r["depth_m"] == path_penetration_m(sc, r["path"])
    rates = summarize_collision_runs(runs)
    assert list(rates["edge_check"]) == ["exact", "discrete 5 cm", "nodes-only"]
    assert rates.loc[0, "colliding"] == 0
    runs_t = timing_runs(sc, n_values=(100, 1000), seeds=range(3))
    table = summarize_timings(runs_t, figure_seed=0)
    assert len(table) == 2 and set(PAPER_TABLES.columns[2:4]) <= set(table.columns)
    assert (table["colliding_runs"] == 0).all() and (table["speed_up"] > 0).all()


def test_rates_grouped_from_the_runs_equal_a_loop_over_fresh_plans():
    """Second derivation: plan each case again and count by hand, as the per-case loop did before runs were kept."""
    sc = scara.load_scenario("circles")
    seeds = range(6)
    rates = summarize_collision_runs(collision_rates([sc], n_values=(100,), seeds=seeds, progress=False))
    optimum = scara.shortest_path(sc).length_m
    for (_, row), (mode, step) in zip(rates.iterrows(), EDGE_CHECKS):
        found = hit = shorter = 0
        depths = []
        for seed in seeds:
            r = scara.plan(sc, 100, seed=seed, edge_check=mode, step=step, try_direct=mode == "exact")
            if r.found:
                found += 1
                d = path_penetration_m(sc, r.path)
                if d > 1e-9:
                    hit += 1
                    depths.append(d)
                shorter += r.length_m < optimum - 1e-12
        assert (row["runs"], row["found"], row["colliding"], row["shorter_than_optimum"]) == (len(seeds), found, hit,
                                                                                           shorter)
        assert row["colliding_%"] == (100.0 * hit / found if found else math.nan)
        assert row["median_depth_mm"] == (1e3 * float(np.median(depths)) if depths else 0.0)


def test_figure_runs_and_edge_check_panels():
    maps = {name: scara.load_scenario(name) for name in ("circles", "squares")}
    optimum = {name: scara.shortest_path(sc) for name, sc in maps.items()}
    runs = figure_plans(maps)
    assert list(runs) == list(FIGURE_RUNS)
    table = figure_runs_table(maps, runs, optimum)
    assert table["found"].all() and not table["collides"].any() and (table["ratio"] >= 1).all()
    assert list(table["paper length [m]"]) == list(PAPER_TABLES["paper_length_m"])
    panels = edge_check_panels(maps["squares"], 100, exact=runs["squares", 100])
    titles = list(panels)
    assert [t.split(":")[0] for t in titles] == ["exact", "discrete 5 cm", "nodes-only"]
    assert panels[titles[0]] is runs["squares", 100] and titles[0].startswith("exact: free, 0.0 mm")
    nodes_only = panels[titles[2]]
    assert ("COLLIDES" in titles[2]) == collides(maps["squares"], nodes_only.path)
    again = scara.plan(maps["squares"], 100, seed=0, edge_check="nodes-only", try_direct=False)  # the replication's setting
    assert np.array_equal(again.path, nodes_only.path)


def test_timed_figure_run_matches_its_parts():
    sc = scara.load_scenario("circles")
    run = timed_figure_run(sc)
    assert run.result.found and run.result.seed == 0
    assert set(run.tables) == {"vertical", "horizontal"}
    peaks = run.peaks
    assert peaks.equals(torque_summary(run.tables).round(4))
    share = 100 * (1 - peaks.loc["rms tau1 [N m]", "horizontal"] / peaks.loc["rms tau1 [N m]", "vertical"])
    assert run.gravity_share_rms_tau1_pct == pytest.approx(share)
    assert run.report.hand_chord_deviation_m < 1e-9


def test_scenario_tables_of_notebook_1():
    maps = [scara.load_scenario(name) for name in ("circles", "squares")]
    reach = scenario_reach_table(maps)
    assert list(reach["r from origin [m]"]) == [round(math.hypot(*p), 4) for sc in maps for p in (sc.start, sc.goal)]
    assert reach["reachable from our base"].all() and not reach["reachable"].all()
    paths = shortest_path_reach_table(maps)
    for sc, row in zip(maps, paths.itertuples(index=False)):
        r = np.hypot(*(scara.shortest_path(sc).points(step_m=1e-5) - sc.arm.base_xy_m).T)
        assert row[3] == pytest.approx(r.min(), abs=1e-8) and row[4] == pytest.approx(r.max(), abs=1e-8)


def test_paper_table_files_and_growth():
    table = pd.DataFrame({"map": ["circles", "circles", "squares", "squares"], "n": [100, 1000, 100, 1000],
                          "mean_ms": [1.0, 5.0, 2.0, 4.0]})
    files = paper_table_files(table)
    assert list(files) == ["table1_circles", "table2_squares"]
    assert list(files["table2_squares"]["mean_ms"]) == [2.0, 4.0]
    growth = growth_table(table)
    assert list(growth["ours: 1000 / 100"]) == [5.0, 2.0]
    assert growth.loc["squares", "paper: 1000 / 100"] == pytest.approx(7.871912 / 1.062079)


def test_torque_summary():
    t = pd.DataFrame({"tau1": [3.0, -4.0], "tau2": [0.0, 1.0]})
    s = torque_summary({"a": t})
    assert s.loc["peak |tau1| [N m]", "a"] == 4.0
    assert s.loc["rms tau1 [N m]", "a"] == pytest.approx(math.sqrt(12.5))


def test_results_index_lists_every_paper_figure(tmp_path, monkeypatch):
    from tools import results_index

    monkeypatch.setenv("SCARA_RESULTS_DIR", str(tmp_path))
    text = results_index.build()
    for k in range(2, 16):
        assert f"| Fig. {k} |" in text
    assert text.count("(missing)") == 14 and "Table 1 (circles): missing" in text
