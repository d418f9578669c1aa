"""Notebook 07's figures and GIFs (scara.plots.whole_arm) from its comparison (scara.replication.whole_arm), small."""

import io

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

from scara.plots import whole_arm as wp
from scara.replication.whole_arm import compare_spaces
from scara.world.scenario import load_scenario

CELLS = 64


@pytest.fixture(scope="module")
def squares():
    """The squares map at n = 300: its whole-arm base differs from the hand-space base (two C-space figures)."""
    return compare_spaces(load_scenario("squares"), n=300, seed=0, cells=CELLS)


def test_figures_are_bare_and_named(squares):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    assert squares.hand.result.found and squares.joint.result.found and not squares.same_base
    cspace = wp.cspace_figures(squares, pyplot=False)
    assert list(cspace) == ["whole_arm_b_cspace_squares.png", "whole_arm_b_cspace_squares_hand_base.png"]
    figs = [wp.hand_only_figure(squares, pyplot=False), *cspace.values(), wp.joint_path_figure(squares, pyplot=False),
            wp.motions_figure(squares, pyplot=False)]
    for fig in figs:
        assert isinstance(fig, Figure)
        fig.savefig(io.BytesIO(), format="png", dpi=30)
    assert plt.get_fignums() == before


def test_cspace_box_puts_the_figure_cells_on_the_reference_cells(squares):
    """The figure's cell centres (scara.plots.arm.cspace_centres of the box) are the reference's own cell centres."""
    from scara.plots.arm import cspace_centres

    ref = squares.reference
    lower, upper = wp.cspace_box(ref)
    for drawn, own in zip(cspace_centres(lower, upper, ref.free.shape), ref.centres_rad()):
        np.testing.assert_allclose(drawn, own, atol=1e-12)


def test_gifs_last_as_long_as_the_longer_motion(squares, tmp_path):
    """anim_squares_joint.gif lasts the longer of both motions, anim_squares_hand.gif the hand-only one, each the
    duration rounded to a centisecond (so within 0.5 cs), read back from the files with PIL."""
    lines = wp.comparison_gifs(squares, tmp_path, fps=5, dpi=30)
    assert [line.split(":")[0] for line in lines] == ["anim_squares_joint.gif", "anim_squares_hand.gif"]
    hand_s, joint_s = squares.hand.trajectory.duration_s, squares.joint.trajectory.duration_s
    for name, duration_s in (("joint", max(hand_s, joint_s)), ("hand", hand_s)):
        with Image.open(tmp_path / f"anim_squares_{name}.gif") as im:
            total_ms = sum(f.info["duration"] for f in ImageSequence.Iterator(im))
        assert total_ms == 10 * round(100 * duration_s) and abs(total_ms / 1000 - duration_s) <= 0.005
