"""The arm's links as segments or capsules: where they are, and how far they are from obstacles.

For the whole arm (not only the hand, as in the paper's point model), a
configuration ``q = (q1, q2)`` places two links in the map plane
(paper section 2, eqs. (1)-(2) read forward):

* link 1 from the base ``B`` to the elbow ``E = B + l1 (cos q1, sin q1)``;
* link 2 from the elbow to the hand ``H = E + l2 (cos(q1 + q2), sin(q1 + q2))``.

A link of radius ``rho`` is a capsule: the points within ``rho`` of its
segment (``rho = 0``: the segment itself). Everything here is closed form and
vectorised over many segments; nothing samples points along a link.

* :func:`segments_distance`: the distance [m] from each segment to an
  obstacle, 0 where they meet (the segment crosses the boundary or lies
  inside), which each obstacle kind computes in its own way
  (:meth:`~scara.geometry.obstacles.Obstacle.segments_distance`, with the
  closed forms of this module: :func:`segments_distance_circle`,
  :func:`segments_distance_rectangle`, :func:`segments_distance_convex_polygon`,
  :func:`segments_distance_polygon`).
* :func:`segments_clearance`: the least of these over every obstacle, and
  which obstacle it comes from. A capsule of radius ``rho`` is clear of the
  obstacles where the clearance exceeds ``rho``.
* :func:`capsules_blocker`: the exact validity test: does a capsule meet the
  *interior* of an obstacle (open sets, as in :mod:`scara.geometry.obstacles`:
  touching is free)? For ``rho = 0`` this is the exact segment test of
  :func:`scara.geometry.segments.segments_blocker`; for ``rho > 0`` a capsule
  meets the interior iff its segment comes nearer than ``rho``.

When ``q2 = +-pi`` link 2 folds back onto link 1 (the hand is then
``|l1 - l2|`` from the base). Nothing special happens here: both links are
segments as always, and the links are not tested against each other (a
SCARA's links move in stacked horizontal planes, so they cannot collide
with one another).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..model.arm import Arm
from .contact import CONTACT_TOL_M
from .projection import project_offset, project_onto_segment
from .segments import FREE, segments_blocker, segments_hit_convex_polygon, segments_hit_rectangle

if TYPE_CHECKING:
    from .obstacles import Obstacle, Polygon, Rectangle


def link_points(q, arm: Arm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Base, elbow and hand positions [m], each of shape ``q.shape`` (``(..., 2)``), for joint angles ``q`` [rad]."""
    q = np.asarray(q, dtype=float)
    q1, q12 = q[..., 0], q[..., 0] + q[..., 1]
    bx, by = arm.base_xy_m
    ex = bx + arm.l1_m * np.cos(q1)
    ey = by + arm.l1_m * np.sin(q1)
    elbow = np.stack([ex, ey], axis=-1)
    hand = np.stack([ex + arm.l2_m * np.cos(q12), ey + arm.l2_m * np.sin(q12)], axis=-1)
    base = np.broadcast_to(np.asarray(arm.base_xy_m, dtype=float), elbow.shape)
    return base, elbow, hand


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] from points ``p`` to segments ``ab``, all broadcasting, shape ``(..., 2)`` -> ``(...)``:
    the length of the offset from the nearest point (:func:`~scara.geometry.projection.project_onto_segment`)."""
    _, ox, oy = project_onto_segment(p, a, b)
    return np.hypot(ox, oy)


def segment_segment_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Distance [m] between segments ``a0 a1`` and ``b0 b1`` (broadcasting), 0 where they cross.

    Two segments that do not cross are nearest at an end of one of them, so
    the distance is the least of the four end-to-segment distances; they
    cross properly iff each one's ends lie strictly on both sides of the
    other's line (a touching end gives distance 0 through the end distances).
    """

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])

    d = np.minimum(np.minimum(point_segment_distance(a0, b0, b1), point_segment_distance(a1, b0, b1)),
                   np.minimum(point_segment_distance(b0, a0, a1), point_segment_distance(b1, a0, a1)))
    cross = (orient(a0, a1, b0) * orient(a0, a1, b1) < 0) & (orient(b0, b1, a0) * orient(b0, b1, a1) < 0)
    return np.where(cross, 0.0, d)


def segments_distance(a: np.ndarray, b: np.ndarray, obstacle: Obstacle) -> np.ndarray:
    """Distance [m] from each segment ``a[i] b[i]`` ((N, 2) each) to the closed obstacle; 0 where they meet:
    the obstacle's own (:meth:`~scara.geometry.obstacles.Obstacle.segments_distance`)."""
    return obstacle.segments_distance(a, b)


def segments_distance_circle(a: np.ndarray, b: np.ndarray, center, radius: float) -> np.ndarray:
    """:func:`segments_distance` to the closed disc ``center``, ``radius`` [m]: the centre's distance to the
    segment less the radius, 0 where the segment meets the disc."""
    c = np.asarray(center, dtype=float)
    return np.maximum(point_segment_distance(c, a, b) - radius, 0.0)


def segments_distance_rectangle(a: np.ndarray, b: np.ndarray, rect: Rectangle) -> np.ndarray:
    """:func:`segments_distance` to a (rotated) rectangle, in the rectangle's own frame (the box ``|x| <= w/2,
    |y| <= h/2``).

    0 if the segment enters the box (:func:`~scara.geometry.segments.segments_hit_rectangle`); else the least of
    the ends' distances to the box and the corners' distances to the segment (two disjoint convex sets are
    nearest at a vertex of one of them, and a segment's vertices are its ends). The corners are projected one at
    a time on coordinate arrays (:func:`~scara.geometry.projection.project_offset`), which spares the stacked
    copies.
    """
    (ux, uy), (vx, vy) = rect.axes
    cx, cy = rect.center
    hw, hh = rect.size[0] / 2.0, rect.size[1] / 2.0
    rax, ray = a[:, 0] - cx, a[:, 1] - cy
    rbx, rby = b[:, 0] - cx, b[:, 1] - cy
    ax, ay = rax * ux + ray * uy, rax * vx + ray * vy
    bx, by = rbx * ux + rby * uy, rbx * vx + rby * vy

    def to_box(x, y):
        return np.hypot(np.maximum(np.abs(x) - hw, 0.0), np.maximum(np.abs(y) - hh, 0.0))

    d = np.minimum(to_box(ax, ay), to_box(bx, by))
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    for sx, sy in ((-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)):
        _, ox, oy = project_offset(sx - ax, sy - ay, dx, dy, dd)
        d = np.minimum(d, np.hypot(ox, oy))
    return np.where(segments_hit_rectangle(a, b, rect, 0.0), 0.0, d)


def segments_distance_convex_polygon(a: np.ndarray, b: np.ndarray, polygon: Polygon) -> np.ndarray:
    """:func:`segments_distance` to a convex polygon: 0 if the segment enters it (Liang-Barsky,
    :func:`~scara.geometry.segments.segments_hit_convex_polygon`), else the least of the ends' distances to its
    edges and its corners' distances to the segment (two disjoint convex sets are nearest at a vertex of one of
    them)."""
    v = polygon.array
    w = np.roll(v, -1, axis=0)
    # (V, N): the polygon's vertices and edges along axis 0 (short), the segments along axis 1.
    d = np.minimum(np.min(point_segment_distance(a[None], v[:, None], w[:, None]), axis=0),
                   np.min(point_segment_distance(b[None], v[:, None], w[:, None]), axis=0))
    d = np.minimum(d, np.min(point_segment_distance(v[:, None], a[None], b[None]), axis=0))
    return np.where(segments_hit_convex_polygon(a, b, polygon, 0.0), 0.0, d)


def segments_distance_polygon(a: np.ndarray, b: np.ndarray, polygon: Polygon) -> np.ndarray:
    """:func:`segments_distance` to any simple polygon: the least distance to its edges
    (:func:`segment_segment_distance`), or 0 if the segment lies inside (a segment that crosses no edge is
    wholly inside or wholly outside, and one end decides, by the even-odd rule)."""
    v = polygon.array
    w = np.roll(v, -1, axis=0)
    d = np.min(segment_segment_distance(a[None], b[None], v[:, None], w[:, None]), axis=0)
    inside = polygon.crossing_parity(a)
    return np.where(inside, 0.0, d)


def segments_clearance(a: np.ndarray, b: np.ndarray, obstacles) -> tuple[np.ndarray, np.ndarray]:
    """The least distance [m] from each segment to any obstacle (``inf`` with none), and the obstacle's index (-1 with none)."""
    a = np.asarray(a, dtype=float)
    best = np.full(a.shape[:-1], np.inf)
    which = np.full(a.shape[:-1], FREE, dtype=np.int16)
    for i, ob in enumerate(obstacles):
        d = segments_distance(a, b, ob)
        nearer = d < best
        best = np.where(nearer, d, best)
        which[nearer] = i
    return best, which


def capsules_blocker(a: np.ndarray, b: np.ndarray, obstacles, radius_m: float = 0.0,
                     tol: float = CONTACT_TOL_M) -> np.ndarray:
    """(N,) int16: :data:`FREE`, or the lowest index of an obstacle whose interior the capsule ``a b`` of ``radius_m`` meets.

    ``radius_m = 0``: the exact segment test
    (:func:`~scara.geometry.segments.segments_blocker`, entering deeper than
    ``tol``). ``radius_m > 0``: the segment comes nearer than ``radius_m - tol``
    to the obstacle (each obstacle's
    :meth:`~scara.geometry.obstacles.Obstacle.capsules_hit`).
    """
    a, b = np.atleast_2d(np.asarray(a, dtype=float)), np.atleast_2d(np.asarray(b, dtype=float))
    if radius_m == 0:
        return segments_blocker(a, b, obstacles, None, tol)
    blocked = np.full(len(a), FREE, dtype=np.int16)
    for i in range(len(obstacles) - 1, -1, -1):  # the lowest index written last
        blocked[obstacles[i].capsules_hit(a, b, radius_m, tol)] = i
    return blocked
