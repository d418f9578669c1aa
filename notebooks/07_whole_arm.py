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
# conservative advancement (`scara.planning.joint.edges`, where the bound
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
# `scara.planning.joint.reference` and `scara.planning.joint.base_placement`;
# the figures in `scara.plots.whole_arm`.

# %%
import matplotlib.pyplot as plt
import pandas as pd

import scara
from scara.paths import results_dir
from scara.replication.experiments import FIGURE_SEED, save_figure, save_figures, save_table
from scara.plots.whole_arm import (bases_figure, comparison_gifs, cspace_figures, hand_only_figure,
                                   joint_path_figure, motions_figure)
from scara.replication.whole_arm import (FIGURE_N, compare_spaces, intrusion_table, motion_table, reference_ratios,
                                         study_bases)

MAPS = ("circles", "squares")
scenarios = [scara.load_scenario(name) for name in MAPS]
comparisons = [compare_spaces(sc, FIGURE_N, FIGURE_SEED) for sc in scenarios]
for c in comparisons:
    print(f"{c.name}: hand-space base {c.scenario.arm.base_xy_m}, whole-arm base {c.joint.scenario.arm.base_xy_m}")

# %% [markdown]
# ## (a) The hand-only plan, drawn as an arm
#
# The paper's plans (n = 1000, exact hand edges, seed `FIGURE_SEED`), timed
# as in notebook 3 (the hand on the checked polyline, rest at every
# corner), with the joints by inverse kinematics on either elbow branch.
# Sampled at 1 kHz: the share of the motion time during which a link meets
# an obstacle's interior, for each link, and the largest length of link
# inside obstacles at one instant (`scara.motion.link_intrusion`).

# %%
intrusion = intrusion_table(comparisons)
save_table(intrusion, "whole_arm_intrusion")
intrusion.round(3)

# %%
assert (intrusion["fraction_of_time"] > 0.3).all()  # on every map and branch the links cross obstacles
assert intrusion.query("map == 'squares' and elbow == 'down'")["fraction_of_time"].iloc[0] > 0.99
assert (intrusion["max_inside_length_m"] > 0.25).all()

# %%
for c in comparisons:
    fig = hand_only_figure(c)
    save_figure(fig, f"whole_arm_a_hand_only_{c.name}.png")
    plt.show()

# %% [markdown]
# ## (b) The configuration space
#
# The C-obstacles of the whole arm on the torus (q1, q2 in degrees; free in
# white), from the joint-space reference's grid of 1024 x 1024 cells. Over
# them: the joint-space roadmap (n = 1000, certified edges), its path, and
# the hand-only plan's joint curve. On the circles map both plans use the
# same base; on the squares map the whole-arm base differs (section (e)),
# so the hand-only curve is drawn over the C-obstacles of its own base, in
# a second figure.

# %%
for c in comparisons:
    names = save_figures(cspace_figures(c))
    plt.show()
    print(f"{c.name}: {', '.join(names)}; the hand-only joint curve lies in C-obstacle cells for "
          f"{100 * c.curve_inside_share():.1f} % of its samples")

# %%
assert all(c.curve_inside_share() > 0.3 for c in comparisons)

# %% [markdown]
# ## (c) The joint-space path in the workspace

# %%
for c in comparisons:
    fig = joint_path_figure(c)
    save_figure(fig, f"whole_arm_c_joint_path_{c.name}.png")
    plt.show()

# %%
assert all(c.joint.result.found and c.joint.intrusion.fraction_of_time == 0.0 for c in comparisons)
assert all(c.joint.result.roadmap.edges.kind == "certified" for c in comparisons)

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
motions = pd.concat([motion_table((c.hand, c.joint)) for c in comparisons], ignore_index=True)
save_table(motions, "whole_arm_motion")
motions.round(3)

# %%
for c in comparisons:
    fig = motions_figure(c)
    save_figure(fig, f"whole_arm_d_motion_{c.name}.png")
    plt.show()

# %% [markdown]
# ## The joint-space PRM against the grid reference
#
# The reference (`scara.planning.joint.reference`) is the shortest path on a
# 1024 x 1024 torus grid, 16-connected, each cell's centre valid and each
# move certified by the same bound as the PRM's edges. Its cost is an upper
# bound on the optimum up to the grid's resolution: a 16-connected path may
# be up to 2.75 % longer than a straight line (`grid_factor`). The ratios are
# PRM cost (joint-space Euclidean length, rad) over the reference's, over
# 20 seeds, at the whole-arm bases.

# %%
ratios = pd.concat([reference_ratios(c.joint.scenario, c.reference) for c in comparisons], ignore_index=True)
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
# (`scara.planning.joint.base_placement`): the cheapest, where costs within the
# grid's resolution tie and ties go to the base nearest the hand-space base;
# checked at 1024 x 1024. Its result is the scenario file's
# `[base.whole_arm]`, which the assert below checks.

# %%
bases = [study_bases(sc) for sc in scenarios]
for b in bases:
    b.save_table(results_dir())
    print(b.summary())
    fig = bases_figure(b)
    save_figure(fig, f"whole_arm_e_bases_{b.scenario.name}.png")
    plt.show()

# %%
assert all(b.chosen.base_xy_m == b.scenario.whole_arm_base_xy_m for b in bases)

# %% [markdown]
# ## (f) Animations
#
# `results/anim_<map>_joint.gif`: the hand-only plan (left) and the
# whole-arm plan (right) side by side, links red where inside an obstacle.
# `results/anim_<map>_hand.gif`: the hand-only plan alone. Both panels are
# drawn at the same scale, and the GIFs play in real time (10 frames a
# second). The command line makes the same: `python -m scara animate
# circles --gif anim.gif`.

# %%
for c in comparisons:
    written = comparison_gifs(c, results_dir())
    print("; ".join(written))
