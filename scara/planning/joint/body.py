"""The joint space's body in the workspace: both links, capsules of the scenario's link radius, and how they move.

What online replanning (:mod:`scara.online`) asks of a space's body, for the
whole arm (:class:`scara.planning.joint.space.JointSpace`):

* **Body points**: base, elbow and hand (each (N, 2) [m],
  :func:`scara.geometry.links.link_points`); the body translates with them.
* **Clearance** to an obstacle: the least distance from either link's
  segment to it (:func:`scara.geometry.links.segments_distance`, 0 where they
  meet) less the link radius. **Contact**: either capsule enters the
  obstacle's interior (:func:`scara.geometry.links.capsules_blocker`).
* **Straight edges clear by a margin**: certified, conservative advancement
  (:class:`~scara.planning.joint.edges.CertifiedJointEdges`) with the links'
  radius grown by the margin (the largest, where each edge has its own:
  conservative), giving up (blocking) where a link comes within a floor of a
  grown obstacle.
* **Swept geometry** of an edge ``q(t) = qa + t dq`` (``dq`` the short way
  round on the torus): for each link ``j``, ``n_j = ceil(B_j / c)`` equal
  pieces of ``t`` of length ``h = 1 / n_j``, ``B_j`` the motion bound of
  :func:`~scara.planning.joint.edges.motion_bounds`; each piece is link
  ``j``'s segment at the piece's middle with radius ``B_j h / 2 + r``, which
  holds everything the link's capsule of radius ``r`` sweeps over the piece
  (a point of it moves at most ``B_j |t - t_k| <= B_j h / 2``).
* **Speed bound**: along ``q(t) = qa + s(t) dq`` no point of either link moves
  faster than ``l1 |dq1| + l2 |dq1 + dq2|`` per unit of ``s`` (a point of link
  2 at ``s2 <= l2`` from the elbow moves at ``|d/ds (E + s2 u(q1 + q2))| <=
  l1 |dq1| + s2 |dq1 + dq2|``; link 1's at most ``l1 |dq1|``).
* **Rest-to-rest quintic**: every joint follows the same quintic,
  ``T = max_j max(1.875 |dq_j| / v_max, sqrt(5.7735 |dq_j| / a_max))``
  (:func:`scara.motion.scaling.quintic_durations_per_axis`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..._arrays import expand_counts
from ...geometry.links import capsules_blocker, link_points, segments_distance
from ..interfaces import FREE
from .edges import CertifiedJointEdges, motion_bounds
from .validity import ArmValidity

#: The online arm's default limits per joint: speed [rad/s] and acceleration [rad/s^2], those of the time-optimal
#: timing (:data:`scara.motion.optimal.DEFAULT_LIMITS`).
MOVE_LIMITS = (3.0, 20.0)
#: Points along a joint edge at which its hand trace is drawn (the hand's path along it is curved).
HAND_TRACE_SAMPLES = 9


def body_points(arm, states) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Base, elbow and hand [m], each (N, 2), of the configurations ``states`` (N, 2) [rad]."""
    return link_points(np.atleast_2d(np.asarray(states, dtype=float)), arm)


def body_clearance(radius_m: float, points, obstacles) -> np.ndarray:
    """(N, M) clearance [m] of the links ``points = (base, elbow, hand)`` to each obstacle: the least distance of
    either segment to it less the link radius ``radius_m``."""
    base, elbow, hand = points
    if not len(obstacles):
        return np.empty((len(base), 0))
    return np.stack([np.minimum(segments_distance(base, elbow, ob), segments_distance(elbow, hand, ob)) - radius_m
                     for ob in obstacles], axis=-1)


def body_penetration(radius_m: float, points, obstacles) -> np.ndarray:
    """(N,) how deep [m] either link's capsule of radius ``radius_m`` reaches into an obstacle: the largest
    ``radius_m - d(p)`` over the links' points ``p`` and the obstacles (``d`` the signed distance,
    :meth:`scara.geometry.obstacles.Obstacle.penetration`), 0 where both capsules stay out."""
    base, elbow, hand = points
    depth = np.zeros(len(base))
    for ob in obstacles:
        for a, b in ((base, elbow), (elbow, hand)):
            depth = np.fmax(depth, ob.penetration(a, b, radius_m))
    return depth


def body_contact(radius_m: float, points, obstacles) -> np.ndarray:
    """(N,) bool: a link's capsule of radius ``radius_m`` meets the interior of an obstacle."""
    base, elbow, hand = points
    return (capsules_blocker(base, elbow, obstacles, radius_m) != FREE) | (
        capsules_blocker(elbow, hand, obstacles, radius_m) != FREE)


def edges_clear(space, qa: np.ndarray, qb: np.ndarray, obstacles, margin_m: np.ndarray, floor_m: float) -> np.ndarray:
    """(N,) bool, certified: along every edge ``qa[i] -> qb[i]`` of ``space`` both links stay at least the largest
    margin [m] (plus the link radius) from every obstacle; an edge on which a link comes within ``floor_m`` of a
    grown obstacle is blocked (module docstring)."""
    sc = space.scenario
    grown = dataclasses.replace(sc, obstacles=tuple(obstacles), link_radius_m=sc.link_radius_m + float(margin_m.max()))
    return CertifiedJointEdges(space, ArmValidity(grown), floor_m=floor_m).check(qa, qb).ok


def swept_capsules(space, qa: np.ndarray, qb: np.ndarray, spacing_m: float, radius_m: float):
    """``(owner, a, b, r)``: the pieces of both links swept along the edges ``qa[i] -> qb[i]`` [rad], each link's
    segment at a piece's middle [m] and its radius [m] (module docstring), ``spacing_m`` the piece length bound."""
    arm = space.arm
    dq = space.displacement(qa, qb)
    bounds = motion_bounds(dq, arm.l1_m, arm.l2_m)
    owner, a, b, r = [], [], [], []
    for j, bj in enumerate(bounds):
        nj = np.maximum(1, np.ceil(bj / spacing_m)).astype(np.int64)
        e, k = expand_counts(nj)
        h = 1.0 / nj[e]
        q = qa[e] + ((k + 0.5) * h)[:, None] * dq[e]
        base, elbow, hand = link_points(q, arm)
        ends = (base, elbow) if j == 0 else (elbow, hand)
        owner.append(e)
        a.append(ends[0])
        b.append(ends[1])
        r.append(bj[e] * h / 2.0 + radius_m)
    return np.concatenate(owner), np.concatenate(a), np.concatenate(b), np.concatenate(r)


def speed_bound(arm, delta: np.ndarray) -> np.ndarray:
    """(N,) ``l1 |dq1| + l2 |dq1 + dq2|`` [m per unit of the move's parameter] along the moves ``delta`` (N, 2) [rad]
    (module docstring)."""
    return arm.l1_m * np.abs(delta[:, 0]) + arm.l2_m * np.abs(delta[:, 0] + delta[:, 1])


def quintic_durations_s(space, qa: np.ndarray, qb: np.ndarray, speed_max, accel_max) -> np.ndarray:
    """(N,) the shortest rest-to-rest quintic [s] from each ``qa[i]`` to ``qb[i]`` [rad] (N, 2), each joint within
    the limits (one number, or one per joint) (module docstring):
    :func:`scara.motion.scaling.quintic_piece_times_per_axis` of the moves' displacements."""
    from ...motion.scaling import quintic_piece_times_per_axis  # the motion code loads when a motion is timed

    return quintic_piece_times_per_axis(space.displacement(qa, qb), speed_max, accel_max)
