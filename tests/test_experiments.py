"""Experiment helpers: the dense collision verdict, the tables, the results index."""

import math

import numpy as np
import pandas as pd
import pytest

import scara
from scara.replication.experiments import (PAPER_TABLES, collides, collision_rates, dense_points, path_penetration_m,
                               summarize_timings, timing_runs, torque_summary)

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


def test_collision_rates_and_timing_tables_have_their_columns():
    sc = scara.load_scenario("squares")
    rates = collision_rates([sc], n_values=(100,), seeds=range(5))
    assert list(rates["edge_check"]) == ["exact", "discrete 5 cm", "nodes-only"]
    assert rates.loc[0, "colliding"] == 0
    runs = timing_runs(sc, n_values=(100, 1000), seeds=range(3))
    table = summarize_timings(runs, figure_seed=0)
    assert len(table) == 2 and set(PAPER_TABLES.columns[2:4]) <= set(table.columns)
    assert (table["colliding_runs"] == 0).all() and (table["speed_up"] > 0).all()


def test_torque_summary():
    t = pd.DataFrame({"tau1": [3.0, -4.0], "tau2": [0.0, 1.0]})
    s = torque_summary({"a": t})
    assert s.loc["peak |tau1| [N m]", "a"] == 4.0
    assert s.loc["rms tau1 [N m]", "a"] == pytest.approx(math.sqrt(12.5))


def test_results_index_lists_every_paper_figure(tmp_path, monkeypatch):
    from scara.replication import results_index

    monkeypatch.setenv("SCARA_RESULTS_DIR", str(tmp_path))
    text = results_index.build()
    for k in range(2, 16):
        assert f"| Fig. {k} |" in text
    assert text.count("(missing)") == 14 and "Table 1 (circles): missing" in text
