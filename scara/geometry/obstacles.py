"""Static obstacles in the map plane: circles, rotated rectangles, polygons, each answering for itself.

Paper section 3.2 uses circles (radius 0.2 m) and squares (side 0.3 m); the
squares are :class:`Rectangle` obstacles here, and any simple polygon,
convex or not, is supported so that other maps fit.

Obstacles are *open* sets: the hand may touch a boundary but not enter the
interior. Without this, the shortest collision-free path (which runs along
boundaries and through corners) would not exist. A point counts as inside
only if it lies deeper than :data:`CONTACT_TOL_M` inside, so rounding on a
boundary is not a collision.

Every kind answers the same questions (:class:`Obstacle`), each with its own
closed form: points inside, distances and exact tests of segments, capsules
and arcs, the parameter intervals of a segment inside it, its bounding box,
what a shortest path can bend around (discs and corners), how it moves, and
its picture (matplotlib) and its shapely shape (for tests). Code outside
:mod:`scara.geometry` asks the obstacle; it never tests the kind.

All lengths in metres, map frame; point arrays have shape (..., 2).
"""

from __future__ import annotations

import abc
import dataclasses
import functools
import math
from typing import ClassVar

import numpy as np

from .._arrays import as_pairs, as_point, positive_number
from .arcs import ArcBatch, arcs_enter_polygon, arcs_min_distance
from .contact import CONTACT_TOL_M
from .intervals import convex_depth, disc_interval, polygon_intervals
from .links import (point_segment_distance, segments_distance_circle, segments_distance_convex_polygon,
                    segments_distance_polygon, segments_distance_rectangle)
from .projection import project_onto_segment
from .segments import segments_hit_circle, segments_hit_convex_polygon, segments_hit_polygon, segments_hit_rectangle

__all__ = ["CONTACT_TOL_M", "SHAPELY_QUAD_SEGS", "ConvexParts", "Obstacle", "Circle", "Rectangle", "Polygon"]

#: Segments per quarter circle when a circle or a round corner becomes a polygon (:meth:`Obstacle.to_shapely`).
SHAPELY_QUAD_SEGS = 256


class Obstacle(abc.ABC):
    """What every obstacle kind answers for itself; :class:`Circle`, :class:`Rectangle` and :class:`Polygon` do.

    Segments are given by their ends ``a`` and ``b``, arrays (N, 2) [m];
    answers about them are arrays (N,). "Meets" and "enters" are about the
    open interior: touching is free, and an exact test counts a segment as
    entering only deeper than ``tol`` (:data:`CONTACT_TOL_M`).
    """

    __slots__ = ()

    # ---- points and extent

    @abc.abstractmethod
    def signed_distance(self, points) -> np.ndarray:
        """Distance [m] of each point from the boundary, negative inside."""

    @abc.abstractmethod
    def contains(self, points) -> np.ndarray:
        """True where a point lies in the interior (deeper than the contact tolerance)."""

    @property
    @abc.abstractmethod
    def bbox(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` [m]."""

    # ---- segments, capsules, arcs

    @abc.abstractmethod
    def segments_hit(self, a: np.ndarray, b: np.ndarray, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """True where segment ``ab`` enters the interior deeper than ``tol`` (exact, closed form)."""

    @abc.abstractmethod
    def segments_distance(self, a, b) -> np.ndarray:
        """Distance [m] from each segment to the closed obstacle; 0 where they meet."""

    def capsules_hit(self, a, b, radius_m: float = 0.0, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """True where the capsule of radius ``radius_m`` [m] about segment ``ab`` meets the interior.

        ``radius_m = 0``: the exact segment test (:meth:`segments_hit`, entering
        deeper than ``tol``); ``radius_m > 0``: the segment comes nearer than
        ``radius_m - tol`` (:meth:`segments_distance`).
        """
        if radius_m == 0:
            return self.segments_hit(np.asarray(a, dtype=float), np.asarray(b, dtype=float), tol)
        return self.segments_distance(a, b) < radius_m - tol

    @abc.abstractmethod
    def inside_intervals(self, a, b, radius_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """``(lo, hi)`` (N, J): intervals of ``u`` along ``a + u (b - a)`` inside the interior or, for
        ``radius_m > 0``, nearer than ``radius_m`` to it (:mod:`scara.geometry.intervals`); not clipped to
        ``[0, 1]``, empty where ``hi <= lo``, possibly overlapping."""

    @abc.abstractmethod
    def penetration(self, a, b, radius_m: float = 0.0) -> np.ndarray:
        """(N,) the largest ``radius_m - d(p)`` over the points ``p`` of each segment, ``d`` the signed distance
        (:meth:`signed_distance`): > 0 iff the capsule meets the interior; NaN where it is not computed."""

    @abc.abstractmethod
    def arcs_enter(self, arcs: ArcBatch, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """(N,) True where the arc enters the interior deeper than ``tol`` (:mod:`scara.geometry.arcs`)."""

    @abc.abstractmethod
    def circles_may_enter(self, centers_m: np.ndarray, radii_m: np.ndarray) -> np.ndarray:
        """(D,) False where the circle of centre ``centers_m[k]`` (D, 2) and radius ``radii_m[k]`` [m] surely
        keeps out of the interior (a cheap, conservative screen before an exact arc test)."""

    # ---- what a shortest path bends around

    @property
    @abc.abstractmethod
    def discs(self) -> tuple[tuple[tuple[float, float], float], ...]:
        """``((center, radius), ...)`` [m]: the discs whose circles make up the boundary (a shortest path
        follows them along arcs)."""

    @property
    @abc.abstractmethod
    def corners(self) -> np.ndarray:
        """(V, 2) [m]: the points where the boundary bends (a shortest path turns there)."""

    # ---- solids

    @property
    @abc.abstractmethod
    def convex_parts(self) -> "ConvexParts":
        """The obstacle as an exact union of convex pieces, each of the simplest kind that is exact
        (:class:`ConvexParts`): what a solid modeller or a physics engine builds it from."""

    # ---- motion

    @property
    @abc.abstractmethod
    def anchor(self) -> np.ndarray:
        """(2,) [m]: the point a motion moves (:mod:`scara.world.moving`)."""

    @abc.abstractmethod
    def translated(self, offset_m) -> "Obstacle":
        """This obstacle moved by ``offset_m`` (dx, dy) [m]: same kind, shape and orientation."""

    # ---- pictures (matplotlib) and the tests' oracle (shapely), imported where used

    #: True if :meth:`update_patch` can draw the obstacle grown by ``grow_m > 0``.
    patch_can_grow: ClassVar[bool] = False

    @abc.abstractmethod
    def patch(self, **style):
        """A :class:`matplotlib.patches.Patch` of the obstacle, with the patch properties ``style``."""

    @abc.abstractmethod
    def update_patch(self, patch, grow_m: float = 0.0) -> None:
        """Move ``patch`` (from :meth:`patch` of an obstacle of this kind and shape) to this obstacle, grown by
        ``grow_m`` [m] (only where :attr:`patch_can_grow`)."""

    @abc.abstractmethod
    def to_shapely(self, grow_m: float = 0.0, *, quad_segs: int = SHAPELY_QUAD_SEGS, circumscribed: bool = False):
        """The points within ``grow_m`` [m] of the obstacle as a shapely polygon.

        Exact for polygons with ``grow_m = 0``; a circle or a round corner
        becomes a regular polygon with ``quad_segs`` edges per quarter turn,
        inscribed (vertices on the arc: inside the exact region) or, with
        ``circumscribed``, its radius scaled by ``1 / cos(pi / (4 quad_segs))``
        (edges outside the arc: the polygon holds the exact region).
        """


@dataclasses.dataclass(frozen=True)
class ConvexParts:
    """A plane shape as the union of convex pieces [m]: ``discs`` ``((center, radius), ...)``, ``boxes``
    ``((center, (half_width, half_height), rotation_rad), ...)`` (counter-clockwise rotation of the width's axis from
    ``+x``) and ``polygons`` (each a (V, 2) array of a convex polygon's vertices, counter-clockwise)."""

    discs: tuple = ()
    boxes: tuple = ()
    polygons: tuple = ()


def _ear_triangles(v: np.ndarray) -> list[tuple[int, int, int]]:
    """The triangles (vertex indices) of a simple counter-clockwise polygon ``v`` (V, 2) by ear clipping (Meisters,
    "Polygons have ears", Amer. Math. Monthly 82, 1975): repeatedly cut off a convex vertex whose triangle holds no
    other vertex (or on its edges). Their union is the polygon exactly; at most V - 2 triangles, none flat."""
    idx = list(range(len(v)))
    span = np.ptp(v, axis=0)
    eps = 1e-12 * float(span[0] * span[1])  # a cross product this small is rounding: the point is on the line

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    out = []
    while len(idx) > 3:
        n = len(idx)
        for k in range(n):
            i, j, m = idx[k - 1], idx[k], idx[(k + 1) % n]
            p, q, r = v[i], v[j], v[m]
            if cross(p, q, r) <= eps:
                continue  # reflex or straight: not an ear
            if any(cross(p, q, v[o]) >= -eps and cross(q, r, v[o]) >= -eps and cross(r, p, v[o]) >= -eps
                   for o in idx if o not in (i, j, m)):
                continue  # another vertex lies in the triangle
            out.append((i, j, m))
            del idx[k]
            break
        else:  # rounding left no ear (nearly straight vertices): drop the flattest vertex
            k = min(range(n), key=lambda k: abs(cross(v[idx[k - 1]], v[idx[k]], v[idx[(k + 1) % n]])))
            del idx[k]
    out.append(tuple(idx))
    return [t for t in out if cross(v[t[0]], v[t[1]], v[t[2]]) > eps]  # a flat triangle covers nothing


def _finite_pair(value, what: str) -> tuple[float, float]:
    return as_point(value, what)


@dataclasses.dataclass(frozen=True)
class Circle(Obstacle):
    """A disc with centre ``center`` [m] and radius ``radius`` [m]."""

    center: tuple[float, float]
    radius: float

    patch_can_grow: ClassVar[bool] = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _finite_pair(self.center, "center"))
        object.__setattr__(self, "radius", positive_number("radius", self.radius, "a positive finite number"))

    def signed_distance(self, points) -> np.ndarray:
        """Distance [m] from the boundary, negative inside: the distance from the centre less the radius."""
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

    def segments_hit(self, a, b, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """The segment's point nearest the centre is nearer than ``radius - tol``
        (:func:`~scara.geometry.segments.segments_hit_circle`)."""
        return segments_hit_circle(a, b, self.center, self.radius, tol)

    def segments_distance(self, a, b) -> np.ndarray:
        """The centre's distance to the segment less the radius, at least 0
        (:func:`~scara.geometry.links.segments_distance_circle`)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return segments_distance_circle(a, b, self.center, self.radius)

    def inside_intervals(self, a, b, radius_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """One interval: the open disc of radius ``radius + radius_m`` (:func:`~scara.geometry.intervals.disc_interval`)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        lo, hi = disc_interval(a, b, np.asarray(self.center, dtype=float), self.radius + radius_m)
        return lo[:, None], hi[:, None]

    def penetration(self, a, b, radius_m: float = 0.0) -> np.ndarray:
        """``radius_m + radius - dist(centre, segment)``."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return radius_m + self.radius - point_segment_distance(np.asarray(self.center, dtype=float), a, b)

    def arcs_enter(self, arcs: ArcBatch, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """The arc's point nearest the centre is nearer than ``radius - tol``
        (:func:`~scara.geometry.arcs.arcs_min_distance`)."""
        return arcs_min_distance(arcs, self.center) < self.radius - tol

    def circles_may_enter(self, centers_m, radii_m) -> np.ndarray:
        """A circle stays at least ``|c - c'| - r`` from this centre ``c'``, so it keeps out if
        ``|c - c'| >= r + radius``."""
        return np.hypot(*(centers_m - self.center).T) < radii_m + self.radius

    @property
    def discs(self) -> tuple[tuple[tuple[float, float], float], ...]:
        """Its own disc."""
        return ((self.center, self.radius),)

    @property
    def corners(self) -> np.ndarray:
        """None: a circle's boundary never bends."""
        return np.empty((0, 2))

    @property
    def convex_parts(self) -> "ConvexParts":
        """Its own disc."""
        return ConvexParts(discs=self.discs)

    @property
    def anchor(self) -> np.ndarray:
        """The centre [m]."""
        return np.asarray(self.center, dtype=float)

    def translated(self, offset_m) -> "Circle":
        dx, dy = (float(v) for v in offset_m)
        return Circle((self.center[0] + dx, self.center[1] + dy), self.radius)

    def patch(self, **style):
        import matplotlib.patches as mpatches

        return mpatches.Circle(self.center, self.radius, **style)

    def update_patch(self, patch, grow_m: float = 0.0) -> None:
        """Centre and radius, the radius grown by ``grow_m`` [m]."""
        patch.set_center(self.center)
        patch.set_radius(self.radius + grow_m)

    def to_shapely(self, grow_m: float = 0.0, *, quad_segs: int = SHAPELY_QUAD_SEGS, circumscribed: bool = False):
        import shapely

        return shapely.Point(self.center).buffer((self.radius + grow_m) * _shapely_scale(quad_segs, circumscribed),
                                                 quad_segs=quad_segs)


class _Polygonal(Obstacle):
    """The answers that rectangles and polygons share, through :meth:`as_polygon`."""

    __slots__ = ()

    @abc.abstractmethod
    def as_polygon(self) -> "Polygon":
        """The obstacle as a counter-clockwise :class:`Polygon`."""

    def inside_intervals(self, a, b, radius_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """The polygon's intervals and, grown, those of its edges' rectangles and its vertices' discs
        (:func:`~scara.geometry.intervals.polygon_intervals`)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return polygon_intervals(a, b, self.as_polygon(), radius_m)

    def penetration(self, a, b, radius_m: float = 0.0) -> np.ndarray:
        """Convex: ``radius_m + depth`` if the segment enters (:func:`~scara.geometry.intervals.convex_depth`),
        else ``radius_m - distance``; NaN for a non-convex polygon."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        poly = self.as_polygon()
        if not poly.is_convex:
            return np.full(len(a), np.nan)
        depth = convex_depth(a, b, *poly.halfplanes)
        return np.where(depth > 0, radius_m + depth, radius_m - self.segments_distance(a, b))

    def arcs_enter(self, arcs: ArcBatch, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """Cut at the edges, each piece decided by its midpoint (:func:`~scara.geometry.arcs.arcs_enter_polygon`)."""
        return arcs_enter_polygon(arcs, self.as_polygon(), tol)

    def circles_may_enter(self, centers_m, radii_m) -> np.ndarray:
        """A circle keeps out of a polygon whose bounding box misses its own."""
        xmin, xmax, ymin, ymax = self.bbox
        cx, cy = centers_m.T
        return (cx + radii_m >= xmin) & (cx - radii_m <= xmax) & (cy + radii_m >= ymin) & (cy - radii_m <= ymax)

    @property
    def discs(self) -> tuple[tuple[tuple[float, float], float], ...]:
        """None: the boundary is straight edges."""
        return ()

    @property
    def corners(self) -> np.ndarray:
        """The vertices, counter-clockwise."""
        return self.as_polygon().array

    def patch(self, **style):
        import matplotlib.patches as mpatches

        return mpatches.Polygon(self.as_polygon().array, closed=True, **style)

    def update_patch(self, patch, grow_m: float = 0.0) -> None:
        """The vertices; a polygon is drawn as it is (``grow_m`` must be 0)."""
        if grow_m != 0:
            raise ValueError(f"a {type(self).__name__.lower()} is drawn as it is, not grown: grow_m must be 0, "
                             f"got {grow_m!r}")
        patch.set_xy(self.as_polygon().array)

    def to_shapely(self, grow_m: float = 0.0, *, quad_segs: int = SHAPELY_QUAD_SEGS, circumscribed: bool = False):
        import shapely

        poly = shapely.Polygon(self.as_polygon().array)
        if not grow_m:
            return poly
        return poly.buffer(grow_m * _shapely_scale(quad_segs, circumscribed), quad_segs=quad_segs)


@dataclasses.dataclass(frozen=True)
class Polygon(_Polygonal):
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

    @property
    def convex_parts(self) -> "ConvexParts":
        """Convex: itself; else the triangles of an ear-clipping triangulation (:func:`_ear_triangles`)."""
        if self.is_convex:
            return ConvexParts(polygons=(self.array,))
        return ConvexParts(polygons=tuple(self.array[list(t)] for t in _ear_triangles(self.array)))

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
        """Distance [m] from the boundary, negative inside: the least distance to the edges
        (:func:`~scara.geometry.projection.project_onto_segment`), its sign by the even-odd rule."""
        p = as_pairs(points, "points")
        a = self.array
        b = np.roll(a, -1, axis=0)
        _, ox, oy = project_onto_segment(p[..., None, :], a, b)  # (..., V)
        d = np.min(np.sqrt(ox * ox + oy * oy), axis=-1)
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

    def segments_hit(self, a, b, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """Convex: Liang-Barsky (:func:`~scara.geometry.segments.segments_hit_convex_polygon`); else the gaps
        between the edges' capsules, each decided by the even-odd rule
        (:func:`~scara.geometry.segments.segments_hit_polygon`)."""
        if self.is_convex:
            return segments_hit_convex_polygon(a, b, self, tol)
        return segments_hit_polygon(a, b, self, tol)

    def segments_distance(self, a, b) -> np.ndarray:
        """Convex: :func:`~scara.geometry.links.segments_distance_convex_polygon`; else
        :func:`~scara.geometry.links.segments_distance_polygon`."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        if self.is_convex:
            return segments_distance_convex_polygon(a, b, self)
        return segments_distance_polygon(a, b, self)

    @property
    def anchor(self) -> np.ndarray:
        """The mean of the vertices [m]."""
        return np.mean(np.asarray(self.vertices, dtype=float), axis=0)

    def translated(self, offset_m) -> "Polygon":
        dx, dy = (float(v) for v in offset_m)
        return Polygon(tuple((x + dx, y + dy) for x, y in self.vertices))


@dataclasses.dataclass(frozen=True)
class Rectangle(_Polygonal):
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

    @property
    def convex_parts(self) -> "ConvexParts":
        """One box: its centre, half sizes and rotation."""
        half = (0.5 * self.size[0], 0.5 * self.size[1])
        return ConvexParts(boxes=((self.center, half, math.radians(self.rotation_deg)),))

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

    def segments_hit(self, a, b, tol: float = CONTACT_TOL_M) -> np.ndarray:
        """The slab method in the rectangle's own axes (:func:`~scara.geometry.segments.segments_hit_rectangle`)."""
        return segments_hit_rectangle(a, b, self, tol)

    def segments_distance(self, a, b) -> np.ndarray:
        """In the rectangle's own frame (:func:`~scara.geometry.links.segments_distance_rectangle`)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return segments_distance_rectangle(a, b, self)

    @property
    def anchor(self) -> np.ndarray:
        """The centre [m]."""
        return np.asarray(self.center, dtype=float)

    def translated(self, offset_m) -> "Rectangle":
        dx, dy = (float(v) for v in offset_m)
        return Rectangle((self.center[0] + dx, self.center[1] + dy), self.size, self.rotation_deg)


def _shapely_scale(quad_segs: int, circumscribed: bool) -> float:
    """1, or for a circumscribed polygon ``1 / cos(pi / (4 quad_segs))``: the radius at which a regular polygon
    of ``4 quad_segs`` edges has its edges tangent to the circle of radius 1."""
    return 1.0 / math.cos(math.pi / (4 * quad_segs)) if circumscribed else 1.0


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
