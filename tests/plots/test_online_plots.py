"""The pictures of online episodes (scara.plots.online): small roadmaps (n = 300), short episodes."""

import math

import matplotlib
import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_rgb, to_rgba
from PIL import Image, ImageSequence

from scara.online.simulate import simulate
from scara.plots.online import (FLASH_COLOR, FLASH_S, OnlineFrames, clearance_figure, flashed, motion_time_figure,
                                online_gif, replay, update_histogram)
from scara.world.scenario import load_scenario

N = 300


@pytest.fixture(scope="module")
def crossing():
    """The crossing circle in the hand space, 3 s: it enters the map, blocks edges, the arm evades and waits."""
    return simulate(load_scenario("circles_crossing"), space="hand", n=N, max_time_s=3.0)


@pytest.fixture(scope="module")
def crossing_joint():
    return simulate(load_scenario("circles_crossing"), space="joint", n=N, max_time_s=1.5)


def test_gif_is_written_with_many_frames_in_real_time(crossing, tmp_path):
    """The frame delays read back with PIL sum to the episode's duration (its last tick's time) rounded to a
    centisecond, so within 0.5 cs of it, though Pillow merges identical frames."""
    duration_s = float(crossing.log["t_s"].iloc[-1])
    path, frames = online_gif(crossing, tmp_path / "online.gif", fps=10, dpi=50)
    assert path.is_file() and frames == math.ceil(round(100 * duration_s) / 10)  # 0 .. 3 s at 10 fps
    with Image.open(path) as im:
        assert im.format == "GIF"
        assert 1 < im.n_frames <= frames
        delays = [f.info["duration"] for f in ImageSequence.Iterator(im)]
    assert sum(delays) == 10 * round(100 * duration_s) and abs(sum(delays) / 1000 - duration_s) <= 0.005


def test_gif_default_size_is_legible(crossing):
    """5.2 in at 100 dpi (520 px wide), the legend and title 8 pt (11 px) or more."""
    frames = OnlineFrames(crossing, fps=2)
    fig = frames.figure
    assert frames[0].shape[1] == 520 and fig.dpi == 100
    ax = fig.axes[0]
    assert min(t.get_fontsize() for t in (*ax.get_legend().get_texts(), ax.title)) * fig.dpi / 72 >= 11


def test_gif_joint_space(crossing_joint, tmp_path):
    path, frames = online_gif(crossing_joint, tmp_path / "joint.gif", fps=5, dpi=40)
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames > 1
        delays = [f.info["duration"] for f in ImageSequence.Iterator(im)]
    assert sum(delays) == 10 * round(100 * float(crossing_joint.log["t_s"].iloc[-1]))


@pytest.mark.parametrize("bad", [dict(fps=0), dict(max_frames=0)])
def test_gif_rejects_bad_arguments(crossing, tmp_path, bad):
    with pytest.raises(ValueError):
        online_gif(crossing, tmp_path / "x.gif", **bad)


def test_gif_rejects_other_suffixes(crossing, tmp_path):
    with pytest.raises(ValueError, match=r"\.gif"):
        online_gif(crossing, tmp_path / "x.png")


@pytest.mark.parametrize("which", ["crossing", "crossing_joint"])
def test_replay_follows_the_log(which, request):
    """The replayed blocked sets have the log's sizes and are what the roadmap's update gives at that tick, the
    roadmap's flags are left alone, and whenever the arm starts a plan edge, the replayed plan starts at the node
    it arrives at, joined by a roadmap edge to the node it leaves."""
    ep = request.getfixturevalue(which)
    before = ep.roadmap.blocked.copy()
    blocked, plans = replay(ep, np.arange(len(ep.log)))
    assert np.array_equal(ep.roadmap.blocked, before)
    assert [len(b) for b in blocked] == ep.log["blocked"].tolist()
    states = ep.log[["x_m", "y_m"] if ep.space == "hand" else ["q1_rad", "q2_rad"]].to_numpy()
    node = {tuple(q): i for i, q in enumerate(ep.roadmap.states.tolist())}
    state, moving = ep.log["state"].to_numpy(), ep.log["moving"].to_numpy()
    starts = [i for i in range(len(ep.log)) if state[i] == "moving" and not moving[i]]
    assert starts, "the episode should start at least one plan edge"
    for i in starts:
        assert plans[i] is not None and len(plans[i]) >= 1
        assert plans[i][0] in ep.roadmap.neighbours(node[tuple(states[i])])
        arrival = next((j for j in range(i + 1, len(ep.log)) if tuple(states[j]) in node), None)
        if arrival is not None:  # None: the episode ended on the way
            assert node[tuple(states[arrival])] == plans[i][0]
    # The record's blocked sets against the update itself, run again where the obstacles were (a second derivation).
    margin = ep.speed_bound_mps * ep.settings.horizon_s
    for i in range(0, len(ep.log), 17):
        ep.roadmap.update([m.at(float(ep.log["t_s"].iloc[i])) for m in ep.scenario.moving], margin)
        assert np.array_equal(np.flatnonzero(ep.roadmap.blocked), blocked[i])
    ep.roadmap.blocked = before


def test_replay_rejects_ticks_outside_the_log(crossing):
    with pytest.raises(ValueError):
        replay(crossing, [len(crossing.log)])


def test_flash_frame_draws_the_flashed_edges(crossing):
    """A frame within FLASH_S of a flash draws exactly those edges, in the flash colour, and its pixels show it;
    a frame with no flash in its window draws none."""
    frames = OnlineFrames(crossing, fps=20, dpi=60)
    with_flash = [j for j, k in enumerate(frames.ticks) if len(flashed(crossing, int(k)))]
    without = [j for j, k in enumerate(frames.ticks) if not len(flashed(crossing, int(k)))]
    assert with_flash and without
    flash = frames.artists["flash"]
    red = np.array(to_rgb(FLASH_COLOR)) * 255

    def red_pixels(image):
        return int(np.count_nonzero(np.all(np.abs(image.astype(float) - red) < 30, axis=-1)))

    j = with_flash[0]
    image = frames.render(j)
    ids = flashed(crossing, int(frames.ticks[j]))
    assert len(flash.get_segments()) == len(ids)
    assert np.allclose(flash.get_colors()[0], to_rgba(FLASH_COLOR))
    assert all(np.allclose(seg, frames.traces[i]) for seg, i in zip(flash.get_segments(), ids))
    assert red_pixels(image) > 20
    quiet = frames.render(without[0])
    assert len(flash.get_segments()) == 0
    assert red_pixels(quiet) == 0


def test_flash_window(crossing):
    """flashed() gathers the edges that became blocked at ticks in (tick - FLASH_S, tick]."""
    first = min(crossing.flashes)
    span = int(round(FLASH_S * crossing.settings.rate_hz))
    assert len(flashed(crossing, first - 1)) == 0
    for tick in (first, first + span - 1):
        assert set(crossing.flashes[first]) <= set(flashed(crossing, tick))
    assert set(flashed(crossing, first + span)) == set(np.concatenate(
        [ids for k, ids in crossing.flashes.items() if first < k <= first + span] or [np.empty(0, int)]))


def test_clearance_figure(crossing, crossing_joint):
    fig = clearance_figure({"hand": crossing, "joint": crossing_joint}, pyplot=False)
    axes = fig.get_axes()
    assert len(axes) == 2
    for ax in axes:
        labels = [line.get_label() for line in ax.get_lines()]
        assert "to moving obstacle 0" in labels and "overall (every obstacle)" in labels
        assert any(np.allclose(line.get_ydata(), 0.0) for line in ax.get_lines())  # 0 is marked
    # the hand-space episode waits or evades within its 3 s: something is shaded
    assert axes[0].collections


def test_update_histogram(crossing, crossing_joint):
    fig = update_histogram([crossing, crossing_joint], pyplot=False)
    axes = fig.get_axes()
    assert len(axes) == 2 and all(ax.get_xscale() == "log" for ax in axes)
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert any(t.startswith("update: median") for t in labels) and any(t.startswith("lookup") for t in labels)


def test_motion_time_figure():
    table = pd.DataFrame({"case": ["a", "b"], "online_s": [12.0, 11.0], "frozen_s": [7.0, 7.0],
                          "wait_s": [3.0, 4.0]})
    fig = motion_time_figure(table, pyplot=False)
    (ax,) = fig.get_axes()
    assert len(ax.patches) == 6  # frozen, online and waiting, per case
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "b"]


def test_no_pyplot_figures_left_open(crossing, tmp_path):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    online_gif(crossing, tmp_path / "a.gif", fps=2, dpi=30)
    clearance_figure([crossing], pyplot=False)
    assert plt.get_fignums() == before
    assert matplotlib.get_backend()  # untouched, whatever it is
