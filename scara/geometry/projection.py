"""The closest point of a line or a segment to a point: the one projection every distance here rests on.

The point of the line ``a + t (b - a)`` nearest to ``p`` is the foot of the
perpendicular, ``t = (p - a) . (b - a) / |b - a|^2``; on the segment
(``0 <= t <= 1``) the distance to ``p`` is convex in ``t``, so the nearest
point is the foot clamped to ``[0, 1]``. A segment of zero length
(``|b - a|^2 = 0``) projects everything onto its one point, ``t = 0``. A zero
``t`` is always ``+0.0``, as from a dot product summed from zero (never
``-0.0``, which ``(-0.0) + (-0.0)`` would give).

Each function returns the parameter and the offset ``p - (a + t (b - a))``
as its two components, so that callers finish as they need (the squared
length against a squared radius, :func:`numpy.hypot` for a distance) without
stacking and slicing coordinates. All arrays broadcast: ``p``, ``a`` and
``b`` have shape ``(..., 2)`` [m].
"""

from __future__ import annotations

import numpy as np


def project_onto_line(p, a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, ox, oy)``: the foot ``a + t (b - a)`` of the perpendicular from ``p`` on the line ``ab``, unclamped,
    and the offset ``(ox, oy) = p - (a + t (b - a))`` [m]; ``t = 0`` where ``a = b``."""
    return _project(p, a, b, clamp=False)


def project_onto_segment(p, a, b) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, ox, oy)``: the point ``a + t (b - a)``, ``0 <= t <= 1``, of the segment ``ab`` nearest to ``p``,
    and the offset ``(ox, oy) = p - (a + t (b - a))`` [m] (its length is the distance)."""
    return _project(p, a, b, clamp=True)


def _project(p, a, b, clamp: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dx, dy = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    dd = dx * dx + dy * dy
    return project_offset(p[..., 0] - a[..., 0], p[..., 1] - a[..., 1], dx, dy, dd, clamp)


def project_offset(px, py, dx, dy, dd, clamp: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The projection on coordinate arrays: ``(px, py) = p - a``, ``(dx, dy) = b - a`` and ``dd = |b - a|^2``
    given, ``(t, ox, oy)`` as :func:`project_onto_segment` (``clamp``) or :func:`project_onto_line` return them.
    For callers that project several points on the same segments (the corners of a box) and work in a frame of
    their own."""
    t = np.divide(px * dx + py * dy, dd, out=np.zeros(np.broadcast(px, dd).shape), where=dd > 0)
    t += 0.0  # -0.0 becomes +0.0, nothing else changes
    if clamp:
        np.clip(t, 0.0, 1.0, out=t)
    return t, px - t * dx, py - t * dy
