"""State validity for the whole arm: both links clear of every obstacle (joint space).

A configuration ``q = (q1, q2)`` [rad] is valid when it lies within the joint
limits (if the scenario sets any) and neither link meets the interior of an
obstacle (:func:`scara.geometry.links.capsules_blocker`: closed form for
circles, rotated rectangles and polygons, links as segments or as capsules of
the scenario's ``link_radius_m``). Touching a boundary is free, as for the
hand. The scenario's bounds are the hand's sampling box and do not confine
the arm: the map holds no obstacle beyond them, so the links and the hand
may pass outside.

At ``q2 = +-pi`` link 2 lies folded back along link 1; the configuration is
valid if both segments are clear, and the links are never tested against
each other (they move in stacked planes). A base inside an obstacle (or
nearer to one than the link radius) leaves no valid configuration at all:
:class:`BaseInObstacleError` says so before any planning.
"""

from __future__ import annotations

import numpy as np

from ...geometry.links import capsules_blocker, link_points, segments_clearance
from ...world.scenario import Scenario
from ..interfaces import FREE, OUTSIDE


class BaseInObstacleError(ValueError):
    """The arm's base stands inside an obstacle (or within the link radius of one): no configuration is valid."""


def check_base_clear(scenario: Scenario) -> None:
    """:class:`BaseInObstacleError` naming the obstacle if link 1 collides at its root whatever ``q``."""
    base = np.asarray(scenario.arm.base_xy_m, dtype=float)[None]
    radius = scenario.link_radius_m
    for i, ob in enumerate(scenario.obstacles):
        inside = bool(ob.contains(base[0]))
        if inside or (radius > 0 and float(segments_clearance(base, base, (ob,))[0][0]) < radius):
            where = "inside" if inside else f"within the link radius {radius:g} m of"
            raise BaseInObstacleError(
                f"the arm's base at {scenario.arm.base_xy_m} m stands {where} obstacles[{i}] "
                f"({type(ob).__name__.lower()}): no configuration of the whole arm is collision free")


class ArmValidity:
    """:class:`~scara.planning.interfaces.ValidityChecker` of the whole arm: limits, then both links."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.arm = scenario.arm
        self.radius_m = scenario.link_radius_m
        limits = scenario.joint_limits_rad
        self.limits = None if limits is None else np.asarray(limits, dtype=float)  # (2, 2): rows are joints

    def within_limits(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if self.limits is None:
            return np.all(np.isfinite(q), axis=-1)
        return np.all((q >= self.limits[:, 0]) & (q <= self.limits[:, 1]), axis=-1)

    def link_blockers(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N,) int16 each: what link 1 and what link 2 meet (:data:`FREE` or the lowest obstacle index)."""
        q = np.asarray(q, dtype=float).reshape(-1, 2)
        base, elbow, hand = link_points(q, self.arm)
        # Both links in one call: the tests are per segment, so the stacked answer is the two answers.
        both = capsules_blocker(np.concatenate([base, elbow]), np.concatenate([elbow, hand]), self.scenario.obstacles,
                                self.radius_m)
        return both[:len(q)], both[len(q):]

    def blocked_by(self, q: np.ndarray) -> np.ndarray:
        """(N,) int16: :data:`FREE`, :data:`OUTSIDE` (beyond a joint limit), or the lowest obstacle index a link meets."""
        q = np.asarray(q, dtype=float).reshape(-1, 2)
        one, two = self.link_blockers(q)
        code = np.where(one == FREE, two, np.where(two == FREE, one, np.minimum(one, two))).astype(np.int16)
        code[~self.within_limits(q)] = OUTSIDE
        return code

    def valid(self, q: np.ndarray) -> np.ndarray:
        return self.blocked_by(q) == FREE

    def why_invalid(self, q) -> str | None:
        """Why one configuration is invalid (the joint limit, or the link and the obstacle), or None."""
        q = np.asarray(q, dtype=float).reshape(1, 2)
        if not bool(self.within_limits(q)[0]):
            lim = np.degrees(self.limits)
            return (f"it lies outside the joint limits q1 in [{lim[0, 0]:g}, {lim[0, 1]:g}], "
                    f"q2 in [{lim[1, 0]:g}, {lim[1, 1]:g}] deg")
        one, two = (int(x[0]) for x in self.link_blockers(q))
        for link, hit in (("link 1", one), ("link 2", two)):
            if hit != FREE:
                ob = self.scenario.obstacles[hit]
                return f"{link} meets obstacles[{hit}] ({type(ob).__name__.lower()})"
        return None

    def clearance(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Each link's clearance [m] (distance to the nearest obstacle less the link radius) and that obstacle's index.

        Returns ``(c1, c2, which1, which2)``, each (N,). A link with clearance
        ``c > 0`` is clear of every obstacle by ``c``; ``c <= 0`` means it
        touches or meets one.
        """
        q = np.asarray(q, dtype=float).reshape(-1, 2)
        n = len(q)
        base, elbow, hand = link_points(q, self.arm)
        # Both links in one call: the distances are per segment, so the stacked answer is the two answers.
        c, w = segments_clearance(np.concatenate([base, elbow]), np.concatenate([elbow, hand]), self.scenario.obstacles)
        return c[:n] - self.radius_m, c[n:] - self.radius_m, w[:n], w[n:]
