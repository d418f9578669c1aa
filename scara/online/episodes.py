"""Random episodes: the paper's maps with circles that cross them in straight lines, for the episode table.

Each episode adds :data:`N_CIRCLES` moving circles to a map's fixed
obstacles, drawn from one seed (:func:`random_crossings`):

* radius uniform in :data:`RADIUS_RANGE_M`;
* a start on the circle of radius :data:`RING_M` around the centre of the
  map's bounds (outside the bounds and the arm's start, so nothing touches
  the arm at ``t = 0``), at a uniform angle;
* a straight line through a point drawn uniformly in the bounds, at a speed
  uniform in ``[SPEED_MIN_MPS, speed_max_mps]`` ("up to" the set's speed);
* a delay uniform in ``[0, DELAY_MAX_S]`` before it sets off, so that the
  circles arrive at different times; it then crosses the whole ring, runs
  on :data:`RUN_ON_M` beyond it and stops there, far outside the map.

The motions are timed waypoints (:class:`scara.world.moving.MovingObstacle`),
so an episode is a :class:`~scara.world.scenario.Scenario` like any other,
and the same seed gives the same episode on any machine.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._arrays import check_seed
from ..geometry.links import segments_distance
from ..geometry.obstacles import Circle
from ..world.moving import MovingObstacle

N_CIRCLES = 3
RADIUS_RANGE_M = (0.03, 0.08)
#: The start ring's radius [m] around the bounds' centre: the paper's bounds are 0.8 m square (half-diagonal
#: 0.57 m), so a circle of the largest radius starting on the ring lies wholly outside them.
RING_M = 0.8
SPEED_MIN_MPS = 0.1
DELAY_MAX_S = 6.0
#: How far past the ring a circle runs on before it stops [m]: far enough that a planner which assumes it may
#: still move at the speed bound leaves the map alone.
RUN_ON_M = 3.0


def random_crossings(scenario, seed: int, speed_max_mps: float, n_circles: int = N_CIRCLES):
    """``scenario`` with ``n_circles`` random crossing circles as its moving obstacles (the module docstring)."""
    check_seed(seed)
    if not speed_max_mps >= SPEED_MIN_MPS:
        raise ValueError(f"speed_max_mps must be at least {SPEED_MIN_MPS} m/s, got {speed_max_mps!r}")
    rng = np.random.default_rng(seed)
    b = scenario.bounds
    centre = np.array([(b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2])
    moving = []
    for _ in range(n_circles):
        radius = float(rng.uniform(*RADIUS_RANGE_M))
        angle = float(rng.uniform(0.0, 2.0 * np.pi))
        start = centre + RING_M * np.array([np.cos(angle), np.sin(angle)])
        through = np.array([rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)])
        speed = float(rng.uniform(SPEED_MIN_MPS, speed_max_mps))
        delay = float(rng.uniform(0.0, DELAY_MAX_S))
        direction = (through - start) / np.linalg.norm(through - start)
        # The chord of the ring along this line: from the start to the far side, 2 R cos(angle to the centre).
        chord = 2.0 * float(np.dot(centre - start, direction))
        end = start + (chord + RUN_ON_M) * direction
        times = (0.0, delay, delay + (chord + RUN_ON_M) / speed)
        anchors = (tuple(start), tuple(start), tuple(end))
        moving.append(MovingObstacle(Circle(tuple(start), radius), "waypoints", times_s=times, anchors_m=anchors))
    return dataclasses.replace(scenario, name=f"{scenario.name}_random{seed}", moving=tuple(moving))


def sweeps_base(scenario, t_max_s: float) -> bool:
    """Does a moving obstacle of ``scenario`` cover the arm's base point within ``[0, t_max_s]``?

    In the whole-arm model every configuration holds the base (link 1
    starts there), so an obstacle that passes over it meets the arm whatever
    the arm does: such a contact cannot be avoided, only counted. The base is
    grown by the scenario's link radius. Exact for the piecewise linear
    motions (:class:`~scara.world.moving.MovingObstacle`): the obstacle
    translates, so it covers the base at ``t`` if the base, moved back by the
    obstacle's displacement, lies in its shape at ``t = 0``; those points form
    a polyline (its corners at the waypoints' times), checked against the
    shape in closed form (:func:`scara.geometry.links.segments_distance`).
    """
    base = np.asarray(scenario.arm.base_xy_m, dtype=float)
    for m in scenario.moving:
        times = np.unique(np.clip(np.concatenate([[0.0, t_max_s], np.asarray(m.times_s, dtype=float)]), 0.0, t_max_s))
        back = base - (m.anchor_at(times) - m.anchor_at(0.0))
        if len(back) == 1:
            back = np.vstack([back, back])
        if np.any(segments_distance(back[:-1], back[1:], m.obstacle) <= scenario.link_radius_m):
            return True
    return False


def frozen(scenario):
    """``scenario`` with every moving obstacle held where it is at ``t = 0`` (the comparison without motion)."""
    held = tuple(MovingObstacle(m.at(0.0), "velocity", velocity_mps=(0.0, 0.0)) for m in scenario.moving)
    return dataclasses.replace(scenario, moving=held)
