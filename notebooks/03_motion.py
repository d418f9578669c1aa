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
# # 3. Joint motion and torques, circles map (paper Figs. 8-11)
#
# From the collision-free 100-point path of Fig. 4 (the figure run of
# notebook 2: exact edges, seed `FIGURE_SEED`, the direct start-goal edge
# tried first as by default and blocked by the obstacles), as in the paper. The paper
# does not say how it times the path; our choice (`scara.motion`):
#
# * the hand follows the planned polyline exactly, by inverse kinematics at
#   every instant (elbow branch "down", `q2 >= 0`, the arccos branch of
#   eq. (2)), never by joint-space interpolation, which would bend the hand
#   off the edges that were checked;
# * it comes to rest at every corner of the polyline (a kink passed at speed
#   needs an infinite acceleration);
# * each edge is a minimum-jerk (quintic) rest-to-rest motion, as short as the
#   hand limits of 0.25 m/s and 1 m/s^2 allow.
#
# Joint speeds and accelerations are then finite and continuous, and zero at
# every corner, which is why they oscillate: one bump per edge. Torques come
# from the point-mass model of eqs. (4)-(5) (m1 at the elbow, m2 at the hand)
# under the published vertical gravity and, beside it, a real SCARA's
# horizontal plane.

# %%
import matplotlib.pyplot as plt

import scara
from scara.motion.trajectory import HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS
from scara.plots.maps import motion_figures
from scara.replication.experiments import FIGURE_SEED, max_end_rate, motion_page, save_figure, save_table

page = motion_page(scara.load_scenario("circles"), n=100, seed=FIGURE_SEED)  # figure run, motion, report, peaks
print(f"path: {len(page.result.path)} waypoints, {page.result.length_m:.5f} m; timed for "
      f"{page.trajectory.duration_s:.4f} s with the hand limited to {HAND_SPEED_MAX_MPS} m/s and "
      f"{HAND_ACCEL_MAX_MPS2} m/s^2")

# %% [markdown]
# ## Checks the trajectory reports about itself

# %%
page.report.rounded()

# %%
assert page.report.max_path_deviation_m < 1e-9  # the hand stays on the checked path
assert page.report.min_obstacle_clearance_m >= 0 and page.report.min_reach_margin_m >= 0
# The hand is free, the links are not (the paper plans the hand alone): notebook 07 plans for the whole arm.
assert page.report.link_inside_fraction_of_time > 0.3 and page.report.link_inside_max_length_m > 0.2
assert max_end_rate(page.tables) < 1e-9  # at rest at both ends, under both gravity choices
assert all(t.notna().all().all() for t in page.tables.values())

# %% [markdown]
# ## Figures 8-11

# %%
for name, fig in motion_figures(page.scenario.name, page.tables, first_figure=8).items():
    print("wrote", save_figure(fig, name))
    plt.show()

# %% [markdown]
# ## Peaks, under both gravity choices

# %%
save_table(page.peaks.reset_index(names="quantity"), "torque_peaks_circles")
page.peaks

# %%
assert (page.peaks.loc["peak |tau1| [N m]", "vertical"] > page.peaks.loc["peak |tau1| [N m]", "horizontal"])
print(f"gravity accounts for {page.gravity_share_rms_tau1_pct:.1f}% of the RMS torque at joint 1 "
      f"in the published model")
