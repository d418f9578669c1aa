"""Notebook 09's computations: the paper's plans timed as fast as the joint limits allow (beyond the paper).

The paper times its paths by a fixed hand profile; :mod:`scara.motion.optimal`
times them by TOPP-RA under joint speed, acceleration and torque limits
(:data:`~scara.motion.optimal.DEFAULT_LIMITS`), at rest at every corner as
the quintic timing is. Here: the figure plans of both maps in both spaces
(the hand-space plan of the paper, the whole-arm plan in joint space), both
gravity choices, timed both ways; and the ratio of the durations over 20
plans per map.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from ..motion.limits import active_limits, check_limits, share_none_active
from ..motion.optimal import DEFAULT_LIMITS, optimal_scaling
from ..planning.prm import plan
from ..world.scenario import load_scenario

MAPS = ("circles", "squares")
SPACES = ("hand", "joint")
GRAVITIES = ("vertical", "horizontal")
#: The figure plans' size and the ratio table's seeds (notebook 07's sizes).
FIGURE_N = 1000
RATIO_SEEDS = tuple(range(20))


@dataclasses.dataclass(frozen=True)
class TimingCase:
    """One plan timed both ways, ``quintic`` (the paper replication's) and ``optimal`` (TOPP-RA), under one
    gravity choice; ``phase`` is the optimal scaling again with its speed limit curve (the same grid, so the
    same motion), for the phase plane."""

    map: str
    space: str
    gravity: str
    scenario: object
    result: object
    quintic: object
    optimal: object
    phase: object

    @property
    def label(self) -> str:
        return f"{self.map}, {self.space} space, {self.gravity} gravity"


def timing_cases(n: int = FIGURE_N, seed: int = 0, maps=MAPS, spaces=SPACES, gravities=GRAVITIES,
                 limits=DEFAULT_LIMITS) -> list[TimingCase]:
    """The plan of each map and space (``plan(scenario, n, seed=seed, space=...)``, the arm where the space stands
    it: the whole-arm base for the joint space) timed both ways under each gravity choice."""
    cases = []
    for name in maps:
        for space in spaces:
            result = plan(load_scenario(name), n, seed=seed, space=space)
            if not result.found:
                raise ValueError(f"no path on {name} in the {space} space at n = {n}, seed {seed}")
            sc = result.problem.scenario  # the arm where the space stands it
            for gravity in gravities:
                quintic = result.trajectory(gravity=gravity)
                optimal = result.trajectory(gravity=gravity, timing="optimal")
                scaling = optimal_scaling(optimal.path, sc.arm, optimal.elbow, gravity, limits, speed_limit=True)
                cases.append(TimingCase(name, space, gravity, sc, result, quintic, optimal, scaling))
    return cases


def select(cases, **fields) -> list[TimingCase]:
    """The cases whose fields equal ``fields`` (``map=``, ``space=``, ``gravity=``), in their order."""
    return [c for c in cases if all(getattr(c, k) == v for k, v in fields.items())]


def duration_table(cases, rate_hz: float = 1000.0) -> pd.DataFrame:
    """Per case: edges, quintic and optimal durations [s] and their ratio; the quintic motion's peak torques and
    whether it keeps within the optimal timing's limits; the share of time each limit is active in the optimal
    motion (within 2 %) and with none; and toppra's solve time [ms] (machine-dependent)."""
    rows = []
    for c in cases:
        limits = c.optimal.scaling.limits
        quintic_table, optimal_table = c.quintic.table(rate_hz), c.optimal.table(rate_hz)
        quantity = np.char.rstrip(active_limits(optimal_table, limits), "12")  # "qdd1" -> "qdd"
        peak = quintic_table[["tau1", "tau2"]].abs().max()
        rows.append({
            "map": c.map, "space": c.space, "gravity": c.gravity, "edges": len(c.result.path) - 1,
            "quintic_s": c.quintic.duration_s, "optimal_s": c.optimal.duration_s,
            "quintic_over_optimal": c.quintic.duration_s / c.optimal.duration_s,
            "quintic_peak_tau1_nm": float(peak["tau1"]), "quintic_peak_tau2_nm": float(peak["tau2"]),
            "quintic_within_limits": not check_limits(quintic_table, limits.qd_max, limits.qdd_max, limits.tau_max),
            **{f"active_{q}": float(np.mean(quantity == q)) for q in ("qd", "qdd", "tau")},
            "none_active": share_none_active(optimal_table, limits),
            "solve_ms": 1e3 * c.optimal.scaling.solve_time_s,
        })
    return pd.DataFrame(rows)


def ratio_table(n: int = FIGURE_N, seeds=RATIO_SEEDS, maps=MAPS, spaces=SPACES, gravities=GRAVITIES) -> pd.DataFrame:
    """Quintic over optimal duration for the plans of ``seeds`` per map, space and gravity: median, min, max."""
    rows = []
    for name in maps:
        for space in spaces:
            sc = load_scenario(name)
            results = [r for r in (plan(sc, n, seed=s, space=space) for s in seeds) if r.found]
            for gravity in gravities:
                ratios = [r.trajectory(gravity=gravity).duration_s
                          / r.trajectory(gravity=gravity, timing="optimal").duration_s for r in results]
                rows.append({"map": name, "space": space, "gravity": gravity, "plans": len(ratios),
                             "ratio_median": float(np.median(ratios)), "ratio_min": float(np.min(ratios)),
                             "ratio_max": float(np.max(ratios))})
    return pd.DataFrame(rows)
