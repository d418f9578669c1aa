"""Where a segment lies inside a shape: the intervals of its parameter, and how deep it reaches.

A segment ``a + u (b - a)``, ``u in [0, 1]``, given by its ends ``a`` and
``b`` ((N, 2) each) [m], meets

* an open disc in one interval of ``u``, between the roots of the quadratic
  ``|a + u d - c|^2 = r^2`` (:func:`disc_interval`);
* a convex region ``n_i . p < c_i`` in one interval, by Cyrus-Beck clipping
  against its half-planes (:func:`convex_interval`);
* a simple polygon, convex or not, in the intervals between consecutive
  crossings of its edges whose midpoints are inside by the even-odd rule
  (:func:`simple_polygon_intervals`);
* a polygon grown by ``radius_m`` (the points nearer than ``radius_m`` to
  it): the union of the polygon, one rectangle per edge (the edge swept
  ``radius_m`` outwards and inwards) and one disc per vertex, each an interval
  (:func:`polygon_intervals`).

Intervals come as ``(lo, hi)``, empty where ``hi <= lo``; they may overlap.
:func:`convex_depth` is how deep a segment reaches into a convex polygon.
Each obstacle kind puts these together for itself
(:meth:`~scara.geometry.obstacles.Obstacle.inside_intervals`,
:meth:`~scara.geometry.obstacles.Obstacle.penetration`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .obstacles import Polygon


def disc_interval(a: np.ndarray, b: np.ndarray, c, r: float) -> tuple[np.ndarray, np.ndarray]:
    """The interval (N,) of ``u`` on which ``|a + u d - c| < r`` (roots of a quadratic); empty (0, 0) where none."""
    d = b - a
    f = a - c
    qa = np.einsum("ij,ij->i", d, d)
    qb = np.einsum("ij,ij->i", d, f)
    qc = np.einsum("ij,ij->i", f, f) - r * r
    disc = qb * qb - qa * qc
    ok = (disc > 0) & (qa > 0)
    root = np.sqrt(np.where(ok, disc, 0.0))
    safe = np.where(qa > 0, qa, 1.0)
    u0 = np.where(ok, (-qb - root) / safe, 0.0)
    u1 = np.where(ok, (-qb + root) / safe, 0.0)
    return u0, u1


def convex_interval(a: np.ndarray, b: np.ndarray, normals: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cyrus-Beck: the interval (N,) of ``u`` in ``[0, 1]`` on which ``n_i . (a + u d) < c_i`` for all ``i``
    (``normals`` (H, 2), ``offsets`` (H,)); empty (0, 0) where a bounding line is parallel and the segment outside."""
    d = b - a
    num = offsets[None, :] - a @ normals.T  # (N, H): > 0 where a is inside half-plane i
    den = d @ normals.T
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = num / den
    lo = np.max(np.where(den < 0, ratio, -np.inf), axis=1)
    hi = np.min(np.where(den > 0, ratio, np.inf), axis=1)
    never = np.any((den == 0) & (num <= 0), axis=1)
    lo = np.where(never, 0.0, np.maximum(lo, 0.0))
    hi = np.where(never, 0.0, np.minimum(hi, 1.0))
    return lo, hi


def simple_polygon_intervals(a: np.ndarray, b: np.ndarray, polygon: Polygon) -> tuple[np.ndarray, np.ndarray]:
    """The intervals (N, V + 1) of ``u`` inside a simple polygon of V vertices: between consecutive crossings of
    its edges, where the midpoint is inside (even-odd rule, :meth:`~scara.geometry.obstacles.Polygon.crossing_parity`)."""
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    d = b - a

    def cross(p, q):
        return p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]

    rel = v[None, :, :] - a[:, None, :]  # (N, V, 2)
    den = cross(d[:, None, :], e[None, :, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        u = cross(rel, e[None]) / den
        s = cross(rel, d[:, None, :]) / den
    hit = (den != 0) & (s >= 0) & (s <= 1) & (u > 0) & (u < 1)
    u = np.sort(np.where(hit, u, 1.0), axis=1)
    knots = np.concatenate([np.zeros((len(a), 1)), u, np.ones((len(a), 1))], axis=1)
    lo, hi = knots[:, :-1], knots[:, 1:]
    mid = a[:, None, :] + ((lo + hi) / 2)[..., None] * d[:, None, :]
    inside = polygon.crossing_parity(mid) & (hi > lo)
    return np.where(inside, lo, 0.0), np.where(inside, hi, 0.0)


def polygon_intervals(a: np.ndarray, b: np.ndarray, polygon: Polygon, radius_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The intervals (N, J) of ``u`` inside a simple polygon grown by ``radius_m`` [m] (the module docstring).

    Columns: the polygon itself (one for a convex polygon, :func:`convex_interval`; V + 1 for any other,
    :func:`simple_polygon_intervals`), then for ``radius_m > 0`` and each edge ``i`` in order, the edge's
    rectangle (its two edge lines and the two lines across its ends, :func:`convex_interval`) and the disc
    about vertex ``i`` (:func:`disc_interval`).
    """
    if polygon.is_convex:
        pieces = [_column(convex_interval(a, b, *polygon.halfplanes))]
    else:
        pieces = [simple_polygon_intervals(a, b, polygon)]
    if radius_m > 0:
        v = polygon.array
        normal, offset = polygon.halfplanes
        w = np.roll(v, -1, axis=0)
        for i in range(len(v)):
            e = (w[i] - v[i]) / np.hypot(*(w[i] - v[i]))
            n_i = normal[i]
            slab_n = np.array([n_i, -n_i, e, -e])
            slab_c = np.array([offset[i] + radius_m, radius_m - offset[i], e @ w[i], -(e @ v[i])])
            pieces.append(_column(convex_interval(a, b, slab_n, slab_c)))
            pieces.append(_column(disc_interval(a, b, v[i], radius_m)))
    return np.concatenate([p[0] for p in pieces], axis=1), np.concatenate([p[1] for p in pieces], axis=1)


def convex_depth(a: np.ndarray, b: np.ndarray, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """(N,) the largest ``min_i (c_i - n_i . p)`` over the points ``p`` of each segment: the depth [m] of its
    deepest point in the convex polygon ``n_i . p < c_i`` (unit normals), <= 0 where it does not enter.

    Along the segment, ``depth(u) = min_i (alpha_i - beta_i u)`` is concave and piecewise linear, so it is
    largest at ``u = 0``, ``u = 1`` or where two of its lines cross; it is evaluated there.
    """
    alpha = offsets[None, :] - a @ normals.T  # (N, V)
    beta = (b - a) @ normals.T
    i, j = np.triu_indices(len(offsets), 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        u_cross = (alpha[:, i] - alpha[:, j]) / (beta[:, i] - beta[:, j])
    u = np.concatenate([np.zeros((len(a), 1)), np.ones((len(a), 1)), u_cross], axis=1)
    u = np.where(np.isfinite(u), np.clip(u, 0.0, 1.0), 0.0)
    return np.max(np.min(alpha[:, None, :] - u[:, :, None] * beta[:, None, :], axis=2), axis=1)


def _column(interval: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """One interval per segment, (N,) each, as columns (N, 1)."""
    return interval[0][:, None], interval[1][:, None]
