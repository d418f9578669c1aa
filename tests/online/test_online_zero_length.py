"""An online episode whose start is its goal: the arm is there at once, as ``plan`` finds a path of length 0."""

import dataclasses

import numpy as np
import pytest

import scara
from scara.online.simulate import simulate


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_start_at_goal_is_an_episode_of_zero_length(space):
    crossing = scara.load_scenario("circles_crossing")
    same = dataclasses.replace(crossing, goal=crossing.start)
    planned = scara.plan(same, 200, seed=0, space=space)
    assert planned.found and planned.cost == pytest.approx(0.0, abs=1e-12)
    episode = simulate(same, space=space, n=200)
    summary = episode.summary()
    assert summary["reached_goal"] and summary["time_to_goal_s"] == 0.0
    assert episode.moves == [] and summary["contacts"] == 0
    # The arm never left the start: the hand is logged there, and the clearance is that of the start.
    np.testing.assert_allclose(episode.log[["x_m", "y_m"]].to_numpy(), [same.start] * len(episode.log), atol=1e-9)
    assert np.isfinite(summary["min_clearance_m"]) and summary["min_clearance_m"] > 0
