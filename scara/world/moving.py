"""Moving obstacles: an obstacle of the usual types, and where it is at each instant.

The paper's future work is an arm that avoids a moving obstacle (a person, another machine). A scenario file
lists such obstacles in ``[[moving]]`` (:mod:`scara.world.scenario`): each is an obstacle as in
``[[obstacles]]``, written where it is at ``t = 0``, with one of two motions:

* ``velocity = [vx, vy]`` [m/s]: a constant velocity from ``t = 0`` on, for ever;
* ``waypoints = [[t, x, y], ...]`` [s, m, m]: the obstacle's anchor at those times (strictly increasing),
  straight from one to the next at constant speed, at rest at the first before its time and at the last
  after its time (so a waypoint held for a while is two waypoints at the same place).

The anchor is the ``center`` of a circle or a rectangle and the mean of a polygon's vertices (each
obstacle's :attr:`~scara.geometry.obstacles.Obstacle.anchor`). The obstacle translates without turning
(:meth:`~scara.geometry.obstacles.Obstacle.translated`). With waypoints, the place written in the file must
be where the waypoints put the anchor at ``t = 0``: the two say the same thing, and a file where they differ
is refused rather than read one way or the other.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np

from .._arrays import check_time
from ..geometry.obstacles import Obstacle

MotionKind = Literal["velocity", "waypoints"]


@dataclasses.dataclass(frozen=True)
class MovingObstacle:
    """An obstacle (its place at ``t = 0``) and its motion (the module docstring).

    ``kind == "velocity"``: ``velocity_mps`` (vx, vy). ``kind == "waypoints"``: ``times_s`` (k,), strictly
    increasing, and ``anchors_m`` (k, 2), the anchor's positions then, k >= 2. The constructor checks
    both and raises ``ValueError`` naming the field.
    """

    obstacle: Obstacle
    kind: MotionKind
    velocity_mps: tuple[float, float] = (0.0, 0.0)
    times_s: tuple[float, ...] = ()
    anchors_m: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        if self.kind == "velocity":
            v = np.asarray(self.velocity_mps, dtype=float)
            if v.shape != (2,) or not np.all(np.isfinite(v)):
                raise ValueError(f"velocity must be two finite numbers [m/s], got {self.velocity_mps!r}")
            object.__setattr__(self, "velocity_mps", (float(v[0]), float(v[1])))
            return
        if self.kind != "waypoints":
            raise ValueError(f"kind must be 'velocity' or 'waypoints', got {self.kind!r}")
        t = np.asarray(self.times_s, dtype=float)
        p = np.asarray(self.anchors_m, dtype=float)
        if t.ndim != 1 or len(t) < 2 or p.shape != (len(t), 2):
            raise ValueError(f"waypoints must be at least two [t, x, y], got times {self.times_s!r} and "
                             f"anchors {self.anchors_m!r}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
            raise ValueError("waypoints must hold finite numbers")
        if np.any(np.diff(t) <= 0):
            i = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise ValueError(f"waypoint times must increase strictly: waypoint {i + 1} at t = {t[i + 1]:g} s does "
                             f"not come after waypoint {i} at t = {t[i]:g} s")
        object.__setattr__(self, "times_s", tuple(map(float, t)))
        object.__setattr__(self, "anchors_m", tuple(map(tuple, p.tolist())))
        start, written = self.anchor_at(0.0), self.obstacle.anchor
        if not np.allclose(start, written, rtol=0.0, atol=1e-9):
            raise ValueError(f"the waypoints put the anchor at ({start[0]:.6g}, {start[1]:.6g}) m at t = 0, but the "
                             f"obstacle is written at ({written[0]:.6g}, {written[1]:.6g}) m: write it where it is "
                             f"at t = 0")

    def anchor_at(self, t_s) -> np.ndarray:
        """The anchor's position [m] at times ``t_s`` [s], shape ``t_s.shape + (2,)``."""
        t = np.asarray(t_s, dtype=float)
        if self.kind == "velocity":
            return self.obstacle.anchor + t[..., None] * np.asarray(self.velocity_mps)
        times, p = np.asarray(self.times_s), np.asarray(self.anchors_m)
        return np.stack([np.interp(t, times, p[:, 0]), np.interp(t, times, p[:, 1])], axis=-1)

    def at(self, t_s: float) -> Obstacle:
        """The obstacle where it is at time ``t_s`` [s] (``TypeError`` unless a number, ``ValueError`` unless
        finite)."""
        return self.obstacle.translated(self.anchor_at(check_time(t_s, "t_s")) - self.obstacle.anchor)

    @property
    def max_speed_mps(self) -> float:
        """The largest speed [m/s] the obstacle ever moves at (what a planner must allow for)."""
        if self.kind == "velocity":
            return float(np.hypot(*self.velocity_mps))
        steps = np.diff(np.asarray(self.anchors_m), axis=0)
        return float(np.max(np.hypot(*steps.T) / np.diff(self.times_s)))
