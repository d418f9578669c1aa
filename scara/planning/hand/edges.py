"""The hand space's exact local planner: closed-form tests of straight hand edges (pseudo-code line 12).

The hand moves along the straight segment between two positions; the edge
is free iff the segment enters no obstacle's interior and stays in the arm's
reachable annulus (:mod:`scara.geometry.segments`, closed form, vectorised).
It never accepts a colliding edge.
"""

from __future__ import annotations

import numpy as np

from ...geometry.obstacles import CONTACT_TOL_M
from ...geometry.segments import segments_blocker
from ...world.scenario import Scenario
from ..interfaces import FREE, EdgeVerdict


class ExactHandEdges:
    """Exact straight hand edges: closed-form tests against the reach annulus and every obstacle."""

    kind = "exact"
    label = "exact"
    step = None

    def __init__(self, scenario: Scenario, tol_m: float = CONTACT_TOL_M):
        self.scenario = scenario
        self.tol_m = tol_m

    def check(self, a: np.ndarray, b: np.ndarray) -> EdgeVerdict:
        blocked = segments_blocker(a, b, self.scenario.obstacles, self.scenario.arm, self.tol_m)
        return EdgeVerdict(blocked == FREE, blocked)

    def check_indexed(self, points: np.ndarray, ia: np.ndarray, ib: np.ndarray) -> EdgeVerdict:
        """:meth:`check` of the edges ``points[ia[i]] -> points[ib[i]]``."""
        return self.check(points[ia], points[ib])
