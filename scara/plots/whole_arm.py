"""Figures and GIFs of notebook 07: one map's hand-only plan beside its whole-arm plan, and its base study.

Each function draws what :mod:`scara.replication.whole_arm` computed: a
``comparison`` is a :class:`scara.replication.whole_arm.SpaceComparison`
(both plans, their motions and the joint-space grids), a ``study`` a
:class:`scara.replication.whole_arm.BaseStudy`. The drawing itself is
:mod:`scara.plots.arm`'s (snapshots, C-space, joint motions, base heat map)
and :mod:`scara.plots.animation`'s (the GIFs); here are the panels, titles
and file names of the notebook's figures (a)-(f).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .animation import animate_arms, samples
from .arm import arm_snapshots_figure, base_heatmap_figure, cspace_figure, joint_motion_figure


def roadmap_edges(result) -> np.ndarray:
    """The accepted roadmap edges of a plan result as pairs of configurations (E, 2, 2) [rad]."""
    c, pts = result.roadmap.candidates, result.roadmap.points
    return np.stack([pts[c.a[c.ok]], pts[c.b[c.ok]]], axis=1)


def cspace_box(reference) -> tuple[np.ndarray, np.ndarray]:
    """``lower_rad``, ``upper_rad`` for :func:`scara.plots.arm.cspace_figure` of a reference's ``free`` grid.

    The reference's cell ``i`` is centred at ``lower + (i + 1/2) h``; the
    figure puts cell ``i`` at ``lower + i h``: the box is shifted by half a cell.
    """
    h = np.asarray(reference.resolution_rad)
    lower = np.asarray(reference.lower_rad) + h / 2
    return lower, lower + h * reference.cells


def hand_only_figure(comparison, *, pyplot: bool = True):
    """(a) Snapshots of the hand-only plan's arm, red where inside."""
    p = comparison.hand
    q = samples(p.trajectory)[1]
    return arm_snapshots_figure(p.scenario, q, title=f"{comparison.name}: the hand-only plan as an arm (elbow down)\n"
                                f"a link inside an obstacle {100 * p.intrusion.fraction_of_time:.0f} % of the time",
                                n_snapshots=12, hand_path=p.result.path, pyplot=pyplot)


def cspace_figures(comparison, *, pyplot: bool = True) -> dict:
    """(b) File name -> figure: the C-space at the whole-arm base with the roadmap and path (and the hand-only
    curve where the bases coincide); where they differ, a second one at the hand-space base with the curve."""
    name, curve = comparison.name, comparison.hand_curve_rad()
    lower, upper = cspace_box(comparison.reference)
    figures = {f"whole_arm_b_cspace_{name}.png": cspace_figure(
        comparison.reference.free, lower_rad=lower, upper_rad=upper, roadmap_edges=roadmap_edges(comparison.joint.result),
        path=comparison.joint.result.path, hand_only_curve=curve if comparison.same_base else None, pyplot=pyplot,
        periodic=comparison.reference.topology == "torus",
        title=f"{name}: C-space at the whole-arm base {comparison.joint.scenario.arm.base_xy_m}")}
    if not comparison.same_base:
        grid = comparison.at_hand_base
        lower, upper = cspace_box(grid)
        figures[f"whole_arm_b_cspace_{name}_hand_base.png"] = cspace_figure(
            grid.free, lower_rad=lower, upper_rad=upper, hand_only_curve=curve, pyplot=pyplot,
            periodic=grid.topology == "torus",
            title=f"{name}: C-space at the hand-space base {comparison.scenario.arm.base_xy_m}")
    return figures


def joint_path_figure(comparison, *, pyplot: bool = True):
    """(c) Snapshots of the whole-arm plan's arm."""
    p = comparison.joint
    q = samples(p.trajectory)[1]
    return arm_snapshots_figure(p.scenario, q, title=f"{comparison.name}: the whole-arm plan ({p.result.start_branch} "
                                f"to {p.result.goal_branch})\na link inside an obstacle "
                                f"{100 * p.intrusion.fraction_of_time:.0f} % of the time", n_snapshots=12,
                                pyplot=pyplot)


def motions_figure(comparison, *, pyplot: bool = True):
    """(d) Joint angles, speeds, accelerations and torques of both motions, side by side (vertical gravity)."""
    panels = [(p.label, p.trajectory.table()) for p in (comparison.hand, comparison.joint)]
    return joint_motion_figure(panels, pyplot=pyplot,
                               title=f"{comparison.name}: hand-only plan against whole-arm plan (vertical gravity)")


def bases_figure(study, *, pyplot: bool = True):
    """(e) The base study's cost heat map with the chosen whole-arm base and the hand-space base."""
    sc = study.scenario
    fig = base_heatmap_figure(study.table, sc, chosen_xy_m=study.chosen.base_xy_m, pyplot=pyplot,
                              title=f"{sc.name}: whole-arm motion cost [rad] by base position")
    ax = fig.axes[0]
    ax.plot(*sc.arm.base_xy_m, "s", color="tab:blue", markersize=7, label="hand-space base", zorder=9)
    ax.legend(loc="lower left", fontsize=7)
    return fig


def comparison_gifs(comparison, out_dir, fps: float = 10, **options) -> list[str]:
    """(f) ``anim_<map>_joint.gif`` (both plans side by side) and ``anim_<map>_hand.gif`` (the hand-only plan) in
    ``out_dir`` (:func:`scara.plots.animation.animate_arms`, ``options`` passed on); one line per GIF."""
    both = comparison.animation_panels()
    lines = []
    for suffix, panels in (("joint", both), ("hand", both[:1])):
        path, frames = animate_arms(comparison.scenario, panels,
                                    Path(out_dir) / f"anim_{comparison.name}_{suffix}.gif", fps=fps, **options)
        lines.append(f"{path.name}: {frames} frames")
    return lines


__all__ = ["bases_figure", "comparison_gifs", "cspace_box", "cspace_figures", "hand_only_figure", "joint_path_figure",
           "motions_figure", "roadmap_edges"]
