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
# # 9. As fast as the motors allow: time-optimal motion under joint torque limits
#
# Beyond the paper. Notebooks 3-4 time each path with a fixed quintic
# profile: the hand is limited to 0.25 m/s and 1 m/s², comes to rest at every
# corner, and the torques follow from that timing. Nothing there asks
# whether the motors could deliver those torques, or how much faster the arm
# could go. Here the same plans are timed by **TOPP-RA** (Pham and Pham
# 2018, the `toppra` package with its Seidel solver), the shortest motion
# along the path within joint limits (`scara.motion.optimal`):
#
# * joint speed |q'| ≤ 3 rad/s and acceleration |q''| ≤ 20 rad/s², three to
#   four times the peaks the quintic hand timing asks of the joints on these
#   maps;
# * torques |τ1| ≤ 60 N m and |τ2| ≤ 20 N m, from the model's inverse
#   dynamics (eqs. (3)-(5)). Holding the arm still against vertical gravity
#   takes up to 54.3 N m at joint 1 (arm stretched out sideways) and 12.6 N m
#   at joint 2, so under vertical gravity these limits bind.
#
# **The path is the checked one.** The motion still comes to rest at every
# corner (a polyline's kink cannot be passed at speed without leaving the
# checked edges), and each edge is its own rest-to-rest problem, solved on
# the exact joint geometry of the edge: inverse kinematics along the straight
# hand edge, or the straight joint edge of the whole-arm plan. No spline is
# fitted through the waypoints.
#
# Plans: n = 1000, seed `FIGURE_SEED` = 0 for the figures, seeds 0-19 for
# the ratio table; the hand-space plans of the paper (exact edges) and the
# whole-arm plans in joint space (certified edges, the whole-arm base), as in
# notebook 7. Both gravity choices: `vertical` as published, `horizontal` a
# real SCARA. The computations live in `scara.replication.time_optimal`, the
# figures in `scara.plots.timing`.

# %%
from scara.motion import DEFAULT_LIMITS
from scara.replication.experiments import FIGURE_SEED, save_figure, save_table
from scara.replication.time_optimal import FIGURE_N, duration_table, ratio_table, select, timing_cases
from scara.plots.timing import limits_figure, phase_plane_figure

print(DEFAULT_LIMITS)
cases = timing_cases(FIGURE_N, FIGURE_SEED)
durations = duration_table(cases)
save_table(durations, "time_optimal_durations")

# %% [markdown]
# ## Quintic against time-optimal
#
# Per map, space and gravity: the motion time with the quintic timing and
# with the time-optimal one, and their ratio; the quintic motion's peak
# torques and whether it keeps within the limits above; and, for the
# time-optimal motion sampled at 1 kHz, the share of the time during which
# each kind of limit is the active one (within 2 % of it) and during which
# none is.

# %%
durations.drop(columns=["solve_ms"]).round(4)

# %%
assert (durations["quintic_over_optimal"] > 1.5).all()  # the optimal motion is faster on every plan
assert (durations["none_active"] < 0.03).all()  # at almost every instant a limit is active
hand, joint = durations.query("space == 'hand'"), durations.query("space == 'joint'")
assert (hand["quintic_over_optimal"] > 2.5).all()
# The whole-arm quintic motions under vertical gravity are slower, yet ask more than 60 N m of joint 1.
assert not joint.query("gravity == 'vertical'")["quintic_within_limits"].any()
assert (joint.query("gravity == 'vertical'")["quintic_peak_tau1_nm"] > 65).all()
# Vertical gravity costs the whole arm time: the torque limits bind for most of the motion.
assert (joint.query("gravity == 'vertical'")["active_tau"] > 0.7).all()

# %% [markdown]
# **What the table says.**
#
# * **The hand-space plans run 2.7 times (circles) and 3.1-3.3 times
#   (squares) faster** than with the quintic timing. Their edges are short
#   (36 and 29 edges over 0.96 and 0.88 m), so every edge is a bang-bang
#   motion at the acceleration limit: no joint ever reaches its speed limit
#   (`active_qd` = 0), and on the circles map the torque limit is active for
#   only 1.6 % of the time, so the two gravity choices give nearly the same
#   motion (5.11 s and 5.08 s).
# * **The whole-arm plans gain less under vertical gravity (1.7 times) than
#   without it (2.4 times).** They swing the arm out sideways, where gravity
#   alone takes most of joint 1's 60 N m, and the torque limit is the active
#   one for 76-79 % of the time.
# * **The quintic whole-arm motions break the torque limit.** Under vertical
#   gravity they ask 70 N m of joint 1 while taking 1.7 times longer: a
#   slower motion is not a feasible one when the load is gravity. The quintic
#   hand-space motions stay within all limits.
# * No limit is within 2 % for 0.6-2.0 % of the time: TOPP-RA holds the path
#   acceleration constant between its grid points, so the joint accelerations
#   and torques drift a little off their limits inside each interval (a finer
#   grid lowers this share at a cost in time: `scara/motion/optimal.py`).

# %% [markdown]
# toppra's solve time per plan [ms] on this machine (it depends on the
# machine; `make bench` measures it over 20 plans):

# %% tags=["nbval-ignore-output"]
durations[["map", "space", "gravity", "edges", "solve_ms"]].round(1)

# %% [markdown]
# ## The joints against their limits
#
# q, q', q'' and τ of the time-optimal motion against time, for each map and
# space, vertical gravity on the left and horizontal on the right. The
# limits are dashed; where a limit is the active one, the time is shaded in
# that joint's colour. The quintic motion of the same plan is drawn thin and
# grey: it takes 2-3 times as long.

# %%
for name, space in [("circles", "hand"), ("squares", "hand"), ("circles", "joint"), ("squares", "joint")]:
    fig = limits_figure(select(cases, map=name, space=space))  # vertical, then horizontal gravity
    save_figure(fig, f"time_optimal_{name}_{space}.png")

# %% [markdown]
# ## The phase plane
#
# The path speed s' against the path coordinate s along the whole path (in m
# for the hand, rad for the whole arm), under vertical gravity, with the speed
# limit curve: the largest s' at which the limits can hold at all. On every
# edge the motion starts and ends at rest; in between it accelerates as hard
# as the limits allow and then brakes as hard. The hand-space edges are so
# short that the motion never comes near the speed limit curve (most of it
# lies above the plotted range); only on the longer whole-arm edges does s'
# approach it.

# %%
fig = phase_plane_figure(select(cases, gravity="vertical"))
save_figure(fig, "time_optimal_phase_plane.png")

# %% [markdown]
# ## Over 20 plans per map
#
# The ratio of the quintic to the time-optimal motion time for the plans of
# seeds 0-19 (n = 1000) in each space, under each gravity choice: the
# median, smallest and largest over the plans.

# %%
ratios = ratio_table(FIGURE_N)
save_table(ratios, "time_optimal_ratios")
ratios.round(3)

# %%
r = ratios.set_index(["map", "space", "gravity"])
assert (r["plans"] == 20).all()
assert (r.loc[(slice(None), "hand", slice(None)), "ratio_min"] > 2.5).all()
assert (r.loc[(slice(None), "joint", "vertical"), "ratio_median"] < r.loc[(slice(None), "joint", "horizontal"),
                                                                            "ratio_median"].to_numpy()).all()

# %% [markdown]
# The figure plans are typical: over 20 plans the hand-space motions run
# 2.6-2.7 times (circles) and 3.0-3.3 times (squares) faster than the
# quintic ones, the whole-arm motions 1.6-1.8 times under vertical gravity
# and 2.3-2.4 times without it.
