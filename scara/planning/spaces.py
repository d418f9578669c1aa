"""The space the PRM plans in: sampling, point validity and the local planner.

The paper (section 3.2) plans for the hand, a point in the map plane.
:class:`CartesianSpace` is that space; the planner in :mod:`scara.prm` only
uses the small interface below, so that a joint-space version can take its
place later without changes to the planner:

* ``lower``, ``upper``: the sampling box;
* ``valid_points(P)``: which points may become roadmap nodes;
* ``valid_edges(A, B, edge_check, step_m)``: the local planner ``Delta``;
* ``hand_path(P)``: the hand's positions [m] along a path of configurations.
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry.segments import segments_free
from ..world.scenario import Scenario

EDGE_CHECKS = ("exact", "discrete", "nodes-only")
#: Default step [m] of the ``discrete`` edge check: 1 cm, a common choice.
DEFAULT_STEP_M = 0.01


def check_edge_check(edge_check: str, step_m: float) -> None:
    if edge_check not in EDGE_CHECKS:
        raise ValueError(f"unknown edge check {edge_check!r}; choose one of: {', '.join(EDGE_CHECKS)}")
    if edge_check == "discrete" and not (isinstance(step_m, (int, float)) and math.isfinite(step_m) and step_m > 0):
        raise ValueError(f"the discrete edge check needs a positive step in metres, got {step_m!r}")


class CartesianSpace:
    """The hand's position in the map plane, free where a scenario says so.

    A point is valid if it lies in the scenario's bounds, in the arm's reach
    and in no obstacle (:meth:`scara.scenario.Scenario.is_free`).
    """

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.arm = scenario.arm
        self.lower = scenario.bounds.lower
        self.upper = scenario.bounds.upper

    def valid_points(self, points: np.ndarray) -> np.ndarray:
        return self.scenario.is_free(points)

    def valid_edges(self, a: np.ndarray, b: np.ndarray, edge_check: str = "exact", step_m: float = DEFAULT_STEP_M) -> np.ndarray:
        """Which straight edges ``a[i] -> b[i]`` the local planner accepts.

        * ``"exact"``: closed-form test against every obstacle and the reach
          (:func:`scara.collision.segments_free`); never accepts a colliding edge.
        * ``"discrete"``: points spaced at most ``step_m`` apart along the
          edge, ends included, must all be valid; an edge can slip past an
          obstacle between two checked points.
        * ``"nodes-only"``: only the end points are checked (they are
          roadmap nodes, so already valid): every edge is accepted.
        """
        check_edge_check(edge_check, step_m)
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        if edge_check == "exact":
            return segments_free(a, b, self.scenario.obstacles, self.arm)
        if edge_check == "nodes-only":
            return np.ones(len(a), dtype=bool)
        length = np.hypot(*(b - a).T)
        pieces = np.maximum(np.ceil(length / step_m).astype(np.int64), 1)
        counts = pieces + 1
        edge_of = np.repeat(np.arange(len(a)), counts)
        starts = np.cumsum(counts) - counts
        j = np.arange(edge_of.size) - np.repeat(starts, counts)
        t = j / np.repeat(pieces, counts)
        pts = a[edge_of] + t[:, None] * (b - a)[edge_of]
        bad = ~self.valid_points(pts)
        ok = np.ones(len(a), dtype=bool)
        ok[edge_of[bad]] = False
        return ok

    def hand_path(self, points: np.ndarray) -> np.ndarray:
        """In this space a configuration is the hand position [m] itself."""
        return np.asarray(points, dtype=float)
