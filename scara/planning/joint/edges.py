"""The certified local planner of the joint space: conservative advancement with a proven bound.

An edge is the straight joint-space move ``q(t) = q_a + t dq``, ``t in [0, 1]``
(on the torus ``dq`` is the short way round, each component in ``[-pi, pi)``).
It is accepted only if no configuration along it collides.

**The bound.** Along the move, a point of link 1 moves at most
``B1 = l1 |dq1|`` and a point of link 2 at most
``B2 = (l1 + l2) |dq1| + l2 |dq2|`` per unit of ``t``.

*Proof.* A point of link 1 at distance ``r <= l1`` from the base is
``base + r (cos q1, sin q1)``; its speed is ``r |dq1/dt| <= l1 |dq1|``. A point
of link 2 at distance ``s <= l2`` from the elbow is
``E(q1) + s (cos(q1 + q2), sin(q1 + q2))``; its speed is at most
``l1 |dq1| + s |dq1 + dq2| <= (l1 + l2) |dq1| + l2 |dq2|`` by the triangle
inequality. A point that moves at speed at most ``B`` for a time ``tau``
moves at most ``B tau`` (the length of a curve bounds its chord). The
distance from a set to the obstacles is 1-Lipschitz under moving each of its
points by at most ``delta``, so if link ``i`` has clearance ``c_i`` at ``q(t)``
(distance to the nearest obstacle less the link radius), it has clearance at
least ``c_i - B_i |t' - t|`` at ``q(t')``: it cannot touch an obstacle while
``|t' - t| < c_i / B_i``. []

**The check.** Both ends are advanced towards each other: from ``t = lo`` the
move is clear up to ``lo + min_i c_i(lo) / B_i``, and likewise down from
``hi``, so each step is the clearance of the configuration just checked. A
stretch is certified once the two advancing ends meet. Where they do not,
the new ends and the middle of what is left are checked, and the two halves
advance in the next round (the middle check makes grazing edges take a
handful of rounds instead of hundreds, and finds edges that plainly cross an
obstacle at once). The edge is rejected as soon as a checked configuration
has clearance at most :data:`MIN_ADVANCE_M` on some link: the step would
fall below that floor. At the floor the edge is rejected, never accepted, so
an accepted edge is free. Rejecting a free edge is the only possible error,
and it needs a configuration within :data:`MIN_ADVANCE_M` of an obstacle (or
the safety stop :data:`MAX_ROUNDS`, which also rejects).

All candidate edges are checked at once: each round advances every edge
still undecided, in one batch of closed-form clearance computations
(:meth:`scara.planning.joint.validity.ArmValidity.clearance`).
"""

from __future__ import annotations

import numpy as np

from ..interfaces import FREE, EdgeVerdict

#: The floor [m]: an edge on which a checked configuration has a link this close to an obstacle is rejected.
MIN_ADVANCE_M = 1e-5
#: Rounds before an undecided edge is rejected [-]: a safety stop. Each round halves what is left of an
#: undecided stretch, so 60 rounds leave less than 1e-18 of the edge.
MAX_ROUNDS = 60


def motion_bounds(dq: np.ndarray, l1_m: float, l2_m: float) -> tuple[np.ndarray, np.ndarray]:
    """``B1 = l1 |dq1|`` and ``B2 = (l1 + l2) |dq1| + l2 |dq2|`` [m per unit t], the farthest any point of each link moves."""
    d1, d2 = np.abs(dq[..., 0]), np.abs(dq[..., 1])
    return l1_m * d1, (l1_m + l2_m) * d1 + l2_m * d2


class CertifiedJointEdges:
    """:class:`~scara.planning.interfaces.EdgeChecker` ``"certified"``: conservative advancement (module docstring)."""

    kind = "certified"
    label = "certified"
    step = None

    def __init__(self, space, validity, floor_m: float = MIN_ADVANCE_M, max_rounds: int = MAX_ROUNDS):
        self.space, self.validity = space, validity
        self.floor_m, self.max_rounds = float(floor_m), int(max_rounds)
        self.rounds = 0  # rounds the last check took (for measurements)

    def check(self, a: np.ndarray, b: np.ndarray) -> EdgeVerdict:
        """Verdicts on the straight joint-space edges ``a[i] -> b[i]`` (module docstring)."""
        a, b = np.asarray(a, dtype=float).reshape(-1, 2), np.asarray(b, dtype=float).reshape(-1, 2)
        n = len(a)
        ends = np.vstack([a, b])
        c1, c2, w1, w2 = self.validity.clearance(ends)
        return self._advance(a, self.space.displacement(a, b), (c1[:n], c1[n:]), (c2[:n], c2[n:]),
                             np.where(c1 <= c2, w1, w2).reshape(2, n))

    def check_indexed(self, points: np.ndarray, ia: np.ndarray, ib: np.ndarray) -> EdgeVerdict:
        """:meth:`check` of the edges ``points[ia[i]] -> points[ib[i]]``, each node's clearance computed once."""
        c1, c2, w1, w2 = self.validity.clearance(points)
        near = np.where(c1 <= c2, w1, w2)
        a = points[ia]
        return self._advance(a, self.space.displacement(a, points[ib]), (c1[ia], c1[ib]), (c2[ia], c2[ib]),
                             np.stack([near[ia], near[ib]]))

    def _advance(self, a, dq, clear1, clear2, near_ends) -> EdgeVerdict:
        """The rounds of advancement, given both ends' clearances (link 1, link 2) and nearest obstacles (2, N).

        Each item is a stretch ``[lo, hi]`` of one edge, not yet certified,
        with its ends' clearances. A round advances both ends of every item
        by their steps; an item whose two certified stretches meet is done;
        the others are checked at their new ends and at the middle, and split
        there into two items. An edge is accepted when all its items are done
        and no checked configuration fell to the floor.
        """
        n = len(a)
        arm = self.validity.arm
        bound1, bound2 = motion_bounds(dq, arm.l1_m, arm.l2_m)
        rejected = np.zeros(n, dtype=bool)
        blocked = np.full(n, FREE, dtype=np.int16)
        edge = np.arange(n)
        lo, hi = np.zeros(n), np.ones(n)
        c1_lo, c1_hi = clear1
        c2_lo, c2_hi = clear2
        near_lo, near_hi = near_ends
        self.rounds = 0
        with np.errstate(divide="ignore", invalid="ignore"):
            while edge.size:
                self.rounds += 1
                # The floor: a checked configuration with a link this close rejects its edge.
                low_lo, low_hi = np.minimum(c1_lo, c2_lo), np.minimum(c1_hi, c2_hi)
                bad = (low_lo <= self.floor_m) | (low_hi <= self.floor_m)
                if bad.any():
                    first = ~rejected[edge] & bad
                    blocked[edge[first]] = np.where(low_lo <= self.floor_m, near_lo, near_hi)[first]
                    rejected[edge[bad]] = True
                # The step from each end: clearance over bound, link by link (a link that does not move never limits).
                b1, b2 = bound1[edge], bound2[edge]
                s_lo = np.minimum(np.where(b1 > 0, c1_lo / b1, np.inf), np.where(b2 > 0, c2_lo / b2, np.inf))
                s_hi = np.minimum(np.where(b1 > 0, c1_hi / b1, np.inf), np.where(b2 > 0, c2_hi / b2, np.inf))
                lo, hi = lo + s_lo, hi - s_hi
                keep = np.flatnonzero((lo < hi) & ~rejected[edge])
                if keep.size == 0:
                    break
                if self.rounds >= self.max_rounds:  # the safety stop: undecided edges are rejected
                    rejected[edge[keep]] = True
                    blocked[edge[keep]] = np.maximum(near_lo[keep], near_hi[keep])
                    break
                edge, lo, hi = edge[keep], lo[keep], hi[keep]
                # Check the new ends and the middle; split each item at its middle.
                m = edge.size
                mid = 0.5 * (lo + hi)
                t = np.concatenate([lo, mid, hi])
                q = np.tile(a[edge], (3, 1)) + t[:, None] * np.tile(dq[edge], (3, 1))
                c1, c2, w1, w2 = self.validity.clearance(q)
                near = np.where(c1 <= c2, w1, w2)
                at_lo, at_mid, at_hi = slice(0, m), slice(m, 2 * m), slice(2 * m, 3 * m)
                edge = np.concatenate([edge, edge])
                lo, hi = np.concatenate([lo, mid]), np.concatenate([mid, hi])
                c1_lo, c1_hi = np.concatenate([c1[at_lo], c1[at_mid]]), np.concatenate([c1[at_mid], c1[at_hi]])
                c2_lo, c2_hi = np.concatenate([c2[at_lo], c2[at_mid]]), np.concatenate([c2[at_mid], c2[at_hi]])
                near_lo, near_hi = np.concatenate([near[at_lo], near[at_mid]]), np.concatenate([near[at_mid], near[at_hi]])
        return EdgeVerdict(~rejected, blocked)
