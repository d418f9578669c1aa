"""Sweeps (`python -m scara sweep SPEC.toml`, scara.study.sweep): the spec's checks, the same table whatever runs it
(one process, two, a dask cluster, an interrupted and resumed sweep), and rows that hold against independent
references (the exact optimum bounds every hand path; a row is reproduced by calling the planner itself)."""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from scara.cli import main
from cli_errors import assert_one_line_error
from scara.geometry.polyline import polyline_length
from scara.planning.prm import plan
from scara.planning.hand.reference import shortest_path
from scara.planning.interfaces import Optimum
from scara.study.sweep import KEY_COLUMNS, StrayRowsError, load_spec, run_one, run_sweep
from scara.world.scenario import load_scenario

SMALL = """[sweep]
maps = ["circles", "squares"]
planners = ["prm", "prm*"]
samplers = ["uniform", "halton"]
n = [50, 100]
seeds = {seeds}
seed = 7
"""


def cli(capsys, *args):
    code = main(["sweep", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out, err


def write_spec(path, text):
    path.write_text(text)
    return path


def same_but_timing(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Bit-for-bit equal tables but for the timing columns (``seconds*``)."""
    keep = [c for c in a.columns if not c.startswith("seconds")]
    assert keep == [c for c in b.columns if not c.startswith("seconds")]
    pd.testing.assert_frame_equal(a[keep], b[keep], check_exact=True)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The small sweep run in one process through the command line: (spec path, table)."""
    d = tmp_path_factory.mktemp("small")
    spec = write_spec(d / "small.toml", SMALL.format(seeds=2))
    assert main(["sweep", str(spec)]) == 0  # default --out: next to the spec
    return spec, pd.read_parquet(d / "small.parquet")


def test_the_table_has_one_row_per_run_in_grid_order(small):
    spec, table = small
    assert len(table) == 2 * 2 * 2 * 2 * 2
    assert list(table.columns[:len(KEY_COLUMNS)]) == list(KEY_COLUMNS)
    assert not table.duplicated(list(KEY_COLUMNS)).any()
    expected = [(m, p, s, n, r) for m in ("circles", "squares") for p in ("prm", "prm*") for s in ("uniform", "halton")
                for n in (50, 100) for r in (0, 1)]
    assert list(zip(table["map"], table["planner"], table["sampler"], table["n"], table["replicate"])) == expected
    csv = pd.read_csv(spec.with_suffix(".csv"))
    assert csv["seed"].tolist() == table["seed"].tolist() and np.allclose(csv["length_m"], table["length_m"])


def test_planners_of_a_cell_share_a_seed_and_runs_differ_otherwise(small):
    _, table = small
    cell = ["map", "space", "sampler", "n", "replicate"]
    assert (table.groupby(cell)["seed"].nunique() == 1).all()  # common random numbers across planners
    assert table.groupby(cell).ngroups == table["seed"].nunique() == len(table) // 2
    # prm* on the same samples: the same nodes, so the same validity checks as prm (its k(n) differs)
    prm, star = (table[table["planner"] == p].reset_index(drop=True) for p in ("prm", "prm*"))
    assert (prm["validity_checks"] == star["validity_checks"]).all() and (star["k"] > prm["k"]).all()


def test_hand_paths_never_beat_the_exact_optimum(small):
    _, table = small
    for name in ("circles", "squares"):
        best = shortest_path(load_scenario(name)).length_m
        rows = table[table["map"] == name]
        assert np.allclose(rows["optimum"], best, rtol=0, atol=0) and (rows["optimum_unit"] == "m").all()
    found = table[table["found"]]
    assert len(found) > 0.9 * len(table)
    assert (found["ratio"] >= 1 - 1e-9).all()
    assert np.allclose(found["ratio"], found["length_m"] / found["optimum"], rtol=1e-15)


@pytest.mark.parametrize("row_index", [0, 13, 30])
def test_a_row_reproduces_by_calling_the_planner_with_its_seed(small, row_index):
    _, table = small
    row = table.iloc[row_index]
    result = plan(load_scenario(row["map"]), int(row["n"]), 10, seed=int(row["seed"]), planner=row["planner"],
                  sampler=row["sampler"], space="hand")
    assert result.found == row["found"]
    assert result.length_m == row["length_m"] == polyline_length(result.path)
    assert result.cost == row["cost"]
    assert (result.n_edges, result.edges_checked, result.roadmap.validity_checks, result.searches) == \
        (row["n_edges"], row["edges_checked"], row["validity_checks"], row["searches"])
    assert result.roadmap.neighbours.k_for(int(row["n"])) == row["k"]


def test_two_jobs_give_the_same_table(small, tmp_path, capsys):
    spec, one = small
    code, out, err = cli(capsys, spec, "--jobs", 2, "--out", tmp_path / "two.parquet")
    assert code == 0, err
    assert "32 runs" in out and (tmp_path / "two.csv").exists()
    two = pd.read_parquet(tmp_path / "two.parquet")
    same_but_timing(one, two)
    assert not one["seconds"].equals(two["seconds"])  # timed anew: the check above did not compare a copy


def test_a_dask_cluster_gives_the_same_table(small, tmp_path, capsys):
    from distributed import LocalCluster

    spec, one = small
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        code, out, err = cli(capsys, spec, "--scheduler", cluster.scheduler_address, "--out", tmp_path / "d.parquet")
    assert code == 0, err
    same_but_timing(one, pd.read_parquet(tmp_path / "d.parquet"))


def test_a_resumed_sweep_keeps_the_runs_done_and_gives_the_same_table(small, tmp_path):
    _, fresh = small
    out = tmp_path / "resumed.parquet"
    half = run_sweep(load_spec(write_spec(tmp_path / "half.toml", SMALL.format(seeds=1))), out=out, progress=False)
    assert len(half) == 16
    # a row of another spec in the file (another root seed): not a run of this spec, an error unless forced
    stray = half.iloc[:1].copy()
    stray["seed"] += 1
    pd.concat([half, stray]).to_parquet(out)
    spec = load_spec(write_spec(tmp_path / "full.toml", SMALL.format(seeds=2)))
    with pytest.raises(StrayRowsError) as err:
        run_sweep(spec, out=out, progress=False)
    assert err.value.stray == 1 and len(pd.read_parquet(out)) == 17  # refused before any work: the file as it was
    full = run_sweep(spec, out=out, progress=False, force=True)
    same_but_timing(fresh, full)
    same_but_timing(full, pd.read_parquet(out))
    kept = full.merge(half, on=list(KEY_COLUMNS), suffixes=("", "_half"))
    assert len(kept) == 16 and (kept["seconds"] == kept["seconds_half"]).all()  # not run again: the same timings


def test_joint_space_rows_compare_cost_with_the_grid_reference(tmp_path):
    spec = write_spec(tmp_path / "joint.toml",
                      '[sweep]\nmaps = ["circles"]\nspaces = ["hand", "joint"]\nn = 60\nseeds = 1\nseed = 3\n')
    table = run_sweep(load_spec(spec), progress=False)
    hand, joint = table.iloc[0], table.iloc[1]
    assert (hand["space"], joint["space"]) == ("hand", "joint") and hand["seed"] != joint["seed"]
    assert (joint["optimum_unit"], joint["optimum_kind"]) == ("rad", "grid upper bound")
    scenario = load_scenario("circles").for_whole_arm()
    result = plan(scenario, 60, 10, seed=int(joint["seed"]), space="joint")
    assert result.found and joint["found"]  # 60 samples find a whole-arm path with this seed
    assert result.cost == joint["cost"] and result.length_m == joint["length_m"]
    assert joint["ratio"] == joint["cost"] / joint["optimum"]


def test_uses_passage_asks_the_scenario_passage_about_the_hand_path():
    class LeftOf:  # a stand-in passage: does the hand pass left of x = 0.3 m?
        def crosses(self, hand_path):
            return bool(np.min(np.asarray(hand_path)[:, 0]) < 0.3)

    spec = load_spec_from_text("[sweep]\nmaps = [\"circles\"]\nn = 80\nseeds = 6\n")
    scenario = dataclasses.replace(spec.scenarios[0])
    object.__setattr__(scenario, "passage", LeftOf())
    runs = spec.runs()
    best = Optimum(1.0, "m", "exact", "a stand-in", "length_m", ("euclidean",), None)  # as sweep.optimum gives it
    rows = [run_one(run, scenario, best) for run in runs]
    for run, row in zip(runs, rows):
        path = plan(scenario, 80, 10, seed=run.seed).path
        assert row["uses_passage"] == (np.min(path[:, 0]) < 0.3)
    assert pd.isna(run_one(runs[0], spec.scenarios[0], best)["uses_passage"])  # no passage


def load_spec_from_text(text):
    from scara.study.sweep import parse_spec
    import tomllib

    return parse_spec(tomllib.loads(text), "test.toml")


def test_a_log_grid_of_sample_counts(tmp_path):
    spec = load_spec(write_spec(tmp_path / "g.toml", '[sweep]\nmaps = ["circles"]\nn = {from = 100, to = 100000, '
                                                      'count = 4}\nseeds = 1\n'))
    assert spec.n == (100, 1000, 10000, 100000)


GOOD = {"maps": '["circles"]', "n": "[50]", "seeds": "1"}


@pytest.mark.parametrize("field, value", [
    ("maps", '"circles"'), ("maps", "[]"), ("maps", '["nowhere"]'), ("maps", '["circles", "circles"]'),
    ("maps", '["missing.toml"]'),
    ("spaces", '["cartesian"]'), ("planners", '["rrt"]'), ("samplers", '["sobol"]'),
    ("n", "0"), ("n", "[100, 100]"), ("n", '"many"'), ("n", "{from = 100, to = 10, count = 3}"),
    ("n", "{from = 1, to = 3, count = 8}"), ("n", "{from = 10, to = 100}"), ("n", "[3000000]"),
    ("seeds", "0"), ("seeds", "1.5"), ("seeds", "true"), ("k", "0"), ("metric", '"l1"'), ("seed", "-1"),
    ("sed", "3"),
])
def test_a_bad_field_exits_2_naming_it(capsys, tmp_path, field, value):
    fields = {**GOOD, field: value}
    spec = write_spec(tmp_path / "bad.toml", "[sweep]\n" + "".join(f"{k} = {v}\n" for k, v in fields.items()))
    code, out, err = cli(capsys, spec)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith(f"python -m scara: error: {spec}: sweep.{field}"), err
    assert not (tmp_path / "bad.parquet").exists()


@pytest.mark.parametrize("text, field", [
    ('[sweep]\nmaps = ["circles"]\nseeds = 1\n', "sweep.n"),
    ('[sweep]\nmaps = ["circles"]\nn = 5\nseeds = 1\n[extra]\n', "extra"),
    ('maps = ["circles"]\n', "maps"),
    ('[sweep\n', "file"),
])
def test_a_bad_spec_shape_exits_2_naming_it(capsys, tmp_path, text, field):
    spec = write_spec(tmp_path / "bad.toml", text)
    code, _, err = cli(capsys, spec)
    assert code == 2 and err.count("\n") == 1 and f"{spec}: {field}" in err, err


@pytest.mark.parametrize("args, fragment", [
    (["--out", "{d}/nowhere/x.parquet"], "--out: the directory"),
    (["--out", "{d}/x.csv"], "--out: the file name must end in .parquet"),
    (["--out", "{d}/junk.parquet"], "--out: "),
    (["--jobs", "0"], "--jobs"),
    (["--scheduler", "tcp://127.0.0.1:1"], "tcp://127.0.0.1:1"),
])
def test_bad_options_exit_2_before_any_work(capsys, tmp_path, args, fragment):
    spec = write_spec(tmp_path / "s.toml", "[sweep]\n" + "".join(f"{k} = {v}\n" for k, v in GOOD.items()))
    (tmp_path / "junk.parquet").write_text("not parquet")
    code, out, err = cli(capsys, spec, *[a.format(d=tmp_path) for a in args])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("python -m scara: error: ") and fragment in err, err
    assert not (tmp_path / "s.parquet").exists()


def test_an_interrupted_sweep_keeps_its_work_and_resumes_to_the_same_table(small, tmp_path, capsys, monkeypatch):
    from scara.study import sweep

    spec, fresh = small
    out = tmp_path / "cut.parquet"
    real, calls = sweep.run_one, []

    def cut_short(*args):  # Ctrl-C during the 11th run
        calls.append(1)
        if len(calls) == 11:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(sweep, "run_one", cut_short)
    monkeypatch.setattr(sweep, "SAVE_EVERY_S", 0.0)
    code, _, err = cli(capsys, spec, "--out", out)
    assert code == 130 and "run the same command again to resume" in err
    partial = pd.read_parquet(out)
    assert 0 < len(partial) <= 10  # the chunks finished before the interrupt, written
    monkeypatch.setattr(sweep, "run_one", real)
    assert cli(capsys, spec, "--out", out)[0] == 0
    resumed = pd.read_parquet(out)
    same_but_timing(fresh, resumed)
    kept = resumed.merge(partial, on=list(KEY_COLUMNS), suffixes=("", "_partial"))
    assert len(kept) == len(partial) and (kept["seconds"] == kept["seconds_partial"]).all()


def test_several_grids_run_into_one_table_with_their_own_seeds(tmp_path):
    from scara.study.sweep import SpecError, parse_spec, run_sweep, run_seed

    one = {"maps": ["circles"], "n": [60], "seeds": 2, "planners": ["prm"], "seed": 5}
    two = {"maps": ["squares", "circles"], "n": [60], "seeds": 1, "spaces": ["joint"], "seed": 5}
    spec = parse_spec({"sweep": [one, two]})
    table = run_sweep(spec, jobs=1, progress=False)
    assert list(zip(table["map"], table["space"])) == [("circles", "hand")] * 2 + [("squares", "joint"), ("circles", "joint")]
    # Grid g's spawn keys start with g; a single grid's keys do not.
    assert table["seed"].tolist() == [run_seed(5, (0, 0, 0, 0, 0, r)) for r in range(2)] + \
        [run_seed(5, (1, i, 0, 0, 0, 0)) for i in range(2)]
    single = run_sweep(parse_spec({"sweep": one}), jobs=1, progress=False)
    assert single["seed"].tolist() == [run_seed(5, (0, 0, 0, 0, r)) for r in range(2)]
    with pytest.raises(SpecError) as err:
        parse_spec({"sweep": [one, dict(two, n=[0])]})
    assert "sweep[1].n" in str(err.value)


def test_the_cli_refuses_an_out_with_rows_of_another_spec_unless_forced(small, tmp_path, capsys):
    spec, one = small
    out = tmp_path / "other.parquet"
    stray = one.iloc[:2].copy()
    stray["seed"] += 1  # not runs of this spec
    pd.concat([one, stray]).to_parquet(out)
    before = out.read_bytes()
    code, out_text, err = cli(capsys, spec, "--out", out)
    assert_one_line_error(out_text, err, "holds 2 rows that are not runs of")
    assert code == 2 and "--force" in err and out.read_bytes() == before
    code, _, err = cli(capsys, spec, "--out", out, "--force")
    assert code == 0
    assert "2 rows" in err and err.count("\n") == 1 and "warning" in err
    same_but_timing(one, pd.read_parquet(out))
    code, _, err = cli(capsys, spec, "--out", out)  # nothing stray any more: no error, no warning
    assert code == 0 and err == ""


def test_rows_stored_with_other_column_types_still_count_as_runs_of_the_spec(small, tmp_path, capsys):
    """A table whose integer key columns were written as strings (or floats) holds runs of the spec all the
    same: compared after the types are brought to the table's, no row is stray and none is run again."""
    spec, one = small
    for convert in (str, float):
        out = tmp_path / f"typed_{convert.__name__}.parquet"
        stored = one.copy()
        for c in ("n", "k", "replicate"):
            stored[c] = stored[c].map(convert)
        stored.to_parquet(out)
        assert pd.read_parquet(out)["n"].dtype != one["n"].dtype
        code, text, err = cli(capsys, spec, "--out", out)
        assert code == 0 and err == "", err
        assert text.startswith(f"{len(one)} runs, 0 new, {len(one)} read from {out}")
        again = pd.read_parquet(out)
        same_but_timing(one, again)
        assert (again["seconds"] == one["seconds"]).all()  # read back, not run again


def test_a_resumed_sweep_says_how_many_runs_were_new(small, tmp_path, capsys):
    spec, one = small
    out = tmp_path / "part.parquet"
    one.iloc[:12].to_parquet(out)
    code, text, err = cli(capsys, spec, "--out", out)
    assert code == 0, err
    assert text.startswith(f"32 runs, 20 new, 12 read from {out} (")
    code, text, _ = cli(capsys, spec, "--out", tmp_path / "fresh.parquet")
    assert code == 0 and text.startswith("32 runs, 32 new (")


def test_the_table_is_never_written_over_the_spec(tmp_path, capsys):
    text = "[sweep]\n" + "".join(f"{k} = {v}\n" for k, v in GOOD.items())
    for name, args in (("s.csv", []), ("s.toml", ["--out", "{d}/s.toml"]), ("t.parquet", ["--out", "{d}/t.parquet"])):
        spec = write_spec(tmp_path / name, text)
        code, out, err = cli(capsys, spec, *[a.format(d=tmp_path) for a in args])
        assert code == 2
        assert_one_line_error(out, err, "over the spec")
        assert spec.read_text() == text
