"""Exact, vectorised collision tests of straight segments (PRM edges).

The PRM's local planner (pseudo-code line 12, ``Delta(q, q')``) must decide
whether the straight edge between two free points stays free. Here that is
decided in closed form, for many edges at once, against every obstacle type
and against the arm's reach:

* circle: the distance from the centre to the segment (closest point by
  projection) must not be less than the radius;
* rectangle (rotated or not): the slab method in the rectangle's own axes;
* convex polygon: Liang-Barsky clipping of the segment against the
  polygon's half-planes;
* any simple polygon: the parts of the segment farther than the tolerance
  from every edge are wholly in or wholly out, decided by the even-odd rule;
* reach: the hand must stay in the annulus ``r_min <= |p - base| <= r_max``.
  The outer disc is convex, so an edge stays inside it if both ends do; the
  inner disc is a circular obstacle, which a straight edge can cross even when
  both ends lie outside it.

As in :mod:`scara.geometry.obstacles`, obstacles are open sets: a segment may
touch a boundary (a tangent, a corner, an edge) and collides only if it enters
deeper than :data:`~scara.geometry.contact.CONTACT_TOL_M`. Each obstacle kind
chooses its test (:meth:`~scara.geometry.obstacles.Obstacle.segments_hit`).

Segments are given by their end points ``a`` and ``b``, arrays of shape
(N, 2) in metres; every function returns a boolean array of shape (N,).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..model.arm import REACH_TOL_M, Arm
from .contact import CONTACT_TOL_M
from .projection import project_onto_line, project_onto_segment

if TYPE_CHECKING:
    from .obstacles import Obstacle, Polygon, Rectangle


def segments_hit_circle(a: np.ndarray, b: np.ndarray, center, radius: float, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters the open disc deeper than ``tol``.

    The closest point of the segment to the centre is its projection, clamped
    to the segment (:func:`~scara.geometry.projection.project_onto_segment`);
    the segment hits iff that point is nearer than ``radius - tol`` (compared
    squared, to spare the square roots).
    """
    inner = radius - tol
    if inner <= 0:
        return np.zeros(len(a), dtype=bool)
    _, ex, ey = project_onto_segment(np.asarray(center, dtype=float), a, b)  # from the closest point to the centre
    return ex * ex + ey * ey < inner * inner


def segments_hit_rectangle(a: np.ndarray, b: np.ndarray, rect: Rectangle, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters a (rotated) rectangle deeper than ``tol``.

    Slab method in the rectangle's own axes: a point is deeper than ``tol``
    iff ``|x| < w/2 - tol`` and ``|y| < h/2 - tol``; along the segment each
    slab bounds ``t`` to an interval, and the segment hits iff the two
    intervals and ``[0, 1]`` overlap. Same predicate as
    :func:`segments_hit_convex_polygon`, with fewer operations.
    """
    hw, hh = rect.size[0] / 2.0 - tol, rect.size[1] / 2.0 - tol
    if hw <= 0 or hh <= 0:
        return np.zeros(len(a), dtype=bool)
    (ux, uy), (vx, vy) = rect.axes
    cx, cy = rect.center
    rx, ry = a[:, 0] - cx, a[:, 1] - cy
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    lower = np.zeros(len(a))
    upper = np.ones(len(a))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for (ex, ey), half in (((ux, uy), hw), ((vx, vy), hh)):
            x0 = rx * ex + ry * ey
            dxe = dx * ex + dy * ey
            t1 = (-half - x0) / dxe
            t2 = (half - x0) / dxe
            # fmin/fmax skip the NaN of 0/0 (a parallel segment on the slab's edge).
            np.fmax(lower, np.fmin(t1, t2), out=lower)
            np.fmin(upper, np.fmax(t1, t2), out=upper)
    return lower < upper


def segments_hit_convex_polygon(a: np.ndarray, b: np.ndarray, polygon, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters a convex polygon deeper than ``tol``.

    ``polygon`` is a convex :class:`~scara.geometry.obstacles.Polygon` (its half-planes are used).

    Liang-Barsky: the points deeper than ``tol`` are ``n_i . p < c_i - tol``
    for every edge ``i`` with outward unit normal ``n_i``
    (:attr:`Polygon.halfplanes`); along ``p(t) = a + t (b - a)`` each
    half-plane bounds ``t`` from one side, and the segment hits iff the
    interval left of ``[0, 1]`` is not empty.
    """
    normal, offset = polygon.halfplanes
    # Edges along axis 0: numpy reduces over a short leading axis much faster
    # than over a short trailing one.
    num = (offset - tol)[:, None] - normal @ a.T  # (V, N): > 0 where a is deeper than tol
    den = normal @ (b - a).T  # (V, N)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = num / den
    lower = np.max(np.where(den < 0, ratio, -np.inf), axis=0, initial=0.0)
    upper = np.min(np.where(den > 0, ratio, np.inf), axis=0, initial=1.0)
    parallel_outside = np.any((den == 0) & (num <= 0), axis=0)
    return (lower < upper) & ~parallel_outside


def segments_hit_polygon(a: np.ndarray, b: np.ndarray, polygon: Polygon, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters a simple polygon (convex or not) deeper than ``tol``.

    A point is deeper than ``tol`` iff it is inside and farther than ``tol``
    from every edge, i.e. outside every edge's capsule (the edge grown by
    ``tol``). A capsule is convex, so it meets the segment in one parameter
    interval (:func:`_capsule_intervals`). The gaps that these intervals leave
    in ``[0, 1]`` never touch the boundary, so each gap is wholly inside or
    wholly outside, and the even-odd rule at its midpoint decides. The segment
    hits iff some gap is inside: exact, with no sampling.
    """
    lo, hi = _capsule_intervals(a, b, polygon, tol)  # (N, E), empty where lo > hi
    empty = lo > hi
    lo = np.where(empty, np.inf, np.clip(lo, 0.0, 1.0))
    hi = np.where(empty, -np.inf, np.clip(hi, 0.0, 1.0))
    order = np.argsort(lo, axis=1)
    lo = np.take_along_axis(lo, order, axis=1)
    reach = np.maximum.accumulate(np.take_along_axis(hi, order, axis=1), axis=1)
    n = len(a)
    # Gap k runs from the end of everything before it to the start of interval k.
    left = np.maximum(np.concatenate([np.zeros((n, 1)), reach], axis=1), 0.0)
    right = np.minimum(np.concatenate([lo, np.ones((n, 1))], axis=1), 1.0)
    gap = right > left
    mid = 0.5 * (left + right)
    pts = a[:, None, :] + mid[..., None] * (b - a)[:, None, :]
    return np.any(gap & polygon.crossing_parity(pts), axis=1)


def _capsule_intervals(a: np.ndarray, b: np.ndarray, polygon: Polygon, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """For each segment and edge, the parameters ``t`` where ``a + t (b - a)`` is within ``tol`` of the edge.

    The capsule is the union of a rectangle (the edge swept ``tol`` along its
    normal) and two discs of radius ``tol`` at the edge's ends; the three
    parameter intervals overlap (the capsule is convex), so their hull is
    the answer. Returns ``(lo, hi)`` of shape (N, E), with ``lo > hi`` where
    the line misses the capsule. Parameters are not clipped to ``[0, 1]``.
    """
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    length = np.hypot(e[:, 0], e[:, 1])
    along = e / length[:, None]
    normal = np.stack([along[:, 1], -along[:, 0]], axis=1)
    d = b - a
    rel = a[:, None, :] - v[None, :, :]  # (N, E, 2)

    def slab(x0, dx, lo_bound, hi_bound):
        # {t : lo_bound <= x0 + t dx <= hi_bound}
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t1, t2 = (lo_bound - x0) / dx, (hi_bound - x0) / dx
        par = dx == 0
        inside = (x0 >= lo_bound) & (x0 <= hi_bound)
        tlo = np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
        thi = np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
        return tlo, thi

    s0, ds = np.einsum("nej,ej->ne", rel, along), d @ along.T
    o0, do = np.einsum("nej,ej->ne", rel, normal), d @ normal.T
    lo_s, hi_s = slab(s0, ds, 0.0, length[None, :])
    lo_o, hi_o = slab(o0, do, -tol, tol)
    lo, hi = np.maximum(lo_s, lo_o), np.minimum(hi_s, hi_o)

    dd = np.einsum("ij,ij->i", d, d)[:, None]
    for corner in (v, v + e):  # discs at both ends of each edge
        # The foot of the perpendicular from the corner, and its offset from the line (N, E).
        t_star, ox, oy = project_onto_line(corner[None, :, :], a[:, None, :], b[:, None, :])
        h2 = ox * ox + oy * oy  # squared distance of the line from the corner
        with np.errstate(divide="ignore", invalid="ignore"):
            half = np.where(dd > 0, np.sqrt(np.maximum(tol * tol - h2, 0.0) / dd), np.inf)
        hit = h2 <= tol * tol
        lo = np.where(hit, np.minimum(lo, t_star - half), lo)
        hi = np.where(hit, np.maximum(hi, t_star + half), hi)
    return lo, hi


def segments_hit_obstacle(a: np.ndarray, b: np.ndarray, obstacle: Obstacle, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters ``obstacle`` deeper than ``tol``: the obstacle's own test
    (:meth:`~scara.geometry.obstacles.Obstacle.segments_hit`)."""
    return obstacle.segments_hit(a, b, tol)


def segments_in_reach(a: np.ndarray, b: np.ndarray, arm: Arm) -> np.ndarray:
    """True where the whole segment stays in the arm's reachable annulus."""
    cx, cy = arm.base_xy_m
    r2 = (arm.r_max_m + REACH_TOL_M) ** 2
    # Plain arithmetic on the columns: 2-5x faster than einsum over rows of two.
    ends_in = ((a[:, 0] - cx) ** 2 + (a[:, 1] - cy) ** 2 <= r2) & ((b[:, 0] - cx) ** 2 + (b[:, 1] - cy) ** 2 <= r2)
    return ends_in & ~segments_hit_circle(a, b, arm.base_xy_m, arm.r_min_m, tol=REACH_TOL_M)


#: :func:`segments_blocker` of a free segment.
FREE = -1
#: :func:`segments_blocker` of a segment that leaves the arm's reach.
OUT_OF_REACH = -2


def segments_blocker(a, b, obstacles, arm: Arm | None = None, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """What blocks each segment ``ab``: (N,) int16.

    :data:`FREE` if it enters no obstacle and, if ``arm`` is given, stays in
    reach; :data:`OUT_OF_REACH` if it leaves the reach; else the index (in
    ``obstacles``) of the lowest-numbered obstacle it enters. ``a`` and ``b``
    have shape (N, 2) or (2,) [m]. This is the exact local planner of the PRM
    and of the shortest-path reference.
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    b = np.atleast_2d(np.asarray(b, dtype=float))
    if a.shape != b.shape or a.shape[-1] != 2 or a.ndim != 2:
        raise ValueError(f"a and b must both have shape (N, 2), got {a.shape} and {b.shape}")
    blocked = np.full(len(a), FREE, dtype=np.int16)
    if arm is not None:
        blocked[~segments_in_reach(a, b, arm)] = OUT_OF_REACH
    # Every segment against every obstacle: PRM edges are short and mostly
    # free, so skipping those already found colliding would cost more in
    # copies than it saves.
    for i, ob in enumerate(obstacles):
        hit = segments_hit_obstacle(a, b, ob, tol)
        blocked[hit & (blocked == FREE)] = i
    return blocked


def segments_free(a, b, obstacles, arm: Arm | None = None, tol: float = CONTACT_TOL_M) -> np.ndarray:
    """True where segment ``ab`` enters no obstacle and, if ``arm`` is given, stays in reach (:func:`segments_blocker`)."""
    return segments_blocker(a, b, obstacles, arm, tol) == FREE
