"""Contacts and clearances over the whole interval between the online loop's ticks.

An obstacle fast enough to cross the arm between two ticks must still show
in the record. The reference is independent of the library's geometry: the
arm and the circles in shapely, sampled densely over the interval (the arm
from the episode's moves, the circle from its velocity).
"""

import dataclasses

import numpy as np
import pytest
import shapely

import scara
from scara.geometry.obstacles import Circle
from scara.model.arm import forward_kinematics
from scara.online.simulate import CLEARANCE_TOL_M, OnlineSettings, simulate
from scara.world.moving import MovingObstacle

CROSSING = scara.load_scenario("circles_crossing")


def _with_circle(center, radius, velocity):
    return dataclasses.replace(CROSSING, moving=(MovingObstacle(Circle(center, radius), "velocity",
                                                                velocity_mps=velocity),))


def _arm_at(episode, t):
    """The arm's state at times ``t`` from the episode's moves (at rest between them)."""
    q = np.repeat(episode.log[["q1_rad", "q2_rad"]].to_numpy()[:1], len(t), axis=0) if episode.space == "joint" \
        else np.repeat(episode.log[["x_m", "y_m"]].to_numpy()[:1], len(t), axis=0)
    for m in episode.moves:  # in order: each move holds its end afterwards, until the next one starts
        after = t >= m.t0_s
        q[after] = m.at(t[after])
    return q


def _shapely_clearance(episode, t, fixed=False):
    """(len(t),) the clearance of the arm's body to the moving circle (and with ``fixed``, the least to it and the
    fixed circles), by shapely, at times ``t``."""
    sc, moving = episode.scenario, episode.scenario.moving[0]
    q = _arm_at(episode, t)
    if episode.space == "joint":
        base = np.broadcast_to(sc.arm.base_xy_m, q.shape)
        elbow = base + sc.arm.l1_m * np.column_stack([np.cos(q[:, 0]), np.sin(q[:, 0])])
        hand = forward_kinematics(q, sc.arm)
        body = shapely.linestrings(np.stack([base, elbow, hand], axis=1))
        radius = sc.link_radius_m
    else:
        body, radius = shapely.points(q), 0.0
    least = shapely.distance(shapely.points(moving.anchor_at(t)), body) - moving.obstacle.radius - radius
    for ob in sc.obstacles if fixed else ():
        least = np.minimum(least, shapely.distance(shapely.Point(ob.center), body) - ob.radius - radius)
    return least


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_a_fast_circle_through_the_arm_between_ticks_is_a_contact(space):
    # A circle of r = 0.05 m at 1000 m/s, down through the arm at rest at the start: 10 m between ticks.
    probe = simulate(CROSSING, space=space, n=300, max_time_s=0.01)
    x = probe.log["x_m"][0] if space == "hand" else 0.05  # over the hand, or over link 1
    sc = _with_circle((x, 1.2), 0.05, (0.0, -1000.0))
    episode = simulate(sc, space=space, n=300)
    dense_t = np.linspace(0.0, 0.01, 200_001)
    dense = _shapely_clearance(episode, dense_t)
    assert dense.min() < -0.01  # the reference: the circle crosses the arm inside the first interval ...
    ticks = _shapely_clearance(episode, episode.log["t_s"].to_numpy()[:2])
    assert np.all(ticks > 0.05)  # ... and at neither tick
    summary = episode.summary()
    assert not episode.log["contact"][:2].any()
    assert episode.log["contact_interval"][0]
    assert summary["contacts_between_ticks"] >= 1 and summary["contacts"] >= 1
    # The joint space's clearance is the distance to the obstacle (0 inside), the hand's a signed distance.
    assert summary["min_clearance_between_ticks_m"] <= (dense.min() if space == "hand" else 0.0) + 1e-9


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_least_clearance_between_ticks_brackets_a_dense_sampling(space):
    """At 1 Hz the crossing circle jumps 0.3 m per tick; the certified least clearance lies within
    CLEARANCE_TOL_M below the least of a dense sampling of the whole episode, and never above it."""
    episode = simulate(CROSSING, space=space, n=300, settings=OnlineSettings(rate_hz=1.0))
    t_end = float(episode.log["t_s"].iloc[-1])
    dense_t = np.linspace(0.0, t_end, 400_001)
    dense = _shapely_clearance(episode, dense_t, fixed=True).min()
    bound = episode.log["clearance_interval_m"].to_numpy()
    assert bound.min() <= dense + 1e-9  # a lower bound (shapely's distance to a circle's centre is exact)
    step = np.max(np.abs(np.diff(_arm_at(episode, dense_t), axis=0))) * 2 + 0.3 * t_end / 400_000
    assert bound.min() >= dense - CLEARANCE_TOL_M - step  # and a tight one
    assert bound.min() <= episode.log["clearance_m"].min()


def test_a_speed_bound_below_an_obstacles_speed_is_reported():
    episode = simulate(CROSSING, n=300, settings=OnlineSettings(speed_bound_mps=0.1))
    summary = episode.summary()
    assert summary["speed_bound_exceeded_by"] == ["moving0"]
    assert summary["obstacle_top_speed_mps"] == pytest.approx(0.3)
    assert "faster than the speed bound" in summary["warnings"][0]
    assert simulate(CROSSING, n=300).summary()["warnings"] == []
