"""Benchmark of the whole PRM plan against a minimal floor pipeline (``make bench``).

For each map and each sample count, 20 repetitions (seeds 0-19) of the whole
plan, sampling to path, with the networkx roadmap (:func:`scara.prm.plan`);
then the same work done by :func:`floor_plan`, a minimal pipeline with no
networkx (the same samples, renumbered in the same KD-tree leaf order,
KD-tree neighbours, the same vectorised exact edge check,
:func:`scipy.sparse.csgraph.dijkstra`), whose time is the floor that the
planner's overheads are measured against. Peak memory is measured in one
further, untimed run under :mod:`tracemalloc` (numpy reports its buffers to it).

Each repetition starts with no roadmap alive: the previous result is
released before the next plan is timed, so that every repetition starts
from the same state (otherwise the old roadmap is still alive while the new
one is built, for the garbage collector to scan and to hold its memory).

The path length is the median over the repetitions that found a path
(``found`` says how many did). Usage:
``python -m benchmarks.bench [--n 100 1000 ...] [--reps 20] [--csv FILE] [--check]``;
after the table it prints each of :data:`TARGETS` that the sizes run cover,
measured and met or not (``--check``: exit code 1 if one is missed).

The online section (``--online-only``, and part of the full run) times the
online replanning's update per tick over real episodes, against whole plans
from scratch measured in the same run (:func:`online_run`).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import re
import time
import tracemalloc

import numpy as np
import pandas as pd
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra
from tqdm import tqdm

from scara.cli.options import positive_int
from scara.geometry.segments import segments_free
from scara.machine import machine_info
from scara.planning.hand.reference import shortest_path
from scara.planning.hand.space import CartesianSpace
from scara.planning.metrics import MetricSpace
from scara.planning.neighbours import unique_pairs
from scara.planning.problem import make_problem
from scara.planning.prm import DEFAULT_K, PRMSettings, load_planner, make_planner, plan
from scara.planning.samplers import sample_free
from scara.planning.spaces import space_class
from scara.world.generators import random_circles
from scara.world.scenario import load_scenario

SIZES = (100, 1000, 10_000, 100_000)
REPS = 20

#: The upper limits of the plan over the floor [-] at every size, and of its peak memory [MB] at n = 100 000
#: (:data:`TARGETS`, :func:`core_table`).
FLOOR_TARGET = 1.4
PEAK_MB_TARGET = 200.0
#: The targets, on the 2-core machine: (what, n, column, upper limit). Times
#: are ratios to the floor measured in the same run, since absolute times on
#: this machine swing by up to 90 % from one minute to the next.
TARGETS = (
    ("plan / floor [-]", 1000, "ratio_to_floor", FLOOR_TARGET),
    ("plan / floor [-]", 10_000, "ratio_to_floor", FLOOR_TARGET),
    ("plan / floor [-]", 100_000, "ratio_to_floor", FLOOR_TARGET),
    ("peak memory [MB]", 100_000, "peak_mb", PEAK_MB_TARGET),
)


def floor_plan(scenario, n: int, k: int = DEFAULT_K, seed: int = 0) -> tuple[float, dict[str, float]]:
    """Minimal PRM with the same samples and edges, no networkx: (hand path length [m], seconds by phase).

    Returns ``math.inf`` as the length if no path is found.
    """
    t0 = time.perf_counter()
    space = CartesianSpace(scenario)
    metric = MetricSpace("euclidean", scenario.arm)  # the planner's KD-tree settings and thread rule
    pts, _ = sample_free(space, n, np.random.default_rng(seed))
    t1 = time.perf_counter()
    pts = pts[metric.tree(pts).indices]  # leaf order, as the planner
    tree = metric.tree(pts)
    _, idx = metric.knn(tree, pts, k + 1)
    a, b = unique_pairs(idx, n)
    ends = np.array([scenario.start, scenario.goal])
    _, end_idx = metric.knn(tree, ends, k)
    t2 = time.perf_counter()
    # Roadmap edges, the ends' links, and the direct edge from start to goal (which the planner tries first).
    ea = np.concatenate([pts[a], np.repeat(ends, end_idx.shape[1], axis=0), ends[:1]])
    eb = np.concatenate([pts[b], pts[end_idx.ravel()], ends[1:]])
    ia = np.concatenate([a, np.repeat([n, n + 1], end_idx.shape[1]), [n]])
    ib = np.concatenate([b, end_idx.ravel(), [n + 1]])
    ok = segments_free(ea, eb, scenario.obstacles, scenario.arm)
    t3 = time.perf_counter()
    ia, ib, w = ia[ok], ib[ok], np.hypot(*(ea[ok] - eb[ok]).T)
    graph = csr_array((np.concatenate([w, w]), (np.concatenate([ia, ib]), np.concatenate([ib, ia]))), shape=(n + 2, n + 2))
    dist = dijkstra(graph, indices=n, return_predecessors=False)
    t4 = time.perf_counter()
    return float(dist[n + 1]), {"sample": t1 - t0, "neighbours": t2 - t1, "edge_check": t3 - t2, "search": t4 - t3,
                                "total": t4 - t0}


def peak_memory_mb(scenario, n: int, k: int = DEFAULT_K) -> float:
    """Peak traced memory [MB] of one whole plan."""
    tracemalloc.start()
    try:
        plan(scenario, n, k, seed=0)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak / 1e6


def run(sizes=SIZES, reps: int = REPS, k: int = DEFAULT_K, maps=("circles", "squares")) -> pd.DataFrame:
    rows = []
    scenarios = {name: load_scenario(name) for name in maps}
    optima = {name: shortest_path(sc).length_m for name, sc in scenarios.items()}
    jobs = [(m, n) for m in maps for n in sizes]
    for name, n in tqdm(jobs, desc="benchmark", unit="case"):
        sc, optimum = scenarios[name], optima[name]
        plan(sc, n, k, seed=reps)  # warm-up, not timed
        floor_plan(sc, n, k, seed=reps)
        totals, phases, lengths, floors, floor_phases = [], [], [], [], []
        for seed in range(reps):
            r = plan(sc, n, k, seed=seed)
            totals.append(r.seconds["total"])
            phases.append(r.seconds)
            lengths.append(r.length_m)
            del r  # every repetition starts with no roadmap alive (see the module docstring)
            f_len, f_sec = floor_plan(sc, n, k, seed=seed)
            floors.append(f_sec["total"])
            floor_phases.append(f_sec)
            if not math.isclose(f_len, lengths[-1], rel_tol=1e-12, abs_tol=1e-12) and math.isfinite(lengths[-1]):
                raise AssertionError(f"floor and planner disagree on {name} n={n} seed={seed}: {f_len} vs {lengths[-1]}")
        ph, fph = pd.DataFrame(phases).median(), pd.DataFrame(floor_phases).median()
        med, floor = float(np.median(totals)), float(np.median(floors))
        found = [x for x in lengths if math.isfinite(x)]
        length = float(np.median(found)) if found else math.inf
        rows.append({
            "map": name, "n": n, "median_ms": 1e3 * med,
            **{f"{p}_ms": 1e3 * ph[p] for p in ("sample", "neighbours", "edge_check", "graph", "query")},
            "floor_ms": 1e3 * floor, "ratio_to_floor": med / floor,
            **{f"floor_{p}_ms": 1e3 * fph[p] for p in ("sample", "neighbours", "edge_check", "search")},
            "found": f"{len(found)}/{reps}", "length_m_median": length, "ratio_to_optimum": length / optimum,
            "peak_mb": peak_memory_mb(sc, n, k),
        })
    return pd.DataFrame(rows)


#: The cost of ``import scara`` against ``import numpy, networkx`` (fresh interpreters, interleaved), and its target.
IMPORT_REPS = 20
IMPORT_TARGET = 1.0


def import_run(reps: int = IMPORT_REPS) -> pd.DataFrame:
    """Seconds of the import statement alone, ``import scara`` and ``import numpy, networkx``, each in a fresh
    interpreter (``sys.executable -c``), ``reps`` of each interleaved: medians and their ratio. ``import scara``
    loads numpy and the package's own modules (networkx, scipy and the rest load where they are first used)."""
    import subprocess
    import sys

    code = "import time; t0 = time.perf_counter(); import {}; print(time.perf_counter() - t0)"
    times = {"scara": [], "numpy, networkx": []}
    for _ in range(reps):
        for modules, out in times.items():
            got = subprocess.run([sys.executable, "-c", code.format(modules)], capture_output=True, text=True,
                                 check=True)
            out.append(float(got.stdout.strip()))
    scara_s, base_s = (float(np.median(times[m])) for m in ("scara", "numpy, networkx"))
    return pd.DataFrame([{"import_scara_ms": 1e3 * scara_s, "import_numpy_networkx_ms": 1e3 * base_s,
                          "ratio": scara_s / base_s, "reps": reps}])


#: A query on a roadmap loaded from a file against building that roadmap: size, and target on the ratio.
LOADED_N = 100_000
LOADED_TARGET = 0.2


def loaded_run(n: int = LOADED_N, reps: int = REPS, maps=("circles", "squares")) -> pd.DataFrame:
    """Per map and seed: build a roadmap of ``n`` nodes (:func:`scara.planning.prm.make_planner`, timed), query it,
    save it (:meth:`~scara.planning.prm.PRM.save`), load it (:func:`~scara.planning.prm.load_planner`, timed) and
    query the loaded roadmap (timed); medians over the seeds of the build, the load and both queries [ms], the
    loaded query over the build, and whether every loaded answer was the built one's, bit for bit."""
    import tempfile
    from pathlib import Path

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "roadmap.npz"
        for name in tqdm(maps, desc="loaded roadmaps", unit="map"):
            problem = make_problem(load_scenario(name))
            make_planner(problem, PRMSettings(1000), reps).solve()  # warm-up, not timed
            build, load, fresh, loaded, same = [], [], [], [], True
            for seed in range(reps):
                t0 = time.perf_counter()
                planner = make_planner(problem, PRMSettings(n), seed)
                t1 = time.perf_counter()
                first = planner.solve()
                t2 = time.perf_counter()
                planner.save(path)
                del planner
                t3 = time.perf_counter()
                again = load_planner(path, problem)
                t4 = time.perf_counter()
                answer = again.solve()
                t5 = time.perf_counter()
                same &= bool(np.array_equal(first.path, answer.path) and first.cost == answer.cost)
                build.append(t1 - t0), fresh.append(t2 - t1), load.append(t4 - t3), loaded.append(t5 - t4)
                del again, first, answer
            med = {k: float(np.median(v)) for k, v in
                   (("build", build), ("load", load), ("fresh", fresh), ("loaded", loaded))}
            rows.append({"map": name, "n": n, "build_ms": 1e3 * med["build"], "load_ms": 1e3 * med["load"],
                         "query_ms": 1e3 * med["fresh"], "loaded_query_ms": 1e3 * med["loaded"],
                         "loaded_query_over_build": med["loaded"] / med["build"], "same_answers": bool(same)})
    return pd.DataFrame(rows)


def core_table(plans: pd.DataFrame, joint: pd.DataFrame, imports: pd.DataFrame, loaded: pd.DataFrame) -> pd.DataFrame:
    """The planning core's targets, each measured as a ratio in the same run, with the absolute medians beside it:
    the hand plan over the floor at each size, the peak memory at the largest, the joint plan over the hand plan,
    ``import scara`` over ``import numpy, networkx``, a query on a loaded roadmap over building it."""
    rows = []
    for _, r in plans.iterrows():
        rows.append({"measure": "hand plan / floor", "map": r["map"], "n": r["n"], "ratio": r["ratio_to_floor"],
                     "target": FLOOR_TARGET, "absolute": f"{r['median_ms']:.4g} / {r['floor_ms']:.4g} ms"})
    for _, r in plans[plans["n"] == plans["n"].max()].iterrows():
        rows.append({"measure": "peak memory [MB]", "map": r["map"], "n": r["n"], "ratio": r["peak_mb"],
                     "target": PEAK_MB_TARGET, "absolute": f"{r['peak_mb']:.4g} MB"})
    for _, r in joint[joint["n"] == 1000].iterrows():
        rows.append({"measure": "joint plan / hand plan", "map": r["map"], "n": r["n"], "ratio": r["ratio_to_hand"],
                     "target": JOINT_HAND_TARGET, "absolute": f"{r['joint_ms']:.4g} / {r['hand_ms']:.4g} ms"})
    for _, r in imports.iterrows():
        rows.append({"measure": "import scara / import numpy, networkx", "map": "", "n": 0, "ratio": r["ratio"],
                     "target": IMPORT_TARGET,
                     "absolute": f"{r['import_scara_ms']:.4g} / {r['import_numpy_networkx_ms']:.4g} ms"})
    for _, r in loaded.iterrows():
        rows.append({"measure": "query on a loaded roadmap / building it", "map": r["map"], "n": r["n"],
                     "ratio": r["loaded_query_over_build"], "target": LOADED_TARGET,
                     "absolute": f"{r['loaded_query_ms']:.4g} / {r['build_ms']:.4g} ms"})
    table = pd.DataFrame(rows)
    table["met"] = table["ratio"] <= table["target"]
    return table


#: The whole arm: joint-space plan against the hand-space plan of the same run, at these sizes.
JOINT_SIZES = (1000, 10_000)
#: The upper limit of the joint plan over the hand plan [-] at n = 1000 (:data:`JOINT_TARGETS`, :func:`core_table`).
JOINT_HAND_TARGET = 2.0
#: Targets of the joint-space plan: (what, n, column, upper limit).
JOINT_TARGETS = (
    ("joint plan / hand plan [-]", 1000, "ratio_to_hand", JOINT_HAND_TARGET),
    ("joint plan peak memory [MB]", 1000, "peak_mb", 50.0),
)
#: Configurations per edge of the dense re-check of every returned joint path (outside the timing).
DENSE_CHECK_PER_EDGE = 2000


def joint_run(sizes=JOINT_SIZES, reps: int = REPS, k: int = DEFAULT_K, maps=("circles", "squares")) -> pd.DataFrame:
    """The whole joint-space plan (build and query, certified edges) at its whole-arm base, beside the hand plan.

    Both are timed in the same run, interleaved seed by seed (the hand plan on
    the scenario as published, the joint plan with ``[base.whole_arm]``).
    Every returned joint path is then re-checked densely
    (:data:`DENSE_CHECK_PER_EDGE` configurations per edge, exact validity),
    untimed: ``certified`` is True if every one passed.
    """
    rows = []
    jobs = [(m, n) for m in maps for n in sizes]
    for name, n in tqdm(jobs, desc="joint space", unit="case"):
        hand_sc = load_scenario(name)
        sc = space_class("joint").placed(hand_sc)  # the arm at the whole-arm base
        plan(sc, n, k, seed=reps, space="joint")  # warm-up, not timed
        plan(hand_sc, n, k, seed=reps)
        joint_s, hand_s, phases, found, dense_ok, costs = [], [], [], 0, True, []
        for seed in range(reps):
            r = plan(sc, n, k, seed=seed, space="joint")
            joint_s.append(r.seconds["total"])
            phases.append(r.seconds)
            if r.found:
                found += 1
                costs.append(r.cost)
                dense_ok &= dense_free(r)
            del r
            h = plan(hand_sc, n, k, seed=seed)
            hand_s.append(h.seconds["total"])
            del h
        ph = pd.DataFrame(phases).median()
        med, hand = float(np.median(joint_s)), float(np.median(hand_s))
        tracemalloc.start()
        try:
            plan(sc, n, k, seed=0, space="joint")
            peak = tracemalloc.get_traced_memory()[1] / 1e6
        finally:
            tracemalloc.stop()
        rows.append({"map": name, "n": n, "base": sc.arm.base_xy_m, "joint_ms": 1e3 * med,
                     **{f"{p}_ms": 1e3 * ph[p] for p in ("sample", "neighbours", "edge_check", "graph", "query")},
                     "hand_ms": 1e3 * hand, "ratio_to_hand": med / hand, "found": f"{found}/{reps}",
                     "cost_rad_median": float(np.median(costs)) if costs else math.inf,
                     "peak_mb": peak, "certified": bool(dense_ok)})
    return pd.DataFrame(rows)


def dense_free(result) -> bool:
    """Every edge of a path free at :data:`DENSE_CHECK_PER_EDGE` states (its space's exact validity)."""
    space, path = result.roadmap.space, result.path
    t = np.linspace(0.0, 1.0, DENSE_CHECK_PER_EDGE)
    for a, b in zip(path[:-1], path[1:]):
        q = space.interpolate(np.repeat(a[None], t.size, 0), np.repeat(b[None], t.size, 0), t)
        if not np.all(result.roadmap.validity.valid(q)):
            return False
    return True


def check_joint_targets(table: pd.DataFrame) -> pd.DataFrame:
    """Each :data:`JOINT_TARGETS` entry, and the dense re-check, against every map's row of that ``n``."""
    rows = []
    for what, n, column, limit in JOINT_TARGETS:
        for _, row in table[table["n"] == n].iterrows():
            value = float(row[column])
            rows.append({"target": what, "map": row["map"], "n": n, "measured": value, "limit": limit,
                         "met": bool(value <= limit)})
    for _, row in table.iterrows():
        rows.append({"target": "every joint path free (dense re-check)", "map": row["map"], "n": row["n"],
                     "measured": float(row["certified"]), "limit": 1.0, "met": bool(row["certified"])})
    return pd.DataFrame(rows, columns=["target", "map", "n", "measured", "limit", "met"])


#: PRM*, lazy PRM* and PRM (k = 10) at this size, interleaved seed by seed in the same run.
PLANNERS_N = 10_000
#: Targets of the planners' section: (what, column, limit, "max" if the value must not exceed it, else "min").
PLANNER_TARGETS = (
    ("PRM* median length / optimum [-]", "prm*_ratio", 1.006, "max"),
    ("PRM* plan / PRM (k = 10) plan [-]", "prm*_over_prm", 4.0, "max"),
    ("eager / lazy PRM* edge checks [-]", "checks_eager_over_lazy", 10.0, "min"),
    ("eager / lazy PRM* plan time [-]", "eager_over_lazy", 2.0, "min"),
    ("largest |lazy - eager| length / length [-]", "lazy_length_diff", 1e-12, "max"),
)


def planners_run(n: int = PLANNERS_N, reps: int = REPS, maps=("circles", "squares")) -> pd.DataFrame:
    """PRM (k = 10), PRM* and lazy PRM* on the same seeds, interleaved, hand space, exact edges.

    Per map: the median plan times [ms] and their ratios, the median length
    over the exact optimum (PRM*), the median edge checks, and the largest
    relative difference between the lazy and the eager PRM*'s lengths.
    """
    rows = []
    for name in tqdm(maps, desc="planners", unit="map"):
        sc = load_scenario(name)
        optimum = shortest_path(sc).length_m
        for planner in ("prm", "prm*", "lazy-prm*"):
            plan(sc, n, seed=reps, planner=planner)  # warm-up (imports, caches), not timed
        t = {p: [] for p in ("prm", "prm*", "lazy-prm*")}
        ratio, checks, lazy_checks, diff, found = [], [], [], 0.0, 0
        for seed in range(reps):
            lengths = {}
            for planner in t:
                r = plan(sc, n, seed=seed, planner=planner)
                t[planner].append(r.seconds["total"])
                lengths[planner] = r.length_m
                if planner == "prm*":
                    checks.append(r.edges_checked)
                    ratio.append(r.length_m / optimum)
                    found += r.found
                if planner == "lazy-prm*":
                    lazy_checks.append(r.edges_checked)
                del r
            diff = max(diff, abs(lengths["lazy-prm*"] - lengths["prm*"]) / lengths["prm*"])
        med = {p: float(np.median(v)) for p, v in t.items()}
        rows.append({"map": name, "n": n, "prm_ms": 1e3 * med["prm"], "prm*_ms": 1e3 * med["prm*"],
                     "lazy-prm*_ms": 1e3 * med["lazy-prm*"], "prm*_over_prm": med["prm*"] / med["prm"],
                     "eager_over_lazy": med["prm*"] / med["lazy-prm*"], "prm*_ratio": float(np.median(ratio)),
                     "prm*_ratio_max": float(np.max(ratio)), "found": f"{found}/{reps}",
                     "prm*_checks": float(np.median(checks)), "lazy_checks": float(np.median(lazy_checks)),
                     "checks_eager_over_lazy": float(np.median(checks) / np.median(lazy_checks)),
                     "lazy_length_diff": diff})
    return pd.DataFrame(rows)


#: The sweep runner: this many runs at n = 1000 (circles and squares, PRM, uniform), --jobs 1 against --jobs 2.
SWEEP_RUNS = 2000
SWEEP_TARGET = 1.7  # at least this speed-up with two workers


def sweep_speedup(runs: int = SWEEP_RUNS) -> pd.DataFrame:
    """Wall time of one sweep of ``runs`` plans with one worker and with two, and the ratio (same run)."""
    from scara.study.sweep import parse_spec, run_sweep

    spec = parse_spec({"sweep": {"maps": ["circles", "squares"], "n": [1000], "seeds": runs // 2, "seed": 1}})
    seconds, tables = {}, {}
    for jobs in (1, 2):
        t0 = time.perf_counter()
        tables[jobs] = run_sweep(spec, jobs=jobs, progress=False)
        seconds[jobs] = time.perf_counter() - t0
    same = tables[1].drop(columns=[c for c in tables[1] if c.startswith("seconds")]).equals(
        tables[2].drop(columns=[c for c in tables[2] if c.startswith("seconds")]))
    return pd.DataFrame([{"runs": len(tables[1]), "jobs1_s": seconds[1], "jobs2_s": seconds[2],
                          "speedup": seconds[1] / seconds[2], "same_table": bool(same)}])


def check_planner_targets(table: pd.DataFrame) -> pd.DataFrame:
    """Each :data:`PLANNER_TARGETS` entry against every map's row."""
    rows = []
    for what, column, limit, kind in PLANNER_TARGETS:
        for _, row in table.iterrows():
            value = float(row[column])
            rows.append({"target": what, "map": row["map"], "n": row["n"], "measured": value,
                         "limit": f"{'<=' if kind == 'max' else '>='} {limit:g}",
                         "met": bool(value <= limit if kind == "max" else value >= limit)})
    return pd.DataFrame(rows)


#: The time-optimal timing: plans at this size in these spaces, and the target on the median time to time one path
#: [ms], for the spaces it is set for (the paper's).
TIMING_N = 1000
TIMING_SPACES = ("hand", "joint")
TIMING_TARGET_MS = 100.0
TIMING_TARGET_SPACES = ("hand",)
#: The jerk-limited timing of the same plans: at most this long [ms] (median), and at most this many times the
#: time-optimal timing's own solve time on the same plan.
JERK_TARGET_MS = 100.0
JERK_OVER_OPTIMAL_TARGET = 2.0


#: The same-run reference of the timing: toppra alone on this many straight joint edges of this many grid points.
FLOOR_EDGES, FLOOR_POINTS = 30, 50


def toppra_floor_ms(edges: int = FLOOR_EDGES, points: int = FLOOR_POINTS, reps: int = 5) -> float:
    """Median time [ms] of toppra used as its documentation shows, with nothing of this project's around it: one
    TOPPRA problem per straight joint edge (a two-point ``SplineInterpolator``), ``points`` grid points each, its
    stock speed and acceleration constraints, the Seidel solver. (Its stock torque constraint calls the inverse
    dynamics three times per grid point, from Python: with the model's that takes about ten times as long, so it
    is left out.) How fast the machine runs toppra, in the same run as :func:`timing_run`."""
    import toppra
    import toppra.algorithm
    import toppra.constraint as tc

    rng = np.random.default_rng(0)
    q = np.cumsum(rng.uniform(-0.15, 0.15, size=(edges + 1, 2)), axis=0) + [0.3, 1.2]
    limits = [tc.JointVelocityConstraint(np.array([[-3.0, 3.0]] * 2)),
              tc.JointAccelerationConstraint(np.array([[-20.0, 20.0]] * 2))]
    times = []
    for _ in range(reps + 1):  # the first is a warm-up
        t0 = time.perf_counter()
        for a, b in zip(q[:-1], q[1:]):
            path = toppra.SplineInterpolator([0.0, 1.0], np.array([a, b]))
            problem = toppra.algorithm.TOPPRA(limits, path, gridpoints=np.linspace(0.0, 1.0, points),
                                              solver_wrapper="seidel")
            problem.compute_parameterization(0.0, 0.0)
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times[1:]))


def timing_run(n: int = TIMING_N, reps: int = REPS, maps=("circles", "squares")) -> pd.DataFrame:
    """Time-optimal (TOPP-RA) and jerk-limited (ruckig) timing of ``reps`` plans per map and space, both gravity
    choices.

    Per (map, space, gravity): the median number of edges, the median wall
    time of ``time_path(..., timing="optimal")`` [ms] and of the plan itself
    (hand space: interleaved in the same run), the median and largest ratio
    of the quintic duration to the optimal one, the median and largest share
    of time with no limit within 2 %, and the largest excess over a limit on
    a 1 kHz resampling; for ``timing="jerk"`` (default limits), the median wall
    time [ms], its median ratio to the optimal timing's on the same plan, the
    median ratio of the durations, and the largest excess over a limit
    (jerk included) at 1 kHz.
    """
    from scara.motion.jerk import DEFAULT_JERK_LIMITS, limit_ratios
    from scara.motion.limits import share_none_active
    from scara.motion.optimal import DEFAULT_LIMITS

    limits = DEFAULT_LIMITS
    rows = []
    for name in tqdm(maps, desc="timing", unit="map"):
        for space in TIMING_SPACES:
            sc = load_scenario(name)
            warm = plan(sc, n, seed=reps, space=space)  # warm-up (imports: toppra, caches), not timed
            warm.trajectory(timing="optimal")
            warm.trajectory(timing="jerk")
            stats = {g: {"ms": [], "plan_ms": [], "ratio": [], "none": [], "excess": [], "edges": [], "jerk_ms": [],
                         "jerk_over_optimal": [], "jerk_duration": [], "jerk_excess": []}
                     for g in ("vertical", "horizontal")}
            for seed in range(reps):
                r = plan(sc, n, seed=seed, space=space)
                if not r.found:
                    continue
                for gravity, st in stats.items():
                    t0 = time.perf_counter()
                    optimal = r.trajectory(gravity=gravity, timing="optimal")
                    st["ms"].append(1e3 * (time.perf_counter() - t0))
                    st["plan_ms"].append(1e3 * r.seconds["total"])
                    st["edges"].append(len(r.path) - 1)
                    st["ratio"].append(r.trajectory(gravity=gravity).duration_s / optimal.duration_s)
                    table = optimal.table(1000.0)
                    st["none"].append(share_none_active(table, limits))
                    over = [v.peak / v.limit - 1 for v in limits.violations(table)]
                    st["excess"].append(max(over, default=0.0))
                    t0 = time.perf_counter()
                    jerk = r.trajectory(gravity=gravity, timing="jerk")
                    st["jerk_ms"].append(1e3 * (time.perf_counter() - t0))
                    st["jerk_over_optimal"].append(st["jerk_ms"][-1] / st["ms"][-1])
                    st["jerk_duration"].append(jerk.duration_s / optimal.duration_s)
                    ratios = limit_ratios(jerk, DEFAULT_JERK_LIMITS, jerk.sample_times(1000.0))
                    st["jerk_excess"].append(max(float(np.max(v)) for v in ratios.values()) - 1.0)
            for gravity, st in stats.items():
                rows.append({"map": name, "space": space, "gravity": gravity, "plans": len(st["ms"]),
                             "edges": float(np.median(st["edges"])), "optimal_ms": float(np.median(st["ms"])),
                             "plan_ms": float(np.median(st["plan_ms"])),
                             "timing_over_plan": float(np.median(st["ms"]) / np.median(st["plan_ms"])),
                             "quintic_over_optimal": float(np.median(st["ratio"])),
                             "ratio_min": float(np.min(st["ratio"])), "ratio_max": float(np.max(st["ratio"])),
                             "none_active": float(np.median(st["none"])), "none_active_max": float(np.max(st["none"])),
                             "largest_excess": float(np.max(st["excess"])),
                             "jerk_ms": float(np.median(st["jerk_ms"])),
                             "jerk_over_optimal_ms": float(np.median(st["jerk_over_optimal"])),
                             "jerk_over_optimal_duration": float(np.median(st["jerk_duration"])),
                             "jerk_largest_excess": float(np.max(st["jerk_excess"]))})
    return pd.DataFrame(rows)


def _timing_section(reps: int) -> bool:
    """Run, print and check the time-optimal timing; True if the target was met (hand space, every map, gravity)."""
    floor_before = toppra_floor_ms()
    table = timing_run(reps=reps)
    floor = 0.5 * (floor_before + toppra_floor_ms())
    table["over_toppra_floor"] = table["optimal_ms"] / floor
    _print_section(f"time-optimal timing (TOPP-RA, rest at every corner) of plans at n = {TIMING_N}, {reps} seeds per "
                   f"map and space; times in ms (medians), durations quintic / optimal:", table)
    print(f"toppra floor (toppra alone, stock constraints, {FLOOR_EDGES} straight joint edges of {FLOOR_POINTS} grid "
          f"points, before and after): {floor_before:.1f} and {2 * floor - floor_before:.1f} ms")
    paper = table[table["space"].isin(TIMING_TARGET_SPACES)]
    each = (("timing one paper path [ms]", "optimal_ms", TIMING_TARGET_MS),
            ("jerk-limited timing of it [ms]", "jerk_ms", JERK_TARGET_MS),
            ("jerk-limited / time-optimal solve", "jerk_over_optimal_ms", JERK_OVER_OPTIMAL_TARGET))
    targets = pd.DataFrame([{"target": what, "map": r["map"], "gravity": r["gravity"], "edges": r["edges"],
                             "measured": r[column], "limit": f"<= {limit:g}", "met": bool(r[column] <= limit)}
                            for what, column, limit in each for _, r in paper.iterrows()])
    _print_targets(targets)
    return bool(targets["met"].all())


#: The online replanning: roadmaps of this size, random crossing episodes per map in each space
#: (a joint episode takes about 6 s on the 2-core machine), the circles' top speed [m/s], from-scratch plans after
#: each episode, and the blocked states on which the warm A* is raced against the cold one.
ONLINE_N = 1000
ONLINE_EPISODES = (("hand", 10), ("joint", 4))
ONLINE_SPEED_MPS = 0.3
ONLINE_SCRATCH_PER_EPISODE = 2
ONLINE_SEARCH_SAMPLES = 30
#: Targets of the online section: (what, space, column, limit, "max" if the value must not exceed it, else "min").
ONLINE_TARGETS = (
    ("update median [ms]", "hand", "update_p50_ms", 2.0, "max"),
    ("update p99 [ms]", "hand", "update_p99_ms", 5.0, "max"),
    ("from scratch / update median [-]", "hand", "scratch_over_update", 3.0, "min"),
    ("update median [ms]", "joint", "update_p50_ms", 10.0, "max"),
)
#: The columns of :func:`online_run` printed as the update table, and as the same-run references' table.
ONLINE_UPDATE_COLUMNS = ("map", "space", "n", "episodes", "ticks", "update_p50_ms", "update_p99_ms", "update_max_ms",
                         "lookup_p50_ms", "recheck_p50_ms", "search_p50_ms", "searched_share",
                         "search_searched_p50_ms", "update_searched_p50_ms", "rechecked_p50")
ONLINE_REFERENCE_COLUMNS = ("map", "space", "scratch_ms", "scratch_found", "scratch_over_update",
                            "scratch_over_update_searched", "found_share", "warm_ms", "cold_ms", "cold_over_warm",
                            "connected_ms", "search_samples", "same_cost")


def online_run(n: int = ONLINE_N, episodes=None, maps=("circles", "squares"), speed_mps: float = ONLINE_SPEED_MPS,
               scratch_per_episode: int = ONLINE_SCRATCH_PER_EPISODE, search_samples: int = ONLINE_SEARCH_SAMPLES,
               max_time_s: float | None = None) -> pd.DataFrame:
    """The online update over real episodes, and two same-run references; one row per (map, space).

    Per map and space: one roadmap of ``n`` nodes (:func:`scara.online.simulate.build_online`, seed 0), then
    ``episodes[space]`` episodes (``episodes``: ``(space, count)`` pairs, default :data:`ONLINE_EPISODES`) of :func:`scara.online.episodes.random_crossings` (seeds 0, 1, ...; circles up to
    ``speed_mps``) at the default :class:`~scara.online.simulate.OnlineSettings` (100 Hz; ``max_time_s`` if given).
    The per-tick ``update_ms`` (index lookup + re-check + re-search where the tick searched) of every episode is
    pooled: its median, 99th percentile and largest value, the phases' medians, and the share of ticks that
    searched (with the search's and the whole update's median over those ticks).

    References, in the same run:

    * **from scratch**: after each episode, ``scratch_per_episode`` whole plans (:func:`scara.planning.prm.plan`,
      ``n`` samples, seeds 1, 2, ..., wall time of the call) of the episode's busiest tick (the most edges blocked,
      the arm not at the goal) frozen: its moving obstacles where they are then, as fixed ones, and the start where
      the arm's hand is then. A tick whose ends are in an obstacle (:class:`~scara.planning.prm.EndError`) gives way
      to the next busiest. ``scratch_over_update`` is their median over ``update_p50_ms``;
      ``scratch_over_update_searched`` over the median update of the ticks that searched.
    * **warm against cold A***: of the searches after tick 0, the share that found a path (``found_share``; the
      others are mostly of an arm waiting with no path, searching again as edges are freed, and stop at the
      search's compiled Dijkstra, which finds the goal out of reach). Up to ``search_samples`` of those that found one, evenly spread, are re-created
      (:meth:`~scara.online.dynamic.DynamicRoadmap.update` with the episode's obstacles at that tick and its margin)
      and searched again from the same node, with the static cost-to-go (``warm_ms``) and with the metric distance
      (``cold_ms``), interleaved; ``connected_ms`` is the connected-components test
      (:meth:`~scara.online.dynamic.DynamicRoadmap.connected`), timed alone. Both heuristics
      are admissible: ``same_cost`` says whether every pair found paths of the same cost.
    """
    from scara.online.episodes import random_crossings
    from scara.online.simulate import OnlineSettings, build_online, run_episode
    from scara.planning.prm import EndError

    episodes = dict(ONLINE_EPISODES if episodes is None else episodes)
    settings = OnlineSettings() if max_time_s is None else OnlineSettings(max_time_s=max_time_s)
    rows = []
    jobs = [(m, s) for s, count in episodes.items() for m in maps if count]
    for name, space in tqdm(jobs, desc="online", unit="case"):
        base = load_scenario(name)
        static, dyn = build_online(base, space, n)
        plan(dyn.scenario, n, seed=0, space=space)  # warm-up of the from-scratch plan, not timed
        logs, scratch, found, seed = [], [], 0, 0
        for e in range(episodes[space]):
            ep = run_episode(random_crossings(base, e, speed_mps), dyn, static, settings)
            log = ep.log.assign(episode=e)
            logs.append((ep, log))
            busiest = log[log["state"] != "at goal"].sort_values("blocked", ascending=False, kind="stable")
            for _ in range(scratch_per_episode):
                seed += 1
                for _, tick in busiest.iterrows():
                    frozen = dataclasses.replace(ep.scenario, name=f"{ep.scenario.name}_frozen",
                                                 start=(float(tick["x_m"]), float(tick["y_m"])),
                                                 obstacles=ep.scenario.obstacles_at(float(tick["t_s"])), moving=())
                    t0 = time.perf_counter()
                    try:
                        r = plan(frozen, n, seed=seed, space=space)
                    except EndError:
                        continue
                    scratch.append(time.perf_counter() - t0)
                    found += r.found
                    del r
                    break
        pooled = pd.concat([log for _, log in logs], ignore_index=True)
        searched = pooled[pooled["replanned"]]
        race = _warm_and_cold(dyn, logs, search_samples)
        later = int(np.count_nonzero(searched["t_s"] > 0))
        update_p50 = float(pooled["update_ms"].median())
        update_searched = float(searched["update_ms"].median())
        scratch_ms = 1e3 * float(np.median(scratch)) if scratch else math.nan
        rows.append({
            "map": name, "space": space, "n": n, "episodes": len(logs), "ticks": len(pooled),
            "update_p50_ms": update_p50, "update_p99_ms": float(np.percentile(pooled["update_ms"], 99)),
            "update_max_ms": float(pooled["update_ms"].max()),
            **{f"{p}_p50_ms": float(pooled[f"{p}_ms"].median()) for p in ("lookup", "recheck", "search")},
            "searched_share": len(searched) / len(pooled),
            "search_searched_p50_ms": float(searched["search_ms"].median()),
            "update_searched_p50_ms": update_searched, "rechecked_p50": float(pooled["rechecked"].median()),
            "scratch_ms": scratch_ms, "scratch_found": f"{found}/{len(scratch)}",
            "scratch_over_update": scratch_ms / update_p50,
            "scratch_over_update_searched": scratch_ms / update_searched,
            "found_share": race["found"] / later if later else math.nan,
            "warm_ms": race["warm_ms"], "cold_ms": race["cold_ms"],
            "cold_over_warm": race["cold_ms"] / race["warm_ms"],
            "connected_ms": race["connected_ms"], "search_samples": race["samples"], "same_cost": race["same_cost"],
        })
    return pd.DataFrame(rows)


def _warm_and_cold(dyn, logs, samples: int) -> dict:
    """Warm and cold A* on re-created blocked states of ``logs`` (see :func:`online_run`): medians [ms] and counts.

    The states are the searches after tick 0 that found a path: each one's event (``"replan"``, its text naming
    the node searched from) gives the tick and the source node. Up to ``samples`` of them, evenly spread, are
    re-created and searched again, warm then cold; the connected-components test
    (:meth:`~scara.online.dynamic.DynamicRoadmap.connected`) is timed alone too.
    """
    found = [(ep, t, int(m.group(1))) for ep, _ in logs for t, kind, text in ep.events
             if kind == "replan" and "found a path" in text and (m := _FROM_NODE.search(text))]
    order = np.unique(np.linspace(0, len(found) - 1, min(len(found), samples)).astype(int)) if found else []
    warm, cold, guard, same = [], [], [], True
    for i in order:
        ep, t, source = found[i]
        dyn.update([m.at(t) for m in ep.scenario.moving], ep.speed_bound_mps * ep.settings.horizon_s)
        if not warm:  # warm-up of both (the distance heuristic is computed once, on first use), not timed
            dyn.search(source), dyn.search(source, heuristic="distance")
        t0 = time.perf_counter()
        path_w = dyn.search(source)
        t1 = time.perf_counter()
        path_c = dyn.search(source, heuristic="distance")
        t2 = time.perf_counter()
        dyn.connected(source)
        t3 = time.perf_counter()
        warm.append(t1 - t0)
        cold.append(t2 - t1)
        guard.append(t3 - t2)
        same &= path_c is not None and path_w is not None and math.isclose(
            dyn.path_cost(path_w), dyn.path_cost(path_c), rel_tol=1e-9, abs_tol=1e-12)
    med = (lambda x: 1e3 * float(np.median(x)) if x else math.nan)
    return {"found": len(found), "warm_ms": med(warm), "cold_ms": med(cold), "connected_ms": med(guard),
            "samples": len(warm), "same_cost": bool(same)}


#: The node a search started from, in the text of an episode's ``"replan"`` event.
_FROM_NODE = re.compile(r"from node (\d+)")


def check_online_targets(table: pd.DataFrame) -> pd.DataFrame:
    """Each :data:`ONLINE_TARGETS` entry against every map's row of its space."""
    rows = []
    for what, space, column, limit, kind in ONLINE_TARGETS:
        for _, row in table[table["space"] == space].iterrows():
            value = float(row[column])
            rows.append({"target": what, "map": row["map"], "space": space, "measured": value,
                         "limit": f"{'<=' if kind == 'max' else '>='} {limit:g}",
                         "met": bool(value <= limit if kind == "max" else value >= limit)})
    return pd.DataFrame(rows, columns=["target", "map", "space", "measured", "limit", "met"])


def _online_section() -> bool:
    """Run, print and check the online update; True if every target was met."""
    load = os.getloadavg()  # the p99 and the largest update are the first to suffer when others share the machine
    t0 = time.perf_counter()
    table = online_run()
    took = time.perf_counter() - t0
    eps = ", ".join(f"{e} per map in the {s} space" for s, e in ONLINE_EPISODES)
    _print_section(f"online replanning: one update per tick (index lookup, re-check, re-search when the plan is "
                   f"blocked) of a dynamic roadmap of n = {ONLINE_N}, pooled over the ticks (100 Hz) of random "
                   f"crossing episodes ({eps}; circles up to {ONLINE_SPEED_MPS:g} m/s); times in ms:",
                   table[list(ONLINE_UPDATE_COLUMNS)])
    _print_section(f"same run: whole plans from scratch (n = {ONLINE_N}) of each episode's busiest tick frozen, "
                   f"{ONLINE_SCRATCH_PER_EPISODE} per episode, against the update's median (all ticks, ticks that "
                   f"searched); warm (static cost-to-go) and cold (metric distance) A* on re-created blocked states; "
                   f"times in ms (medians):", table[list(ONLINE_REFERENCE_COLUMNS)])
    print(f"online section: {took:.0f} s; load average (1 min) before and after: {load[0]:.1f}, "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    targets = check_online_targets(table)
    _print_targets(targets)
    return bool(targets["met"].all())


#: The exact reference on many obstacles: circle counts, radius [m], seeds, and its limits (seconds, MB at 200).
REFERENCE_COUNTS = (40, 100, 200)
REFERENCE_RADIUS_M = 0.008
REFERENCE_SEEDS = tuple(range(5))
REFERENCE_LIMITS = {"median_s": 10.0, "peak_mb": 1000.0}


def reference_run(counts=REFERENCE_COUNTS, seeds=REFERENCE_SEEDS, radius_m: float = REFERENCE_RADIUS_M) -> pd.DataFrame:
    """:func:`scara.shortest_path` on maps of many small random circles: median time and peak traced memory."""
    rows = []
    for count in tqdm(counts, desc="reference", unit="size"):
        times, peaks, found = [], [], 0
        for seed in seeds:
            sc = random_circles(count, seed, radius_m)
            t0 = time.perf_counter()
            found += shortest_path(sc).found
            times.append(time.perf_counter() - t0)
            tracemalloc.start()
            try:
                shortest_path(sc)
                peaks.append(tracemalloc.get_traced_memory()[1] / 1e6)
            finally:
                tracemalloc.stop()
        rows.append({"circles": count, "radius_m": radius_m, "maps": len(seeds), "found": found,
                     "median_s": float(np.median(times)), "max_s": float(np.max(times)),
                     "peak_mb": float(np.max(peaks))})
    return pd.DataFrame(rows)


def check_targets(table: pd.DataFrame) -> pd.DataFrame:
    """Each :data:`TARGETS` entry against every map's row of that ``n`` in ``table``.

    Sizes that ``table`` does not hold are left out. Columns: target, map, n,
    measured, limit, met.
    """
    rows = []
    for what, n, column, limit in TARGETS:
        for _, row in table[table["n"] == n].iterrows():
            value = float(row[column])
            rows.append({"target": what, "map": row["map"], "n": n, "measured": value, "limit": limit,
                         "met": bool(value <= limit)})
    return pd.DataFrame(rows, columns=["target", "map", "n", "measured", "limit", "met"])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=positive_int, nargs="+", default=list(SIZES), help="sample counts")
    parser.add_argument("--reps", type=positive_int, default=REPS, help="repetitions per case (default 20)")
    parser.add_argument("--csv", help="also write the table to this CSV file")
    parser.add_argument("--check", action="store_true", help="exit with code 1 if a target is missed")
    parser.add_argument("--joint-only", action="store_true", help="only the joint-space plan against the hand-space plan")
    parser.add_argument("--planners-only", action="store_true",
                        help="only PRM, PRM* and lazy PRM* at n = 10 000, and the sweep's speed-up")
    parser.add_argument("--timing-only", action="store_true",
                        help="only the time-optimal and the jerk-limited timing of plans at n = 1000")
    parser.add_argument("--online-only", action="store_true",
                        help="only the online replanning's update over random crossing episodes")
    parser.add_argument("--cell-only", action="store_true",
                        help="only the four-axis cell's targets: its plan against the joint plan with every obstacle "
                             "tall, its peak memory at n = 10 000, and a ten-station task with an optimized order")
    parser.add_argument("--execution-only", action="store_true",
                        help="only the execution's target: a 10 s motion simulated at 1 kHz in MuJoCo")
    parser.add_argument("--core-only", action="store_true",
                        help="only the planning core's targets: the hand plan against the floor at n = 1000, 10 000 "
                             "and 100 000, its peak memory, the joint plan against the hand plan, the import, and a "
                             "query on a loaded 100 000-node roadmap against building it")
    args = parser.parse_args(argv)
    if args.core_only:
        return 1 if not _core_section(args.reps) and args.check else 0
    info = machine_info()
    if args.timing_only:
        return 1 if not _timing_section(args.reps) and args.check else 0
    if args.online_only:
        return 1 if not _online_section() and args.check else 0
    if args.cell_only:
        return 1 if not _cell_section(args.reps) and args.check else 0
    if args.execution_only:
        return 1 if not _execution_section(args.reps) and args.check else 0
    timing_met = _timing_section(args.reps)
    planners_met = _planners_section(args.reps)
    if args.planners_only:
        return 1 if args.check and not planners_met else 0
    joint_met, joint = _joint_section(args.reps)
    if args.joint_only:
        return 1 if args.check and not joint_met else 0
    online_met = _online_section()
    cell_met = _cell_section(args.reps)
    execution_met = _execution_section(args.reps)
    table = run(args.n, args.reps)
    core_met = _core_section(args.reps, table[table["n"] >= 1000], joint)  # the joint section's n = 1000 rows
    print(f"\n{info['cpu']} ({info['cores']} cores); Python {info['python']}, numpy {info['numpy']}, "
          f"scipy {info['scipy']}, networkx {info['networkx']}; k = {DEFAULT_K}; medians of {args.reps} repetitions")
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    if args.csv:
        table.to_csv(args.csv, index=False)
    targets = check_targets(table)
    if len(targets):
        print("\ntargets (the plan's median over the repetitions; the floor shows how fast the machine ran):")
        shown = targets.assign(met=targets["met"].map({True: "yes", False: "NO"}))
        print(shown.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    reference = reference_run()
    print(f"\nexact reference on {len(REFERENCE_SEEDS)} maps of random circles of radius {1e3 * REFERENCE_RADIUS_M:g} mm "
          f"(limits at {max(REFERENCE_COUNTS)} circles: {REFERENCE_LIMITS['median_s']:g} s, "
          f"{REFERENCE_LIMITS['peak_mb']:g} MB):")
    print(reference.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    big = reference[reference["circles"] == max(REFERENCE_COUNTS)].iloc[0]
    reference_met = all(big[column] <= limit for column, limit in REFERENCE_LIMITS.items())
    print(f"reference targets met: {'yes' if reference_met else 'NO'}")
    return 1 if args.check and not (targets["met"].all() and reference_met and joint_met and planners_met
                                    and timing_met and online_met and core_met and cell_met and execution_met) else 0


def _core_section(reps: int, plans: pd.DataFrame | None = None, joint: pd.DataFrame | None = None) -> bool:
    """Run (or take) the core's measurements, print them and the targets' table; True if every target was met.

    ``joint``: a :func:`joint_run` table with n = 1000 rows (its other rows are not used); None runs it at 1000."""
    plans = run(SIZES[1:], reps) if plans is None else plans
    joint = joint_run((1000,), reps) if joint is None else joint
    imports = import_run()
    loaded = loaded_run(reps=reps)
    _print_section(f"hand plans against the floor, medians of {reps} seeds [ms], by phase:", plans)
    _print_section(f"roadmaps of n = {LOADED_N} built, saved, loaded and queried, medians of {reps} seeds [ms]:",
                   loaded)
    _print_section(f"import scara against import numpy, networkx, fresh interpreters, medians of {IMPORT_REPS}:",
                   imports)
    table = core_table(plans, joint, imports, loaded)
    _print_section("planning core targets (ratios in the same run; absolute medians beside them):",
                   table.assign(met=table["met"].map({True: "yes", False: "NO"})))
    return bool(table["met"].all() and loaded["same_answers"].all())


def _planners_section(reps: int) -> bool:
    """Run, print and check PRM, PRM* and lazy PRM*; True if every target was met."""
    table = planners_run(reps=reps)
    _print_section(f"planners at n = {PLANNERS_N}: PRM (k = {DEFAULT_K}), PRM* and lazy PRM*, hand space, exact "
                   f"edges, medians of {reps} seeds, interleaved:", table)
    targets = check_planner_targets(table)
    _print_targets(targets)
    sweep = sweep_speedup()
    row = sweep.iloc[0]
    sweep_met = bool(row["speedup"] >= SWEEP_TARGET and row["same_table"])
    print(f"\nsweep of {row['runs']} runs at n = 1000: --jobs 1 {row['jobs1_s']:.1f} s, --jobs 2 {row['jobs2_s']:.1f} s, "
          f"speed-up {row['speedup']:.2f} (target >= {SWEEP_TARGET:g}); same table but the timings: "
          f"{'yes' if row['same_table'] else 'NO'}; met: {'yes' if sweep_met else 'NO'}")
    return bool(targets["met"].all()) and sweep_met


def _joint_section(reps: int) -> tuple[bool, pd.DataFrame]:
    """Run, print and check the joint-space benchmark: True if every target was met, and its table (the core
    section takes its n = 1000 rows)."""
    joint = joint_run(reps=reps)
    _print_section(f"whole arm: joint-space plan (certified edges, whole-arm base) against the hand-space plan, "
                   f"medians of {reps} seeds, interleaved:", joint, ".3f")
    targets = check_joint_targets(joint)
    _print_targets(targets)
    return bool(targets["met"].all()), joint


def _cell_section(reps: int) -> bool:
    """Run, print and check the four-axis cell's targets (:mod:`benchmarks.cell`); True if every one was met."""
    from .cell import CELL_N, cell_run, check_cell_targets, check_task_targets, task_run

    cells = cell_run(reps)
    _print_section(f"four-axis cell: cell plan (certified, time metric) against the joint plan of the same map with "
                   f"every obstacle tall, n = {CELL_N}, medians of {reps} seeds, interleaved:", cells, ".4g")
    tasks = task_run(reps)
    _print_section(f"a ten-station task with an optimized order, medians of {reps} seeds:", tasks, ".4g")
    targets = pd.concat([check_cell_targets(cells), check_task_targets(tasks)], ignore_index=True)
    _print_targets(targets)
    return bool(targets["met"].all())


def _execution_section(reps: int) -> bool:
    """Run, print and check the execution's target (:mod:`benchmarks.execution`); True if it was met."""
    from .execution import SIM_DURATION_S, check_sim_targets, sim_run

    table = sim_run(min(reps, 5))
    _print_section(f"a {SIM_DURATION_S:g} s motion simulated at 1 kHz in MuJoCo (physics, controller, contact "
                   f"check), medians, against the bare physics in the same run:", table, ".4g")
    targets = check_sim_targets(table)
    _print_targets(targets)
    return bool(targets["met"].all())


def _print_section(heading: str, table: pd.DataFrame, digits: str = ".4g") -> None:
    """A blank line, the heading, and the table (wide, every column)."""
    print(f"\n{heading}")
    with pd.option_context("display.width", 220, "display.max_columns", 30):
        print(table.to_string(index=False, float_format=lambda x: f"{x:{digits}}"))


def _print_targets(targets: pd.DataFrame) -> None:
    print(targets.assign(met=targets["met"].map({True: "yes", False: "NO"})).to_string(
        index=False, float_format=lambda x: f"{x:.4g}"))


if __name__ == "__main__":
    raise SystemExit(main())
