"""Generated scenarios for stress tests and the benchmark: many obstacles on the paper's circles map.

The circles map's start, goal, bounds and base (:func:`scara.load_scenario`
``("circles")``), with its two circles replaced by ``count`` random ones.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._arrays import check_positive_int, check_seed
from ..geometry.obstacles import Circle
from .scenario import Scenario, load_scenario


def random_circles(count: int, seed: int, radius_m: float) -> Scenario:
    """``count`` circles of radius ``radius_m`` [m], centres uniform in the bounds, none covering start or goal.

    Centres are drawn one at a time from ``numpy.random.default_rng(seed)``
    and a centre nearer than ``radius_m + 1 mm`` to the start or the goal is
    drawn again, so the query stays valid. The arm is the circles map's
    (reach 0.05 to 0.65 m from (-0.05, 0.4) m).
    """
    check_positive_int(count, "count")
    check_seed(seed)
    if not (isinstance(radius_m, (int, float)) and 0 < radius_m < 0.2):
        raise ValueError(f"radius_m must be a number in (0, 0.2) m, got {radius_m!r}")
    sc = load_scenario("circles")
    b = sc.bounds
    rng = np.random.default_rng(seed)
    ends = np.array([sc.start, sc.goal])
    centres = []
    while len(centres) < count:
        c = rng.uniform([b.xmin, b.ymin], [b.xmax, b.ymax])
        if np.min(np.linalg.norm(ends - c, axis=1)) > radius_m + 1e-3:
            centres.append(tuple(c))
    return dataclasses.replace(sc, name=f"{count} circles", description=f"{count} random circles of radius {radius_m} m",
                               obstacles=tuple(Circle(c, radius_m) for c in centres), source=None)
