"""Inputs that cannot work are refused at once, in words that say what is wrong and name the field."""

import dataclasses
import re

import numpy as np
import pytest

import scara
from scara.motion.trajectory import MAX_TABLE_SAMPLES, MIN_SAMPLES_PER_EDGE
from scara.online.simulate import MotionlessObstacleError, build_online
from scara.paths import SCENARIOS


def _variant(tmp_path, name, edit):
    text = edit((SCENARIOS / f"{name}.toml").read_text())
    path = tmp_path / f"{name}_variant.toml"
    path.write_text(text)
    return path


def test_bounds_without_a_finite_area_are_refused_by_name(tmp_path):
    path = _variant(tmp_path, "circles", lambda t: t.replace("x = [0.0, 0.8]", "x = [-1e300, 1e300]")
                    .replace("y = [0.0, 0.8]", "y = [-1e300, 1e300]"))
    with pytest.raises(scara.ScenarioError, match=r"bounds: .*no finite area"):
        scara.load_scenario(path)


def test_bounds_far_larger_than_the_reach_are_refused_by_name(tmp_path):
    path = _variant(tmp_path, "circles", lambda t: t.replace("x = [0.0, 0.8]", "x = [-1e4, 1e4]")
                    .replace("y = [0.0, 0.8]", "y = [-1e4, 1e4]"))
    with pytest.raises(scara.ScenarioError, match=r"bounds: .*too large for the arm"):
        scara.load_scenario(path)


def test_bounds_the_reach_covers_enough_of_still_plan(tmp_path):
    # 2000 m by 0.8 m: the reach covers 6.5e-4 of it, enough to sample (about 1500 draws per reachable point).
    path = _variant(tmp_path, "circles", lambda t: t.replace("x = [0.0, 0.8]", "x = [-1e3, 1e3]"))
    assert scara.plan(scara.load_scenario(path), 50, seed=0).n_nodes >= 50


def test_a_whole_arm_base_out_of_reach_names_the_field(tmp_path):
    def far(text):
        head, tail = text.split("[base.whole_arm]", 1)
        return head + "[base.whole_arm]" + re.sub(r"position = \[[^\]]*\]", "position = [3.0, 3.0]", tail, count=1)

    with pytest.raises(scara.ScenarioError, match=r"base\.whole_arm\.position: .*out of the start's reach"):
        scara.load_scenario(_variant(tmp_path, "circles", far))


def test_a_motionless_moving_circle_over_the_base_is_refused_as_a_fixed_one(tmp_path):
    def still(text):
        head, tail = text.split("[[moving]]", 1)
        return head + ('[[moving]]\ntype = "circle"\ncenter = [-0.05, 0.4]\nradius = 0.03\n'
                       'velocity = [0.0, 0.0]\n')

    moving = scara.load_scenario(_variant(tmp_path, "circles_crossing", still))
    fixed = dataclasses.replace(moving, obstacles=moving.obstacles + (moving.moving[0].obstacle,), moving=())
    with pytest.raises(scara.BaseInObstacleError) as as_fixed:
        scara.make_problem(fixed, "joint")
    with pytest.raises(MotionlessObstacleError) as as_moving:  # before any roadmap is built
        build_online(moving, "joint", n=10**6)
    assert isinstance(as_moving.value, ValueError)
    # The same words, naming the moving obstacle instead of a fixed one.
    assert str(as_moving.value) == str(as_fixed.value).replace("obstacles[2]", "moving[0] (which never moves)")
    # A moving circle that does move is not refused, nor a motionless one in the hand space (no base there).
    build_online(moving, "hand", n=50)


@pytest.mark.parametrize("rate_hz", [1e-6, 1e-3, 1.0, 1e3, 1e9])
def test_sample_rate_messages_give_a_rate_that_works(rate_hz):
    """Whenever a rate is refused, the rate the message names is accepted (or no rate fits, and it says so)."""
    result = scara.plan("circles", 100, seed=0)
    for duration_s in (1e-3, 10.0, 1e6, 1e9):
        traj = result.trajectory(duration_s=duration_s)
        try:
            traj.sample_times(rate_hz)
        except ValueError as exc:
            text = str(exc)
            found = re.search(r"must be at (?:most|least) ([0-9.e+-]+) Hz", text)
            if "no rate_hz fits" in text:
                shortest = float(np.min(np.diff(traj.times_s)))
                assert MIN_SAMPLES_PER_EDGE / shortest > (MAX_TABLE_SAMPLES - 2) / traj.duration_s
                continue
            assert found, text
            advised = float(found.group(1))
            assert advised != rate_hz
            assert len(traj.sample_times(advised)) <= MAX_TABLE_SAMPLES
