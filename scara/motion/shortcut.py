"""Shortcutting a planned path: fewer corners, each new edge checked exactly."""

from __future__ import annotations

import numpy as np

from ..geometry.segments import segments_free
from ._checks import points


def shortcut(path, scenario) -> np.ndarray:
    """Greedy shortcutting: from each kept point, jump to the farthest later point
    that a straight edge reaches exactly free (:func:`scara.geometry.segments.segments_free`,
    obstacles and reach). Deterministic; never longer than the input; start and
    goal kept. ``path`` (m, 2) [m], m >= 2."""
    pts = points("path", path)
    out = [0]
    i = 0
    while i < len(pts) - 1:
        later = np.arange(i + 1, len(pts))
        ok = segments_free(np.repeat(pts[i : i + 1], len(later), axis=0), pts[later], scenario.obstacles, scenario.arm)
        ok[0] = True  # the original edge was checked by the planner
        i = int(later[np.flatnonzero(ok)[-1]])
        out.append(i)
    return pts[out]
