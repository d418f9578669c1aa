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
# # 3. Joint motion and torques, circles and squares maps (paper Figs. 8-15)
#
# From the collision-free 100-point paths of Figs. 4 and 6 (the figure runs
# of notebook 2: exact edges, seed `FIGURE_SEED`, the direct start-goal edge
# tried first as by default and blocked by the obstacles), as in the paper.
# The paper does not say how it times the path; our choice (`scara.motion`):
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
#
# One back-end call per map, `timed_figure_run(scenario)`
# (`scara.replication.experiments`): the figure run, its motion, the checks
# it reports about itself and its torque peaks. The circles map first
# (Figs. 8-11), then the squares map (Figs. 12-15).

# %%
import matplotlib.pyplot as plt

import scara
from scara.motion.trajectory import HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS
from scara.plots.maps import motion_figures
from scara.replication.experiments import FIGURE_SEED, max_end_rate, save_figure, save_table, timed_figure_run

runs = {name: timed_figure_run(scara.load_scenario(name), n=100, seed=FIGURE_SEED) for name in ("circles", "squares")}
for name, run in runs.items():
    print(f"{name}: path {len(run.result.path)} waypoints, {run.result.length_m:.5f} m; timed for "
          f"{run.trajectory.duration_s:.4f} s with the hand limited to {HAND_SPEED_MAX_MPS} m/s and "
          f"{HAND_ACCEL_MAX_MPS2} m/s^2")

# %% [markdown]
# ## Circles map
#
# ### Checks the trajectory reports about itself

# %%
run = runs["circles"]
run.report.rounded()

# %%
assert run.report.hand_chord_deviation_m < 1e-9  # the hand stays on the checked path
assert run.report.min_obstacle_clearance_m >= 0 and run.report.min_reach_margin_m >= 0
# The hand is free, the links are not (the paper plans the hand alone): notebook 07 plans for the whole arm.
assert run.report.link_inside_fraction_of_time > 0.3 and run.report.link_inside_max_length_m > 0.2
assert max_end_rate(run.tables) < 1e-9  # at rest at both ends, under both gravity choices
assert all(t.notna().all().all() for t in run.tables.values())

# %% [markdown]
# ### Figures 8-11

# %%
for name, fig in motion_figures(run.scenario.name, run.tables, first_figure=8).items():
    print("wrote", save_figure(fig, name))
    plt.show()

# %% [markdown]
# ### Peaks, under both gravity choices

# %%
save_table(run.peaks.reset_index(names="quantity"), "torque_peaks_circles")
run.peaks

# %%
assert (run.peaks.loc["peak |tau1| [N m]", "vertical"] > run.peaks.loc["peak |tau1| [N m]", "horizontal"])
print(f"gravity accounts for {run.gravity_share_rms_tau1_pct:.1f}% of the RMS torque at joint 1 "
      f"in the published model")

# %% [markdown]
# ## Squares map
#
# ### Checks the trajectory reports about itself

# %%
run = runs["squares"]
run.report.rounded()

# %%
assert run.report.hand_chord_deviation_m < 1e-9  # the hand stays on the checked path
assert run.report.min_obstacle_clearance_m >= 0 and run.report.min_reach_margin_m >= 0
assert run.report.link_inside_fraction_of_time > 0.3 and run.report.link_inside_max_length_m > 0.2
assert max_end_rate(run.tables) < 1e-9  # at rest at both ends, under both gravity choices
assert all(t.notna().all().all() for t in run.tables.values())

# %% [markdown]
# ### Figures 12-15
#
# This figure run's path passes 2.7 mm outside the inner reach circle, where
# the arm is almost fully folded (q2 near 3.09 rad): the hand moves slowly,
# but joint 1 must turn fast to follow it, hence the spike near t = 4.2 s in
# the speeds (6 rad/s), accelerations (54 rad/s^2) and torques. Nothing in
# the PRM keeps paths away from the reach limits; the exact check only keeps
# them inside.

# %%
print(f"closest approach to a reach limit: {1e3 * run.report.min_reach_margin_m:.2f} mm; "
      f"peak joint 1 speed {run.report.peak_qd_radps[0]:.2f} rad/s")
assert 0 < run.report.min_reach_margin_m < 0.003 and run.report.peak_qd_radps[0] > 5.0

# %%
for name, fig in motion_figures(run.scenario.name, run.tables, first_figure=12).items():
    print("wrote", save_figure(fig, name))
    plt.show()

# %% [markdown]
# ### Peaks, under both gravity choices

# %%
save_table(run.peaks.reset_index(names="quantity"), "torque_peaks_squares")
run.peaks

# %%
assert (run.peaks.loc["peak |tau1| [N m]", "vertical"] > run.peaks.loc["peak |tau1| [N m]", "horizontal"])
print(f"gravity accounts for {run.gravity_share_rms_tau1_pct:.1f}% of the RMS torque at joint 1 "
      f"in the published model")
