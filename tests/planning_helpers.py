"""Small helpers the planning tests share: a grown planner in one call, a space registered for one test."""

from __future__ import annotations

import contextlib

from scara.planning.prm import make_planner
from scara.planning.problem import make_problem
from scara.planning.registry import SPACES, register_space
from scara.planning.settings import DEFAULT_K, PRMSettings


def grown(scenario, n: int, *, seed=0, space: str = "hand", k: int = DEFAULT_K, sampler: str = "uniform",
          try_direct: bool = True, planner: str = "prm", **problem):
    """The planner ``planner`` on ``make_problem(scenario, space, **problem)``, grown to ``n`` samples from ``seed``."""
    return make_planner(make_problem(scenario, space, **problem), PRMSettings(n, k, sampler, try_direct, planner), seed)


def roadmap_of(scenario, n: int, **kwargs):
    """The roadmap of :func:`grown`."""
    return grown(scenario, n, **kwargs).roadmap


@contextlib.contextmanager
def registered_space(name: str, cls):
    """``cls`` registered under ``name`` for the ``with`` block, the registry as it was afterwards."""
    before = dict(SPACES)
    had_name = "name" in cls.__dict__
    old_name = cls.__dict__.get("name")
    try:
        yield register_space(name)(cls)
    finally:
        SPACES.clear()
        SPACES.update(before)
        if had_name:
            cls.name = old_name
        else:
            with contextlib.suppress(AttributeError):
                del cls.name


def path_collides(scenario, path, step_m: float = 1e-4) -> bool:
    """Independent of the segment tests: points at most ``step_m`` apart along the hand's polyline, tested by
    signed distance to each obstacle and distance from the base; True if any lies deeper than 1e-9 m inside an
    obstacle or out of reach."""
    import numpy as np

    from scara.geometry.polyline import densify

    pts = densify(np.asarray(path, dtype=float), step_m)
    depth = 0.0
    if scenario.obstacles:
        depth = max(depth, float(-np.min(scenario.clearance(pts))))
    r = np.hypot(*(pts - np.asarray(scenario.arm.base_xy_m)).T)
    depth = max(depth, float(np.max(scenario.arm.r_min_m - r)), float(np.max(r - scenario.arm.r_max_m)))
    return depth > 1e-9
