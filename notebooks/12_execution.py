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
# # 12. Will it run on the robot? Jerk-limited motion, MuJoCo as the judge, and the standard cycle
#
# Beyond the paper. The time-optimal motions of notebook 09 switch the joint accelerations instantly: their jerk
# is unbounded, and no servo tracks that. Here:
#
# * **Jerk-limited timing** (`timing="jerk"`, `scara.motion.jerk`): every edge, rest to rest, is ruckig's
#   time-optimal jerk-limited profile of the edge's path parameter, under bounds derived from the edge's
#   geometry that keep every joint's speed, acceleration and jerk limit (the proof is in the module's
#   docstring), checked at 1 kHz and slowed down where a torque limit is broken.
# * **A physics simulator as the judge** (`scara.execution`): a MuJoCo model generated from the robot
#   description and the cell (the links as capsule prisms, the tool a cylinder, the obstacles as geoms, the
#   masses and inertias of our dynamics), checked against our inverse dynamics; each planned motion is run at
#   1 kHz under feed-forward of our inverse dynamics plus PD, the motors saturated at the robot's torque limits.
#   MuJoCo's own collision detection reports every contact of the arm with an obstacle (the obstacles are
#   ghosts: found, not pushed against).
# * **The standard cycle** of each bundled robot, time-optimal, jerk-limited and as tracked in simulation.
#
# The computations live in `scara.replication.execution`, the figures in `scara.plots.execution`.

# %%
import numpy as np
import pandas as pd

from scara.motion.jerk import DEFAULT_JERK_LIMITS
from scara.plots.execution import timing_panels_figure, tracking_figure
from scara.replication.execution import (cycle_table, execution_runs, execution_table, inverse_dynamics_table,
                                         jerk_limits_table, payload_runs, plan_of, runs_by_timing, smoothness_scan,
                                         smoothness_table, task_run, three_timings, write_simulated_gif)
from scara.replication.experiments import save_figure, save_table

# %% [markdown]
# ## Three timings of one path
#
# The whole-arm plan on the circles map (joint space, n = 1000, seed 0) under the quintic timing (1 rad/s,
# 5 rad/s^2, no torque limit), the time-optimal one (3 rad/s, 20 rad/s^2, 60 and 20 N m, TOPP-RA) and the
# jerk-limited one (the same and 400 rad/s^3: the acceleration built up in 50 ms, our assumption), with the
# paper's vertical gravity. The time-optimal q''' is drawn clipped: it is a train of spikes where q'' steps.

# %%
result = plan_of("circles", "joint")
timings = three_timings(result)
save_figure(timing_panels_figure(timings, DEFAULT_JERK_LIMITS, title="circles, joint space: three timings"),
            "fig_exec_timings.png")

# %% [markdown]
# Every limit of the jerk-limited timing holds on every bundled plan, resampled at 1 kHz (the jerk from a
# central difference of the exact accelerations; the tests check it against the difference quotients of the
# 1 kHz samples themselves). `repair_rounds`: how often a piece had to be slowed down for its torques.

# %%
limits = jerk_limits_table()
save_table(limits, "exec_jerk_limits")
limits.round(4)

# %%
over = limits.filter(like="_over_limit")
assert (over.fillna(0.0) <= 1.01).all().all()  # every limit within 1 % at 1 kHz
assert (over["qddd_over_limit"] <= 1.01).all()

# %% [markdown]
# ## The price of smoothness
#
# The jerk-limited duration against the time-optimal one, per map and space, at the default jerk limit, with no
# effective jerk limit (1e7 rad/s^3), and the least jerk limit, from 25 to 25 600 rad/s^3 doubling, at which the
# two come within 5 %.

# %%
smooth = smoothness_table()
save_table(smooth, "exec_smoothness")
smooth.round(4)

# %%
scan = smoothness_scan("circles", "joint")
save_table(scan, "exec_smoothness_scan")
assert (smooth["jerk_over_optimal"] > 1.0).all()  # smoothness costs time on every plan
assert np.all(np.diff(scan["jerk_over_optimal"]) <= 1e-9)  # and less as the jerk limit grows
scan.round(4)

# %% [markdown]
# **What surprised us, in numbers.** No scanned jerk limit brings the jerk-limited timing within 5 % of the
# time-optimal one: even with the jerk effectively unbounded it takes 17-26 % longer (`unbounded_jerk_over_optimal`).
# That gap is the method's, not the jerk's. Each edge gets one set of bounds on the path parameter's rate,
# acceleration and jerk, the least over the edge of what the joints allow (conservative, as proved), where
# TOPP-RA's bounds vary along the edge; and a torque limit broken anywhere slows the whole edge's profile down
# (the repair that provably ends), where TOPP-RA slows down only where the torque binds. On the plane maps with
# the paper's vertical gravity the torque limits bind; on a straight joint edge without torque limits, the
# jerk-limited timing tends to the time-optimal one as the jerk limit grows (a test checks it against ruckig's
# own multi-axis phase-synchronised profile).
#
# ## MuJoCo's inverse dynamics against ours
#
# The generated model's `mj_inverse` at 500 random states per robot, gravity (the real one along -z, the
# paper's in the plane) and payload (none, the largest), against `scara.model.rrpr.inverse_dynamics`.

# %%
inverse = inverse_dynamics_table()
save_table(inverse, "exec_inverse_dynamics")
inverse

# %%
assert (inverse["largest_difference"] <= 1e-6).all()

# %% [markdown]
# ## Every bundled plan, run in MuJoCo
#
# Each plan under each timing, run at 1 kHz (the default gains: a 10 Hz critically damped loop on each joint's
# inertia), the paper's gravity on the plane maps, the real one in the cells, no payload. `tracked_s` adds the
# settling: until the tool tip stays within 0.05 mm of its goal. `planned_clearance_mm` is the planned motion's
# least clearance by the space's own measure (the hand space's is the hand point's).

# %%
runs = execution_runs()
table = execution_table(runs)
save_table(table, "exec_runs")
table.round(4)

# %%
certified = table.query("space != 'hand'")
assert not certified["contact"].any()  # no plan of a certified whole-arm space touches an obstacle in MuJoCo
jerk = certified.query("timing == 'jerk'")
assert (jerk["max_tip_error_mm"] < jerk["planned_clearance_mm"]).all()  # jerk-limited: tracked inside the clearance
hand = table.query("space == 'hand'")
assert hand["contact"].all() and set(hand["contact_part"]) <= {"link 1", "link 2"}

# %% [markdown]
# **The contacts are explained**: every hand-space plan touches an obstacle with a link, from the first instant
# (link 1 lies over an obstacle at the start of both maps) and up to 0.2 m deep, while its hand keeps 0.7 to
# 1.3 mm from every obstacle and is tracked to 0.4 mm: the hand-space planner, as the paper's, checks the hand
# point only (notebooks 06 and 07 measured the same link intrusions without a simulator). No whole-arm plan
# touches. The jerk-limited ones are tracked to well inside their least planned clearance (0.2 mm against 2.9 to
# 105 mm); the quintic joint-space motion on the squares map strays by 43 mm, more than its least clearance
# (5.3 mm), and still touches nothing, because it strays where the obstacles are far: a margin check on the
# least clearance alone would have flagged it, the simulator says it passes.
#
# **What the timings do to tracking.** The quintic joint-space timing ignores the torques: under the paper's
# vertical gravity it asks for more than the 60 and 20 N m the motors give, saturates them for over a second,
# and the tool tip strays by up to 37-43 mm. The time-optimal timing runs at its torque limits by design, so
# the feedback has no room: the motors saturate for 2-3 s and the tip strays by 1.5 mm. The jerk-limited timing
# leaves room (it is slower) and is tracked to about 0.2 mm, with almost no saturation. The tracking error over
# time on the circles map's whole-arm plan:

# %%
joint_runs = runs_by_timing(runs, "circles", "joint")
save_figure(tracking_figure(joint_runs, title="circles, joint space: tool tip error in MuJoCo"),
            "fig_exec_tracking.png")

# %%
rows = table.set_index(["scenario", "space", "timing"])
assert rows.loc[("circles", "joint", "jerk"), "max_tip_error_mm"] < rows.loc[("circles", "joint", "optimal"),
                                                                             "max_tip_error_mm"]
assert rows.loc[("squares", "joint", "jerk"), "max_tip_error_mm"] < rows.loc[("squares", "joint", "optimal"),
                                                                             "max_tip_error_mm"]
assert rows.loc[("circles", "joint", "quintic"), "saturation_s"] > 0.5  # the quintic ignores the torque limits
assert rows.loc[("squares", "joint", "quintic"), "saturation_s"] > 0.5

# %% [markdown]
# ## A payload the plan does not know of
#
# The circles cell's plan, jerk-limited, run with no payload and with the paper robot's largest (3 kg) at the
# tool tip while the feed-forward assumes none: J3 sags by about m g / Kp and the tool tip never settles within
# 0.05 mm (`tracked_s` empty).

# %%
payload = payload_runs()
payload_table = execution_table({(label, "cell", "jerk"): run for label, run in payload.items()})
save_table(payload_table, "exec_payload")
payload_table.round(4)

# %%
none, heavy = payload.values()
assert heavy.result.max_tip_error_m > 10 * none.result.max_tip_error_m
assert heavy.tracked_duration_s is None

# %% [markdown]
# ## The standard cycle against the datasheets
#
# Each bundled robot's standard cycle (up 25 mm, across 305 mm, down 25 mm, and back, placed as
# `scara.tasks.cycle` says), timed at the robot's `speed_max` and `accel_max` (and for the jerk-limited timing
# a jerk of `accel_max` / 50 ms), and the jerk-limited cycle run in MuJoCo with the rated payload, which the
# feed-forward knows. `binds_*` names the limit active for the largest share of the time (`qdd1`: J1's
# acceleration; `qddd3`: J3's jerk).
#
# **The published cycle times are not here**: none could be read from a datasheet reachable from this project
# (notebook 11), so `published_s` is empty and no comparison with the makers is made. The robots' speeds and
# accelerations are themselves estimates (the paper robot's round figures for all three), so the cycle times
# below say what the cycle costs under those estimates. Were ours compared with a datasheet, they would be
# optimistic in at least these ways: no settling window beyond 0.05 mm, no controller latency or servo lag
# beyond the 10 Hz loop, ideal motors up to a hard torque limit; and pessimistic in one: the jump's corners are
# left square, where a real controller's arch motion blends them, which is faster.

# %%
cycle, cycle_runs = cycle_table()
save_table(cycle, "exec_standard_cycle")
cycle.round(4)

# %%
assert cycle["published_s"].isna().all()  # none read: left empty, never invented
assert (cycle["jerk_s"] > cycle["optimal_s"]).all()
assert (cycle["tracked_s"] >= cycle["jerk_s"]).all()
assert (cycle["saturation_s"] == 0).all()  # the rated payload, known to the feed-forward, never saturates

# %% [markdown]
# ## A simulated task
#
# Notebook 11's pick-and-place task, its legs jerk-limited, run in MuJoCo one after the other, and drawn from the
# simulated joint state (`results/fig_exec_pick_place.gif`, in real time).

# %%
task_plan, task_problem, task_execution = task_run("pick_place", "jerk")
gif = write_simulated_gif(task_problem, task_execution, "exec_pick_place",
                          title="pick and place, jerk-limited, as simulated in MuJoCo")
summary = task_execution.summary()
gif

# %%
assert not summary["in_contact"] and summary["max_tip_error_m"] < 1e-3
assert gif["frames"].iloc[0] > 50
pd.Series(summary)[["duration_s", "tracked_duration_s", "max_tip_error_m", "saturation_time_s",
                    "planned_clearance_m"]]
