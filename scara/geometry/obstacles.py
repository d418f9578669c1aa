"""Static obstacles in the map plane: circles, rotated rectangles, polygons.

Paper section 3.2 uses circles (radius 0.2 m) and squares (side 0.3 m); the
squares are :class:`Rectangle` obstacles here, and any simple polygon,
convex or not, is supported so that other maps fit.

Obstacles are *open* sets: the hand may touch a boundary but not enter the
interior. Without this, the shortest collision-free path (which runs along
boundaries and through corners) would not exist. A point counts as inside
only if it lies deeper than :data:`CONTACT_TOL_M` inside, so rounding on a
boundary is not a collision.

All lengths in metres, map frame; point arrays have shape (..., 2).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .._arrays import as_pairs

#: Penetration depth [m] below which a point on an obstacle boundary is
#: touching, not colliding.
CONTACT_TOL_M = 1e-9


def _finite_pair(value, what: str) -> tuple[float, float]:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be two finite numbers, got {value!r}")
    return float(arr[0]), float(arr[1])


@dataclasses.dataclass(frozen=True)
class Circle:
    """A disc with centre ``center`` [m] and radius ``radius`` [m]."""

    center: tuple[float, float]
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _finite_pair(self.center, "center"))
        r = float(self.radius)
        if not (math.isfinite(r) and r > 0):
            raise ValueError(f"radius must be a positive finite number, got {self.radius!r}")
        object.__setattr__(self, "radius", r)

    def signed_distance(self, points) -> np.ndarray:
        """Distance [m] from the boundary, negative inside."""
        p = as_pairs(points, "points")
        return np.hypot(p[..., 0] - self.center[0], p[..., 1] - self.center[1]) - self.radius

    def contains(self, points) -> np.ndarray:
        """True where a point lies in the interior (deeper than the contact tolerance)."""
        return self.signed_distance(points) < -CONTACT_TOL_M

    @property
    def bbox(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` [m]."""
        (cx, cy), r = self.center, self.radius
        return cx - r, cx + r, cy - r, cy + r


@dataclasses.dataclass(frozen=True)
class Polygon:
    """A simple polygon (convex or not) given by its vertices [m], in order.

    The orientation is normalised to counter-clockwise. Fewer than three
    vertices, repeated vertices, zero area and self-intersection are errors.
    """

    vertices: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2:
            raise ValueError(f"vertices must be a list of [x, y] pairs, got {self.vertices!r}")
        if len(v) < 3:
            raise ValueError(f"a polygon needs at least 3 vertices, got {len(v)}")
        if not np.all(np.isfinite(v)):
            raise ValueError("vertices contain non-finite values")
        nxt = np.roll(v, -1, axis=0)
        if np.any(np.all(v == nxt, axis=1)):
            raise ValueError("vertices repeat a point consecutively")
        rel = v[1:] - v[0]
        if np.max(np.abs(np.outer(rel[:, 0], rel[:, 1]) - np.outer(rel[:, 1], rel[:, 0]))) <= 1e-15:
            raise ValueError("the polygon has zero area (all vertices on one line)")
        if _self_intersects(v):
            raise ValueError("the polygon's edges cross each other (it is not simple)")
        area2 = float(np.sum(v[:, 0] * nxt[:, 1] - nxt[:, 0] * v[:, 1]))
        if area2 < 0:
            v = v[::-1]
        object.__setattr__(self, "vertices", tuple((float(x), float(y)) for x, y in v))

    @property
    def array(self) -> np.ndarray:
        """Vertices as an array of shape (V, 2), counter-clockwise [m]."""
        return np.asarray(self.vertices)

    def as_polygon(self) -> "Polygon":
        """This polygon (rectangles convert to polygons the same way)."""
        return self

    @functools.cached_property
    def is_convex(self) -> bool:
        """True if every turn is a left turn or straight (vertices are counter-clockwise)."""
        e = np.roll(self.array, -1, axis=0) - self.array
        turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        return bool(np.all(turn >= 0))

    @functools.cached_property
    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """Outward unit normals ``n`` (V, 2) and offsets ``c`` (V,) [m] of the edge lines.

        For a convex polygon the interior is ``n_i . p < c_i`` for all ``i``, and
        ``min_i (c_i - n_i . p)`` is the depth of an interior point.
        """
        v = self.array
        e = np.roll(v, -1, axis=0) - v
        normal = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.hypot(e[:, 0], e[:, 1])[:, None]
        return normal, np.einsum("ij,ij->i", normal, v)

    def signed_distance(self, points) -> np.ndarray:
        """Distance [m] from the boundary, negative inside."""
        p = as_pairs(points, "points")
        a = self.array
        b = np.roll(a, -1, axis=0)
        rel = p[..., None, :] - a  # (..., V, 2)
        e = b - a
        t = np.clip(np.sum(rel * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
        d = np.min(np.linalg.norm(rel - t[..., None] * e, axis=-1), axis=-1)
        return np.where(self.crossing_parity(p), -d, d)

    def crossing_parity(self, points) -> np.ndarray:
        """Even-odd rule: True where a ray to +x crosses the boundary an odd number of times.

        Exact away from the boundary; on it, either answer may come out.
        """
        p = np.asarray(points, dtype=float)
        a = self.array
        b = np.roll(a, -1, axis=0)
        e = b - a
        py = p[..., None, 1]
        straddle = (a[:, 1] > py) != (b[:, 1] > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = a[:, 0] + (py - a[:, 1]) * e[:, 0] / e[:, 1]
        crossings = straddle & (p[..., None, 0] < x_cross)
        return (np.sum(crossings, axis=-1) % 2) == 1

    def contains(self, points) -> np.ndarray:
        """True where a point lies in the interior (deeper than the contact tolerance)."""
        if not self.is_convex:
            return self.signed_distance(points) < -CONTACT_TOL_M
        p = as_pairs(points, "points")
        normal, offset = self.halfplanes
        flat = p.reshape(-1, 2)
        depth = np.min(offset[:, None] - normal @ flat.T, axis=0)  # = -signed_distance inside
        return (depth > CONTACT_TOL_M).reshape(p.shape[:-1])

    @property
    def bbox(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` [m]."""
        a = self.array
        return float(a[:, 0].min()), float(a[:, 0].max()), float(a[:, 1].min()), float(a[:, 1].max())


@dataclasses.dataclass(frozen=True)
class Rectangle:
    """A rectangle with centre ``center`` [m], ``size = (width, height)`` [m]
    and a counter-clockwise rotation ``rotation_deg`` [deg] about its centre.
    """

    center: tuple[float, float]
    size: tuple[float, float]
    rotation_deg: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _finite_pair(self.center, "center"))
        size = _finite_pair(self.size, "size")
        if not (size[0] > 0 and size[1] > 0):
            raise ValueError(f"size must be two positive numbers, got {self.size!r}")
        object.__setattr__(self, "size", size)
        rot = float(self.rotation_deg)
        if not math.isfinite(rot):
            raise ValueError(f"rotation_deg must be finite, got {self.rotation_deg!r}")
        object.__setattr__(self, "rotation_deg", rot)

    @functools.cached_property
    def polygon(self) -> Polygon:
        """The rectangle's four corners as a counter-clockwise :class:`Polygon`."""
        w, h = self.size
        corners = np.array([[-w, -h], [w, -h], [w, h], [-w, h]]) / 2.0
        # Exact for multiples of 90 degrees, so the paper's squares have exact corners.
        rot = np.array(self.axes).T  # columns: the two axes
        return Polygon(tuple(map(tuple, corners @ rot.T + np.asarray(self.center))))

    @functools.cached_property
    def axes(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Unit vectors along the rectangle's width and height (exact at multiples of 90 degrees)."""
        th = math.radians(self.rotation_deg)
        c, s = (round(math.cos(th)), round(math.sin(th))) if self.rotation_deg % 90 == 0 else (math.cos(th), math.sin(th))
        return (float(c), float(s)), (float(-s), float(c))

    def as_polygon(self) -> Polygon:
        """The corners as a :class:`Polygon` (same as :attr:`polygon`)."""
        return self.polygon

    def signed_distance(self, points) -> np.ndarray:
        """Distance [m] from the boundary, negative inside."""
        return self.polygon.signed_distance(points)

    def contains(self, points) -> np.ndarray:
        """True where a point lies in the interior (deeper than the contact tolerance)."""
        return self.polygon.contains(points)

    @property
    def bbox(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` [m]."""
        return self.polygon.bbox


Obstacle = Circle | Rectangle | Polygon


def _self_intersects(v: np.ndarray) -> bool:
    """Do two non-adjacent edges of the closed polyline ``v`` touch or cross?"""
    n = len(v)
    a, b = v, np.roll(v, -1, axis=0)

    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # adjacent edges share a vertex
            p1, p2, p3, p4 = a[i], b[i], a[j], b[j]
            d1, d2 = orient(p3, p4, p1), orient(p3, p4, p2)
            d3, d4 = orient(p1, p2, p3), orient(p1, p2, p4)
            if d1 * d2 < 0 and d3 * d4 < 0:
                return True
            for p, q, r, d in ((p3, p4, p1, d1), (p3, p4, p2, d2), (p1, p2, p3, d3), (p1, p2, p4, d4)):
                if d == 0 and min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1]):
                    return True
    # Adjacent edges folding back onto each other (a spike of zero width).
    for i in range(n):
        p, q, r = a[i - 1], a[i], b[i]
        if orient(p, q, r) == 0 and np.dot(q - p, r - q) < 0:
            return True
    return False
