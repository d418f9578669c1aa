"""State validity in the hand space: the paper's point robot (pseudo-code line 6, "q is collision free").

The hand, a point, is valid where it lies in the scenario's sampling box, in
the arm's reachable annulus ``|L1 - L2| <= |p - base| <= L1 + L2`` (eq. (2)
has a real solution only there) and in no obstacle. Obstacles are open sets:
touching a boundary is free (:data:`scara.geometry.obstacles.CONTACT_TOL_M`).
"""

from __future__ import annotations

import numpy as np

from ...model.arm import distance_from_base, is_reachable
from ...world.scenario import Scenario
from ..interfaces import FREE, OUTSIDE


class HandValidity:
    """:class:`~scara.planning.interfaces.ValidityChecker` of the hand as a point (paper section 3.2)."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario

    def valid(self, points: np.ndarray) -> np.ndarray:
        """(N,) bool: in the box, in reach, in no obstacle (:meth:`scara.world.scenario.Scenario.is_free`)."""
        return self.scenario.is_free(points)

    def blocked_by(self, points: np.ndarray) -> np.ndarray:
        """(N,) int16: :data:`FREE`, :data:`OUTSIDE` (box or reach), or the lowest obstacle index that holds the point."""
        p = np.asarray(points, dtype=float)
        sc = self.scenario
        code = np.full(p.shape[:-1], FREE, dtype=np.int16)
        for i in range(len(sc.obstacles) - 1, -1, -1):  # the lowest index written last
            code[sc.obstacles[i].contains(p)] = i
        code[~(sc.bounds.contains(p) & is_reachable(p, sc.arm))] = OUTSIDE
        return code

    def why_invalid(self, point) -> str | None:
        """Why one point is not a valid hand position, or None if it is."""
        p = np.asarray(point, dtype=float)
        sc, arm = self.scenario, self.scenario.arm
        b = sc.bounds
        if not b.contains(p):
            return f"it lies outside the bounds x in [{b.xmin:g}, {b.xmax:g}], y in [{b.ymin:g}, {b.ymax:g}] m"
        if not is_reachable(p, arm):
            r = float(distance_from_base(p, arm))
            return (f"it is {r:.6g} m from the base at {arm.base_xy_m}, out of the arm's reach "
                    f"[{arm.r_min_m:.6g}, {arm.r_max_m:.6g}] m")
        for i, ob in enumerate(sc.obstacles):
            if ob.contains(p):
                return f"it lies inside obstacles[{i}] ({type(ob).__name__.lower()})"
        return None
