"""The convergence study's tables and tests (scara.replication.convergence) against direct computations."""

import itertools
import math

import numpy as np
import pandas as pd

from scara.replication.convergence import first_within, paper_claim, passage_table, slopes, summary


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
