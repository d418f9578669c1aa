"""Where the arm's base stands: the rule of the scenario files, carried out.

The paper never says where the base stands, and from the origin its start and
goal points are out of reach (README, discrepancy 1). Both bundled scenario
files (``data/scenarios/*.toml``, ``[base] reason``) give one rule for both
maps: "on a 5 cm grid, among bases at least 5 cm clear of every obstacle, take
the one that keeps the exact shortest path farthest from both reach limits
(0.05 m and 0.65 m)". :func:`place_base` applies it, with every part of it
made exact:

* **Grid.** Candidate bases are ``(i / 20, j / 20)`` [m] for integers ``i``,
  ``j`` (``GRID_PER_M = 20``: integer multiples of 0.05 m, written as a
  quotient so that each is the float of its decimal literal, -0.05, 0.4,
  0.15 and so on; ``i * 0.05`` is not always: ``3 * 0.05`` is
  0.15000000000000002). The grid is not limited to the sampling
  box: a base may stand beside the map (the circles' does, at x = -0.05 m).
* **Region searched.** Every grid point from which both the start and the
  goal are reachable, i.e. ``r_min <= |p - base| <= r_max`` for both (the
  closed annulus of :func:`scara.model.arm.is_reachable`). Any other base
  cannot serve the query at all; this region is finite (the intersection of
  two discs of radius ``r_max``), so the search is exhaustive.
* **Clear.** The base's signed distance to every obstacle
  (:meth:`scara.world.scenario.Scenario.clearance`) is at least
  ``CLEARANCE_M = 0.05`` m, less ``CLEARANCE_TOL_M = 1e-9`` m, so that a grid
  point exactly 5 cm from a side (0.2, 0.75 m on the squares, computed as
  0.04999999999999993 m) counts as clear, as it is in exact arithmetic.
* **Margin.** For a clear candidate, :func:`scara.shortest_path` is solved
  with the base *at the candidate* (so the path respects that base's reach
  annulus, the inner disc being an obstacle of the tangent graph). Its margin
  is ``min(r_lo - r_min, r_max - r_hi)``, where ``r_lo`` and ``r_hi`` are the
  smallest and largest distances of the path from the base. They are exact,
  computed piece by piece from the path's straight segments (closest point by
  projection, farthest point at an end) and circular arcs
  (:func:`scara.planning.hand.reference.arc_min_distance` and
  :func:`~scara.planning.hand.reference.arc_max_distance`), not from sampled
  points, so that mirror-image candidates tie to rounding. A candidate with
  no collision-free reachable path has no margin and is never chosen.
* **Equally short paths.** Where two different paths are equally short (to
  rounding) and both stay in reach, "the" shortest path is whichever
  :func:`scara.shortest_path` returns: a deterministic but arbitrary choice,
  and the margin is that path's. On the circles map, symmetric about
  x = 0.4 m, this happens for some bases from which the arm reaches both the
  path around the left circle and the one around the right; such a base and
  its mirror image then need not tie (7 pairs of 122 clear candidates). All
  of them have margins below half the winner's, so the choice changes
  neither the winner nor the runners-up (``tests/planning/test_base_placement.py``).
* **Ties.** Margins within ``TIE_TOL_M = 1e-9`` m of the largest tie; among
  them the smallest x wins, then the smallest y. (The circles map is
  symmetric about x = 0.4 m: (-0.05, 0.4) and (0.85, 0.4) tie, and the
  circles file takes the left one.) The candidate table ranks every
  candidate by applying the same rule again to those not yet ranked.

The rule is ours, not the paper's; it is applied as written, and its result
is compared with the scenario files by ``tests/planning/test_base_placement.py``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from ...geometry.polyline import project_onto_segments
from ...model.arm import REACH_TOL_M
from .reference import Arc, ReferencePath, Segment, arc_max_distance, arc_min_distance, shortest_path

#: Grid points per metre: candidates are ``(i / GRID_PER_M, j / GRID_PER_M)`` [m], a 5 cm grid.
GRID_PER_M = 20
#: Smallest signed distance [m] from the base to every obstacle.
CLEARANCE_M = 0.05
#: Rounding slack [m] on :data:`CLEARANCE_M` (a grid point exactly 5 cm from a side is clear).
CLEARANCE_TOL_M = 1e-9
#: Margins [m] closer than this to the largest one tie (then smallest x, then smallest y).
TIE_TOL_M = 1e-9

#: Columns of the candidate table, in order.
COLUMNS = ["x_m", "y_m", "clearance_m", "clear", "path_found", "path_length_m", "path_r_min_m", "path_r_max_m",
           "margin_m", "rank", "ties_winner"]


@dataclasses.dataclass(frozen=True)
class BasePlacement:
    """The chosen base [m] and the table of every candidate (columns :data:`COLUMNS`, best first)."""

    base_xy_m: tuple[float, float]
    candidates: pd.DataFrame


def path_distance_range(path: ReferencePath, base_xy_m) -> tuple[float, float]:
    """Smallest and largest distance [m] of an exact shortest path from ``base_xy_m``.

    Exact per piece: a straight segment's nearest point is the base's
    projection clamped to the segment and its farthest point an end; an arc's
    come from :func:`~scara.planning.hand.reference.arc_min_distance` and
    :func:`~scara.planning.hand.reference.arc_max_distance`.
    """
    if not path.found or not path.pieces:
        raise ValueError("the path has no pieces: no shortest path was found")
    base = np.asarray(base_xy_m, dtype=float)
    lo, hi = math.inf, -math.inf
    for piece in path.pieces:
        if isinstance(piece, Segment):
            closest, _ = project_onto_segments(base[None, :], piece.start[None, :], piece.end[None, :])
            near = math.hypot(*(closest[0, 0] - base))
            far = max(math.hypot(*(piece.start - base)), math.hypot(*(piece.end - base)))
        elif isinstance(piece, Arc):
            near, far = arc_min_distance(piece, base), arc_max_distance(piece, base)
        else:  # pragma: no cover - a ReferencePath holds only segments and arcs
            raise TypeError(f"unknown path piece {type(piece).__name__}")
        lo, hi = min(lo, near), max(hi, far)
    return lo, hi


def reach_margin_m(path: ReferencePath, arm) -> float:
    """How far [m] the path stays inside both reach limits of ``arm``: ``min(r_lo - r_min, r_max - r_hi)``."""
    lo, hi = path_distance_range(path, arm.base_xy_m)
    return min(lo - arm.r_min_m, arm.r_max_m - hi)


def search_region(scenario, grid_per_m: int = GRID_PER_M) -> list[tuple[float, float]]:
    """Every grid point ``(i / grid_per_m, j / grid_per_m)`` [m] from which start and goal are both reachable.

    In order of increasing x, then y.
    """
    arm = scenario.arm
    ends = np.array([scenario.start, scenario.goal], dtype=float)
    lo = ends.max(axis=0) - arm.r_max_m  # a base within r_max of both ends lies in this box
    hi = ends.min(axis=0) + arm.r_max_m
    i_range = range(math.floor(lo[0] * grid_per_m) - 1, math.ceil(hi[0] * grid_per_m) + 2)
    j_range = range(math.floor(lo[1] * grid_per_m) - 1, math.ceil(hi[1] * grid_per_m) + 2)
    grid = np.array([(i / grid_per_m, j / grid_per_m) for i in i_range for j in j_range])
    r = np.hypot(grid[:, None, 0] - ends[None, :, 0], grid[:, None, 1] - ends[None, :, 1])
    reach_both = np.all((r >= arm.r_min_m - REACH_TOL_M) & (r <= arm.r_max_m + REACH_TOL_M), axis=1)
    return [(float(x), float(y)) for x, y in grid[reach_both]]


def evaluate_base(scenario, base_xy_m, clearance_m: float = CLEARANCE_M) -> dict:
    """One row of the candidate table: the base's clearance and, if it is clear, its path and margin."""
    base = (float(base_xy_m[0]), float(base_xy_m[1]))
    clearance = float(scenario.clearance(np.array(base))) if scenario.obstacles else math.inf
    row = {"x_m": base[0], "y_m": base[1], "clearance_m": clearance,
           "clear": bool(clearance >= clearance_m - CLEARANCE_TOL_M), "path_found": False,
           "path_length_m": math.nan, "path_r_min_m": math.nan, "path_r_max_m": math.nan, "margin_m": math.nan}
    if not row["clear"]:
        return row
    moved = dataclasses.replace(scenario, arm=scenario.arm.at(base))
    ref = shortest_path(moved)
    if not ref.found:
        return row
    lo, hi = path_distance_range(ref, base)
    row.update(path_found=True, path_length_m=ref.length_m, path_r_min_m=lo, path_r_max_m=hi,
               margin_m=min(lo - moved.arm.r_min_m, moved.arm.r_max_m - hi))
    return row


def rank_by_rule(table: pd.DataFrame, tie_tol_m: float = TIE_TOL_M) -> list[int]:
    """Row labels of ``table`` with a margin, in the rule's order.

    The first is the candidate with the largest ``margin_m`` (ties within
    ``tie_tol_m``: smallest ``x_m``, then ``y_m``); each next one is the
    rule's choice among the rows not yet taken.
    """
    left = table[table["margin_m"].notna()]
    order = []
    while len(left):
        tied = left[left["margin_m"] >= left["margin_m"].max() - tie_tol_m]
        best = tied.sort_values(["x_m", "y_m"], kind="stable").index[0]
        order.append(best)
        left = left.drop(index=best)
    return order


def place_base(scenario, *, grid_per_m: int = GRID_PER_M, clearance_m: float = CLEARANCE_M,
               tie_tol_m: float = TIE_TOL_M) -> BasePlacement:
    """The base the scenario files' rule chooses for ``scenario`` (see the module docstring).

    ``scenario.arm`` supplies the link lengths (its own base is ignored).
    Returns the chosen base ``(x, y)`` [m] and a table of every grid point of
    the search region, best first: its clearance, whether it is clear, the
    length [m] of the exact shortest path with the base there, the path's
    distance range from the base, its margin, its rank (1 = chosen; NaN where
    there is no margin) and whether it ties the winner. Raises ``ValueError``
    if no candidate has a path.
    """
    rows = [evaluate_base(scenario, base, clearance_m) for base in search_region(scenario, grid_per_m)]
    table = pd.DataFrame(rows, columns=COLUMNS[:-2])
    order = rank_by_rule(table, tie_tol_m)
    if not order:
        raise ValueError(f"{scenario.name}: no grid base at least {clearance_m} m clear has a reachable path")
    table["rank"] = pd.Series(range(1, len(order) + 1), index=order, dtype=float)
    best = table.loc[order[0]]
    table["ties_winner"] = table["margin_m"] >= best["margin_m"] - tie_tol_m
    ranked = set(order)
    table = table.loc[order + [i for i in table.index if i not in ranked]].reset_index(drop=True)
    return BasePlacement((float(best["x_m"]), float(best["y_m"])), table)
