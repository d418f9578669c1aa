"""The benchmark's floor pipeline: an independent search that must agree with the planner."""

import math

import pytest

import scara
from scara.bench import floor_plan, run


@pytest.mark.parametrize("name", ["circles", "squares"])
def test_floor_pipeline_finds_the_same_shortest_roadmap_path(name):
    """scipy's Dijkstra on a CSR matrix vs networkx's A*: same roadmap, same optimum."""
    sc = scara.load_scenario(name)
    agreed = 0
    for seed in range(10):
        r = scara.plan(sc, 400, seed=seed)
        length, seconds = floor_plan(sc, 400, seed=seed)
        assert set(seconds) == {"sample", "neighbours", "edge_check", "search", "total"}
        if r.found:
            assert length == pytest.approx(r.length_m, rel=1e-12)
            agreed += 1
        else:
            assert length == math.inf
    assert agreed >= 5


def test_run_reports_every_column():
    table = run(sizes=(150,), reps=2, maps=("squares",))
    assert list(table.columns) == [
        "map", "n", "median_ms", "sample_ms", "neighbours_ms", "edge_check_ms", "graph_ms", "query_ms",
        "floor_ms", "ratio_to_floor", "found", "length_m_median", "ratio_to_optimum", "peak_mb",
    ]
    row = table.iloc[0]
    assert row["n"] == 150 and row["median_ms"] > 0 and row["peak_mb"] > 0
    if row["found"] != "0/2":
        assert row["ratio_to_optimum"] >= 1.0
