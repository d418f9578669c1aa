"""The per-tick check: how far the arm is from each obstacle, and whether it meets one (exact geometry).

In the hand space the arm is the hand, a point (the paper's model): its
clearance to an obstacle is the obstacle's signed distance
(:meth:`~scara.geometry.obstacles.Circle.signed_distance`, negative inside).
In the joint space it is both links, capsules of the scenario's link radius:
the least distance from either link's segment to the obstacle
(:func:`scara.geometry.links.segments_distance`, 0 where they meet) less the
radius. A contact is an arm that meets an obstacle's interior (obstacles are
open sets, so touching is free): the point inside it, or a capsule that
enters it (:func:`scara.geometry.links.capsules_blocker`).
"""

from __future__ import annotations

import numpy as np

from ..geometry.links import capsules_blocker, link_points, segments_distance
from ..planning.interfaces import FREE


def _links(arm, states):
    """Base, elbow and hand [m] of joint-space states (N, 2), or the triple itself if given one."""
    if isinstance(states, tuple):
        return states
    return link_points(np.atleast_2d(np.asarray(states, dtype=float)), arm)


def clearances(space: str, arm, radius_m: float, states, obstacles) -> np.ndarray:
    """(N, M) clearance [m] of the arm at each of ``states`` to each of the M ``obstacles``.

    ``states``: (N, 2) hand positions or joint angles; in the joint space also
    the links' points ``(base, elbow, hand)``, each (N, 2).
    """
    if space == "hand":
        states = np.atleast_2d(np.asarray(states, dtype=float))
        if not len(obstacles):
            return np.empty((len(states), 0))
        return np.stack([ob.signed_distance(states) for ob in obstacles], axis=-1)
    base, elbow, hand = _links(arm, states)
    if not len(obstacles):
        return np.empty((len(base), 0))
    return np.stack([np.minimum(segments_distance(base, elbow, ob), segments_distance(elbow, hand, ob)) - radius_m
                     for ob in obstacles], axis=-1)


def in_contact(space: str, arm, radius_m: float, states, obstacles) -> np.ndarray:
    """(N,) bool: the arm at each of ``states`` (as in :func:`clearances`) meets the interior of an obstacle."""
    if space == "hand":
        states = np.atleast_2d(np.asarray(states, dtype=float))
        hit = np.zeros(len(states), dtype=bool)
        for ob in obstacles:
            hit |= ob.contains(states)
        return hit
    base, elbow, hand = _links(arm, states)
    return (capsules_blocker(base, elbow, obstacles, radius_m) != FREE) | (
        capsules_blocker(elbow, hand, obstacles, radius_m) != FREE)
