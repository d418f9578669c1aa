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
# # 10. Around moving obstacles: online replanning on a dynamic roadmap
#
# Beyond the paper, its future work: an arm that gets out of the way of a
# moving obstacle rather than stopping. Notebooks 2-9 plan once, before the
# arm moves, around obstacles that stand still. Here some obstacles move;
# the planner sees only where they are now and a bound on how fast they may
# go, never where they are heading, and it revises the plan 100 times a
# second while the arm moves (`scara.online`).
#
# **A roadmap built once, edges switched off and on.** Building a roadmap
# is the expensive part of a PRM; searching it is cheap. Dynamic roadmaps
# (Leven and Hutchinson 2002; Kallmann and Mataric 2004) therefore build
# the roadmap once, around the fixed obstacles only, and at run time only
# decide which of its edges a moving obstacle blocks now. That decision has
# to touch few edges, which is what the next two ideas are for.
#
# **The cell index.** Once, with the roadmap, the workspace is cut into
# square cells and each edge is listed in every cell its geometry can enter:
# in the hand space the hand's straight segment; in the joint space both
# links swept along the joint edge, covered by capsules that are wide enough
# to bound how far any point of a link moves (so the list is a superset,
# never missing a cell). At a tick, the cells under each moving obstacle's
# bounding box name the only edges whose verdict can have changed.
#
# **The re-check, grown by the horizon.** Those edges are checked against
# each moving obstacle where it is now, grown by the distance it could
# cover within the planning horizon at the speed bound (0.3 m/s × 0.5 s =
# 0.15 m in the bundled scenarios): exactly in the hand space (the segment's
# distance to the obstacle), certified in the joint space (conservative
# advancement with the links' radius grown by that distance). An edge that
# fails is blocked for the search; one that passes is free again.
#
# **A\* warm-started with the static cost-to-go.** When an edge of the
# remaining plan becomes blocked, A\* searches again from the node the arm is
# at or moving to. Its heuristic is each node's exact cost to the goal in
# the roadmap without moving obstacles, one backward Dijkstra run when the
# roadmap is built. Blocking edges can only make paths longer, so this
# heuristic never overestimates and stays consistent, and where the blocked
# edges do not matter it is exact: the search expands little beyond the path
# it returns. A connected-components test first tells cheaply when no path
# is left at all.
#
# **Passive safety: an edge is committed only if nothing can reach it in
# time.** The arm moves one roadmap edge at a time, each a rest-to-rest
# quintic under speed and acceleration limits (the online limits: 1 m/s and
# 4 m/s² for the hand, 3 rad/s and 20 rad/s² per joint). Before starting an
# edge, the arm checks that nothing can reach it in time: an obstacle no
# faster than v, the speed bound, is at most v·t from where it is now by
# time t into the edge, so the edge is safe if at every instant t of it the
# arm is farther than v·t from every obstacle's present shape. Two tests
# decide, either enough: the whole edge against each obstacle grown by v·T
# (T the edge's duration), exact in the hand space and certified in the
# joint space; or the instant-by-instant bound, sampled 64 times along the
# edge with a margin for how fast the clearance can change between samples
# (the arm's peak speed plus v), so that it is certified too. The second
# lets the arm move away from an obstacle that is already near. So the arm
# is never moving when a contact happens. That is the whole guarantee: an
# obstacle may still run into an arm standing still, and those contacts are
# counted apart ("standing").
#
# **Waiting and evading.** If no path avoids the blocked edges, or the next
# edge could be reached in time, or an obstacle is heading for the next edge
# (its last two positions extrapolated), the arm waits at its node. If an
# obstacle is heading for the waiting arm within the threat time (1 s), the
# arm weighs one straight move to each of the 200 nodes nearest to it (each
# passing the check above, and the fixed map's) by how long the obstacles,
# moving on as they do, would stay clear of it over the next 2 s, during
# the move and at rest after it; among the moves that keep them far away
# for all of it, the one nearest the goal wins. Staying put competes. The
# extrapolation only chooses; safety rests on the check.
#
# **The check, independent of the planner.** At every tick the arm (the
# hand point in the hand space, both links in the joint space) is tested
# against the exact geometry of every obstacle where it is then; the
# clearances and any contact go into the record. The loop is simulated: the
# arm does not wait for the planner, whose time per tick is measured and
# set against the tick's 10 ms.
#
# Everything runs on the paper's n = 1000 roadmap (k = 10, seed 0), 100
# ticks per second. The comparison "frozen" is the same episode with every
# moving obstacle held where it is at t = 0; in both bundled scenarios that
# is outside the arm's reach, so the frozen episode is the motion without
# moving obstacles at the online limits. The computations live in
# `scara.replication.online`, the pictures in `scara.plots.online`.

# %%
from scara.online.simulate import ONLINE_LIMITS, OnlineSettings
from scara.study.episodes import share_table
from scara.plots.online import clearance_figure, motion_time_figure, update_histogram
from scara.replication import online
from scara.replication.experiments import save_figure, save_table

print(OnlineSettings())
print("arm limits (speed, acceleration), hand [m/s, m/s^2] and joints [rad/s, rad/s^2]:", ONLINE_LIMITS)
cases = online.run_cases()
summary = online.case_table(cases)
save_table(summary, "online_cases")

# %% [markdown]
# ## The bundled scenarios
#
# `circles_crossing`: a circle of radius 0.15 m comes down along x = 0.2 m at
# 0.3 m/s, across the paper's path and then through the corridor between
# the base and the fixed circles. `circles_parked`: a small circle parks on
# the goal from t = 1.7 s to 4.7 s. Both in the hand space (the paper's
# point hand), and `circles_crossing` also for the whole arm in the joint
# space. Per case: reached or not, the time to the goal online and frozen,
# the waiting, evasions, searches, contacts while moving and while
# standing, the least clearance to the moving obstacle and to any obstacle.

# %%
online.without_timings(summary).round(3)

# %%
assert summary["reached_goal"].all() and summary["frozen_reached_goal"].all()
assert (summary["contacts_moving"] == 0).all()  # passive safety: never in motion at a contact
hand = summary.query("space == 'hand'")
assert (summary["contacts_standing"] == 0).all() and (hand["min_clearance_moving_m"] > 0.05).all()
assert (summary["delay_s"] > 4).all()

# %% [markdown]
# What happened, in the loop's own words (a run of identical events is
# shown once, with how many times it came):

# %%
for case in cases:
    print(case.label)
    display(online.events_table(case))

# %% [markdown]
# **What the table and the events say.**
#
# * **`circles_crossing`, hand space.** While the circle is still above the
#   map, the arm steps aside once (0.34 s) from where the circle is heading;
#   at 0.94 s the circle, grown by its 0.15 m horizon travel, cuts every
#   path to the goal, and the arm waits 3.44 s, 0.134 m from the circle at
#   the closest, until the corridor is open again. It arrives after 12.41 s,
#   5.27 s later than frozen (7.14 s).
# * **`circles_parked`, hand space.** The arm stops at 1.12 s when the
#   circle's grown footprint covers every way into the goal, waits 4.22 s,
#   and arrives 4.22 s later than frozen: the delay is the wait, nothing
#   else.
# * **`circles_crossing`, joint space.** The whole arm needs much more room.
#   It steps aside at 0.18 s, then the circle cuts every path twice, and the
#   arm waits 3.55 s in all (from 0.95 s to 1.89 s and from 2.12 s to
#   4.73 s), its links 0.060 m from the circle at the closest. It arrives
#   after 9.17 s, 4.36 s later than frozen (4.81 s), and **the circle never
#   touches it**, at rest or moving. (An earlier version of this loop, whose
#   safety test held the whole edge against the obstacle grown by v·T and
#   whose evasion went one roadmap edge at a time, stood still here while
#   the circle ran into the arm for 1.01 s.)

# %% [markdown]
# ## The animations
#
# `results/anim_online_circles_crossing.gif`,
# `results/anim_online_circles_parked.gif` and
# `results/anim_online_circles_crossing_joint.gif`: the map, every roadmap
# edge thin and grey (in the joint space, the hand's trace along the joint
# edge), the edges blocked now light red, those that became blocked in the
# last 0.2 s thick and red (they flash as the obstacle advances), the moving
# obstacle with its grown footprint dashed, the arm's remaining plan in
# blue, the hand's trail in orange and the arm, its links red where inside
# an obstacle (in the hand space the links are not planned for, as in the
# paper, and cross the fixed circles). The title gives the time and the
# arm's state. The GIFs play in real time at 20 frames per second.

# %% tags=["nbval-ignore-output"]
gifs = online.write_gifs(cases)
gifs

# %%
assert (gifs["size_MB"] < 2).all() and (gifs["frames_stored"] > 100).all()

# %% [markdown]
# ## Clearance against time
#
# The clearance to the moving obstacle (blue) and to every obstacle, fixed
# ones included (black), with 0 dashed; waiting is shaded grey, evading
# orange; red crosses mark the ticks with a contact. The overall clearance
# falls to 0.7 mm where the hand-space path grazes the fixed circles, as
# every PRM path here does (notebook 2). In the joint space a clearance is a
# distance between the links and the obstacle, 0 when they meet: it does
# not measure how deep the circle is in.

# %%
fig = clearance_figure(online.episodes(cases))
save_figure(fig, "online_clearance.png")

# %% [markdown]
# ## Update times
#
# Per tick, the time the planner spends: the whole update, and its phases,
# the index lookup, the re-check of the edges it lists and the A\* search
# (at the ticks that searched only). Ticks that spent nothing in a phase
# are left out of its histogram (log x). The dashed line is the 10 ms tick.
# Timings depend on the machine; the numbers below are this run's.

# %% tags=["nbval-ignore-output"]
fig = update_histogram(online.episodes(cases))
save_figure(fig, "online_update_times.png")
summary[["case", *online.CASE_TIMING_COLUMNS]].round(4)

# %% [markdown]
# In the hand space the update takes a few hundredths of a millisecond at
# the median: most ticks the index lists no edge at all (the circle is off
# the map), and when the circle's grown box covers most of the map it lists
# up to 4913 of the 5819 edges, re-checked in closed form in about a
# millisecond; a search adds about 0.4 ms. In the joint space the index
# helps less against a 0.15 m circle grown by 0.15 m near the base: the
# links of most edges pass near it, and in a quarter of the ticks the
# index lists all 5755 edges, re-checked with the certified check, a few
# milliseconds per tick at the median. The worst ticks are slower: when the
# circle moves off and edges start to come free, certifying an edge
# *clear* takes more subdivision than refuting it. The re-check therefore
# blocks any edge that passes within 1 mm of the grown obstacle
# (`scara.online.dynamic.RECHECK_FLOOR_M`, conservative); with the certified
# check's own 0.01 mm floor one such tick took over half a second. The
# slowest tick is in the table's `update_max_ms`.

# %% [markdown]
# ## Motion time, online and frozen
#
# The time to the goal of each case online against the same episode with
# the moving obstacle frozen where it starts, the time spent waiting drawn
# lighter inside the online bar.

# %%
fig = motion_time_figure(summary)
save_figure(fig, "online_motion_time.png")
summary[["case", "online_s", "frozen_s", "delay_s", "wait_s", "evasions"]].round(3)

# %% [markdown]
# ## Many episodes: random crossing circles
#
# `scara.online.episodes.random_crossings`: each episode adds three circles
# (radius 3-8 cm) to a map's fixed obstacles, each starting on a ring
# 0.8 m around the map's centre, outside the map, after a random delay of
# up to 6 s, and crossing it along a straight line through a random point
# of the map at a random speed from 0.1 m/s up to the set's speed, 0.3 m/s
# or 0.5 m/s. 100 episodes per map and speed set, in the hand space, on one
# roadmap per map; the planner assumes each episode's fastest circle's
# speed. The whole table (Parquet and CSV, one row per episode) is
# `results/online_episodes.*`; the shares per set, `results/online_shares.*`.
#
# **The episode tables are committed.** They take a few minutes on two
# cores, so `online.episode_runs` reads each committed table
# (`results/<table>.parquet`) when it was made with the same arguments,
# which the Parquet file records, and runs it otherwise: `make reproduce`
# runs a table again only when its arguments change or its file is deleted,
# and `make test` reads the committed ones (writing its copies into a
# scratch folder). `tests/online/test_online.py` replans a random sample of the
# committed rows and checks that they are the same bits, the timings aside.

# %% tags=["nbval-ignore-output"]
episodes = online.episode_runs("online_episodes", episodes=online.EPISODES, jobs=2, progress=True)
shares = share_table(episodes)
save_table(shares, "online_shares")

# %%
online.without_timings(shares).round(3)

# %%
print(online.report(shares, "hand space, the online arm limits (1 m/s, 4 m/s^2):"))
print(online.standing_requirement(shares, 0.3))
assert (episodes["contacts_moving"] == 0).all()  # both speed sets: never in motion at a contact
assert (shares["reached_goal"] == 1).all()
# the requirement: no contact even at rest with circles up to 0.3 m/s; at 0.5 m/s, rare at most
assert (shares.query("speed_max_mps == 0.3")["contacts_standing"] == 0).all()
assert (shares["episodes_standing_contact"] <= 5).all()

# %% [markdown]
# The episodes in which a circle ran into the arm at rest:

# %%
online.standing_contacts(episodes).round(3)

# %% [markdown]
# **What the episodes say.**
#
# * **Every episode reaches the goal, and no contact happens while the arm
#   moves**, in both speed sets: passive safety holds in all 400 episodes.
# * **Waiting is common**: 76 % (circles) and 59 % (squares) of the
#   episodes wait at least once at 0.3 m/s, 94 % and 84 % at 0.5 m/s. The
#   planner allows for the fastest circle's speed over the whole horizon, so
#   a circle blocks a band around itself up to 0.15 m (0.3 m/s) or 0.25 m
#   (0.5 m/s) wide, and on these small maps that often cuts every path.
# * **No contact at rest at 0.3 m/s**, on either map: the requirement
#   holds in these 200 episodes. At 0.5 m/s, one episode (circles, seed 69)
#   ends with a circle running into the waiting hand, 51 ticks and 23 mm
#   deep, after 4 evasions; on squares, none.
# * **These seeds were looked at while the evasion was designed.** The
#   loop's earlier version was run into at rest in 4 of these 100 circles
#   episodes at 0.3 m/s; the time-resolved safety test and the straight,
#   ranked evasion were built while looking at them. So the same table was
#   run on 500 other episodes per map, seeds 1000-1499, seen only after:
#   `episode_table(speeds_mps=(0.3,), episodes=500, first=1000, jobs=2)`
#   (about 5 minutes, not part of this notebook). No contact while moving;
#   at rest, none of 500 on circles and **one of 500 on squares** (seed 1092:
#   the hand waits in the narrow slot between the two upper squares, and two
#   circles come at the slot from both ends; 116 ticks). Zero at rest is
#   therefore what these seeds show, not a guarantee: nothing in the loop
#   promises it.
#
# Update times over the episodes (per set, the median over the episodes of
# each episode's median and 99th percentile, the slowest tick of all, and
# the phases' medians; this machine). Three small circles come onto the
# map more often than the one of `circles_crossing`, so the median tick
# re-checks a few edges and takes a few tenths of a millisecond; the 99th
# percentile is a millisecond or a few, and the slowest of all ticks came
# near or over the 10 ms tick.

# %% tags=["nbval-ignore-output"]
online.timing_summary(episodes).round(3)

# %% [markdown]
# ## A slower arm cannot always get out of the way
#
# The same random episodes, 20 per map at 0.3 m/s, with the hand limited to
# the offline timing's 0.25 m/s and 1 m/s² (notebook 3) instead of the
# online 1 m/s and 4 m/s². A rest-to-rest quintic averages at most
# 1/1.875 of its peak speed, so this arm covers ground at 0.13 m/s at best,
# less than half the circles' top speed: it cannot outrun them, only wait
# for them to pass. `results/online_slow_arm.*` (the shares) and
# `results/online_slow_arm_episodes.*`.

# %% tags=["nbval-ignore-output"]
slow = online.episode_runs("online_slow_arm_episodes", speeds_mps=(0.3,), episodes=online.SLOW_EPISODES,
                          settings=online.SLOW_ARM, jobs=2)
slow_shares = share_table(slow)
save_table(slow_shares, "online_slow_arm")

# %%
online.without_timings(slow_shares).round(3)

# %%
print(online.report(slow_shares, "hand space, the offline hand limits (0.25 m/s, 1 m/s^2):"))
print(online.standing_requirement(slow_shares, 0.3))
assert (slow["contacts_moving"] == 0).all()
assert (slow_shares["waited"] >= 0.9).all()
# the slow arm is run into at rest where the fast one (0 of 200 at 0.3 m/s) is not
assert slow_shares["episodes_standing_contact"].sum() >= 2
online.standing_contacts(slow).round(3)

# %% [markdown]
# **The slower arm waits in 100 % and 95 % of the episodes**, takes about
# twice as long to the goal (medians 19.7 s and 16.9 s, against 10.4 s and
# 7.4 s), and is run into at rest in 1 and 3 of 20 episodes (5 % and 15 %),
# against none of 100 at the online limits: passive safety still holds (no
# contact while moving), but an arm slower than the obstacles cannot always
# evade. How fast the arm can get away matters as much as the planner.
#
# ## A glimpse of the whole arm
#
# The same random episodes for the whole arm in the joint space (certified
# re-checks, both links checked every tick), 0.3 m/s, only
# `online.JOINT_EPISODES` = 10 per map: each takes about 5 s, and the
# notebook's budget is a few minutes. Ten episodes give only a rough share.
# For the whole arm one more column matters: `sweeps_base`, whether a
# circle's path passes over the arm's base
# (`scara.online.episodes.sweeps_base`, exact). Every configuration of the
# arm holds its base, so such a circle meets the arm whatever it does: that
# contact cannot be avoided, only counted.
# `results/online_joint.*` (the shares) and `results/online_joint_episodes.*`.

# %% tags=["nbval-ignore-output"]
joint = online.episode_runs("online_joint_episodes", speeds_mps=(0.3,), episodes=online.JOINT_EPISODES, space="joint",
                           jobs=2)
joint_shares = share_table(joint)
save_table(joint_shares, "online_joint")

# %%
online.without_timings(joint_shares).round(3)

# %%
print(online.report(joint_shares, "joint space (whole arm), the online joint limits (3 rad/s, 20 rad/s^2):"))
print(online.standing_requirement(joint_shares, 0.3))
assert (joint["contacts_moving"] == 0).all()
assert joint_shares["episodes_standing_contact"].sum() >= 2
online.standing_contacts(joint).round(3)

# %% [markdown]
# **The whole arm is run into at rest far more often** than the hand: in 3
# of 10 episodes on circles and 6 of 10 on squares (the hand: none of 200 at
# this speed), never while moving. **In 5 of those 9 a circle crosses the
# base**, and no motion of the arm could have avoided it. The other 4
# (circles seeds 1 and 7, squares 3 and 8) could be avoided in principle,
# but in each a circle passes within 0.11 m of the base (0.000 m to
# 0.108 m from it), where it sweeps across link 1 over a wide range of
# angles, and the one-move evasion finds no move that keeps the links
# clear of it.
#
# ## What this adds up to
#
# * The dynamic roadmap does its job in the hand space: the update costs a
#   fraction of a millisecond at the median, far inside the 10 ms tick, and
#   the plan follows the obstacles.
# * Committing an edge only when nothing can reach it in time keeps the
#   arm out of contacts while moving, in every episode here, and with the
#   time-resolved test it still lets the arm move away from an obstacle that
#   is close. It does not by itself protect an arm at rest; the evasion
#   does that in these episodes: no contact at rest in the 200 random
#   hand-space episodes at 0.3 m/s, and 1 in the 1000 held-out ones; 1 of
#   200 at 0.5 m/s. A slower arm is caught more often (4 of 40).
# * The whole arm fares worse: run into at rest in 9 of 20 random
#   episodes, 5 of them by a circle that crosses the base, which no motion
#   avoids; it is not hit in `circles_crossing`. Its cell index lists most
#   edges for a large obstacle near the base, and the certified re-check
#   then costs milliseconds per tick, with rare ticks longer than the 10 ms
#   tick.
