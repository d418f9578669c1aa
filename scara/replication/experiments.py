"""The paper's experiments, as functions the notebooks call (paper section 4).

Seeds, repetition counts and the paper's own numbers live here, so that every
notebook uses the same ones and none of them holds logic:

* :data:`FIGURE_SEED`: the one seed of every figure run (fixed in advance,
  never chosen to look like the paper's figures);
* :data:`TABLE_SEEDS`: the 20 repetitions of Tables 1-2, one seed each;
* :data:`PAPER_TABLES`: Tables 1-2 as printed.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
from tqdm import tqdm

from ..geometry.polyline import densify
from ..model.arm import PAPER_ARM, distance_from_base, is_reachable
from ..motion.report import report
from ..motion.trajectory import time_path
from ..paths import results_dir
from ..planning.hand.base_placement import path_distance_range
from ..planning.prm import DEFAULT_K, plan
from ..planning.hand.reference import shortest_path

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
    """Points along a polyline at most ``step_m`` apart, vertices included (:func:`scara.geometry.polyline.densify`)."""
    return densify(path, step_m)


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


def replication_plan(scenario, n: int, k: int = DEFAULT_K, *, seed: int = FIGURE_SEED, edge_check: str = "exact",
                     step_m: float | None = None):
    """:func:`scara.plan` as the replication runs it.

    The planner tries the straight start-goal edge first by default. The
    replication keeps that default with exact checks, where it changes
    nothing on the paper's maps (the obstacles block the straight line), and
    turns it off (``try_direct=False``) with unchecked or coarsely checked
    edges: the paper's pseudo-code has no such step, and a nodes-only check
    would accept the straight line through the obstacles, which is not the
    collision the paper reports.
    """
    return plan(scenario, n, k, seed=seed, edge_check=edge_check, step=step_m, try_direct=edge_check == "exact")


#: The three local planners compared: exact closed-form checks, points 5 cm apart, nodes only.
EDGE_CHECKS = (("exact", None), ("discrete", COARSE_STEP_M), ("nodes-only", None))


def collision_rates(scenarios, n_values=(100, 1000), seeds=RATE_SEEDS, k: int = DEFAULT_K, checks=EDGE_CHECKS,
                    progress: bool = True) -> pd.DataFrame:
    """One PRM run per map, n, edge check and seed: did it find a path, how long, does the path collide.

    One row per run, in the order map, n, edge check, seed, with the columns
    ``map``, ``n``, ``k``, ``edge_check`` (the edge checker's label), ``seed``,
    ``found``, ``length_m`` (inf if not found), ``colliding`` (the path
    enters an obstacle or leaves the reach deeper than 1e-9 m, by
    :func:`path_penetration_m`: False if no path), ``depth_m`` (that depth;
    NaN if no path), ``shorter_than_optimum`` (shorter than
    :func:`scara.shortest_path` by more than 1e-12 m, which proves a
    collision) and ``path`` (the (m, 2) polyline [m]). The per-case rates
    are :func:`summarize_collision_runs` of this table.

    ``progress`` shows a progress bar on stderr (notebooks turn it off: their
    outputs are compared, and ``make reproduce`` reports progress per notebook).
    """
    rows = []
    jobs = [(sc, n, mode, step) for sc in scenarios for n in n_values for mode, step in checks]
    for sc, n, mode, step in tqdm(jobs, desc="collision rates", unit="case", disable=not progress):
        optimum = shortest_path(sc).length_m
        for seed in seeds:
            r = replication_plan(sc, n, k, seed=seed, edge_check=mode, step_m=step)
            depth = path_penetration_m(sc, r.path) if r.found else math.nan
            rows.append({"map": sc.name, "n": n, "k": k, "edge_check": r.roadmap.edges.label, "seed": seed,
                         "found": r.found, "length_m": r.length_m, "colliding": bool(r.found and depth > 1e-9),
                         "depth_m": depth, "shorter_than_optimum": bool(r.found and r.length_m < optimum - 1e-12),
                         "path": r.path})
    return pd.DataFrame(rows)


def summarize_collision_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """How often each map, n and edge check returns a colliding path: the runs of :func:`collision_rates`, grouped.

    Columns: ``map``, ``n``, ``edge_check``, ``runs``, ``found``,
    ``colliding`` (of the found), ``colliding_%`` (of the found; NaN if none
    was found), ``shorter_than_optimum`` and ``median_depth_mm`` (median
    depth of the colliding paths [mm]; 0 if none collides).
    """
    rows = []
    for (name, n, check), g in runs.groupby(["map", "n", "edge_check"], sort=False):
        found = g[g["found"]]
        depths = found.loc[found["colliding"], "depth_m"].to_numpy()
        rows.append({"map": name, "n": n, "edge_check": check, "runs": len(g), "found": len(found),
                     "colliding": len(depths), "colliding_%": 100.0 * len(depths) / len(found) if len(found) else math.nan,
                     "shorter_than_optimum": int(found["shorter_than_optimum"].sum()),
                     "median_depth_mm": 1e3 * float(np.median(depths)) if len(depths) else 0.0})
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


def save_figures(figures: dict) -> list[str]:
    """Write each ``{name: figure}`` of ``figures`` with :func:`save_figure`; return the names."""
    return [save_figure(fig, name) for name, fig in figures.items()]


def save_table(table: pd.DataFrame, stem: str, floatfmt: str = ".6g") -> str:
    """Write ``results/<stem>.csv`` and ``results/<stem>.md``; return the stem."""
    out = results_dir()
    table.to_csv(out / f"{stem}.csv", index=False)
    (out / f"{stem}.md").write_text(table.to_markdown(index=False, floatfmt=floatfmt) + "\n", encoding="utf-8")
    return stem


def figure_motion(scenario, n: int = 100, seed: int = FIGURE_SEED, **timing):
    """The motion behind Figs. 8-11 (circles) and 12-15 (squares).

    The collision-free ``n``-point path of the figure run (exact edges), timed
    by :func:`scara.motion.time_path` with its defaults (or ``timing``),
    sampled at 1 kHz under both gravity choices. Returns the plan result, the
    trajectory (vertical gravity) and a dict of tables keyed by gravity.
    """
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


# ---- notebook 1: the scenarios (Figs. 2-3) -------------------------------------------------------


def scenario_reach_table(scenarios) -> pd.DataFrame:
    """Distance [m] of each start and goal point from a base at the origin and from the map's base.

    The published points against the reachable interval ``[r_min, r_max]``
    (README, discrepancy 1): one row per map and point.
    """
    rows = []
    for sc in scenarios:
        for label, p in (("start", sc.start), ("goal", sc.goal)):
            d0 = float(distance_from_base(p, PAPER_ARM))
            d1 = float(distance_from_base(p, sc.arm))
            rows.append((sc.name, label, p, round(d0, 4), bool(is_reachable(p, PAPER_ARM)), round(d1, 4),
                         bool(is_reachable(p, sc.arm))))
    return pd.DataFrame(rows, columns=["map", "point", "xy [m]", "r from origin [m]", "reachable", "r from our base [m]",
                                       "reachable from our base"])


def shortest_path_reach_table(scenarios) -> pd.DataFrame:
    """How far the exact shortest path stays from both reach limits of each map's base.

    Distances of the path from the base are exact (segments and arcs, by
    :func:`scara.planning.hand.base_placement.path_distance_range`), not sampled.
    """
    rows = []
    for sc in scenarios:
        ref = shortest_path(sc)
        lo, hi = path_distance_range(ref, sc.arm.base_xy_m)
        rows.append({"map": sc.name, "base [m]": sc.arm.base_xy_m, "path length [m]": ref.length_m,
                     "r min [m]": lo, "r max [m]": hi, "inside the inner limit by [m]": lo - sc.arm.r_min_m,
                     "inside the outer limit by [m]": sc.arm.r_max_m - hi})
    return pd.DataFrame(rows)


# ---- notebook 2: PRM paths (Figs. 4-7) -----------------------------------------------------------

#: The four PRM figures of the paper: (map, n) -> figure number.
FIGURE_RUNS = {("circles", 100): 4, ("circles", 1000): 5, ("squares", 100): 6, ("squares", 1000): 7}


def figure_plans(maps: dict, seed: int = FIGURE_SEED) -> dict:
    """The runs of Figs. 4-7: (map, n) -> :class:`scara.PlanResult` (exact edges, ``seed``)."""
    return {(name, n): plan(maps[name], n, seed=seed) for name, n in FIGURE_RUNS}


def figure_runs_table(maps: dict, runs: dict, optimum: dict) -> pd.DataFrame:
    """Figs. 4-7: each run's length against the exact optimum and the paper's length (Tables 1-2)."""
    rows = []
    for (name, n), r in runs.items():
        paper = PAPER_TABLES[(PAPER_TABLES["map"] == name) & (PAPER_TABLES["n"] == n)].iloc[0]
        rows.append({"map": name, "n": n, "found": r.found, "nodes": r.n_nodes, "edges": r.n_edges,
                     "our length [m]": round(r.length_m, 5), "optimum [m]": round(optimum[name].length_m, 5),
                     "ratio": round(r.length_m / optimum[name].length_m, 4),
                     "collides": collides(maps[name], r.path),
                     "paper length [m]": paper["paper_length_m"], "paper: collides": paper["paper_says_collides"]})
    return pd.DataFrame(rows)


def edge_check_panels(scenario, n: int, seed: int = FIGURE_SEED, exact=None) -> dict:
    """The same run (same seed, same samples) with each edge check of :data:`EDGE_CHECKS`.

    Returns panel title -> :class:`scara.PlanResult`; each title says whether
    the path collides and how deep [mm]. ``exact``, if given, is the run with
    exact edges, reused instead of planned again.
    """
    panels = {}
    for mode, step in EDGE_CHECKS:
        r = exact if mode == "exact" and exact is not None else replication_plan(
            scenario, n, seed=seed, edge_check=mode, step_m=step)
        verdict = "COLLIDES" if collides(scenario, r.path) else "free"
        panels[f"{r.roadmap.edges.label}: {verdict}, {1e3 * path_penetration_m(scenario, r.path):.1f} mm deep"] = r
    return panels


# ---- notebook 3: joint motion and torques (Figs. 8-15) -------------------------------------------


@dataclasses.dataclass(frozen=True)
class TimedFigureRun:
    """The figure run on one map timed (notebook 3, once per map): the plan, its motion, its checks and its torque peaks.

    ``tables`` maps each gravity choice to the 1 kHz trajectory table;
    ``report`` is :func:`scara.motion.report` of the vertical-gravity
    table; ``peaks`` is :func:`torque_summary` rounded to 4 decimals, and
    ``gravity_share_rms_tau1_pct`` the share [%] of joint 1's RMS torque that
    vertical gravity accounts for (from the rounded peaks).
    """

    scenario: object
    result: object
    trajectory: object
    tables: dict
    report: object
    peaks: pd.DataFrame
    gravity_share_rms_tau1_pct: float


def timed_figure_run(scenario, n: int = 100, seed: int = FIGURE_SEED) -> TimedFigureRun:
    """The motion of the figure run on ``scenario`` (:func:`figure_motion`), with its report and torque peaks."""
    result, traj, tables = figure_motion(scenario, n=n, seed=seed)
    peaks = torque_summary(tables).round(4)
    share = 100 * (1 - peaks.loc["rms tau1 [N m]", "horizontal"] / peaks.loc["rms tau1 [N m]", "vertical"])
    return TimedFigureRun(scenario, result, traj, tables, report(traj, tables["vertical"], scenario), peaks, float(share))


# ---- notebook 5: Tables 1-2 ---------------------------------------------------------------------


def paper_table_files(table: pd.DataFrame) -> dict:
    """The rows of :func:`summarize_timings` split into Table 1 (circles) and Table 2 (squares): file stem -> rows."""
    return {f"table{number}_{name}": table[table["map"] == name] for number, name in ((1, "circles"), (2, "squares"))}


def growth_table(table: pd.DataFrame) -> pd.DataFrame:
    """Mean time [ms] at n = 100 and 1000 per map, and how much it grows, ours beside the paper's."""
    growth = table.pivot(index="map", columns="n", values="mean_ms")
    growth["ours: 1000 / 100"] = growth[1000] / growth[100]
    paper = PAPER_TABLES.pivot(index="map", columns="n", values="paper_mean_s")
    growth["paper: 1000 / 100"] = paper[1000] / paper[100]
    return growth
