"""Circular arcs and straight segments as path pieces, and exact arc tests.

The exact shortest path of a point among discs and polygons
(:mod:`scara.planning.hand.reference`) is a chain of straight :class:`Segment`
pieces and circular :class:`Arc` pieces. This module holds the two piece
types and the closed-form tests that decide whether an arc stays clear of an
obstacle, inside a disc or inside a box.

Every test exists twice:

* vectorised over many arcs at once (``arcs_*``, on an :class:`ArcBatch`):
  the tangent graph of a map with a few hundred circles has 10^5 arcs, far
  too many for a Python loop;
* for one :class:`Arc` (``arc_*``), a thin wrapper around the vectorised
  version, so that both always give the same answer.

The geometry of an arc test rests on one fact: seen from a point ``q``, the
distance to the points of a circle grows monotonically with the angle
between their direction from the centre and the direction of ``q``. So on an
arc the nearest (farthest) point is the circle's nearest (farthest) point if
its direction lies on the arc, and otherwise one of the arc's two ends.

Obstacles are open sets (:data:`scara.geometry.contact.CONTACT_TOL_M`): an
arc may touch a boundary. Angles are in radians, counter-clockwise from the
+x axis; lengths in metres. Nothing here knows about scenarios, arms or
planners: boxes are anything with ``xmin``, ``xmax``, ``ymin``, ``ymax``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .contact import CONTACT_TOL_M

if TYPE_CHECKING:
    from .obstacles import Polygon

TWO_PI = 2.0 * math.pi

#: Slack [m] on the box when testing an arc's extent (absorbs rounding of
#: arcs that touch the box from inside).
BOUNDS_TOL_M = 1e-12

#: Working memory [bytes] that :func:`arcs_enter_polygon` aims to stay under
#: per block of arcs (the test points of one arc grow with the polygon's size).
_POLYGON_BLOCK_BYTES = 32 * 2**20


# ---- path pieces ----------------------------------------------------------------------


def _pair(value) -> tuple[float, float]:
    a = np.asarray(value, dtype=float)
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise ValueError(f"expected a point of two finite numbers, got {value!r}")
    return float(a[0]), float(a[1])


def _steps(length_m: float, step_m: float) -> int:
    """Number of sub-intervals so that none is longer than ``step_m``."""
    return max(1, math.ceil(length_m / step_m))


@dataclasses.dataclass(frozen=True)
class Segment:
    """The straight segment from ``p`` to ``q`` [m]."""

    p: tuple[float, float]
    q: tuple[float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "p", _pair(self.p))
        object.__setattr__(self, "q", _pair(self.q))

    @property
    def length_m(self) -> float:
        return math.hypot(self.q[0] - self.p[0], self.q[1] - self.p[1])

    @property
    def start(self) -> np.ndarray:
        return np.array(self.p)

    @property
    def end(self) -> np.ndarray:
        return np.array(self.q)

    def reversed(self) -> "Segment":
        return Segment(self.q, self.p)

    def sample(self, step_m: float) -> np.ndarray:
        """Points (K, 2) from ``p`` to ``q``, both included, at most ``step_m`` apart."""
        t = np.linspace(0.0, 1.0, _steps(self.length_m, step_m) + 1)[:, None]
        pts = self.start + t * (self.end - self.start)
        pts[0], pts[-1] = self.p, self.q
        return pts


@dataclasses.dataclass(frozen=True)
class Arc:
    """The arc of the circle ``center``, ``radius`` [m] from angle ``theta0_rad``
    through the signed angle ``sweep_rad`` [rad] (counter-clockwise positive)."""

    center: tuple[float, float]
    radius: float
    theta0_rad: float
    sweep_rad: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _pair(self.center))
        for name in ("radius", "theta0_rad", "sweep_rad"):
            object.__setattr__(self, name, float(getattr(self, name)))

    @property
    def length_m(self) -> float:
        return self.radius * abs(self.sweep_rad)

    @property
    def theta1_rad(self) -> float:
        """Angle [rad] of the arc's end."""
        return self.theta0_rad + self.sweep_rad

    @property
    def ccw_range(self) -> tuple[float, float]:
        """``(lo, span)`` [rad]: the arc is the angles ``lo + [0, span]``, whatever its direction."""
        lo = self.theta0_rad if self.sweep_rad >= 0 else self.theta1_rad
        return lo, abs(self.sweep_rad)

    def point_at(self, theta_rad) -> np.ndarray:
        """Points (..., 2) of the circle at angles ``theta_rad`` [rad]."""
        th = np.asarray(theta_rad, dtype=float)
        return np.stack([self.center[0] + self.radius * np.cos(th), self.center[1] + self.radius * np.sin(th)], axis=-1)

    @property
    def start(self) -> np.ndarray:
        return self.point_at(self.theta0_rad)

    @property
    def end(self) -> np.ndarray:
        return self.point_at(self.theta1_rad)

    def reversed(self) -> "Arc":
        return Arc(self.center, self.radius, self.theta1_rad, -self.sweep_rad)

    def contains_angle(self, theta_rad) -> np.ndarray:
        """True where the direction ``theta_rad`` [rad] (any multiple of 2 pi) lies on the arc."""
        lo, span = self.ccw_range
        return np.mod(np.asarray(theta_rad, dtype=float) - lo, TWO_PI) <= span

    def sample(self, step_m: float) -> np.ndarray:
        """Points (K, 2) from start to end, both included, at most ``step_m`` apart along the arc."""
        n = _steps(self.length_m, step_m)
        return self.point_at(self.theta0_rad + self.sweep_rad * np.linspace(0.0, 1.0, n + 1))


Piece = Segment | Arc


# ---- many arcs at once ----------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class ArcBatch:
    """N arcs as arrays, with the fields of :class:`Arc`: centres (N, 2) [m],
    radii (N,) [m], start angles ``theta0_rad`` (N,) and signed sweeps
    ``sweep_rad`` (N,) [rad]."""

    center: np.ndarray
    radius: np.ndarray
    theta0_rad: np.ndarray
    sweep_rad: np.ndarray

    def __post_init__(self) -> None:
        center = np.asarray(self.center, dtype=float).reshape(-1, 2)
        object.__setattr__(self, "center", center)
        for name in ("radius", "theta0_rad", "sweep_rad"):
            value = np.broadcast_to(np.asarray(getattr(self, name), dtype=float), (len(center),))
            object.__setattr__(self, name, value)

    @classmethod
    def of(cls, arcs: Sequence[Arc]) -> "ArcBatch":
        """The batch of the given :class:`Arc` objects, in order."""
        return cls(
            np.array([a.center for a in arcs], dtype=float).reshape(-1, 2),
            np.array([a.radius for a in arcs], dtype=float),
            np.array([a.theta0_rad for a in arcs], dtype=float),
            np.array([a.sweep_rad for a in arcs], dtype=float),
        )

    def __len__(self) -> int:
        return len(self.radius)

    def take(self, index) -> "ArcBatch":
        """The arcs at ``index`` (an index array or a boolean mask)."""
        return ArcBatch(self.center[index], self.radius[index], self.theta0_rad[index], self.sweep_rad[index])

    @property
    def lo_rad(self) -> np.ndarray:
        """(N,) [rad]: where each arc starts when walked counter-clockwise (see :attr:`Arc.ccw_range`)."""
        return np.where(self.sweep_rad >= 0, self.theta0_rad, self.theta0_rad + self.sweep_rad)

    @property
    def span_rad(self) -> np.ndarray:
        """(N,) [rad]: the angle each arc covers."""
        return np.abs(self.sweep_rad)

    def point_at(self, theta_rad) -> np.ndarray:
        """Points (N, ..., 2) of each arc's circle at angles ``theta_rad`` (N, ...) [rad]."""
        th = np.asarray(theta_rad, dtype=float)
        shape = (len(self),) + (1,) * (th.ndim - 1)
        cx, cy, r = (self.center[:, 0].reshape(shape), self.center[:, 1].reshape(shape), self.radius.reshape(shape))
        return np.stack([cx + r * np.cos(th), cy + r * np.sin(th)], axis=-1)

    @property
    def start(self) -> np.ndarray:
        return self.point_at(self.theta0_rad)

    @property
    def end(self) -> np.ndarray:
        return self.point_at(self.theta0_rad + self.sweep_rad)

    def contains_angle(self, theta_rad) -> np.ndarray:
        """True where the direction ``theta_rad`` (N, ...) [rad] lies on its arc."""
        th = np.asarray(theta_rad, dtype=float)
        shape = (len(self),) + (1,) * (th.ndim - 1)
        return np.mod(th - self.lo_rad.reshape(shape), TWO_PI) <= self.span_rad.reshape(shape)


def _directions(arcs: ArcBatch, point) -> tuple[np.ndarray, np.ndarray]:
    """Distance (N,) [m] of ``point`` ((2,) or (N, 2)) from each centre, and its direction (N,) [rad]."""
    rel = np.asarray(point, dtype=float) - arcs.center
    return np.hypot(rel[:, 0], rel[:, 1]), np.arctan2(rel[:, 1], rel[:, 0])


def _end_distances(arcs: ArcBatch, point) -> tuple[np.ndarray, np.ndarray]:
    """Distances (N,) [m] of ``point`` from each arc's start and end."""
    q = np.asarray(point, dtype=float)
    return np.linalg.norm(arcs.start - q, axis=-1), np.linalg.norm(arcs.end - q, axis=-1)


def arcs_min_distance(arcs: ArcBatch, point) -> np.ndarray:
    """Smallest distance (N,) [m] from ``point`` ((2,) or (N, 2)) to the points of each arc.

    On the full circle the nearest point lies in the direction of ``point``
    seen from the centre, at distance ``|d - r|``; on an arc it is that point
    if its direction is on the arc, else the nearer end. A point at the
    centre is ``r`` from every point of the circle.
    """
    d, phi = _directions(arcs, point)
    to_start, to_end = _end_distances(arcs, point)
    nearest = np.where(arcs.contains_angle(phi), np.abs(d - arcs.radius), np.minimum(to_start, to_end))
    return np.where(d == 0.0, arcs.radius, nearest)


def arcs_max_distance(arcs: ArcBatch, point) -> np.ndarray:
    """Largest distance (N,) [m] from ``point`` to the points of each arc: ``d + r``
    in the direction away from ``point`` if that is on the arc, else the farther end."""
    d, phi = _directions(arcs, point)
    to_start, to_end = _end_distances(arcs, point)
    farthest = np.where(arcs.contains_angle(phi + math.pi), d + arcs.radius, np.maximum(to_start, to_end))
    return np.where(d == 0.0, arcs.radius, farthest)


def arcs_extent(arcs: ArcBatch) -> np.ndarray:
    """``(xmin, xmax, ymin, ymax)`` (N, 4) [m] of each arc: each is reached at the
    circle's extreme point in that direction if it is on the arc, else at an end."""
    start, end = arcs.start, arcs.end
    (cx, cy), r = arcs.center.T, arcs.radius
    n = len(arcs)

    def at(theta_rad: float) -> np.ndarray:
        return arcs.contains_angle(np.full(n, theta_rad))

    xmax = np.where(at(0.0), cx + r, np.maximum(start[:, 0], end[:, 0]))
    ymax = np.where(at(0.5 * math.pi), cy + r, np.maximum(start[:, 1], end[:, 1]))
    xmin = np.where(at(math.pi), cx - r, np.minimum(start[:, 0], end[:, 0]))
    ymin = np.where(at(1.5 * math.pi), cy - r, np.minimum(start[:, 1], end[:, 1]))
    return np.stack([xmin, xmax, ymin, ymax], axis=1)


def arcs_in_bounds(arcs: ArcBatch, bounds, tol: float = BOUNDS_TOL_M) -> np.ndarray:
    """True (N,) where the whole arc lies in the closed box ``bounds``, up to ``tol`` [m]."""
    xmin, xmax, ymin, ymax = arcs_extent(arcs).T
    return (xmin >= bounds.xmin - tol) & (xmax <= bounds.xmax + tol) & (ymin >= bounds.ymin - tol) & (ymax <= bounds.ymax + tol)


def _circle_edge_angles(arcs: ArcBatch, polygon: Polygon) -> np.ndarray:
    """Angles (N, 2E) [rad] where each arc's full circle meets the polygon's E edges; NaN where it does not.

    Edge ``v + u e``, ``u in [0, 1]``, meets the circle where
    ``|e|^2 u^2 + 2 e.(v - c) u + |v - c|^2 - r^2 = 0``: two roots per edge.
    """
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    f = v[None, :, :] - arcs.center[:, None, :]  # (N, E, 2)
    a = np.einsum("ij,ij->i", e, e)
    b = 2.0 * np.einsum("nij,ij->ni", f, e)
    c = np.einsum("nij,nij->ni", f, f) - (arcs.radius**2)[:, None]
    disc = b * b - 4.0 * a * c
    real = disc >= 0
    root = np.sqrt(np.where(real, disc, 0.0))
    u = np.concatenate([(-b - root) / (2 * a), (-b + root) / (2 * a)], axis=1)  # (N, 2E)
    on_edge = np.concatenate([real, real], axis=1) & (u >= -1e-12) & (u <= 1 + 1e-12)
    pts = np.concatenate([v, v])[None] + u[..., None] * np.concatenate([e, e])[None]
    rel = pts - arcs.center[:, None, :]
    return np.where(on_edge, np.arctan2(rel[..., 1], rel[..., 0]), np.nan)


def _arcs_enter_polygon_block(arcs: ArcBatch, polygon: Polygon, tol: float) -> np.ndarray:
    lo, span = arcs.lo_rad[:, None], arcs.span_rad[:, None]
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    to_vertex = v[None, :, :] - arcs.center[:, None, :]
    inward = np.arctan2(e[:, 0], -e[:, 1])  # direction of the left normal (-e_y, e_x): inside for a CCW edge
    angles = np.concatenate(
        [
            _circle_edge_angles(arcs, polygon),
            np.arctan2(to_vertex[..., 1], to_vertex[..., 0]),
            np.broadcast_to(inward, (len(arcs), len(v))),
        ],
        axis=1,
    )
    offsets = np.mod(angles - lo, TWO_PI)
    offsets = np.where(offsets <= span, offsets, span)  # cuts beyond the arc (and NaN: no cut) fall on its end
    cuts = np.sort(np.concatenate([np.zeros_like(span), span, offsets], axis=1), axis=1)
    test = np.concatenate([cuts, 0.5 * (cuts[:, 1:] + cuts[:, :-1])], axis=1)
    return np.any(polygon.signed_distance(arcs.point_at(lo + test)) < -tol, axis=1)


def arcs_enter_polygon(arcs: ArcBatch, polygon: Polygon, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True (N,) where the arc enters the polygon (convex or not) deeper than ``tol`` [m].

    Each arc is cut at every angle where its circle meets an edge; between
    two cuts it does not cross the boundary, so each piece is wholly inside
    or wholly outside, and its midpoint decides. The cut points themselves,
    the arc's ends, and the arc's points nearest each vertex and deepest
    behind each edge are tested too (harmless extra points that make grazing
    contacts robust). Worked through in blocks of arcs, so that memory stays
    bounded whatever N.
    """
    n_edges = len(polygon.vertices)
    n_test = 2 * (4 * n_edges + 2)  # cuts and midpoints per arc
    block = max(1, _POLYGON_BLOCK_BYTES // (n_test * n_edges * 2 * 8 * 4))
    out = np.zeros(len(arcs), dtype=bool)
    for s in range(0, len(arcs), block):
        out[s : s + block] = _arcs_enter_polygon_block(arcs.take(slice(s, s + block)), polygon, tol)
    return out


# ---- one arc --------------------------------------------------------------------------


def arc_min_distance(arc: Arc, point) -> float:
    """Smallest distance [m] from ``point`` to the points of ``arc`` (see :func:`arcs_min_distance`)."""
    return float(arcs_min_distance(ArcBatch.of([arc]), point)[0])


def arc_max_distance(arc: Arc, point) -> float:
    """Largest distance [m] from ``point`` to the points of ``arc`` (see :func:`arcs_max_distance`)."""
    return float(arcs_max_distance(ArcBatch.of([arc]), point)[0])


def arc_extent(arc: Arc) -> tuple[float, float, float, float]:
    """``(xmin, xmax, ymin, ymax)`` [m] of the arc (see :func:`arcs_extent`)."""
    xmin, xmax, ymin, ymax = arcs_extent(ArcBatch.of([arc]))[0]
    return float(xmin), float(xmax), float(ymin), float(ymax)


def arc_enters_polygon(arc: Arc, polygon: Polygon, tol: float = CONTACT_TOL_M) -> bool:
    """True if the arc enters the polygon (convex or not) deeper than ``tol`` (see :func:`arcs_enter_polygon`)."""
    return bool(arcs_enter_polygon(ArcBatch.of([arc]), polygon, tol)[0])


def arc_in_bounds(arc: Arc, bounds, tol: float = BOUNDS_TOL_M) -> bool:
    """True if the whole arc lies in the (closed) box, up to ``tol`` [m]."""
    return bool(arcs_in_bounds(ArcBatch.of([arc]), bounds, tol)[0])
