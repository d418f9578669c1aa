"""A scenario's marked passage: a segment across the mouth of a narrow passage (``[passage]`` in a scenario file).

A path "goes through" the passage when its hand polyline crosses or touches
the segment. The test is the classic orientation test for two closed
segments (Cormen, Leiserson, Rivest and Stein, *Introduction to Algorithms*,
3rd ed., section 33.1, SEGMENTS-INTERSECT): segments ``p1 p2`` and ``q1 q2``
meet iff each one's end points lie on different sides of the other's line
(or on it), or, when an end point is collinear, it lies within the other
segment's bounding box. Coordinates are in metres, as everywhere in the map.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np


def _orientation(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Sign of the cross product ``(b - a) x (c - a)`` [m^2]: +1 left turn, -1 right turn, 0 collinear."""
    return np.sign((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))


def _on_segment(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """For ``c`` collinear with ``a b``: True where ``c`` lies in the segment's bounding box (so on the segment)."""
    return ((np.minimum(a[..., 0], b[..., 0]) <= c[..., 0]) & (c[..., 0] <= np.maximum(a[..., 0], b[..., 0]))
            & (np.minimum(a[..., 1], b[..., 1]) <= c[..., 1]) & (c[..., 1] <= np.maximum(a[..., 1], b[..., 1])))


def segments_meet(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """True where the closed segments ``p1[i] p2[i]`` and ``q1 q2`` share a point (crossing or touching); (N,)."""
    d1, d2 = _orientation(q1, q2, p1), _orientation(q1, q2, p2)
    d3, d4 = _orientation(p1, p2, q1), _orientation(p1, p2, q2)
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)
    touch = (((d1 == 0) & _on_segment(q1, q2, p1)) | ((d2 == 0) & _on_segment(q1, q2, p2))
             | ((d3 == 0) & _on_segment(p1, p2, q1)) | ((d4 == 0) & _on_segment(p1, p2, q2)))
    return proper | touch


@dataclasses.dataclass(frozen=True)
class Passage:
    """A segment [m] across a narrow passage's mouth, from ``from_xy_m`` to ``to_xy_m`` (distinct, finite)."""

    from_xy_m: tuple[float, float]
    to_xy_m: tuple[float, float]
    name: str = ""

    def __post_init__(self):
        for field in ("from_xy_m", "to_xy_m"):
            value = getattr(self, field)
            if np.shape(value) != (2,) or not all(math.isfinite(float(v)) for v in value):
                raise ValueError(f"Passage.{field} must be two finite numbers [m], got {value!r}")
            object.__setattr__(self, field, (float(value[0]), float(value[1])))
        if self.from_xy_m == self.to_xy_m:
            raise ValueError(f"Passage: from_xy_m and to_xy_m must differ (a segment of zero length), got {self.from_xy_m}")

    @property
    def width_m(self) -> float:
        """The segment's length [m]: the passage's width where it is marked."""
        return math.dist(self.from_xy_m, self.to_xy_m)

    def crosses(self, hand_path) -> bool:
        """True if the polyline ``hand_path`` (N, 2) [m] crosses or touches the segment (a single point: lies on it)."""
        p = np.asarray(hand_path, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or len(p) == 0:
            raise ValueError(f"hand_path must be a polyline of shape (N, 2) with N >= 1, got shape {p.shape}")
        if not np.all(np.isfinite(p)):
            raise ValueError("hand_path must hold finite coordinates [m]")
        a, b = np.array(self.from_xy_m), np.array(self.to_xy_m)
        if len(p) == 1:
            p = np.concatenate([p, p])
        return bool(np.any(segments_meet(p[:-1], p[1:], a, b)))
