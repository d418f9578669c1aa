"""The tables of notebook 6: every discrepancy with the paper, with numbers (one function per table).

Each point of the README's list "What the paper gets wrong, and what we
chose" (cited as README, discrepancy N) has its functions here; notebook 6
only calls them, displays the tables, saves them and asserts the headline
numbers. Seeds are explicit: :data:`EQ1_SEED` for the random configurations
of discrepancy 2; every PRM run is seeded by its own seed, given where it is
used (the 30 seeds :data:`DISCUSSION_SEEDS`, or ``seeds`` arguments).
"""

from __future__ import annotations

import dataclasses
import inspect
import math

import numpy as np
import pandas as pd

from ..geometry.obstacles import Circle
from ..model import symbolic
from ..model.arm import PAPER_ARM, Arm, distance_from_base, forward_kinematics, inverse_kinematics, is_reachable
from ..model.arm import paper_eq1_q1
from ..model.dynamics import (PAPER_PRINTED_COEFFICIENTS, gravity_torque, model_coefficients, paper_printed_torques,
                              torques_from_coefficients)
from ..motion.trajectory import time_path
from ..planning.hand.base_placement import reach_margin_m
from ..planning.problem import make_problem
from ..planning.prm import PRMSettings
from ..planning.hand.reference import shortest_path
from ..world.passage import Passage
from .experiments import EDGE_CHECKS, FIGURE_SEED, PAPER_TABLES, TABLE_SEEDS, collision_rates

#: Seed of the random joint configurations of discrepancy 2 (eq. (1)).
EQ1_SEED = 6
#: How many random configurations test eq. (1).
EQ1_CONFIGS = 100_000
#: The example configuration of discrepancy 2 [rad]: printed eq. (1) gives 1.50 rad for q1 = 0.7 rad.
EQ1_EXAMPLE_Q_RAD = (0.7, 0.9)
#: Seeds of the PRM runs of discrepancies 7 and 8 (collision rates, path lengths, gap usage).
DISCUSSION_SEEDS = tuple(range(30))
#: Seeds, n and k of the long-edge runs of discrepancy 7 (circles).
LONG_EDGE_SEEDS = tuple(range(10))
LONG_EDGE_K = (10, 50, 300)
#: An arm that reaches the whole map (1 m to 199 m from a base at (-10, -10) m): "no reach limits".
UNLIMITED_ARM = Arm(l1_m=100.0, l2_m=99.0, base_xy_m=(-10.0, -10.0))
#: Dense step [m] at which the unconstrained optimum is sampled for its distance range from a base.
RANGE_STEP_M = 1e-4


def _wrapped_error_rad(a, b) -> np.ndarray:
    """|a - b| wrapped to [0, pi] [rad]."""
    return np.abs(np.angle(np.exp(1j * (a - b))))


# ---- discrepancy 1: reach and the base -----------------------------------------------------------


def reach_table(scenarios: dict, arm: Arm = PAPER_ARM) -> pd.DataFrame:
    """The published start and goal points seen from a base at the origin (``arm``) and from ours.

    With the base at the origin, eq. (2) takes the arccos of
    ``(Px^2 + Py^2 - L1^2 - L2^2) / (2 L1 L2)``, which exceeds 1 beyond the
    outer reach circle (numpy: NaN; MATLAB: a complex angle, shown).
    """
    rows = []
    for name, sc in scenarios.items():
        for label, p in (("start", sc.start), ("goal", sc.goal)):
            px, py = p
            arg = (px**2 + py**2 - arm.l1_m**2 - arm.l2_m**2) / (2 * arm.l1_m * arm.l2_m)
            rows.append({"map": name, "point": label, "x [m]": px, "y [m]": py,
                         "r from origin [m]": round(float(np.hypot(px, py)), 4),
                         "eq. (2) arccos argument": round(arg, 4),
                         "reachable from origin": bool(is_reachable(p, arm)),
                         "eq. (2) as complex [rad]": "{0.real:.4f} {0.imag:+.4f}j".format(np.arccos(complex(arg))),
                         "r from our base [m]": round(float(distance_from_base(p, sc.arm)), 4)})
    return pd.DataFrame(rows)


def unconstrained_optimum(scenario):
    """The exact shortest path with no reach limits (the base far away, :data:`UNLIMITED_ARM`)."""
    return shortest_path(dataclasses.replace(scenario, arm=UNLIMITED_ARM))


def obvious_bases(scenario) -> list[tuple[str, tuple[float, float]]]:
    """The 8 "obvious" base positions [m] we tried for ``scenario``, labelled, ours last."""
    midpoint = tuple(round(v, 4) for v in (np.add(scenario.start, scenario.goal) / 2).tolist())
    return [("origin", (0.0, 0.0)), ("centre of the bounds / map", (0.4, 0.4)),
            ("midpoint of start and goal", midpoint), ("middle of the bottom side", (0.4, 0.0)),
            ("middle of the left side", (0.0, 0.4)), ("middle of the right side", (0.8, 0.4)),
            ("middle of the top side", (0.4, 0.8)), ("our base", scenario.arm.base_xy_m)]


def base_placement_table(scenarios: dict) -> pd.DataFrame:
    """Each "obvious" base (:func:`obvious_bases`, duplicates dropped): does it work, and why not.

    Columns: is the base inside an obstacle, are start and goal within reach,
    the exact shortest path *with* the reach limits against the optimum
    *without* them (:func:`unconstrained_optimum`), that optimum's distance
    range from the base (sampled every :data:`RANGE_STEP_M`; for the circles,
    whose map is symmetric about x = 0.4 m, the better of the two mirror-image
    optima), the margin of the constrained path
    (:func:`scara.planning.hand.base_placement.reach_margin_m`, exact, rounded to
    0.1 mm) and a verdict.
    """
    rows = []
    for name, sc in scenarios.items():
        free = unconstrained_optimum(sc)
        pts = free.points(step_m=RANGE_STEP_M)
        mirrored = pts * [-1.0, 1.0] + [0.8, 0.0]  # the circles' other optimum (x -> 0.8 - x)
        variants = [pts, mirrored] if name == "circles" else [pts]
        for label, base in obvious_bases(sc):
            if any(row["map"] == name and row["base [m]"] == tuple(map(float, base)) for row in rows):
                continue  # the circles' midpoint of start and goal is the centre of the map
            moved = dataclasses.replace(sc, arm=sc.arm.at(base))
            ends_ok = bool(np.all(is_reachable(np.array([sc.start, sc.goal]), moved.arm)))
            ref = shortest_path(moved)
            ranges = [distance_from_base(v, moved.arm) for v in variants]
            violation = [max(PAPER_ARM.r_min_m - r.min(), r.max() - PAPER_ARM.r_max_m) for r in ranges]
            best = ranges[int(np.argmin(violation))]
            margin = round(reach_margin_m(ref, moved.arm), 4) + 0.0 if ref.found else np.nan  # + 0.0: no -0.0
            inside = bool(sc.in_collision(np.array(base)))
            if inside:
                verdict = "base inside an obstacle"
            elif not ends_ok:
                verdict = "start or goal out of reach"
            elif not ref.found:
                verdict = "no reachable path"
            elif ref.length_m > free.length_m + 1e-9:
                verdict = "optimum " + ("crosses the inner disc" if best.min() < PAPER_ARM.r_min_m
                                        else "leaves the outer circle")
            else:
                verdict = "ok"
            rows.append({"map": name, "candidate": label, "base [m]": tuple(float(v) for v in base),
                         "base in obstacle": inside, "start and goal reachable": ends_ok,
                         "path with reach limits [m]": round(ref.length_m, 6) if ref.found else np.inf,
                         "optimum without limits [m]": round(free.length_m, 6),
                         "its r min [m]": round(float(best.min()), 4), "its r max [m]": round(float(best.max()), 4),
                         "margin [m]": margin, "verdict": verdict})
    return pd.DataFrame(rows)


def base_search_table(placements: dict, top: int = 4) -> pd.DataFrame:
    """The rule's winner and runners-up per map, from :func:`scara.planning.hand.base_placement.place_base`.

    ``placements`` maps a map's name to its :class:`~scara.planning.hand.base_placement.BasePlacement`;
    the ``top`` best candidates of each are shown, with how many candidates
    the search region held, how many were clear and how many had a path.
    """
    rows = []
    for name, placement in placements.items():
        table = placement.candidates
        for _, c in table.head(top).iterrows():
            rows.append({"map": name, "rank": int(c["rank"]), "base [m]": (c["x_m"], c["y_m"]),
                         "clearance [m]": round(c["clearance_m"], 4), "path length [m]": round(c["path_length_m"], 6),
                         "path r min [m]": round(c["path_r_min_m"], 4), "path r max [m]": round(c["path_r_max_m"], 4),
                         "margin [m]": round(c["margin_m"], 6), "ties the winner": bool(c["ties_winner"]),
                         "grid points searched": len(table), "clear": int(table["clear"].sum()),
                         "with a path": int(table["path_found"].sum())})
    return pd.DataFrame(rows)


def placement_failure_panels(scenarios: dict, cases=(("circles", (0.0, 0.0)), ("squares", (0.4, 0.4)))) -> list:
    """Two failed placements to draw: (map with the base moved, title, optimum without limits, shortest reachable path)."""
    panels = []
    for name, base in cases:
        moved = dataclasses.replace(scenarios[name], arm=scenarios[name].arm.at(base))
        panels.append((moved, f"{name}, base at {base}", unconstrained_optimum(scenarios[name]), shortest_path(moved)))
    return panels


# ---- discrepancy 2: eq. (1) ----------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Eq1Example:
    """One configuration through forward kinematics and back, by printed eq. (1) and by ours [rad, m]."""

    q_rad: np.ndarray
    hand_xy_m: np.ndarray
    printed_q1_rad: float
    ours_q1_rad: float


def eq1_example(arm: Arm = PAPER_ARM, q_rad=EQ1_EXAMPLE_Q_RAD) -> Eq1Example:
    """``q_rad`` -> hand position (forward kinematics) -> q1 by printed eq. (1) and by our atan2 form."""
    q = np.array(q_rad, dtype=float)
    xy = forward_kinematics(q, arm)
    printed = float(paper_eq1_q1(xy, q[1], arm))
    ours = float(inverse_kinematics(xy, arm, elbow="down")[0])
    return Eq1Example(q, xy, printed, ours)


@dataclasses.dataclass(frozen=True)
class Eq1Errors:
    """Error statistics of three forms of eq. (1) (``table``), and where the printed one puts the hand."""

    table: pd.DataFrame
    hand_error_m: np.ndarray  # per configuration: |FK(printed q1, q2) - hand| [m]

    @property
    def hand_error_median_m(self) -> float:
        return float(np.median(self.hand_error_m))

    @property
    def hand_error_over_1mm_pct(self) -> float:
        return float(100 * np.mean(self.hand_error_m > 1e-3))


def eq1_error_statistics(arm: Arm = PAPER_ARM, n_configs: int = EQ1_CONFIGS, seed: int = EQ1_SEED) -> Eq1Errors:
    """Eq. (1) as printed, with only its sign fixed, and ours, over random configurations.

    ``q1`` uniform in [-pi, pi], ``q2`` in [0, pi] (elbow-down branch), base
    at the origin, drawn from ``numpy.random.default_rng(seed)``. Errors are
    wrapped to [0, pi]; "correct" means below 1e-9 rad.
    """
    rng = np.random.default_rng(seed)
    q_rand = np.column_stack([rng.uniform(-np.pi, np.pi, n_configs), rng.uniform(0.0, np.pi, n_configs)])
    xy_rand = forward_kinematics(q_rand, arm)
    q1_printed = paper_eq1_q1(xy_rand, q_rand[:, 1], arm)
    err_printed = _wrapped_error_rad(q1_printed, q_rand[:, 0])
    k1 = arm.l1_m + arm.l2_m * np.cos(q_rand[:, 1])
    k2 = arm.l2_m * np.sin(q_rand[:, 1])
    q1_sign_fixed = np.arctan((xy_rand[:, 1] * k1 - xy_rand[:, 0] * k2) / (xy_rand[:, 0] * k1 + xy_rand[:, 1] * k2))
    err_sign_fixed = _wrapped_error_rad(q1_sign_fixed, q_rand[:, 0])
    err_ours = _wrapped_error_rad(inverse_kinematics(xy_rand, arm)[:, 0], q_rand[:, 0])
    hand_err = np.hypot(*(forward_kinematics(np.column_stack([q1_printed, q_rand[:, 1]]), arm) - xy_rand).T)
    table = pd.DataFrame([
        {"formula": name, "configurations": n_configs, "correct (< 1e-9 rad) %": round(100 * float(np.mean(e < 1e-9)), 3),
         "off by pi %": round(100 * float(np.mean(np.abs(e - np.pi) < 1e-9)), 3),
         "median error [rad]": round(float(np.median(e)), 4), "max error [rad]": round(float(np.max(e)), 4)}
        for name, e in (("printed eq. (1)", err_printed), ("sign fixed, one-argument arctan", err_sign_fixed),
                        ("ours: atan2, sign fixed", err_ours))])
    return Eq1Errors(table, hand_err)


def eq1_error_grid(arm: Arm = PAPER_ARM) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """|printed eq. (1) - q1| [rad] on a 1-degree grid of q1 in [-pi, pi], q2 in [0, pi]: (q1, q2, error)."""
    g1, g2 = np.meshgrid(np.linspace(-np.pi, np.pi, 361), np.linspace(0.0, np.pi, 181))
    grid_xy = forward_kinematics(np.stack([g1, g2], -1), arm)
    return g1, g2, _wrapped_error_rad(paper_eq1_q1(grid_xy, g2, arm), g1)


# ---- discrepancy 3: eqs. (6)-(7) ------------------------------------------------------------------


def coefficient_table(arm: Arm = PAPER_ARM) -> pd.DataFrame:
    """Every coefficient of eqs. (6)-(7): printed, from sympy (:mod:`scara.model.symbolic`), truncated, rounded.

    "misprint" marks a printed value more than 1e-3 from the symbolic one;
    "l2 in place of l1, truncated" is the hypothesis that explains both
    misprints (:func:`scara.model.symbolic.swapped_l1_l2_coefficients`).
    """
    formulas = symbolic.symbolic_coefficients("vertical")
    ours = symbolic.numeric_coefficients(arm)
    swapped = symbolic.swapped_l1_l2_coefficients(arm)
    rows = []
    for key, printed in PAPER_PRINTED_COEFFICIENTS.items():
        value = ours[key]
        rows.append({"term": key, "formula": str(formulas[key]), "symbolic": round(value, 6), "printed": printed,
                     "printed - symbolic": round(printed - value, 6),
                     "symbolic truncated": float(np.trunc(value * 1000) / 1000),
                     "symbolic rounded": round(value, 3),
                     "l2 in place of l1, truncated": float(np.trunc(swapped[key] * 1000) / 1000),
                     "misprint": abs(printed - value) >= 1e-3})
    return pd.DataFrame(rows)


def torque_error_table(scenarios: dict, figure: dict, misprint_terms, arm: Arm = PAPER_ARM) -> pd.DataFrame:
    """What the printed eqs. (6)-(7) cost along the figure runs, split into misprints and truncation.

    ``figure`` maps a map's name to :func:`scara.replication.experiments.figure_motion`
    of it. For each map, timing (as timed, and the same path four times
    faster), torque (printed eqs. (6)-(7); the model with only the
    ``misprint_terms`` printed; the model truncated to 3 decimals) and joint:
    the error against the model's torque (eqs. (4)-(5), vertical gravity).
    """
    only_misprints = dict(model_coefficients(arm), **{k: PAPER_PRINTED_COEFFICIENTS[k] for k in misprint_terms})
    only_truncation = {k: float(np.trunc(v * 1000) / 1000) for k, v in model_coefficients(arm).items()}
    rows = []
    for name, sc in scenarios.items():
        run, slow = figure[name][0], figure[name][1]
        for speed, traj in (("as timed", slow), ("4x faster", time_path(run.path, sc.arm, duration_s=slow.duration_s / 4))):
            tab = traj.table()
            q, qd, qdd = (tab[list(c)].to_numpy() for c in (("q1", "q2"), ("q1d", "q2d"), ("q1dd", "q2dd")))
            model = tab[["tau1", "tau2"]].to_numpy()
            peak = np.abs(model).max(axis=0)
            for label, tau in (("printed eqs. (6)-(7)", paper_printed_torques(q, qd, qdd)),
                               ("two misprints only", torques_from_coefficients(q, qd, qdd, only_misprints)),
                               ("truncation only", torques_from_coefficients(q, qd, qdd, only_truncation))):
                e = tau - model
                for j in (0, 1):
                    rows.append({"map": name, "timing": speed, "duration [s]": round(traj.duration_s, 4),
                                 "torque": label, "joint": j + 1, "peak model torque [N m]": round(peak[j], 4),
                                 "max error [N m]": round(float(np.abs(e[:, j]).max()), 5),
                                 "RMS error [N m]": round(float(np.sqrt(np.mean(e[:, j] ** 2))), 5),
                                 "max error [% of peak]": round(float(100 * np.abs(e[:, j]).max() / peak[j]), 4)})
    return pd.DataFrame(rows)


def misprint_speed_ratios(torque_error: pd.DataFrame) -> np.ndarray:
    """Per map: joint 1's largest misprint-only error four times faster over that as timed (16 if it scales with speed^2)."""
    misprint_tau1 = torque_error[(torque_error["torque"] == "two misprints only") & (torque_error["joint"] == 1)]
    fast = misprint_tau1.loc[misprint_tau1["timing"] == "4x faster", "max error [N m]"].to_numpy()
    return fast / misprint_tau1.loc[misprint_tau1["timing"] == "as timed", "max error [N m]"].to_numpy()


def printed_torques(figure: dict) -> dict:
    """Eqs. (6)-(7) as printed along each map's figure run (vertical gravity table): name -> (K, 2) [N m]."""
    return {name: paper_printed_torques(*(f[2]["vertical"][list(c)].to_numpy()
                                          for c in (("q1", "q2"), ("q1d", "q2d"), ("q1dd", "q2dd"))))
            for name, f in figure.items()}


# ---- discrepancy 4: gravity ------------------------------------------------------------------------


def gravity_table(scenarios: dict, figure: dict) -> pd.DataFrame:
    """Peak and RMS torque per joint with gravity in the plane (as published) and without it, and ``G(q)`` alone (eq. (3))."""
    rows = []
    for name in scenarios:
        vert, horiz = figure[name][2]["vertical"], figure[name][2]["horizontal"]
        g_part = gravity_torque(vert[["q1", "q2"]].to_numpy(), scenarios[name].arm, "vertical")
        for j in (1, 2):
            tv, th, gj = vert[f"tau{j}"].to_numpy(), horiz[f"tau{j}"].to_numpy(), g_part[:, j - 1]
            peak_v, peak_h = float(np.abs(tv).max()), float(np.abs(th).max())
            rms_v, rms_h, rms_g = (float(np.sqrt(np.mean(x**2))) for x in (tv, th, gj))
            rows.append({"map": name, "joint": j, "peak vertical [N m]": round(peak_v, 4),
                         "peak horizontal [N m]": round(peak_h, 4), "RMS vertical [N m]": round(rms_v, 4),
                         "RMS horizontal [N m]": round(rms_h, 4), "RMS of G(q) alone [N m]": round(rms_g, 4),
                         "horizontal / vertical, peak [%]": round(100 * peak_h / peak_v, 2),
                         "horizontal / vertical, RMS [%]": round(100 * rms_h / rms_v, 2)})
    return pd.DataFrame(rows)


# ---- discrepancy 5: the circles overlap -----------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CircleOverlap:
    """Two circles' overlap [m]: centre distance, sum of radii, the lens's half chord and midpoint, the union's x extent."""

    centre_distance_m: float
    radius_sum_m: float
    half_chord_m: float
    mid_xy_m: np.ndarray
    union_x_m: tuple[float, float]
    lens_in_both: bool  # 199 points of the chord between the crossing points lie inside both discs


def circle_overlap(c1: Circle, c2: Circle) -> CircleOverlap:
    """Where two circles of equal radius overlap (the chord through their crossing points)."""
    centre_distance = float(np.hypot(*np.subtract(c2.center, c1.center)))
    half_chord = float(np.sqrt(c1.radius**2 - (centre_distance / 2) ** 2))
    union_x = (min(c1.bbox[0], c2.bbox[0]), max(c1.bbox[1], c2.bbox[1]))
    mid = np.add(c1.center, c2.center) / 2
    lens = np.column_stack([np.full(199, mid[0]), mid[1] + np.linspace(-half_chord, half_chord, 201)[1:-1]])
    return CircleOverlap(centre_distance, c1.radius + c2.radius, half_chord, mid, union_x,
                         bool(np.all(c1.contains(lens) & c2.contains(lens))))


# ---- discrepancy 6: path lengths ---------------------------------------------------------------------


def paper_length_table(scenarios: dict, optimum: dict) -> pd.DataFrame:
    """Tables 1-2's path lengths against the exact optimum: a length below it proves a collision."""
    rows = []
    for _, row in PAPER_TABLES.iterrows():
        sc = scenarios[row["map"]]
        opt = optimum[row["map"]].length_m
        straight = float(np.hypot(*np.subtract(sc.goal, sc.start)))
        rows.append({"map": row["map"], "n": row["n"], "paper length [m]": row["paper_length_m"],
                     "exact optimum [m]": round(opt, 6), "paper / optimum": round(row["paper_length_m"] / opt, 4),
                     "straight line [m]": round(straight, 6),
                     "paper says it collides": bool(row["paper_says_collides"]),
                     "shorter than optimum: must collide": bool(row["paper_length_m"] < opt)})
    return pd.DataFrame(rows)


# ---- discrepancy 7: where collisions come from --------------------------------------------------------


def discussion_collision_rates(rates: pd.DataFrame) -> pd.DataFrame:
    """:func:`scara.replication.experiments.summarize_collision_runs` as notebook 6 shows it (rounded)."""
    rates = rates.copy()
    rates["colliding_%"] = rates["colliding_%"].round(2)
    rates["median_depth_mm"] = rates["median_depth_mm"].round(3)
    return rates


def prm_length_table(runs: pd.DataFrame, optimum: dict) -> pd.DataFrame:
    """Per map, n and edge check, over the runs that found a path: how many collide, the shortest and mean lengths [m]."""
    found = runs[runs["found"]]
    lengths = found.groupby(["map", "n", "edge_check"], sort=False).agg(
        found=("found", "size"), colliding=("colliding", "sum"), shortest_m=("length_m", "min"),
        mean_m=("length_m", "mean")).reset_index()
    lengths["shortest colliding [m]"] = [
        round(float(g.loc[g["colliding"], "length_m"].min()), 5) if g["colliding"].any() else np.nan
        for _, g in found.groupby(["map", "n", "edge_check"], sort=False)]
    lengths["optimum [m]"] = [round(optimum[m].length_m, 5) for m in lengths["map"]]
    return lengths.round({"shortest_m": 5, "mean_m": 5})


def long_edge_runs(scenario, k_values=LONG_EDGE_K, n: int = 1000, seeds=LONG_EDGE_SEEDS) -> pd.DataFrame:
    """:func:`scara.replication.experiments.collision_rates` on one map for each k (longer edges as k grows)."""
    return pd.concat([collision_rates([scenario], n_values=(n,), seeds=seeds, k=k, progress=False) for k in k_values],
                     ignore_index=True)


def long_edge_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per k and edge check: colliding runs, shortest and median length [m] and the deepest penetration [mm]."""
    rows = []
    for (k, check), g in runs.groupby(["k", "edge_check"], sort=False):
        ls = g["length_m"].to_numpy()
        rows.append({"k": k, "edge_check": check, "runs": len(g), "colliding": int(g["colliding"].sum()),
                     "shortest [m]": round(float(ls.min()), 5), "median [m]": round(float(np.median(ls)), 5),
                     "deepest penetration [mm]": round(1e3 * float(g["depth_m"].max()), 3)})
    return pd.DataFrame(rows)


def thin_circle_optima(circles, radii_m=(0.1, 0.1001)) -> dict:
    """The circles map's exact optimum [m] with both radii replaced by each of ``radii_m`` (0.2 m read as a diameter)."""
    out = {}
    for radius in radii_m:
        thin = dataclasses.replace(circles, obstacles=tuple(Circle(c.center, radius) for c in circles.obstacles))
        out[radius] = shortest_path(thin).length_m
    return out


def collision_examples(runs: pd.DataFrame, n: int = 1000) -> dict:
    """Per map: the shortest colliding nodes-only run at ``n`` points, and the exact run with the same seed.

    Returns name -> (exact run, nodes-only run), rows of ``runs``.
    """
    out = {}
    found = runs[runs["found"]]
    for name in found["map"].unique():
        case = found[(found["map"] == name) & (found["n"] == n)]
        hit = case[(case["edge_check"] == "nodes-only") & case["colliding"]].sort_values("length_m").iloc[0]
        ok = case[(case["edge_check"] == "exact") & (case["seed"] == hit["seed"])].iloc[0]
        out[name] = (ok, hit)
    return out


# ---- discrepancy 8: the gap ---------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Gap:
    """The vertical gap between two axis-aligned obstacles [m]: its x and y extent, its width [mm]."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]

    @property
    def width_mm(self) -> float:
        return (self.x_m[1] - self.x_m[0]) * 1e3

    def across(self, y_m: float) -> Passage:
        """The gap's width at height ``y_m`` [m] as a :class:`~scara.world.passage.Passage`, from the left obstacle to the
        right one: a path goes through the gap there if :meth:`~scara.world.passage.Passage.crosses` says so."""
        if not self.y_m[0] <= y_m <= self.y_m[1]:
            raise ValueError(f"y_m must lie in the gap's y extent {self.y_m} m, got {y_m!r}")
        return Passage((self.x_m[0], y_m), (self.x_m[1], y_m), "gap")


def gap_between(left, right) -> Gap:
    """The gap between ``left`` and ``right`` (bounding boxes ``(xmin, xmax, ymin, ymax)``), where they overlap in y."""
    return Gap((left.bbox[1], right.bbox[0]), (max(left.bbox[2], right.bbox[2]), min(left.bbox[3], right.bbox[3])))


def gap_usage_table(runs: pd.DataFrame, passage: Passage, name: str = "squares", n_values=(100, 1000)) -> pd.DataFrame:
    """How many exactly checked PRM paths on map ``name`` go through ``passage`` (cross or touch it), and their mean
    lengths [m]."""
    rows = []
    for n in n_values:
        case_all = runs[(runs["map"] == name) & (runs["edge_check"] == "exact") & (runs["n"] == n)]
        case = case_all[case_all["found"]]
        uses = np.array([passage.crosses(p) for p in case["path"]])
        rows.append({"n": n, "runs": len(case_all), "found": len(case), "through the gap": int(uses.sum()),
                     "through the gap [%]": round(100 * uses.mean(), 2),
                     "mean length through the gap [m]": round(float(case["length_m"][uses].mean()), 5),
                     "mean length around [m]": round(float(case["length_m"][~uses].mean()), 5)})
    return pd.DataFrame(rows)


# ---- open choices and the summary ---------------------------------------------------------------------


def open_choices_table(circles, squares) -> pd.DataFrame:
    """What the paper leaves open, our choice (read from the code) and the module that sets it."""
    prm_defaults = {f.name: f.default for f in dataclasses.fields(PRMSettings) if f.name != "n"}
    problem = inspect.signature(make_problem).parameters
    edge_check = make_problem(circles).edge_check  # the hand problem's default: its space's certified check
    timing = inspect.signature(time_path).parameters
    return pd.DataFrame([
        ("base position", f"circles {circles.arm.base_xy_m}, squares {squares.arm.base_xy_m} m",
         "data/scenarios/*.toml [base] position and reason"),
        ("elbow branch", f"{problem['elbow'].default!r}: q2 >= 0, the arccos branch of eq. (2)",
         "scara.model.arm.inverse_kinematics, make_problem(elbow=), time_path(elbow=)"),
        ("joint limits", "none; reported, not enforced", "scara.motion.trajectory.check_limits"),
        ("timing of the path", f"rest at every corner, quintic edges, v <= {timing['v_max_mps'].default} m/s, "
         f"a <= {timing['a_max_mps2'].default} m/s^2 at the hand", "scara.motion.trajectory (module docstring), time_path"),
        ("masses", "point masses: m1 at the elbow, m2 at the hand, massless links",
         "scara.model.arm.Arm, scara.model.dynamics"),
        ("gravity", "'vertical' (as published) by default; 'horizontal' beside it",
         "scara.model.dynamics, time_path(gravity=)"),
        ("metric", f"{problem['metric'].default!r}: eq. (8); eqs. (9)-(11) available",
         "scara.planning.metrics, make_problem(metric=)"),
        ("neighbours k", f"{prm_defaults['k']}", "scara.planning.prm.DEFAULT_K"),
        ("edge check", f"{edge_check!r} (closed form)", "scara.planning.hand.edges, make_problem(edge_check=)"),
        ("sampler", f"{prm_defaults['sampler']!r}", "scara.planning.samplers, PRMSettings.sampler"),
        ("path length in our tables", f"mean over {len(TABLE_SEEDS)} seeds, and the figure run (seed {FIGURE_SEED})",
         "scara.replication.experiments.TABLE_SEEDS, FIGURE_SEED, summarize_timings"),
        ("sampling bounds", f"x {(circles.bounds.xmin, circles.bounds.xmax)}, y {(circles.bounds.ymin, circles.bounds.ymax)} m",
         "data/scenarios/*.toml [bounds]"),
    ], columns=["open choice", "our choice", "where it is set"])


def summary_table(*, circles, squares, reach, placements, eq1, eq1_errors, model_coeffs, torque_error, gravity,
                  overlap, optimum, paper_lengths, rates, shortest_colliding_circles_m, long_edges, gap, gap_usage):
    """One row per discrepancy (README, discrepancies 1-8, and the open choices): what the paper says, what we find.

    Every number is read from the tables of this module passed in.
    """
    pc = PAPER_PRINTED_COEFFICIENTS
    eq1_stats = eq1_errors.table
    printed_err = torque_error[(torque_error["torque"] == "printed eqs. (6)-(7)") & (torque_error["timing"] == "as timed")]
    le = long_edges.set_index(["k", "edge_check"])
    return pd.DataFrame([
        ("1 reach", "start/goal reachable; base not given",
         f"from the origin the circles' start is {reach.loc[0, 'r from origin [m]']} m away, the squares' start and goal "
         f"{reach.loc[2, 'r from origin [m]']} and {reach.loc[3, 'r from origin [m]']} m (reach 0.65 m); eq. (2)'s arccos "
         f"argument {reach.loc[0, 'eq. (2) arccos argument']}; {(placements['verdict'] != 'ok').sum()} of "
         f"{len(placements)} obvious bases fail; ours: {circles.arm.base_xy_m}, {squares.arm.base_xy_m}"),
        ("2 eq. (1)", "arctan[(Py k1 - Px k2) / (Px k1 - Py k2)]",
         f"t = (0.7, 0.9): printed {eq1.printed_q1_rad:.2f} rad, true {eq1.ours_q1_rad:.2f}; printed right in "
         f"{eq1_stats.loc[0, 'correct (< 1e-9 rad) %']} % of {eq1_stats.loc[0, 'configurations']} configurations, "
         f"median error {eq1_stats.loc[0, 'median error [rad]']} rad"),
        ("3 eq. (6)", f"S2 q1'q2': {pc['tau1_S2_q1d_q2d']}, S2 q2'^2: {pc['tau1_S2_q2d2']}",
         f"{model_coeffs['tau1_S2_q1d_q2d']:.5g} and {model_coeffs['tau1_S2_q2d2']:.6g} (sympy); the other 11 are "
         f"truncated; torque error along the figure runs at most "
         f"{printed_err['max error [% of peak]'].max()} % of the peak"),
        ("4 gravity", "in the plane of motion",
         f"without gravity (a real SCARA) the RMS torque is {gravity['horizontal / vertical, RMS [%]'].min()} to "
         f"{gravity['horizontal / vertical, RMS [%]'].max()} % of the published; circles, joint 2: "
         f"{gravity.loc[1, 'RMS horizontal [N m]']} N m RMS instead of {gravity.loc[1, 'RMS vertical [N m]']}"),
        ("5 circles", "two obstacles", f"centres {overlap.centre_distance_m:.3g} m apart < {overlap.radius_sum_m:.3g} m: "
         f"one obstacle from x = {overlap.union_x_m[0]:.3g} to {overlap.union_x_m[1]:.3g} m"),
        ("6 lengths", "circles n = 100: 0.88845 m, collision-free",
         f"exact optimum {optimum['circles'].length_m:.6f} m: the paper's path is shorter, so it collides (so does "
         f"the 1000-point one, {PAPER_TABLES.loc[1, 'paper_length_m']} m); the squares' lengths are "
         f"{paper_lengths.loc[2, 'paper / optimum']} and {paper_lengths.loc[3, 'paper / optimum']} x the optimum"),
        ("7 collisions", "1000 points: too close to the obstacles",
         f"exact checks: 0 colliding of {int(rates.loc[rates['edge_check'] == 'exact', 'found'].sum())}; nodes-only: "
         f"{int(rates.loc[rates['edge_check'] == 'nodes-only', 'colliding'].sum())} of "
         f"{int(rates.loc[rates['edge_check'] == 'nodes-only', 'found'].sum())} ({rates['runs'].max()} seeds); k = 10 "
         f"never gets below {shortest_colliding_circles_m:.4f} m on the circles; long edges (k = 300, nodes-only) give "
         f"{le.loc[(300, 'nodes-only'), 'shortest [m]']} m (inference: a long-edge rule, e.g. MATLAB's)"),
        ("8 gap", "not mentioned", f"{gap.width_mm:.3f} mm wide; the optimum goes through it; PRM (exact) uses it in "
         f"{gap_usage.loc[0, 'through the gap [%]']} % (n = 100) and {gap_usage.loc[1, 'through the gap [%]']} % "
         f"(n = 1000) of the runs"),
        ("open choices", "not stated", "see the table above: base, elbow 'down', no joint limits, quintic timing, "
         "point masses, eq. (8) with k = 10, mean of 20 seeds, bounds [0, 0.8]^2"),
    ], columns=["point", "paper says", "we find"])
