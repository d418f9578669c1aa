"""How close to optimal, how fast (notebook 08): tables and tests over one sweep's runs.

The input is the table that :mod:`scara.study.sweep` writes, one row per
plan: ``map``, ``space``, ``planner``, ``sampler``, ``n``, ``replicate``,
``found``, ``length_m``, ``cost``, ``optimum``, ``ratio`` (the plan's length
over the optimum: the exact shortest hand path in the hand space; in the
joint space its cost over the grid reference's, an upper bound of the
optimum, so a ratio there may fall a little below 1), ``seconds``,
``edges_checked``, ``validity_checks``, ``uses_passage``.

* :func:`summary` per cell (map, space, planner, sampler, n): the success
  rate, the median and the 10-90 % band of the excess ``ratio - 1`` over the
  runs that found a path, and the median time, edge and validity checks.
* :func:`slopes`: least-squares slopes of ``log10`` of a column against
  ``log10 n``.
* :func:`first_within`: the smallest ``n`` whose median lies within a
  tolerance of the optimum.
* :func:`paper_claim`: the paper's "1000 points give a shorter path than
  100", tested per map and planner with a one-sided Mann-Whitney U test.
* :func:`passage_table`: per sampler and ``n``, the success rate and the
  share of found paths through the map's marked passage.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pandas as pd

from ..paths import RESULTS, ROOT, results_dir
from ..planning.spaces import space_class

#: The spec notebook 08 runs: ``make reproduce``'s size; ``SCARA_SWEEP_SPEC`` names another (the full study).
DEFAULT_SPEC = ROOT / "data" / "sweeps" / "convergence.toml"


def spec_path() -> Path:
    """The sweep spec of notebook 08: ``$SCARA_SWEEP_SPEC`` if set (relative to the repository), else :data:`DEFAULT_SPEC`."""
    given = os.environ.get("SCARA_SWEEP_SPEC")
    return DEFAULT_SPEC if not given else (ROOT / given if not Path(given).is_absolute() else Path(given))


def runs_path(spec: Path) -> Path:
    """Where notebook 08 keeps a spec's runs: ``results/<spec stem>_runs.parquet`` (and ``.csv``)."""
    return results_dir() / f"{Path(spec).stem}_runs.parquet"


def resume_path(spec: Path, committed: Path = RESULTS) -> Path:
    """:func:`runs_path`, the file notebook 08's sweep resumes from and writes, started from the committed runs.

    ``make reproduce`` writes into ``results/``, where the committed runs
    are: the sweep resumes from them and runs only what they lack (none if
    they are the spec's whole sweep; delete the file to run it anew).
    ``make test`` writes into a scratch folder (``SCARA_RESULTS_DIR``): if
    that holds no runs of the spec yet, the committed file of the same name
    in ``committed`` is copied there first, so that the notebook resumes from
    the same runs. Either way :func:`scara.study.sweep.run_sweep` keeps only
    the rows whose key columns (the seed included) are runs of the spec, and
    runs the rest. That the committed rows are what the code gives is tested
    on a random sample of them (``tests/replication/test_convergence.py``).
    """
    out = runs_path(spec)
    source = Path(committed) / out.name
    if not out.exists() and source.is_file():
        shutil.copyfile(source, out)
    return out

CELL = ["map", "space", "planner", "sampler", "n"]
LINE = ["map", "space", "planner", "sampler"]


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per cell: runs, success rate, excess median / 10 % / 90 %, median seconds and checks."""
    runs = runs.assign(excess=runs["ratio"] - 1.0)
    found = runs[runs["found"]]
    by_cell = runs.groupby(CELL, sort=True)
    table = pd.DataFrame({"runs": by_cell.size(), "success_rate": by_cell["found"].mean(),
                          "seconds_median": by_cell["seconds"].median(),
                          "edges_checked_median": by_cell["edges_checked"].median(),
                          "validity_checks_median": by_cell["validity_checks"].median()})
    f = found.groupby(CELL, sort=True)["excess"]
    table["excess_median"] = f.median()
    table["excess_q10"] = f.quantile(0.1)
    table["excess_q90"] = f.quantile(0.9)
    return table.reset_index()


def slopes(table: pd.DataFrame, column: str, min_n: int = 0) -> pd.DataFrame:
    """Per line (map, space, planner, sampler): the slope of ``log10(column)`` against ``log10(n)``.

    Least squares over the cells with ``n >= min_n`` and a positive, finite
    value; ``points`` says how many cells that was (no slope under 2).
    """
    rows = []
    for key, part in table[table["n"] >= min_n].groupby(LINE, sort=True):
        good = part[np.isfinite(part[column]) & (part[column] > 0)]
        slope = np.polyfit(np.log10(good["n"]), np.log10(good[column]), 1)[0] if len(good) >= 2 else np.nan
        rows.append(dict(zip(LINE, key), slope=float(slope), points=len(good)))
    return pd.DataFrame(rows)


def first_within(table: pd.DataFrame, tolerance: float = 0.01) -> pd.DataFrame:
    """Per line: the smallest ``n`` whose median excess is at most ``tolerance`` (NaN if no ``n`` run reaches it).

    The median of a cell counts the runs that found a path; ``success_rate``
    at that ``n`` is given beside it.
    """
    rows = []
    for key, part in table.groupby(LINE, sort=True):
        hit = part[part["excess_median"] <= tolerance].sort_values("n")
        first = hit.iloc[0] if len(hit) else None
        rows.append(dict(zip(LINE, key), n_within=np.nan if first is None else int(first["n"]),
                         success_rate=np.nan if first is None else float(first["success_rate"]),
                         largest_n_run=int(part["n"].max()),
                         excess_median_at_largest=float(part.sort_values("n")["excess_median"].iloc[-1])))
    return pd.DataFrame(rows)


def paper_claim(runs: pd.DataFrame, small: int = 100, large: int = 1000, sampler: str = "uniform") -> pd.DataFrame:
    """"``large`` points give a shorter path than ``small``": a one-sided Mann-Whitney U test per map, space and planner.

    The samples are the runs' lengths over the seeds (the hand path [m] in
    the hand space; the plan's cost [rad] in the joint space, what that
    planner minimises); a run that found no path counts as infinitely long.
    ``p_value`` is that of the alternative "the lengths at ``large`` are
    stochastically smaller"; ``median_small`` and ``median_large`` are over all runs.
    """
    from scipy.stats import mannwhitneyu  # scipy.stats takes 0.4 s to import

    rows = []
    picked = runs[(runs["sampler"] == sampler) & runs["n"].isin([small, large])]
    for (name, space, planner), part in picked.groupby(["map", "space", "planner"], sort=True):
        value = np.where(part["found"], part[space_class(space).measure], np.inf)
        a, b = value[part["n"].to_numpy() == large], value[part["n"].to_numpy() == small]
        if len(a) == 0 or len(b) == 0:
            continue
        test = mannwhitneyu(a, b, alternative="less")
        rows.append({"map": name, "space": space, "planner": planner, "runs": f"{len(b)} + {len(a)}",
                     "median_small": float(np.median(b)), "median_large": float(np.median(a)),
                     "U": float(test.statistic), "p_value": float(test.pvalue)})
    return pd.DataFrame(rows)


def passage_table(runs: pd.DataFrame, maps=("narrow", "squares"), space: str = "hand") -> pd.DataFrame:
    """Per map, planner, sampler and ``n``: the success rate and the share of found paths through the passage [%]."""
    picked = runs[runs["map"].isin(maps) & (runs["space"] == space)]
    rows = []
    for key, part in picked.groupby(["map", "planner", "sampler", "n"], sort=True):
        found = part[part["found"]]
        through = found["uses_passage"].astype("boolean")
        rows.append(dict(zip(["map", "planner", "sampler", "n"], key), runs=len(part),
                         success_pct=100.0 * len(found) / len(part),
                         through_passage_pct=100.0 * float(through.mean()) if len(found) else np.nan,
                         validity_checks_median=float(part["validity_checks"].median())))
    return pd.DataFrame(rows)


def lazy_twins(runs: pd.DataFrame, lazy: str = "lazy-prm*", eager: str = "prm*", by=("map", "space")) -> pd.DataFrame:
    """Per group ``by`` (map and space): the lazy planner against its eager twin on the same seeds (common random numbers).

    ``same_found``: the runs that agree on finding a path [%]; ``length_diff_max``:
    the largest ``|lazy - eager| / eager`` length; ``checks_ratio_median``: the
    median of the eager run's edge checks over the lazy one's; ``time_ratio_median``
    the same for the plan time.
    """
    key = ["map", "space", "sampler", "n", "replicate", "seed"]
    a = runs[runs["planner"] == lazy].set_index(key)
    b = runs[runs["planner"] == eager].set_index(key)
    both = a.join(b, lsuffix="_lazy", rsuffix="_eager", how="inner")
    both = both.assign(diff=(both["length_m_lazy"] - both["length_m_eager"]).abs() / both["length_m_eager"],
                       checks=both["edges_checked_eager"] / both["edges_checked_lazy"].clip(lower=1),
                       time=both["seconds_eager"] / both["seconds_lazy"],
                       same=both["found_lazy"] == both["found_eager"])
    grouped = both.reset_index().groupby(list(by), sort=True)
    return pd.DataFrame({"pairs": grouped.size(), "same_found_pct": 100.0 * grouped["same"].mean(),
                         "length_diff_max": grouped["diff"].max(),
                         "checks_ratio_median": grouped["checks"].median(),
                         "time_ratio_median": grouped["time"].median()}).reset_index()
