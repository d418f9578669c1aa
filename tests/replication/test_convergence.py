"""The convergence study's tables and tests (scara.replication.convergence) against direct computations."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest

from scara.paths import RESULTS
from scara.replication.convergence import (DEFAULT_SPEC, first_within, paper_claim, passage_table, resume_path, runs_path,
                                           slopes, summary)
from scara.study.sweep import KEY_COLUMNS, load_spec, make_table, optimum, read_table, run_one


def synthetic_runs(seed=0):
    """Runs whose excess falls as n^-0.5 and whose time grows as n^1.2, with noise; a few failures."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, planner, sampler, n, rep in itertools.product(["a", "b"], ["prm", "prm*"], ["uniform"],
                                                              [100, 1000, 10_000], range(30)):
        found = not (n == 100 and rep < 3)
        excess = 0.5 * n ** -0.5 * math.exp(rng.normal(0, 0.1))
        rows.append({"map": name, "space": "hand", "planner": planner, "sampler": sampler, "n": n,
                     "replicate": rep, "found": found, "ratio": 1 + excess if found else math.nan,
                     "length_m": (1 + excess) if found else math.inf, "cost": 1 + excess,
                     "seconds": 1e-5 * n ** 1.2 * math.exp(rng.normal(0, 0.05)),
                     "edges_checked": 5 * n, "validity_checks": 2 * n,
                     "uses_passage": bool(rep % 2) if found else pd.NA})
    return pd.DataFrame(rows)


def test_summary_matches_direct_quantiles():
    runs = synthetic_runs()
    table = summary(runs)
    assert len(table) == 2 * 2 * 3 and (table["runs"] == 30).all()
    cell = runs[(runs["map"] == "a") & (runs["planner"] == "prm") & (runs["n"] == 100)]
    row = table[(table["map"] == "a") & (table["planner"] == "prm") & (table["n"] == 100)].iloc[0]
    ex = cell.loc[cell["found"], "ratio"].to_numpy() - 1
    assert row["success_rate"] == 27 / 30
    assert math.isclose(row["excess_median"], np.median(ex), rel_tol=1e-12)
    assert math.isclose(row["excess_q10"], np.quantile(ex, 0.1), rel_tol=1e-12)
    assert math.isclose(row["excess_q90"], np.quantile(ex, 0.9), rel_tol=1e-12)


def test_slopes_recover_the_exponents():
    table = summary(synthetic_runs())
    ex, t = slopes(table, "excess_median"), slopes(table, "seconds_median")
    assert np.allclose(ex["slope"], -0.5, atol=0.05) and np.allclose(t["slope"], 1.2, atol=0.05)
    assert (ex["points"] == 3).all()


def test_first_within_is_the_smallest_n_below_the_tolerance():
    table = summary(synthetic_runs())
    # 0.5 n^-0.5 <= 0.01 needs n >= 2500: of 100, 1000, 10 000 the first is 10 000; at 2 % it is ... 1000 (0.0158).
    assert (first_within(table, 0.01)["n_within"] == 10_000).all()
    assert (first_within(table, 0.02)["n_within"] == 1000).all()
    assert first_within(table, 1e-9)["n_within"].isna().all()


def test_paper_claim_p_value_against_a_brute_force_u():
    runs = synthetic_runs(1)
    claim = paper_claim(runs)
    assert len(claim) == 4
    row = claim[(claim["map"] == "a") & (claim["planner"] == "prm")].iloc[0]
    cell = runs[(runs["map"] == "a") & (runs["planner"] == "prm")]
    small = np.where(cell["found"], cell["length_m"], np.inf)[cell["n"].to_numpy() == 100]
    large = np.where(cell["found"], cell["length_m"], np.inf)[cell["n"].to_numpy() == 1000]
    # scipy's U is that of the first ("large") sample: the pairs in which it is the greater, ties counted half.
    u = sum((x > y) + 0.5 * (x == y) for x in large for y in small)
    assert row["U"] == u
    assert row["p_value"] < 1e-6  # every path at 1000 is shorter than every one at 100 here
    # The reversed claim is not supported.
    flipped = paper_claim(runs, small=1000, large=100)
    assert (flipped["p_value"] > 0.99).all()


def test_passage_table_counts_found_paths_only():
    runs = synthetic_runs().assign(map=lambda d: d["map"].map({"a": "narrow", "b": "squares"}))
    t = passage_table(runs)
    row = t[(t["map"] == "narrow") & (t["planner"] == "prm") & (t["n"] == 100)].iloc[0]
    assert row["success_pct"] == 90.0
    found = [r for r in range(3, 30)]
    assert math.isclose(row["through_passage_pct"], 100 * sum(r % 2 for r in found) / len(found))


# ---- the committed runs of notebook 08 ------------------------------------------------------------------

#: Rows of the committed sweep replanned: at least 30, drawn at random (this seed) among the cheap ones, n <= 300.
SAMPLE_ROWS, SAMPLE_SEED, SAMPLE_MAX_N = 32, 20260, 300


@pytest.fixture(scope="module")
def committed_sweep():
    """The spec notebook 08 runs and its committed runs, ``results/convergence_runs.parquet``."""
    spec = load_spec(DEFAULT_SPEC)
    table = read_table(RESULTS / runs_path(DEFAULT_SPEC).name)
    assert table is not None, "results/convergence_runs.parquet is missing: run make reproduce"
    return spec, table


def test_the_committed_runs_are_the_whole_sweep_of_the_spec(committed_sweep):
    spec, table = committed_sweep
    keys = [run.key for run in spec.runs()]
    assert list(zip(*(table[c].tolist() for c in KEY_COLUMNS))) == keys  # every run once, in grid order


def test_a_random_sample_of_the_committed_runs_replans_to_the_same_bits(committed_sweep):
    """Notebook 08 reads these runs instead of planning them: each sampled row, planned again, is the same bits
    (but for the timings). If this fails the code has changed what a run gives: delete
    results/convergence_runs.parquet and run make reproduce."""
    spec, table = committed_sweep
    runs = {run.key: run for run in spec.runs()}
    cheap = table[table["n"] <= SAMPLE_MAX_N]
    sample = cheap.iloc[np.sort(np.random.default_rng(SAMPLE_SEED).choice(len(cheap), SAMPLE_ROWS, replace=False))]
    picked = [runs[key] for key in zip(*(sample[c].tolist() for c in KEY_COLUMNS))]
    assert {r.space for r in picked} == {"hand", "joint"}  # both spaces, hence both optimum oracles, are checked
    # One optimum per map and space (the grid reference takes seconds; the sweep computes it once per grid).
    bests = {(r.map, r.space): optimum(spec.scenarios[r.map_index], r.space) for r in picked}
    again = make_table([run_one(r, spec.scenarios[r.map_index], bests[r.map, r.space]) for r in picked])
    timings = [c for c in table.columns if c.startswith("seconds")]
    pd.testing.assert_frame_equal(again.drop(columns=timings), sample.drop(columns=timings).reset_index(drop=True),
                                  check_exact=True)


def test_the_notebook_resumes_from_a_copy_of_the_committed_runs(tmp_path, monkeypatch):
    committed = tmp_path / "committed"
    committed.mkdir()
    (committed / "convergence_runs.parquet").write_bytes(b"the committed runs")
    monkeypatch.setenv("SCARA_RESULTS_DIR", str(tmp_path / "scratch"))
    out = resume_path(DEFAULT_SPEC, committed)
    assert out == tmp_path / "scratch" / "convergence_runs.parquet" and out.read_bytes() == b"the committed runs"
    out.write_bytes(b"runs of this folder")
    assert resume_path(DEFAULT_SPEC, committed).read_bytes() == b"runs of this folder"  # what is there is kept
    monkeypatch.setenv("SCARA_RESULTS_DIR", str(committed))
    assert resume_path(DEFAULT_SPEC, committed) == committed / "convergence_runs.parquet"  # make reproduce's case
