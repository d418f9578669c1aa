"""The benchmark: its floor pipeline, an independent search that must agree with the planner, and its target check."""

import math

import pandas as pd
import pytest

import scara
from scara.bench import check_targets, floor_plan, run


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


def test_check_targets_compares_each_covered_target_with_its_limit():
    table = pd.DataFrame([
        {"map": "circles", "n": 1000, "median_ms": 5.9, "ratio_to_floor": 2.01, "peak_mb": 3.0},
        {"map": "squares", "n": 1000, "median_ms": 6.1, "ratio_to_floor": 1.5, "peak_mb": 3.0},
        {"map": "circles", "n": 100_000, "median_ms": 2400.0, "ratio_to_floor": 2.5, "peak_mb": 1000.5},
    ])
    got = check_targets(table)
    met = {(r.target, r.map, r.n): r.met for r in got.itertuples()}
    assert met == {
        ("plan / floor [-]", "circles", 1000): False,
        ("plan / floor [-]", "squares", 1000): True,
        ("plan / floor [-]", "circles", 100_000): True,  # at the limit is met
        ("peak memory [MB]", "circles", 100_000): False,
    }  # no n = 10 000 row in the table, so no n = 10 000 target
    assert check_targets(table[table["n"] == 100]).empty


def test_bench_check_flag_sets_the_exit_code(monkeypatch, capsys):
    import scara.bench as bench

    fake = pd.DataFrame([{"map": "circles", "n": 1000, "median_ms": 7.0, "ratio_to_floor": 2.1, "peak_mb": 3.0}])
    monkeypatch.setattr(bench, "run", lambda sizes, reps: fake)
    assert bench.main(["--n", "1000"]) == 0
    assert bench.main(["--n", "1000", "--check"]) == 1
    assert "NO" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        bench.main(["--n", "0"])
    assert exc.value.code == 2


def test_collector_cost_measures_both_and_restores_the_collector():
    import gc

    from scara.bench import collector_cost

    assert gc.isenabled()
    table = collector_cost(sizes=(300,), reps=1, maps=("squares",))
    assert gc.isenabled()
    assert list(table.columns) == ["map", "n", "graph_on_ms", "graph_off_ms", "query_on_ms", "query_off_ms",
                                   "plan_on_ms", "plan_off_ms"]
    assert (table.drop(columns=["map", "n"]) > 0).all().all()
