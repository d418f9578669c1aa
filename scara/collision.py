"""Exact, vectorised collision tests of straight segments (PRM edges).

The PRM's local planner (pseudo-code line 12, ``Delta(q, q')``) must decide
whether the straight edge between two free points stays free. Here that is
decided in closed form, for many edges at once, against every obstacle type
and against the arm's reach:

* circle: the distance from the centre to the segment (closest point by
  projection) must not be less than the radius;
* convex polygon (every rectangle): Liang-Barsky clipping of the segment
  against the polygon's half-planes;
* any simple polygon: the segment is split wherever it meets the boundary
  (and where it passes closest to each vertex); each piece is then wholly in
  or wholly out, decided by its midpoint;
* reach: the hand must stay in the annulus ``r_min <= |p - base| <= r_max``.
  The outer disc is convex, so an edge stays inside it if both ends do; the
  inner disc is a circular obstacle, which a straight edge can cross even when
  both ends lie outside it.

As in :mod:`scara.obstacles`, obstacles are open sets: a segment may touch a
boundary (a tangent, a corner, an edge) and collides only if it enters deeper
than :data:`~scara.obstacles.CONTACT_TOL_M`.

Segments are given by their end points ``a`` and ``b``, arrays of shape
(N, 2) in metres; every function returns a boolean array of shape (N,).
"""

from __future__ import annotations

import numpy as np

from .arm import REACH_TOL_M, Arm
from .obstacles import CONTACT_TOL_M, Circle, Obstacle, Polygon


def segments_hit_circle(a: np.ndarray, b: np.ndarray, center, radius: float, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters the open disc deeper than ``tol``."""
    c = np.asarray(center, dtype=float)
    d = b - a
    ac = c - a
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(dd > 0, np.einsum("ij,ij->i", ac, d) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[:, None] * d
    dist = np.hypot(closest[:, 0] - c[0], closest[:, 1] - c[1])
    return dist < radius - tol


def segments_hit_convex_polygon(a: np.ndarray, b: np.ndarray, polygon, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters a convex polygon deeper than ``tol``.

    ``polygon`` is a :class:`~scara.obstacles.Polygon` or its vertices (V, 2).

    Liang-Barsky: the points deeper than ``tol`` are ``n_i . p < c_i - tol``
    for every edge ``i`` with outward unit normal ``n_i``
    (:attr:`Polygon.halfplanes`); along ``p(t) = a + t (b - a)`` each
    half-plane bounds ``t`` from one side, and the segment hits iff the
    interval left of ``[0, 1]`` is not empty.
    """
    if not isinstance(polygon, Polygon):
        polygon = Polygon(tuple(map(tuple, np.asarray(polygon, dtype=float))))
    normal, offset = polygon.halfplanes
    offset = offset - tol
    d = b - a
    num = offset[None, :] - a @ normal.T  # (N, V): > 0 means a is deeper than tol w.r.t. edge i
    den = d @ normal.T  # (N, V)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = num / den
    lower = np.max(np.where(den < 0, ratio, -np.inf), axis=1, initial=0.0)
    upper = np.min(np.where(den > 0, ratio, np.inf), axis=1, initial=1.0)
    parallel_outside = np.any((den == 0) & (num <= 0), axis=1)
    return (lower < upper) & ~parallel_outside


def segments_hit_polygon(a: np.ndarray, b: np.ndarray, polygon: Polygon, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters a simple polygon (convex or not) deeper than ``tol``.

    The segment is cut at every parameter where it meets an edge (crossing,
    touching or overlapping) and where it passes closest to a vertex. Between
    two cuts it does not cross the boundary, so it is wholly inside or wholly
    outside; the midpoint of each piece decides, by the polygon's signed
    distance.
    """
    v = polygon.array
    w = np.roll(v, -1, axis=0)
    e = w - v  # (E, 2)
    d = b - a  # (N, 2)
    n = len(a)
    cuts = [np.zeros((n, 1)), np.ones((n, 1))]

    # Proper and touching intersections with each edge: a + t d = v + u e.
    ca = v[None, :, :] - a[:, None, :]  # (N, E, 2)
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]  # cross(d, e)
    cross_ca_e = ca[..., 0] * e[None, :, 1] - ca[..., 1] * e[None, :, 0]
    cross_ca_d = ca[..., 0] * d[:, None, 1] - ca[..., 1] * d[:, None, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross_ca_e / denom
        u = cross_ca_d / denom
    slack = 1e-9
    ok = (denom != 0) & (u >= -slack) & (u <= 1 + slack) & (t >= 0) & (t <= 1)
    cuts.append(np.where(ok, t, 0.0))

    # Projections of every vertex onto the segment: covers collinear overlaps
    # (their ends are vertices) and pieces that pass close to a vertex.
    dd = np.einsum("ij,ij->i", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(dd[:, None] > 0, np.einsum("nej,nj->ne", ca, d) / dd[:, None], 0.0)
    cuts.append(np.clip(tv, 0.0, 1.0))

    ts = np.sort(np.concatenate(cuts, axis=1), axis=1)  # (N, K)
    mid = 0.5 * (ts[:, 1:] + ts[:, :-1])  # (N, K - 1)
    pts = a[:, None, :] + mid[..., None] * d[:, None, :]
    return np.any(polygon.signed_distance(pts) < -tol, axis=1)


def segments_hit_obstacle(a: np.ndarray, b: np.ndarray, obstacle: Obstacle, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """Dispatch on the obstacle type; see the functions above."""
    if isinstance(obstacle, Circle):
        return segments_hit_circle(a, b, obstacle.center, obstacle.radius, tol)
    poly = obstacle.as_polygon()
    if poly.is_convex:
        return segments_hit_convex_polygon(a, b, poly, tol)
    return segments_hit_polygon(a, b, poly, tol)


def segments_in_reach(a: np.ndarray, b: np.ndarray, arm: Arm) -> np.ndarray:
    """True where the whole segment stays in the arm's reachable annulus."""
    base = np.asarray(arm.base_xy_m)
    r_max = arm.r_max_m + REACH_TOL_M
    ends_in = (np.hypot(*(a - base).T) <= r_max) & (np.hypot(*(b - base).T) <= r_max)
    return ends_in & ~segments_hit_circle(a, b, base, arm.r_min_m, tol=REACH_TOL_M)


def segments_free(a, b, obstacles, arm: Arm | None = None, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters no obstacle and, if ``arm`` is given, stays in reach.

    ``a`` and ``b`` have shape (N, 2) or (2,) [m]. This is the exact local
    planner of the PRM and of the shortest-path reference.
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    if a.shape != b.shape or a.shape[-1] != 2 or a.ndim != 2:
        raise ValueError(f"a and b must both have shape (N, 2), got {a.shape} and {b.shape}")
    free = np.ones(len(a), dtype=bool) if arm is None else segments_in_reach(a, b, arm)
    for ob in obstacles:
        idx = np.flatnonzero(free)  # only test what is still free
        if idx.size == 0:
            break
        free[idx] = ~segments_hit_obstacle(a[idx], b[idx], ob, tol)
    return free
