"""Where the base should stand for the whole arm: a base study and the rule of ``[base.whole_arm]``.

The hand-space base (:mod:`scara.planning.hand.base_placement`, ``[base]``) is
chosen for the paper's point model: it keeps the hand's shortest path inside
the reach annulus, and says nothing of the links. From it the whole arm may
have no collision-free motion at all (on the squares map no configuration of
the start is valid there: both branches put a link through square 3). This
module looks for a base that suits the whole arm, with the joint-space grid
reference (:func:`scara.planning.joint.reference.joint_reference`) as the
judge.

The study (:func:`base_study`)
------------------------------
* **Grid.** Bases ``(i / 40, j / 40)`` [m] (``GRID_PER_M = 40``: a 2.5 cm
  grid; each the float of its decimal literal, as in base_placement) with x
  and y in :data:`WINDOW_M` = [-0.5, 1.3] m. A base must lie within
  ``r_max = l1 + l2 = 0.65`` m of both the start and the goal, hence in the
  box ``[max(start, goal) - r_max, min(start, goal) + r_max]`` (per
  coordinate): x in [-0.25, 1.05], y in [0.05, 0.75] m on the circles map,
  x in [0.022, 0.927], y in [0.131, 0.762] m on the squares map, both inside
  the window. :func:`reachable_outside` counts the grid bases in reach of
  both ends outside the window, and the reason states it (none on either
  map): the search is exhaustive.
* **Reachable.** Start and goal both in the closed annulus
  ``[|l1 - l2|, l1 + l2]`` about the base
  (:func:`scara.model.arm.is_reachable`).
* **Clear.** Signed distance from the base to every obstacle at least
  ``CLEARANCE_M = 0.05`` m (less ``CLEARANCE_TOL_M``), as for the hand-space
  rule.
* **Reference.** For each reachable, clear base, the joint reference on a
  :data:`COARSE_CELLS` x :data:`COARSE_CELLS` grid (256: a cell of 1.41 deg).
  Measured on this project's machine, one core: 54 ms a base on the circles
  map and 81 ms on the squares (rectangles cost more), so a map's study (444
  and 216 clear bases in reach) takes 24 s and 18 s; 128 cells take about
  7 s. Its ``found`` and
  ``cost_rad`` [rad] are recorded; bases not run have ``found = False`` and
  ``cost_rad = NaN``, bases run without a motion ``cost_rad = inf``.

The rule (:func:`place_whole_arm_base`)
---------------------------------------
Among the bases at least 5 cm clear of every obstacle where the coarse
reference finds a whole-arm motion, take the cheapest, where "cheapest"
allows for what the grid can resolve: every base whose coarse
``cost_rad`` is within the grid's own uncertainty of the smallest, a
factor :func:`~scara.planning.joint.reference.move_factor` (1.0275 for
square cells: a 16-connected path may be 2.75 % longer than the straight
line), ties; and ties go to the base nearest the hand-space base
(``scenario.arm.base_xy_m`` as loaded, the ``[base] position``; distances
within ``DIST_TOL_M = 1e-9`` m tie, since ``0.375 - 0.4`` and ``0.425 -
0.4`` differ in the last digits), then the smallest x, then the smallest y.
So the hand-space base is kept whenever the grid cannot tell it from the
best, and moved only for a difference the grid resolves. The chosen base
is then checked at full resolution (:data:`FULL_CELLS` = 1024: a cell of
0.35 deg): if the full-resolution reference finds no motion, the next base
in the rule's order is taken (and checked), and the reason says so. Where
the coarse reference finds no motion from any clear base, the map admits no
whole-arm base on this grid, and the result says so with the counts.

Why the tolerance: on the circles map the costs are nearly flat (the eight
cheapest bases lie within 4.4e-4 rad, 0.01 %, of each other), and with a
tolerance of 1e-9 rad the winner changed with the coarse grid (128 cells
picked (-0.075, 0.375), 256 cells (0.05, 0.4)), a choice made by grid noise.

The coarse grid can miss a motion that only a finer grid finds (a passage a
few coarse cells wide); such a base is not a candidate. It is a documented,
reproducible choice, not an optimum over the plane.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from ...model.arm import is_reachable
from ..hand.base_placement import CLEARANCE_M, CLEARANCE_TOL_M
from .reference import JointReference, move_factor
from .space import JointSpace
from .validity import BaseInObstacleError, check_base_clear

#: Base grid points per metre: bases ``(i / GRID_PER_M, j / GRID_PER_M)`` [m], a 2.5 cm grid.
GRID_PER_M = 40
#: The study's window [m]: x and y from -0.5 to 1.3.
WINDOW_M = ((-0.5, 1.3), (-0.5, 1.3))
#: Cells per joint of the study's coarse reference.
COARSE_CELLS = 256
#: Cells per joint of the full-resolution check of the chosen base.
FULL_CELLS = 1024

#: Distances [m] to the hand-space base closer than this to the smallest tie (mirror bases differ by rounding).
DIST_TOL_M = 1e-9

#: Columns of the study's table, in order.
COLUMNS = ["x_m", "y_m", "reachable", "clear", "found", "cost_rad", "clearance_m", "start_branch", "goal_branch"]


def base_grid(window_m=WINDOW_M, grid_per_m: int = GRID_PER_M) -> np.ndarray:
    """The window's grid points (k, 2) [m], ``(i / grid_per_m, j / grid_per_m)``, in order of x, then y."""
    (x0, x1), (y0, y1) = window_m
    if not (x0 < x1 and y0 < y1):
        raise ValueError(f"window_m must be ((x_lo, x_hi), (y_lo, y_hi)) with lo < hi, got {window_m!r}")
    if isinstance(grid_per_m, bool) or not isinstance(grid_per_m, int) or grid_per_m < 1:
        raise ValueError(f"grid_per_m must be a positive int, got {grid_per_m!r}")
    tol = 1e-9
    ii = range(math.ceil(x0 * grid_per_m - tol), math.floor(x1 * grid_per_m + tol) + 1)
    jj = range(math.ceil(y0 * grid_per_m - tol), math.floor(y1 * grid_per_m + tol) + 1)
    return np.array([(i / grid_per_m, j / grid_per_m) for i in ii for j in jj], dtype=float)


def _reach_both(scenario, bases: np.ndarray) -> np.ndarray:
    ends = np.array([scenario.start, scenario.goal], dtype=float)
    arms = [scenario.arm.at((float(x), float(y))) for x, y in bases]
    return np.array([bool(np.all(is_reachable(ends, arm))) for arm in arms], dtype=bool)


def reachable_outside(scenario, window_m=WINDOW_M, grid_per_m: int = GRID_PER_M) -> int:
    """How many grid bases within reach of both start and goal lie outside the window (0: the study is exhaustive)."""
    ends = np.array([scenario.start, scenario.goal], dtype=float)
    r = scenario.arm.r_max_m
    lo, hi = ends.max(axis=0) - r, ends.min(axis=0) + r  # the box holding every base within r_max of both
    outer = base_grid(((min(lo[0], window_m[0][0]) - 0.1, max(hi[0], window_m[0][1]) + 0.1),
                       (min(lo[1], window_m[1][0]) - 0.1, max(hi[1], window_m[1][1]) + 0.1)), grid_per_m)
    (x0, x1), (y0, y1) = window_m
    out = ~((outer[:, 0] >= x0 - 1e-9) & (outer[:, 0] <= x1 + 1e-9) & (outer[:, 1] >= y0 - 1e-9)
            & (outer[:, 1] <= y1 + 1e-9))
    return int(_reach_both(scenario, outer[out]).sum()) if out.any() else 0


def evaluate_base(scenario, base_xy_m, cells: int = COARSE_CELLS, clearance_m: float = CLEARANCE_M,
                  reachable: bool | None = None) -> dict:
    """One row of the study: is the base in reach of both ends, is it clear, and the coarse reference from it."""
    base = (float(base_xy_m[0]), float(base_xy_m[1]))
    if reachable is None:
        reachable = bool(_reach_both(scenario, np.array([base]))[0])
    clearance = float(scenario.clearance(np.array(base))) if scenario.obstacles else math.inf
    row = {"x_m": base[0], "y_m": base[1], "reachable": bool(reachable),
           "clear": bool(clearance >= clearance_m - CLEARANCE_TOL_M), "found": False, "cost_rad": math.nan,
           "clearance_m": clearance, "start_branch": "", "goal_branch": ""}
    if not (row["reachable"] and row["clear"]):
        return row
    try:
        ref = JointSpace(dataclasses.replace(scenario, arm=scenario.arm.at(base))).reference(cells)
    except BaseInObstacleError:  # a link radius of 5 cm or more: the base is not clear for the links
        row["cost_rad"] = math.inf
        return row
    row.update(found=ref.found, cost_rad=ref.cost_rad, start_branch=ref.start_branch, goal_branch=ref.goal_branch)
    return row


def base_study(scenario, *, cells: int = COARSE_CELLS, window_m=WINDOW_M, grid_per_m: int = GRID_PER_M,
               clearance_m: float = CLEARANCE_M) -> pd.DataFrame:
    """The study's table (columns :data:`COLUMNS`), one row per base of the window's grid (module docstring).

    ``scenario.arm`` supplies the link lengths (its base is ignored);
    the scenario's joint limits and link radius apply at every base.
    """
    bases = base_grid(window_m, grid_per_m)
    reach = _reach_both(scenario, bases)
    rows = [evaluate_base(scenario, b, cells, clearance_m, reachable=r) for b, r in zip(bases, reach)]
    return pd.DataFrame(rows, columns=COLUMNS)


def rank_whole_arm(table: pd.DataFrame, hand_base_xy_m, tie_factor: float) -> list:
    """Row labels of the candidates (clear, found) in the rule's order (module docstring).

    ``tie_factor``: costs up to this factor times the smallest remaining tie
    (:func:`~scara.planning.joint.reference.move_factor` of the coarse grid).
    """
    cand = table[table["clear"] & table["found"]].copy()
    hx, hy = float(hand_base_xy_m[0]), float(hand_base_xy_m[1])
    cand["_d"] = np.hypot(cand["x_m"] - hx, cand["y_m"] - hy)
    order = []
    while len(cand):
        tied = cand[cand["cost_rad"] <= cand["cost_rad"].min() * tie_factor]
        tied = tied[tied["_d"] <= tied["_d"].min() + DIST_TOL_M]
        best = tied.sort_values(["x_m", "y_m"], kind="stable").index[0]
        order.append(best)
        cand = cand.drop(index=best)
    return order


@dataclasses.dataclass(frozen=True, eq=False)
class WholeArmBase:
    """The rule's result: the base [m] (None if the map admits none), its costs [rad], the reason, the study.

    ``coarse_cost_rad`` and ``full_cost_rad``: the reference's cost at
    :data:`COARSE_CELLS` and :data:`FULL_CELLS` cells per joint (NaN if no
    base). ``rejected``: bases the rule chose first whose full-resolution
    reference found no motion. ``reference``: the full-resolution reference
    at the chosen base (None if none). ``table``: :func:`base_study`.
    """

    base_xy_m: tuple[float, float] | None
    coarse_cost_rad: float
    full_cost_rad: float
    reason: str
    table: pd.DataFrame
    rejected: tuple[tuple[float, float], ...] = ()
    reference: JointReference | None = None


def _cell(scenario, cells: int) -> str:
    """The cell side in degrees, per joint if the limits' box makes them differ."""
    if scenario.joint_limits_rad is None:
        return f"{math.degrees(2 * math.pi / cells):.3g} deg"
    sides = [math.degrees(hi - lo) / cells for lo, hi in scenario.joint_limits_rad]
    return " by ".join(f"{d:.3g}" for d in sides) + " deg"


def place_whole_arm_base(scenario, *, coarse_cells: int = COARSE_CELLS, full_cells: int = FULL_CELLS,
                         window_m=WINDOW_M, grid_per_m: int = GRID_PER_M, clearance_m: float = CLEARANCE_M,
                         table: pd.DataFrame | None = None) -> WholeArmBase:
    """The whole-arm base the rule chooses for ``scenario`` (module docstring), with a reason stating the numbers.

    ``table``: a study already made with the same settings (else it is made
    here). The reason string is written for ``[base.whole_arm] reason``.
    """
    if table is None:
        table = base_study(scenario, cells=coarse_cells, window_m=window_m, grid_per_m=grid_per_m,
                           clearance_m=clearance_m)
    hand_base = tuple(float(v) for v in scenario.arm.base_xy_m)
    n_reach = int(table["reachable"].sum())
    n_clear = int((table["reachable"] & table["clear"]).sum())
    n_found = int((table["clear"] & table["found"]).sum())
    outside = reachable_outside(scenario, window_m, grid_per_m)
    (x0, x1), (y0, y1) = window_m
    inside = ("every base in reach of both ends lies inside" if outside == 0
              else f"{outside} bases in reach of both ends lie outside it")
    rule = (f"Rule used for both maps (whole arm): on a {100.0 / grid_per_m:g} cm grid over x in [{x0:g}, {x1:g}] m, "
            f"y in [{y0:g}, {y1:g}] m ({inside}), among bases at least {100 * clearance_m:g} cm clear of every "
            f"obstacle from which the joint-space grid reference (16-connected, every move certified collision free "
            f"for both links) on {coarse_cells} x {coarse_cells} cells ({_cell(scenario, coarse_cells)}) finds a "
            f"motion, take the one with the smallest joint-space cost, where costs within the grid's resolution "
            f"({100 * (_tie_factor(scenario, coarse_cells) - 1):.2f} %: a 16-connected path may be that much longer "
            f"than the straight line) tie, and ties go to the base nearest the hand-space base, then the smallest x, "
            f"then y; check it on {full_cells} x {full_cells} cells ({_cell(scenario, full_cells)}) and "
            f"take the next if that finds none.")
    counts = (f"Of the {n_reach} bases in reach of start and goal, {n_clear} are clear and from {n_found} the "
              f"{coarse_cells}-cell reference finds a motion")
    at_hand = JointSpace(scenario).reference(full_cells) if _clear_of_obstacles(scenario) else None
    if at_hand is None:
        hand_note = f"The hand-space base ({hand_base[0]:g}, {hand_base[1]:g}) m stands in an obstacle."
    elif at_hand.found:
        hand_note = (f"From the hand-space base ({hand_base[0]:g}, {hand_base[1]:g}) m the {full_cells}-cell "
                     f"reference costs {at_hand.cost_rad:.4f} rad.")
    else:
        hand_note = (f"From the hand-space base ({hand_base[0]:g}, {hand_base[1]:g}) m the {full_cells}-cell "
                     f"reference finds no motion: {at_hand.reason}.")
    tie_factor = _tie_factor(scenario, coarse_cells)
    order = rank_whole_arm(table, hand_base, tie_factor)
    if not order:
        reason = f"{rule} {counts}: this map admits no whole-arm base on this grid. {hand_note}"
        return WholeArmBase(None, math.nan, math.nan, reason, table)
    rejected = []
    for label in order:
        row = table.loc[label]
        base = (float(row["x_m"]), float(row["y_m"]))
        ref = JointSpace(dataclasses.replace(scenario, arm=scenario.arm.at(base))).reference(full_cells)
        if ref.found:
            break
        rejected.append(base)
    else:
        reason = (f"{rule} {counts}, but from none of them does the {full_cells}-cell reference find one: "
                  f"this map admits no whole-arm base by this rule. {hand_note}")
        return WholeArmBase(None, math.nan, math.nan, reason, table, tuple(rejected))
    coarse = float(row["cost_rad"])
    found = table[table["clear"] & table["found"]]
    cheapest = float(found["cost_rad"].min())
    tied = [o for o in found.index if o != label and found.loc[o, "cost_rad"] <= cheapest * tie_factor]
    tie_note = (f" (the cheapest base costs {cheapest:.4f} rad; {len(tied)} other bases lie within the resolution "
                f"of it)") if tied else ""
    rej_note = ""
    if rejected:
        rej_note = (" The rule's first choice" + ("s " if len(rejected) > 1 else " ")
                    + ", ".join(f"({x:g}, {y:g})" for x, y in rejected)
                    + f" had no motion on {full_cells} cells, so the next base is taken.")
    reason = (f"{rule} {counts}. The rule picks ({base[0]:g}, {base[1]:g}) m{tie_note}, "
              f"{row['clearance_m']:.3f} m from the nearest obstacle: {coarse:.4f} rad on {coarse_cells} cells, "
              f"{ref.cost_rad:.4f} rad on {full_cells} ({ref.start_branch} to {ref.goal_branch}).{rej_note} "
              f"{hand_note}")
    return WholeArmBase(base, coarse, float(ref.cost_rad), reason, table, tuple(rejected), ref)


def _tie_factor(scenario, cells: int) -> float:
    """The coarse grid's resolution factor: costs within it of the cheapest tie."""
    if scenario.joint_limits_rad is None:
        sides = (2 * math.pi / cells,) * 2
    else:
        sides = tuple((hi - lo) / cells for lo, hi in scenario.joint_limits_rad)
    return move_factor(sides)


def _clear_of_obstacles(scenario) -> bool:
    try:
        check_base_clear(scenario)
    except BaseInObstacleError:
        return False
    return True
