"""The benchmark: its floor pipeline, an independent search that must agree with the planner, and its target check."""

import pandas as pd
import pytest

import scara
from benchmarks.bench import check_targets, floor_plan, run


@pytest.mark.parametrize("name", ["circles", "squares"])
def test_floor_pipeline_finds_the_same_shortest_roadmap_path(name):
    """scipy's Dijkstra on a CSR matrix vs networkx's A*: same roadmap, same optimum."""
    sc = scara.load_scenario(name)
    for seed in range(10):
        r = scara.plan(sc, 400, seed=seed)
        length, seconds = floor_plan(sc, 400, seed=seed)
        assert set(seconds) == {"sample", "neighbours", "edge_check", "search", "total"}
        assert r.found  # 400 samples find a path on both paper maps, for every one of these seeds
        assert length == pytest.approx(r.length_m, rel=1e-12)


def test_run_reports_every_column():
    table = run(sizes=(150,), reps=2, maps=("squares",))
    assert list(table.columns) == [
        "map", "n", "median_ms", "sample_ms", "neighbours_ms", "edge_check_ms", "graph_ms", "query_ms",
        "floor_ms", "ratio_to_floor", "floor_sample_ms", "floor_neighbours_ms", "floor_edge_check_ms",
        "floor_search_ms", "found", "length_m_median", "ratio_to_optimum", "peak_mb",
    ]
    row = table.iloc[0]
    assert row["n"] == 150 and row["median_ms"] > 0 and row["peak_mb"] > 0
    assert row["found"] == "2/2" and row["ratio_to_optimum"] >= 1.0


def test_check_targets_compares_each_covered_target_with_its_limit():
    table = pd.DataFrame([
        {"map": "circles", "n": 1000, "median_ms": 5.9, "ratio_to_floor": 2.01, "peak_mb": 3.0},
        {"map": "squares", "n": 1000, "median_ms": 6.1, "ratio_to_floor": 1.3, "peak_mb": 3.0},
        {"map": "circles", "n": 100_000, "median_ms": 2400.0, "ratio_to_floor": 1.4, "peak_mb": 200.5},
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


FAKE_JOINT = pd.DataFrame([{"map": "circles", "n": 1000, "ratio_to_hand": 2.0, "peak_mb": 3.0, "certified": True,
                            "joint_ms": 8.0, "hand_ms": 4.0},
                           {"map": "squares", "n": 1000, "ratio_to_hand": 1.9, "peak_mb": 3.0, "certified": True,
                            "joint_ms": 7.6, "hand_ms": 4.0}])


def test_joint_targets_compare_ratio_memory_and_the_dense_recheck():
    from benchmarks.bench import check_joint_targets

    ok = check_joint_targets(FAKE_JOINT)
    assert ok["met"].all() and len(ok) == 6
    slow = FAKE_JOINT.assign(ratio_to_hand=[8.5, 1.9], certified=[True, False])
    met = {(r.target, r.map): r.met for r in check_joint_targets(slow).itertuples()}
    assert not met[("joint plan / hand plan [-]", "circles")] and met[("joint plan / hand plan [-]", "squares")]
    assert not met[("every joint path free (dense re-check)", "squares")]


def test_joint_run_times_both_spaces_and_rechecks_the_paths():
    from benchmarks.bench import joint_run

    table = joint_run(sizes=(200,), reps=2, maps=("circles",))
    row = table.iloc[0]
    assert row["found"] == "2/2" and bool(row["certified"]) and row["joint_ms"] > 0 and row["hand_ms"] > 0
    assert row["ratio_to_hand"] == row["joint_ms"] / row["hand_ms"]


def test_bench_check_flag_sets_the_exit_code(monkeypatch, capsys):
    import benchmarks.bench as bench

    fake = pd.DataFrame([{"map": "circles", "n": 1000, "median_ms": 7.0, "ratio_to_floor": 2.1, "peak_mb": 3.0,
                          "floor_ms": 3.3}])
    monkeypatch.setattr(bench, "run", lambda sizes, reps: fake)
    joint_runs = []  # the arguments of each joint_run call
    monkeypatch.setattr(bench, "joint_run", lambda *args, **kwargs: joint_runs.append((args, kwargs)) or FAKE_JOINT)
    # The core's import and loaded-roadmap measurements run for real in `make bench`; here their tables, met.
    monkeypatch.setattr(bench, "import_run", lambda: pd.DataFrame(
        [{"import_scara_ms": 180.0, "import_numpy_networkx_ms": 200.0, "ratio": 0.9, "reps": 20}]))
    monkeypatch.setattr(bench, "loaded_run", lambda reps: pd.DataFrame(
        [{"map": "circles", "n": 100_000, "build_ms": 300.0, "load_ms": 100.0, "query_ms": 40.0,
          "loaded_query_ms": 40.0, "loaded_query_over_build": 0.13, "same_answers": True}]))
    # The planners' section and the sweep run for real in `make bench`; here their tables are given, every target met.
    planners = pd.DataFrame([{"map": "circles", "n": 10_000, "prm*_ratio": 1.005, "prm*_over_prm": 3.0,
                              "checks_eager_over_lazy": 1000.0, "eager_over_lazy": 2.5, "lazy_length_diff": 0.0}])
    monkeypatch.setattr(bench, "planners_run", lambda reps: planners)
    monkeypatch.setattr(bench, "sweep_speedup", lambda: pd.DataFrame(
        [{"runs": 2000, "jobs1_s": 40.0, "jobs2_s": 20.0, "speedup": 2.0, "same_table": True}]))
    # Likewise the time-optimal timing's section.
    timing = pd.DataFrame([{"map": "circles", "space": "hand", "gravity": g, "edges": 36, "optimal_ms": 60.0,
                            "jerk_ms": 30.0, "jerk_over_optimal_ms": 0.5} for g in ("vertical", "horizontal")])
    monkeypatch.setattr(bench, "timing_run", lambda reps: timing)
    # And the online section's (every target met), so that the full run's exit code is decided by the plan's table.
    online = pd.DataFrame([{"map": "circles", "space": s, "update_p50_ms": 1.0, "update_p99_ms": 3.0,
                            "scratch_over_update": 10.0} for s in ("hand", "joint")])
    for column in bench.ONLINE_UPDATE_COLUMNS + bench.ONLINE_REFERENCE_COLUMNS:
        online[column] = online.get(column, 1.0)
    monkeypatch.setattr(bench, "online_run", lambda: online)
    # The exact reference's timing runs for real in `make bench`; here its table is given, within its limits.
    monkeypatch.setattr(bench, "reference_run", lambda: pd.DataFrame([{"circles": 200, "median_s": 0.5, "peak_mb": 58.0}]))
    # And the cell's section (every target met).
    import benchmarks.cell as cell

    cells = pd.DataFrame([{"map": "squares_cell", "n": 1000, "ratio_to_joint": 2.0, "certified": True,
                           f"peak_mb_n{cell.CELL_PEAK_N}": 50.0}])
    monkeypatch.setattr(cell, "cell_run", lambda reps: cells)
    monkeypatch.setattr(cell, "task_run", lambda reps: pd.DataFrame(
        [{"task": "t", "stations": 10, "seconds_median": 1.0, "ratio_median": 1.05}]))
    # And the execution's (met).
    import benchmarks.execution as execution

    sim = pd.DataFrame([{"motion_s": 10.0, "steps": 10_001, "sim_s": 0.3, "bare_physics_s": 0.03,
                         "sim_over_physics": 10.0, "max_tip_error_m": 1e-4, "contact": False}])
    monkeypatch.setattr(execution, "sim_run", lambda reps: sim)
    assert bench.main(["--n", "1000"]) == 0
    assert len(joint_runs) == 1  # the joint section's; the core section takes its n = 1000 rows
    assert bench.main(["--n", "1000", "--check"]) == 1
    assert "NO" in capsys.readouterr().out
    joint_runs.clear()
    assert bench.main(["--core-only", "--reps", "3"]) == 0
    assert joint_runs == [(((1000,), 3), {})]  # alone, the core section runs the joint plan at n = 1000 itself
    assert bench.main(["--planners-only", "--check"]) == 0  # every planner target met in the given tables
    planners.loc[0, "prm*_ratio"] = 1.007
    assert bench.main(["--planners-only", "--check"]) == 1
    assert bench.main(["--timing-only", "--check"]) == 0
    timing.loc[1, "optimal_ms"] = 120.0
    assert bench.main(["--timing-only", "--check"]) == 1
    timing.loc[1, "optimal_ms"] = 60.0
    timing.loc[0, "jerk_over_optimal_ms"] = 2.5  # the jerk-limited timing more than twice the optimal one's solve
    assert bench.main(["--timing-only", "--check"]) == 1
    assert bench.main(["--execution-only", "--check"]) == 0
    sim.loc[0, "sim_s"] = 2.5
    assert bench.main(["--execution-only", "--check"]) == 1
    assert bench.main(["--cell-only", "--check"]) == 0
    cells.loc[0, "ratio_to_joint"] = 3.5
    assert bench.main(["--cell-only", "--check"]) == 1
    with pytest.raises(SystemExit) as exc:
        bench.main(["--n", "0"])
    assert exc.value.code == 2


def test_reference_run_reports_time_and_memory():
    from benchmarks.bench import reference_run

    table = reference_run(counts=(10,), seeds=(0, 1))
    row = table.iloc[0]
    assert row["maps"] == 2 and 0 < row["median_s"] <= row["max_s"] and row["peak_mb"] > 0


def test_planners_run_and_its_targets_on_a_small_case():
    from benchmarks.bench import check_planner_targets, planners_run

    table = planners_run(n=600, reps=2, maps=("squares",))
    row = table.iloc[0]
    assert row["found"] == "2/2" and row["prm*_ratio"] >= 1.0 and row["lazy_length_diff"] <= 1e-12
    assert row["checks_eager_over_lazy"] > 10
    targets = check_planner_targets(table)
    assert len(targets) == 5 and set(targets["target"]) >= {"eager / lazy PRM* edge checks [-]"}
    assert targets.set_index("target").loc["eager / lazy PRM* edge checks [-]", "met"]


def test_timing_run_times_both_spaces_within_the_limits():
    from benchmarks.bench import timing_run

    table = timing_run(n=400, reps=2, maps=("squares",))
    assert list(table["space"]) == ["hand", "hand", "joint", "joint"]
    assert (table["plans"] == 2).all() and (table["optimal_ms"] > 0).all()
    assert (table["ratio_min"] > 1).all()  # the optimal motion is shorter than the quintic one, every time
    assert (table["largest_excess"] < 0.01).all() and (table["none_active_max"] < 0.03).all()
    assert (table["jerk_largest_excess"] < 0.01).all()  # every limit of the jerk-limited timing within 1 %
    assert (table["jerk_over_optimal_duration"] > 1).all() and (table["jerk_ms"] > 0).all()


def test_sweep_speedup_gives_the_same_table_with_one_and_two_workers():
    from benchmarks.bench import sweep_speedup

    row = sweep_speedup(runs=40).iloc[0]
    assert row["runs"] == 40 and row["same_table"] and row["jobs1_s"] > 0 and row["jobs2_s"] > 0


def test_online_run_pools_the_ticks_and_takes_its_ratios_from_the_same_run():
    from benchmarks.bench import ONLINE_REFERENCE_COLUMNS, ONLINE_UPDATE_COLUMNS, check_online_targets, online_run

    table = online_run(n=200, episodes={"hand": 1, "joint": 1}, maps=("squares",), max_time_s=8.0,
                       scratch_per_episode=1, search_samples=2)
    assert list(table.columns) == list(dict.fromkeys(ONLINE_UPDATE_COLUMNS + ONLINE_REFERENCE_COLUMNS))
    assert list(table["space"]) == ["hand", "joint"]
    for _, row in table.iterrows():
        assert row["episodes"] == 1 and row["ticks"] > 1 and row["scratch_found"].endswith("/1")
        assert 0 < row["searched_share"] <= 1 and row["update_p50_ms"] <= row["update_p99_ms"] <= row["update_max_ms"]
        # The ratios are the quotients of the numbers measured in the same run, not constants of their own.
        assert row["scratch_over_update"] == row["scratch_ms"] / row["update_p50_ms"]
        assert row["scratch_over_update_searched"] == row["scratch_ms"] / row["update_searched_p50_ms"]
        if row["search_samples"]:
            assert row["cold_over_warm"] == row["cold_ms"] / row["warm_ms"]
            assert row["same_cost"]  # both heuristics are admissible: paths of the same cost
    assert table["search_samples"].sum() > 0  # the blocked states are re-created from the episodes' events
    targets = check_online_targets(table)
    assert list(targets["space"]) == ["hand", "hand", "hand", "joint"]  # the median, p99 and ratio; the joint median


def test_online_targets_and_the_online_only_flag(monkeypatch, capsys):
    import benchmarks.bench as bench

    fake = pd.DataFrame([{"map": m, "space": s, "update_p50_ms": 0.5 if s == "hand" else 6.0, "update_p99_ms": 4.0,
                          "scratch_over_update": 20.0} for s in ("hand", "joint") for m in ("circles", "squares")])
    for column in bench.ONLINE_UPDATE_COLUMNS + bench.ONLINE_REFERENCE_COLUMNS:
        if column not in fake:
            fake[column] = 1.0
    assert bench.check_online_targets(fake)["met"].all()
    monkeypatch.setattr(bench, "online_run", lambda: fake)
    assert bench.main(["--online-only", "--check"]) == 0
    fake.loc[(fake["space"] == "hand") & (fake["map"] == "squares"), "scratch_over_update"] = 2.9
    fake.loc[(fake["space"] == "joint") & (fake["map"] == "circles"), "update_p50_ms"] = 10.5
    met = {(r.target, r.map, r.space): r.met for r in bench.check_online_targets(fake).itertuples()}
    assert not met[("from scratch / update median [-]", "squares", "hand")]
    assert not met[("update median [ms]", "circles", "joint")] and met[("update median [ms]", "squares", "joint")]
    assert bench.main(["--online-only"]) == 0  # without --check a miss is printed, not an exit code
    assert bench.main(["--online-only", "--check"]) == 1
    assert "NO" in capsys.readouterr().out


def test_loaded_roadmaps_answer_as_built_and_the_core_table_checks_each_target():
    from benchmarks.bench import JOINT_TARGETS, TARGETS, core_table, import_run, loaded_run

    loaded = loaded_run(n=300, reps=2, maps=("circles",))
    assert loaded["same_answers"].all() and (loaded[["build_ms", "load_ms", "loaded_query_ms"]] > 0).all().all()
    imports = import_run(reps=2)
    assert imports.iloc[0]["import_scara_ms"] > 0 and imports.iloc[0]["ratio"] > 0
    plans = pd.DataFrame([{"map": "circles", "n": 1000, "ratio_to_floor": 1.5, "median_ms": 6.0, "floor_ms": 4.0,
                           "peak_mb": 2.0}])
    table = core_table(plans, FAKE_JOINT, imports.assign(ratio=0.9), loaded.assign(loaded_query_over_build=0.25))
    met = {r.measure: r.met for r in table.itertuples()}
    assert met == {"hand plan / floor": False, "peak memory [MB]": True, "joint plan / hand plan": True,
                   "import scara / import numpy, networkx": True, "query on a loaded roadmap / building it": False}
    limits = dict(zip(table["measure"], table["target"]))  # the same limits as the targets' tables
    assert {t[3] for t in TARGETS if t[2] == "ratio_to_floor"} == {limits["hand plan / floor"]}
    assert {t[3] for t in TARGETS if t[2] == "peak_mb"} == {limits["peak memory [MB]"]}
    assert {t[3] for t in JOINT_TARGETS if t[2] == "ratio_to_hand"} == {limits["joint plan / hand plan"]}


def test_cell_and_task_runs_measure_what_their_targets_check():
    from benchmarks.cell import cell_run, check_cell_targets, check_task_targets, task_run

    cells = cell_run(reps=2, n=200, maps=("squares_cell",), peak_n=500)
    row = cells.iloc[0]
    assert row["found"] == "2/2" and row["certified"] and row["ratio_to_joint"] > 0 and row["peak_mb_n500"] > 0
    assert check_cell_targets(cells)["target"].str.contains("n = 500").any()
    tasks = task_run(reps=1, n=300)
    assert tasks.iloc[0]["ratio_median"] >= 1.0  # never better than the best order
    assert len(check_task_targets(tasks)) == 2

