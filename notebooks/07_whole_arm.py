# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 7. The whole arm, not just the hand
#
# Beyond the paper. The paper plans for the hand as a point (section 3.2),
# and so do notebooks 2-5. A real arm has links, and this notebook shows
# where they go: first along the paper's hand-only plans, then along plans
# made in joint space for the whole arm (`scara.plan(..., space="joint")`),
# whose every edge is certified collision free for both links by
# conservative advancement (`scara.planning.joint_edges`, where the bound
# and its proof are written out).
#
# * (a) the hand-only plan drawn as an arm, with the parts of the links
#   inside obstacles in red, and how long and how deep they are inside;
# * (b) the configuration space: C-obstacles on the torus, the joint-space
#   roadmap and path, and the hand-only plan's joint curve;
# * (c) the joint-space path in the workspace;
# * (d) joint angles, speeds, accelerations and torques of both motions;
# * the joint-space PRM against a grid reference (1024 x 1024 cells);
# * (e) where the base should stand for the whole arm (heat maps);
# * (f) animations of both plans side by side.
#
# Seeds: every PRM run is seeded by its own seed (`FIGURE_SEED` = 0 for the
# figures, 0-19 for the ratio table). Sizes: n = 1000, the benchmark's.
# The computations live in `scara.replication.whole_arm`,
# `scara.planning.joint_reference` and `scara.planning.whole_arm_base`.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import scara
from scara.animation import animate_arms
from scara.arm_plots import arm_snapshots_figure, base_heatmap_figure, cspace_figure, joint_motion_figure
from scara.paths import results_dir
from scara.planning.joint_reference import joint_reference
from scara.planning.whole_arm_base import base_study, place_whole_arm_base
from scara.replication.experiments import FIGURE_SEED, save_figure, save_table
from scara.replication.whole_arm import (FIGURE_N, REFERENCE_CELLS, animation_panels, cspace_box, hand_only_joint_curve,
                                         intrusion_table, motion_table, plan_in_space, reference_ratios, roadmap_edges,
                                         samples)

MAPS = ("circles", "squares")
scenarios = {name: scara.load_scenario(name) for name in MAPS}
for name, sc in scenarios.items():
    print(f"{name}: hand-space base {sc.arm.base_xy_m}, whole-arm base {sc.for_whole_arm().arm.base_xy_m}")

# %% [markdown]
# ## (a) The hand-only plan, drawn as an arm
#
# The paper's plans (n = 1000, exact hand edges, seed `FIGURE_SEED`), timed
# as in notebooks 3-4 (the hand on the checked polyline, rest at every
# corner), with the joints by inverse kinematics on either elbow branch.
# Sampled at 1 kHz: the share of the motion time during which a link meets
# an obstacle's interior, for each link, and the largest length of link
# inside obstacles at one instant (`scara.motion.link_intrusion`).

# %%
intrusion = intrusion_table(scenarios.values(), n=FIGURE_N, seed=FIGURE_SEED)
save_table(intrusion, "whole_arm_intrusion")
intrusion.round(3)

# %%
assert (intrusion["fraction_of_time"] > 0.3).all()  # on every map and branch the links cross obstacles
assert intrusion.query("map == 'squares' and elbow == 'down'")["fraction_of_time"].iloc[0] > 0.99
assert (intrusion["max_inside_length_m"] > 0.25).all()

# %%
plans = {name: {space: plan_in_space(sc, space, FIGURE_N, seed=FIGURE_SEED) for space in ("hand", "joint")}
         for name, sc in scenarios.items()}
for name in MAPS:
    p = plans[name]["hand"]
    t, q, hand = samples(p.trajectory)
    fig = arm_snapshots_figure(p.scenario, q, title=f"{name}: the hand-only plan as an arm (elbow down)\n"
                                   f"a link inside an obstacle {100 * p.intrusion.fraction_of_time:.0f} % of the time",
                                   n_snapshots=12, hand_path=p.result.path)
    save_figure(fig, f"whole_arm_a_hand_only_{name}.png")
    plt.show()

# %% [markdown]
# ## (b) The configuration space
#
# The C-obstacles of the whole arm on the torus (q1, q2 in degrees; free in
# white), from the joint-space reference's grid of 1024 x 1024 cells. Over
# them: the joint-space roadmap (n = 1000, certified edges), its path, and
# the hand-only plan's joint curve. On the circles map both plans use the
# same base; on the squares map the whole-arm base differs (section (e)),
# so the hand-only curve is drawn over the C-obstacles of its own base.

# %%
references = {name: joint_reference(sc.for_whole_arm(), REFERENCE_CELLS) for name, sc in scenarios.items()}
for name, sc in scenarios.items():
    hand, joint = plans[name]["hand"], plans[name]["joint"]
    ref = references[name]
    lower, upper = cspace_box(ref)
    same_base = hand.scenario.arm.base_xy_m == joint.scenario.arm.base_xy_m
    curve = hand_only_joint_curve(hand.trajectory)
    fig = cspace_figure(ref.free, lower_rad=lower, upper_rad=upper, roadmap_edges=roadmap_edges(joint.result),
                            path=joint.result.path, hand_only_curve=curve if same_base else None,
                            title=f"{name}: C-space at the whole-arm base {joint.scenario.arm.base_xy_m}")
    save_figure(fig, f"whole_arm_b_cspace_{name}.png")
    plt.show()
    if not same_base:
        at_hand = joint_reference(sc, REFERENCE_CELLS)
        lower, upper = cspace_box(at_hand)
        fig = cspace_figure(at_hand.free, lower_rad=lower, upper_rad=upper, hand_only_curve=curve,
                                title=f"{name}: C-space at the hand-space base {sc.arm.base_xy_m}")
        save_figure(fig, f"whole_arm_b_cspace_{name}_hand_base.png")
        plt.show()
    inside = ~ref.free if same_base else ~at_hand.free
    cell = np.floor((curve - lower) / ((upper - lower) / ref.cells)).astype(int) % ref.cells
    print(f"{name}: the hand-only joint curve lies in C-obstacle cells for "
          f"{100 * inside[cell[:, 0], cell[:, 1]].mean():.1f} % of its samples")

# %% [markdown]
# ## (c) The joint-space path in the workspace

# %%
for name in MAPS:
    p = plans[name]["joint"]
    t, q, hand = samples(p.trajectory)
    fig = arm_snapshots_figure(p.scenario, q, title=f"{name}: the whole-arm plan ({p.result.start_branch} to "
                                   f"{p.result.goal_branch})\na link inside an obstacle "
                                   f"{100 * p.intrusion.fraction_of_time:.0f} % of the time", n_snapshots=12)
    save_figure(fig, f"whole_arm_c_joint_path_{name}.png")
    plt.show()

# %%
for name in MAPS:
    assert plans[name]["joint"].result.found and plans[name]["joint"].intrusion.fraction_of_time == 0.0

# %% [markdown]
# ## (d) Joint motion and torques, both plans
#
# Both motions rest at every corner with quintic rest-to-rest edges: the
# hand-only plan under the hand limits (0.25 m/s, 1 m/s^2), the whole-arm
# plan straight along its certified joint edges under the joint limits
# (1 rad/s, 5 rad/s^2, the order of the hand-only motions' own peaks; see
# `scara.motion.trajectory`). Torques under the published vertical gravity
# in the figures; the table gives both gravity choices.

# %%
motions = motion_table([plans[name][space] for name in MAPS for space in ("hand", "joint")])
save_table(motions, "whole_arm_motion")
motions.round(3)

# %%
for name in MAPS:
    panels = [(plans[name][s].label, plans[name][s].trajectory.table()) for s in ("hand", "joint")]
    fig = joint_motion_figure(panels, title=f"{name}: hand-only plan against whole-arm plan (vertical gravity)")
    save_figure(fig, f"whole_arm_d_motion_{name}.png")
    plt.show()

# %% [markdown]
# ## The joint-space PRM against the grid reference
#
# The reference (`scara.planning.joint_reference`) is the shortest path on a
# 1024 x 1024 torus grid, 16-connected, each cell's centre valid and each
# move certified by the same bound as the PRM's edges. Its cost is an upper
# bound on the optimum up to the grid's resolution: a 16-connected path may
# be up to 2.75 % longer than a straight line. The ratios are PRM cost
# (joint-space Euclidean length, rad) over the reference's, over 20 seeds.

# %%
ratios = pd.concat(
    [reference_ratios(sc.for_whole_arm(), references[name]) for name, sc in scenarios.items()], ignore_index=True)
save_table(ratios, "whole_arm_reference_ratios")
ratios.round(4)

# %%
assert (ratios["found"] == "20/20").all()
assert (ratios["ratio_min"] > 1 / ratios["grid_factor"]).all()  # no PRM path beats the grid by more than its resolution

# %% [markdown]
# ## (e) Where the base should stand for the whole arm
#
# For every base on a 2.5 cm grid (x and y in [-0.5, 1.3] m) in reach of
# the start and the goal and at least 5 cm clear of every obstacle, the
# reference on a coarser grid (256 x 256 cells, 1.41 deg) says whether a
# whole-arm motion exists and what it costs. The rule
# (`scara.planning.whole_arm_base`): the cheapest, where costs within the
# grid's resolution tie and ties go to the base nearest the hand-space base;
# checked at 1024 x 1024. Its result is the scenario file's
# `[base.whole_arm]`, which this cell checks.

# %%
for name, sc in scenarios.items():
    table = base_study(sc)
    table.to_csv(results_dir() / f"whole_arm_bases_{name}.csv", index=False)  # 2209 rows: CSV only
    chosen = place_whole_arm_base(sc, table=table)
    assert chosen.base_xy_m == sc.whole_arm_base_xy_m, (chosen.base_xy_m, sc.whole_arm_base_xy_m)
    run = table[table.reachable & table.clear]
    print(f"{name}: {int(table.reachable.sum())} bases in reach, {len(run)} clear, {int(run.found.sum())} with a "
          f"whole-arm motion; chosen {chosen.base_xy_m}: {chosen.coarse_cost_rad:.4f} rad (256 cells), "
          f"{chosen.full_cost_rad:.4f} rad (1024 cells)")
    fig = base_heatmap_figure(table, sc, chosen_xy_m=chosen.base_xy_m,
                                  title=f"{name}: whole-arm motion cost [rad] by base position")
    ax = fig.axes[0]
    ax.plot(*sc.arm.base_xy_m, "s", color="tab:blue", markersize=7, label="hand-space base", zorder=9)
    ax.legend(loc="lower left", fontsize=7)
    save_figure(fig, f"whole_arm_e_bases_{name}.png")
    plt.show()

# %% [markdown]
# ## (f) Animations
#
# `results/anim_<map>_joint.gif`: the hand-only plan (left) and the
# whole-arm plan (right) side by side, links red where inside an obstacle.
# `results/anim_<map>_hand.gif`: the hand-only plan alone. The command line
# makes the same: `python -m scara animate circles --gif anim.gif`.

# %%
for name, sc in scenarios.items():
    both = animation_panels([plans[name]["hand"], plans[name]["joint"]])
    path, frames = animate_arms(sc, both, results_dir() / f"anim_{name}_joint.gif", fps=10, dpi=60)
    print(f"{path.name}: {frames} frames")
    path, frames = animate_arms(sc, both[:1], results_dir() / f"anim_{name}_hand.gif", fps=10, dpi=60)
    print(f"{path.name}: {frames} frames")
