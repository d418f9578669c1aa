"""The hand space's body in the workspace: the hand, a point (the paper's model), and what moves with it.

What online replanning (:mod:`scara.online`) asks of a space's body, for the
hand space (:class:`scara.planning.hand.space.CartesianSpace`):

* **Body points**: the hand position itself, one (N, 2) array [m]; the body
  translates with its points.
* **Clearance** to an obstacle: its signed distance
  (:meth:`~scara.geometry.obstacles.Circle.signed_distance`, negative
  inside). **Contact**: the point lies in the obstacle's interior (obstacles
  are open sets, so touching is free).
* **Straight edges clear by a margin**: exact, the segment's distance to each
  obstacle in closed form (:func:`scara.geometry.links.segments_distance`)
  is at least the margin; at a zero margin the exact segment test decides
  (:func:`scara.geometry.links.capsules_blocker`), so that touching passes.
* **Swept geometry** of an edge: its own segment with radius ``r`` (0: the
  point hand), for the cell index's exact test.
* **Speed bound**: along a straight move ``p(t) = a + s(t) d`` no point of the
  body moves faster than ``|d|`` per unit of ``s``.
* **Rest-to-rest quintic**: one axis, the segment of length ``L``:
  ``T = max(1.875 L / v_max, sqrt(5.7735 L / a_max))``
  (:func:`scara.motion.scaling.quintic_durations`).
"""

from __future__ import annotations

import numpy as np

from ...geometry.links import capsules_blocker, segments_distance
from ...geometry.obstacles import CONTACT_TOL_M
from ..interfaces import FREE

#: The online arm's default limits along a hand edge: speed [m/s] and acceleration [m/s^2]. The offline
#: timing's hand limits (0.25 m/s, 1 m/s^2) are too slow to evade: a rest-to-rest quintic's average speed is at
#: most 1 / 1.875 of its peak, so 0.13 m/s, less than half the obstacles' 0.3 m/s (notebook 10 measures both).
MOVE_LIMITS = (1.0, 4.0)


def body_points(states) -> tuple[np.ndarray]:
    """``(hand,)``: the hand positions (N, 2) [m] themselves."""
    return (np.atleast_2d(np.asarray(states, dtype=float)),)


def body_clearance(points, obstacles) -> np.ndarray:
    """(N, M) the signed distance [m] of each hand position in ``points`` (``(hand,)``) to each obstacle."""
    (hand,) = points
    if not len(obstacles):
        return np.empty((len(hand), 0))
    return np.stack([ob.signed_distance(hand) for ob in obstacles], axis=-1)


def body_penetration(points, obstacles) -> np.ndarray:
    """(N,) how deep [m] each hand position in ``points`` (``(hand,)``) lies inside an obstacle: the largest
    ``-signed distance`` over the obstacles, 0 where it is outside them all."""
    (hand,) = points
    depth = np.zeros(len(hand))
    for ob in obstacles:
        depth = np.maximum(depth, -ob.signed_distance(hand))
    return depth


def body_contact(points, obstacles) -> np.ndarray:
    """(N,) bool: the hand position lies in the interior of an obstacle."""
    (hand,) = points
    hit = np.zeros(len(hand), dtype=bool)
    for ob in obstacles:
        hit |= ob.contains(hand)
    return hit


def edges_clear(qa: np.ndarray, qb: np.ndarray, obstacles, margin_m: np.ndarray) -> np.ndarray:
    """(N,) bool, exact: every segment ``qa[i] qb[i]`` stays at least ``margin_m[i]`` [m] from every obstacle
    (within :data:`~scara.geometry.obstacles.CONTACT_TOL_M`; a zero margin: the segment enters no interior)."""
    ok = np.ones(len(qa), dtype=bool)
    for ob in obstacles:
        ok &= segments_distance(qa, qb, ob) >= margin_m - CONTACT_TOL_M
    # A distance of 0 (meeting the obstacle) passes a zero margin: there the exact segment test decides.
    bare = margin_m <= CONTACT_TOL_M
    if bare.any():
        ok[bare] &= capsules_blocker(qa[bare], qb[bare], obstacles, 0.0) == FREE
    return ok


def swept_capsules(qa: np.ndarray, qb: np.ndarray, radius_m: float):
    """``(owner, a, b, r)``: edge ``i``'s own segment ``qa[i] qb[i]`` [m] with radius ``radius_m`` (E each)."""
    n = len(qa)
    return np.arange(n, dtype=np.int64), qa, qb, np.zeros(n) + radius_m


def speed_bound(delta: np.ndarray) -> np.ndarray:
    """(N,) ``|d|`` [m per unit of the move's parameter]: the hand's speed bound along the moves ``delta`` (N, 2)."""
    return np.hypot(delta[:, 0], delta[:, 1])


def quintic_durations_s(qa: np.ndarray, qb: np.ndarray, speed_max: float, accel_max: float) -> np.ndarray:
    """(N,) the shortest rest-to-rest quintic [s] along each segment ``qa[i] qb[i]`` [m] (N, 2) (module docstring):
    :func:`scara.motion.scaling.quintic_piece_times` of the segments' lengths."""
    from ...motion.scaling import quintic_piece_times  # the motion code loads when a motion is timed

    d = np.asarray(qb, dtype=float) - np.asarray(qa, dtype=float)
    return quintic_piece_times(np.hypot(d[:, 0], d[:, 1]), speed_max, accel_max)
