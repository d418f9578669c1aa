"""Polylines in the plane: length, densifying, and distance by projection onto segments.

One home for the helpers that the planner, the motion module and the
experiments all need. A polyline is an array of shape (m, 2) [m], its
vertices in order; a segment's closest point to ``p`` is the projection of
``p`` onto its line, clamped to the segment
(:func:`~scara.geometry.projection.project_onto_segment`).
"""

from __future__ import annotations

import math

import numpy as np

from .projection import project_onto_segment


def polyline_length(points) -> float:
    """Sum of the lengths [m] of the straight pieces between consecutive points (0 for fewer than two)."""
    p = np.asarray(points, dtype=float)
    if len(p) < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)))


def densify(points, step_m: float) -> np.ndarray:
    """Points along a polyline at most ``step_m`` [m] apart, every vertex included exactly.

    Each piece ``p -> q`` is cut into ``max(ceil(|q - p| / step_m), 1)`` equal parts.
    """
    if not (isinstance(step_m, (int, float)) and not isinstance(step_m, bool) and math.isfinite(step_m) and step_m > 0):
        raise ValueError(f"step_m must be a positive number of metres, got {step_m!r}")
    path = np.asarray(points, dtype=float)
    out = [path[:1]]
    for p, q in zip(path[:-1], path[1:]):
        m = max(int(math.ceil(np.hypot(*(q - p)) / step_m)), 1)
        out.append(p + np.linspace(0.0, 1.0, m + 1)[1:, None] * (q - p))
    return np.vstack(out)


def project_onto_segments(points, a, b) -> tuple[np.ndarray, np.ndarray]:
    """Closest points of segments ``a[j] -> b[j]`` to each point, and their parameters.

    ``points`` (N, 2), ``a`` and ``b`` (S, 2) [m]. Returns ``(closest, t)`` of
    shapes (N, S, 2) and (N, S), with ``closest = a + t (b - a)``,
    ``t in [0, 1]``. A segment of zero length projects everything onto its
    one point.
    """
    p = np.asarray(points, dtype=float)
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    t, _, _ = project_onto_segment(p[:, None, :], a[None, :, :], b[None, :, :])
    return a[None, :, :] + t[..., None] * (b - a)[None, :, :], t


def distance_to_polyline(points, polyline) -> np.ndarray:
    """Distance [m] of each point (N, 2) from a polyline (m, 2), m >= 1."""
    p = np.asarray(points, dtype=float)
    poly = np.asarray(polyline, dtype=float)
    if len(poly) == 1:
        return np.hypot(*(p - poly[0]).T)
    _, ox, oy = project_onto_segment(p[:, None, :], poly[None, :-1], poly[None, 1:])  # (N, m - 1)
    return np.min(np.sqrt(ox * ox + oy * oy), axis=1)
