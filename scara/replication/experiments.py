"""The paper's experiments, as functions the notebooks call (paper section 4).

Seeds, repetition counts and the paper's own numbers live here, so that every
notebook uses the same ones and none of them holds logic:

* :data:`FIGURE_SEED`: the one seed of every figure run (fixed in advance,
  never chosen to look like the paper's figures);
* :data:`TABLE_SEEDS`: the 20 repetitions of Tables 1-2, one seed each;
* :data:`PAPER_TABLES`: Tables 1-2 as printed.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from tqdm import tqdm

from ..paths import results_dir
from ..planning.prm import DEFAULT_K, plan
from ..planning.reference import shortest_path

#: Seed of every figure run (Figs. 4-15).
FIGURE_SEED = 0
#: Seeds of the 20 repetitions of Tables 1-2.
TABLE_SEEDS = tuple(range(20))
#: Seeds over which collision rates are counted.
RATE_SEEDS = tuple(range(100))
#: Step [m] of the "coarse" discrete edge check shown beside the exact one: 5 cm,
#: a quarter of a circle's radius.
COARSE_STEP_M = 0.05
#: Spacing [m] of the points with which a returned path is checked for collisions.
CHECK_STEP_M = 1e-4

#: Tables 1-2 of the paper: mean processing time of 20 runs [s] and path length [m].
PAPER_TABLES = pd.DataFrame(
    [("circles", 100, 1.121537, 0.88845, False), ("circles", 1000, 1.641262, 0.73370, True),
     ("squares", 100, 1.062079, 0.85657, False), ("squares", 1000, 7.871912, 0.83825, True)],
    columns=["map", "n", "paper_mean_s", "paper_length_m", "paper_says_collides"],
)
PAPER_MACHINE = "MATLAB M-code, Core i3 7th gen at 3.9 GHz, 8 GB RAM"


def dense_points(path, step_m: float = CHECK_STEP_M) -> np.ndarray:
    """Points along a polyline at most ``step_m`` apart, vertices included."""
    path = np.asarray(path, dtype=float)
    out = [path[:1]]
    for p, q in zip(path[:-1], path[1:]):
        m = max(int(math.ceil(np.hypot(*(q - p)) / step_m)), 1)
        out.append(p + np.linspace(0.0, 1.0, m + 1)[1:, None] * (q - p))
    return np.vstack(out)


def path_penetration_m(scenario, path, step_m: float = CHECK_STEP_M) -> float:
    """Deepest point [m] of a path inside an obstacle or out of reach, by dense points.

    Zero for a free path. Independent of the exact segment tests: it only uses
    point containment (signed distances) and the distance from the base.
    """
    pts = dense_points(path, step_m)
    depth = 0.0
    if scenario.obstacles:
        depth = max(depth, float(-np.min(scenario.clearance(pts))))
    r = np.hypot(*(pts - np.asarray(scenario.arm.base_xy_m)).T)
    depth = max(depth, float(np.max(scenario.arm.r_min_m - r)), float(np.max(r - scenario.arm.r_max_m)))
    return max(depth, 0.0)


def collides(scenario, path, step_m: float = CHECK_STEP_M) -> bool:
    """True if the path enters an obstacle or leaves the reach deeper than 1e-9 m."""
    return path_penetration_m(scenario, path, step_m) > 1e-9


def collision_rates(scenarios, n_values=(100, 1000), seeds=RATE_SEEDS, k: int = DEFAULT_K,
                    checks=(("exact", None), ("discrete", COARSE_STEP_M), ("nodes-only", None)),
                    progress: bool = True) -> pd.DataFrame:
    """For each map, n and edge check: how often the returned path collides, over ``seeds``.

    ``progress`` shows a progress bar on stderr (notebooks turn it off: their
    outputs are compared, and ``make reproduce`` reports progress per notebook).
    """
    rows = []
    jobs = [(sc, n, mode, step) for sc in scenarios for n in n_values for mode, step in checks]
    for sc, n, mode, step in tqdm(jobs, desc="collision rates", unit="case", disable=not progress):
        optimum = shortest_path(sc).length_m
        found = hit = shorter = 0
        depths = []
        for seed in seeds:
            r = plan(sc, n, k, seed=seed, edge_check=mode, step_m=step if step else 0.01)
            if not r.found:
                continue
            found += 1
            depth = path_penetration_m(sc, r.path)
            if depth > 1e-9:
                hit += 1
                depths.append(depth)
            shorter += r.length_m < optimum - 1e-12
        rows.append({"map": sc.name, "n": n, "edge_check": mode if step is None else f"{mode} {step * 100:g} cm",
                     "runs": len(seeds), "found": found, "colliding": hit,
                     "colliding_%": 100.0 * hit / found if found else math.nan,
                     "shorter_than_optimum": shorter,
                     "median_depth_mm": 1e3 * float(np.median(depths)) if depths else 0.0})
    return pd.DataFrame(rows)


def timing_runs(scenario, n_values=(100, 1000), seeds=TABLE_SEEDS, k: int = DEFAULT_K) -> pd.DataFrame:
    """One timed plan (sampling, roadmap and query, as in the paper) per seed and n."""
    rows = []
    optimum = shortest_path(scenario).length_m
    for n in n_values:
        plan(scenario, n, k, seed=max(seeds) + 1)  # warm-up, not recorded
        for seed in seeds:
            r = plan(scenario, n, k, seed=seed)
            rows.append({"map": scenario.name, "n": n, "seed": seed, "seconds": r.seconds["total"],
                         "found": r.found, "length_m": r.length_m, "ratio_to_optimum": r.length_m / optimum,
                         "collides": collides(scenario, r.path) if r.found else False})
    return pd.DataFrame(rows)


def summarize_timings(runs: pd.DataFrame, figure_seed: int = FIGURE_SEED) -> pd.DataFrame:
    """Tables 1-2: our statistics over the repetitions beside the paper's numbers."""
    rows = []
    for (name, n), g in runs.groupby(["map", "n"], sort=False):
        ok = g[g["found"]]
        fig = g[g["seed"] == figure_seed].iloc[0]
        paper = PAPER_TABLES[(PAPER_TABLES["map"] == name) & (PAPER_TABLES["n"] == n)].iloc[0]
        mean_s = float(g["seconds"].mean())
        rows.append({
            "map": name, "n": n, "runs": len(g), "found": len(ok),
            "mean_ms": 1e3 * mean_s, "std_ms": 1e3 * float(g["seconds"].std()),
            "min_ms": 1e3 * float(g["seconds"].min()), "max_ms": 1e3 * float(g["seconds"].max()),
            "length_mean_m": float(ok["length_m"].mean()), "length_std_m": float(ok["length_m"].std()),
            "length_figure_run_m": float(fig["length_m"]),
            "ratio_to_optimum_mean": float(ok["ratio_to_optimum"].mean()),
            "colliding_runs": int(g["collides"].sum()),
            "paper_mean_s": float(paper["paper_mean_s"]), "paper_length_m": float(paper["paper_length_m"]),
            "speed_up": float(paper["paper_mean_s"]) / mean_s,
        })
    return pd.DataFrame(rows)


def save_figure(fig, name: str) -> str:
    """Write ``fig`` to ``results/<name>`` (PNG, 150 dpi) and return the name."""
    fig.savefig(results_dir() / name, dpi=150)
    return name


def save_table(table: pd.DataFrame, stem: str, floatfmt: str = ".6g") -> str:
    """Write ``results/<stem>.csv`` and ``results/<stem>.md``; return the stem."""
    out = results_dir()
    table.to_csv(out / f"{stem}.csv", index=False)
    (out / f"{stem}.md").write_text(table.to_markdown(index=False, floatfmt=floatfmt) + "\n", encoding="utf-8")
    return stem


def figure_motion(scenario, n: int = 100, seed: int = FIGURE_SEED, **timing):
    """The motion behind Figs. 8-11 (circles) and 12-15 (squares).

    The collision-free ``n``-point path of the figure run (exact edges), timed
    by :func:`scara.trajectory.time_path` with its defaults (or ``timing``),
    sampled at 1 kHz under both gravity choices. Returns the plan result, the
    trajectory (vertical gravity) and a dict of tables keyed by gravity.
    """
    from ..motion.trajectory import time_path

    r = plan(scenario, n, seed=seed)
    if not r.found:
        raise RuntimeError(f"{scenario.name}: the figure run (n = {n}, seed {seed}) found no path")
    tables = {}
    for gravity in ("vertical", "horizontal"):
        traj = time_path(r.path, scenario.arm, gravity=gravity, **timing)
        tables[gravity] = traj.table()
    return r, time_path(r.path, scenario.arm, gravity="vertical", **timing), tables


def torque_summary(tables: dict) -> pd.DataFrame:
    """Peak and RMS torque per joint [N m], one column per table (e.g. per gravity choice)."""
    return pd.DataFrame({
        name: {"peak |tau1| [N m]": t["tau1"].abs().max(), "peak |tau2| [N m]": t["tau2"].abs().max(),
               "rms tau1 [N m]": float(np.sqrt((t["tau1"] ** 2).mean())),
               "rms tau2 [N m]": float(np.sqrt((t["tau2"] ** 2).mean()))}
        for name, t in tables.items()
    })


def max_end_rate(tables: dict) -> float:
    """Largest |q'| [rad/s] or |q''| [rad/s^2] at the first and last sample of any table: 0 if all start and end at rest."""
    return max(float(t[["q1d", "q2d", "q1dd", "q2dd"]].iloc[[0, -1]].abs().to_numpy().max()) for t in tables.values())
