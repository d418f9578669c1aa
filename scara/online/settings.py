"""The online loop's settings, in a module of their own so that the command line reads their defaults without
loading the online code."""

from __future__ import annotations

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class OnlineSettings:
    """The online loop's settings (:mod:`scara.online.simulate`); ``None`` means the default named beside it.

    ``speed_max``, ``accel_max``: the arm's limits along an edge, [m/s] and
    [m/s^2] for the hand, [rad/s] and [rad/s^2] per joint for the whole arm
    (default: the space's ``move_limits``, :data:`scara.online.simulate.ONLINE_LIMITS`).
    ``speed_bound_mps``: what the planner assumes of the obstacles' speed
    (default: the fastest moving obstacle's top speed). ``horizon_s``: the
    planning horizon; edges within ``speed_bound_mps * horizon_s`` of an
    obstacle are blocked for the search. ``threat_s``: an arm at rest moves
    away from an obstacle heading for it within this time (:mod:`scara.online.simulate`).
    ``max_time_s``: the episode stops there if the goal is not reached.
    """

    rate_hz: float = 100.0
    horizon_s: float = 0.5
    threat_s: float = 1.0
    max_time_s: float = 60.0
    speed_max: float | None = None
    accel_max: float | None = None
    speed_bound_mps: float | None = None

    def __post_init__(self) -> None:
        for name in ("rate_hz", "horizon_s", "threat_s", "max_time_s", "speed_max", "accel_max", "speed_bound_mps"):
            value = getattr(self, name)
            if value is None and name in ("speed_max", "accel_max", "speed_bound_mps"):
                continue
            positive = name != "speed_bound_mps"
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value < 0 or (positive and value == 0):
                raise ValueError(f"{name} must be a {'positive' if positive else 'non-negative'} finite number, "
                                 f"got {value!r}")
