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
# # 6. Discussion: what the paper gets wrong, and what we chose
#
# Every point of the README's list "What the paper gets wrong, and what we
# chose" (README, discrepancies 1-8), each shown with numbers that the code
# computes (none is typed in): the reach of the published points and the
# base placement (1), eq. (1) (2), eqs. (6)-(7) against a symbolic derivation
# of eqs. (4)-(5) (3), gravity (4), the overlapping circles (5), the path
# lengths of Tables 1-2 against the exact optimum (6), where collisions come
# from (7), the narrow passage of the squares map (8), and the choices the
# paper leaves open. A summary table closes the notebook. The computations
# live in `scara.replication.discussion` (one function per table) and
# `scara.planning.hand.base_placement`; this notebook calls them, shows the
# tables and asserts the headline numbers.
#
# Seeds: one generator for the random configurations of point 2
# (`discussion.EQ1_SEED`); every PRM run is seeded by its own seed, listed
# where it is used.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import scara
from scara.model import symbolic
from scara.model.dynamics import PAPER_PRINTED_COEFFICIENTS, gravity_torque, model_coefficients
from scara.planning.hand.base_placement import place_base
from scara.plots.maps import (collision_examples_figure, eq1_error_map_figure, gap_figure, placement_failures_figure,
                            printed_torques_figure)
from scara.replication import discussion
from scara.replication.experiments import (FIGURE_SEED, PAPER_TABLES, collision_rates, figure_motion, save_figure,
                                           save_table, summarize_collision_runs)

circles = scara.load_scenario("circles")
squares = scara.load_scenario("squares")
MAPS = {"circles": circles, "squares": squares}
ARM = scara.PAPER_ARM  # base at the origin
optimum = {name: scara.shortest_path(sc) for name, sc in MAPS.items()}
print({name: round(ref.length_m, 6) for name, ref in optimum.items()})

# %% [markdown]
# ## 1. The published start and goal points are out of reach from the origin
#
# A base at the origin reaches only the annulus `|L1 - L2| <= r <= L1 + L2`.
# Eq. (2) takes the arccos of `(Px^2 + Py^2 - L1^2 - L2^2) / (2 L1 L2)`, which
# exceeds 1 beyond the outer circle: numpy returns NaN there, MATLAB (and
# numpy on a complex argument) a complex angle.

# %%
reach = discussion.reach_table(MAPS, ARM)
print(f"reachable annulus: {ARM.r_min_m:.3g} m <= r <= {ARM.r_max_m:.3g} m")
print("wrote", save_table(reach, "discussion_reach"))
reach

# %%
out_of_reach = reach.query("not `reachable from origin`")
assert list(zip(out_of_reach["map"], out_of_reach["point"])) == [("circles", "start"), ("squares", "start"),
                                                                  ("squares", "goal")]
assert (out_of_reach["eq. (2) arccos argument"] > 1).all()
assert reach.loc[0, "r from origin [m]"] == 0.8062 and reach.loc[2, "r from origin [m]"] == 0.8286
assert (reach["r from our base [m]"].between(ARM.r_min_m, ARM.r_max_m)).all()

# %% [markdown]
# ### The bases we chose, and why
#
# The paper never says where the base stands. The scenario files give our
# base and the reason (one rule for both maps).

# %%
for name, sc in MAPS.items():
    print(f"{name}: base {sc.arm.base_xy_m} m\n  {sc.base_reason}\n")

# %% [markdown]
# ### "Obvious" placements fail
#
# For each candidate base: is the base itself inside an obstacle, are the
# start and goal within reach, and does the exact shortest path *with* the
# reach limits (`scara.shortest_path` on the scenario with the base moved)
# equal the optimum *without* them (a huge arm standing far away)? Where it
# does not, the unconstrained optimum crosses the unreachable inner disc
# (`r < 0.05 m`) or leaves the outer circle (`r > 0.65 m`); its distance range
# from the candidate base is shown. The circles map is symmetric about
# x = 0.4 m and has two equally short optimal paths (left and right of the
# circles); the range is given for the better of the two. "margin" is how far
# the constrained shortest path stays from both reach limits, the quantity
# our rule maximises (`scara.planning.hand.base_placement.reach_margin_m`, exact
# from the path's segments and arcs).

# %%
placements = discussion.base_placement_table(MAPS)
print("wrote", save_table(placements, "discussion_base_placements"))
placements

# %%
verdict = placements.set_index(["map", "candidate"])["verdict"]
assert verdict["circles", "origin"] == verdict["squares", "origin"] == "start or goal out of reach"
assert verdict["circles", "centre of the bounds / map"] == "base inside an obstacle"
assert verdict["squares", "centre of the bounds / map"] == "optimum crosses the inner disc"
assert verdict["circles", "our base"] == verdict["squares", "our base"] == "ok"
our_margin = placements.query("candidate == 'our base'")["margin [m]"].to_numpy()
outside = placements.query("not `base in obstacle`")
assert (outside.groupby("map", sort=False)["margin [m]"].max().to_numpy() == our_margin).all()  # best of these
print(f"{(placements['verdict'] != 'ok').sum()} of {len(placements)} candidate placements fail")

# %% [markdown]
# ### The rule, carried out over the whole grid
#
# `scara.planning.hand.base_placement.place_base` applies the scenario files' rule
# to every point of the 5 cm grid from which both start and goal are within
# reach: bases at least 5 cm clear of every obstacle, the exact shortest path
# solved with the base there, its margin from both reach circles computed
# exactly from its segments and arcs, ties (within 1e-9 m) broken by the
# smallest x, then the smallest y. The winner and the runners-up of each map,
# beside the "obvious" candidates above:

# %%
searches = {name: place_base(sc) for name, sc in MAPS.items()}
search = discussion.base_search_table(searches, top=4)
print("wrote", save_table(search, "discussion_base_search"))
search

# %%
assert searches["circles"].base_xy_m == circles.arm.base_xy_m == (-0.05, 0.4)  # the rule gives the files' bases
assert searches["squares"].base_xy_m == squares.arm.base_xy_m == (0.75, 0.6)
best = search.set_index(["map", "rank"])
assert best.loc[("circles", 2), "base [m]"] == (0.85, 0.4) and best.loc[("circles", 2), "ties the winner"]  # the mirror
assert abs(searches["circles"].candidates.loc[0, "margin_m"] - searches["circles"].candidates.loc[1, "margin_m"]) < 1e-9
assert not best.loc[("circles", 3), "ties the winner"] and not best.loc[("squares", 2), "ties the winner"]
assert (search.loc[search["rank"] == 1, "margin [m]"].round(4).to_numpy() == our_margin).all()  # = best obvious one
print(f"squares: winner {best.loc[('squares', 1), 'base [m]']} margin {best.loc[('squares', 1), 'margin [m]']} m, "
      f"runner-up {best.loc[('squares', 2), 'base [m]']} margin {best.loc[('squares', 2), 'margin [m]']} m")

# %% [markdown]
# Two failures drawn: the circles with the base at the origin (the start lies
# outside the dashed outer reach circle), and the squares with the base at the centre
# of the map, where the unconstrained optimum (dashed) runs through the
# unreachable inner disc and the reachable shortest path (solid) must detour.

# %%
fig = placement_failures_figure(discussion.placement_failure_panels(MAPS))
print("wrote", save_figure(fig, "discussion_base_placements.png"))
plt.show()

# %% [markdown]
# ## 2. Eq. (1): a sign error and a lost quadrant
#
# Printed: `t1 = arctan[(Py k1 - Px k2) / (Px k1 - Py k2)]`; correct:
# `t1 = atan2(Py k1 - Px k2, Px k1 + Py k2)`, with `k1 = L1 + L2 cos t2` and
# `k2 = L2 sin t2` (`scara.model.arm.paper_eq1_q1` keeps the printed form). First
# the example of discrepancy 2, then many random configurations (elbow-down
# branch, `q2` in `[0, pi]`, base at the origin; `discussion.eq1_error_statistics`).

# %%
eq1 = discussion.eq1_example(ARM)
print(f"t = {tuple(eq1.q_rad.tolist())} rad -> hand {eq1.hand_xy_m.round(5)} m -> printed eq. (1): "
      f"{eq1.printed_q1_rad:.2f} rad, ours: {eq1.ours_q1_rad:.2f} rad")
assert round(eq1.printed_q1_rad, 2) == 1.50 and round(eq1.ours_q1_rad, 2) == 0.70

# %%
eq1_errors = discussion.eq1_error_statistics(ARM, n_configs=discussion.EQ1_CONFIGS, seed=discussion.EQ1_SEED)
eq1_stats = eq1_errors.table
print(f"printed eq. (1): hand misplaced by {eq1_errors.hand_error_median_m:.4f} m (median), more than 1 mm in "
      f"{eq1_errors.hand_error_over_1mm_pct:.2f} % of the configurations")
print("wrote", save_table(eq1_stats, "discussion_eq1_errors"))
eq1_stats

# %%
assert eq1_stats.loc[0, "correct (< 1e-9 rad) %"] < 1  # the printed formula is almost never right
assert 40 < eq1_stats.loc[1, "correct (< 1e-9 rad) %"] < 60  # fixing the sign alone: right in half the cases
assert eq1_stats.loc[1, "correct (< 1e-9 rad) %"] + eq1_stats.loc[1, "off by pi %"] == 100  # ... else off by pi
assert eq1_stats.loc[2, "max error [rad]"] < 1e-9

# %% [markdown]
# The error of the printed eq. (1) over the whole joint space (elbow-down
# branch): it is zero only along isolated curves.

# %%
fig = eq1_error_map_figure(*discussion.eq1_error_grid(ARM), eq1.q_rad, eq1.printed_q1_rad)
print("wrote", save_figure(fig, "discussion_eq1_error_map.png"))
plt.show()

# %% [markdown]
# ## 3. Eqs. (6)-(7) against a symbolic derivation of eqs. (4)-(5)
#
# `scara.model.symbolic` derives the torques with sympy from the energies of the
# point-mass model (m1 at the elbow, m2 at the hand, massless links; gravity
# along -y), by `tau_i = d/dt dL/dq_i' - dL/dq_i`, and reads off the
# coefficient of every term of eqs. (6)-(7). This is independent of
# `scara.model.dynamics`, whose hand-written coefficients it must match.

# %%
tau1_sym, tau2_sym = symbolic.lagrange_torques("vertical")
print("tau1 =", tau1_sym)
print("tau2 =", tau2_sym)
formulas = symbolic.symbolic_coefficients("vertical")
ours = symbolic.numeric_coefficients(ARM)
hand_written = model_coefficients(ARM)
assert all(abs(ours[key] - hand_written[key]) < 1e-12 for key in ours)

# %%
coefficients = discussion.coefficient_table(ARM)
print("wrote", save_table(coefficients, "discussion_eq6_coefficients"))
coefficients

# %%
misprints = coefficients[coefficients["misprint"]]
correct = coefficients.query("not misprint")
assert list(misprints["term"]) == ["tau1_S2_q1d_q2d", "tau1_S2_q2d2"]
assert list(misprints["symbolic"]) == [-0.89817, -0.449085] and list(misprints["printed"]) == [-0.769, -0.384]
assert (correct["printed"] == correct["symbolic truncated"]).all()  # the other eleven: truncated ...
not_rounded = correct.query("printed != `symbolic rounded`")
assert len(not_rounded) == 3  # ... not rounded: m2 l2^2 = 0.38493 is printed 0.384, three times
assert (misprints["printed"] == misprints["l2 in place of l1, truncated"]).all()
print(f"{len(misprints)} misprints: {', '.join(misprints['term'])}")
print(f"truncated, not rounded: {', '.join(not_rounded['term'])} ({not_rounded['symbolic'].iloc[0]} printed "
      f"{not_rounded['printed'].iloc[0]}); the misprints equal the formulas with l2 in place of l1 "
      f"({', '.join(str(formulas[k].subs(symbolic.l1, symbolic.l2)) for k in misprints['term'])})")

# %% [markdown]
# ### What the misprints cost along the paper's figure trajectories
#
# The figure runs of notebooks 03-04 (`scara.replication.experiments.figure_motion`:
# n = 100, `FIGURE_SEED`, timed by `scara.motion.time_path` with its
# defaults, sampled at 1 kHz) on both maps. The torque
# of eqs. (6)-(7) as printed is compared with the model's, split into the
# part due to the two misprints and the part due to truncation. Since the
# misprinted terms are velocity products, the error grows with the square of
# the speed: the same paths timed four times faster are shown too
# (`discussion.torque_error_table`).

# %%
figure = {name: figure_motion(sc) for name, sc in MAPS.items()}  # plan result, trajectory, tables by gravity
assert all(f[0].seed == FIGURE_SEED and f[0].found for f in figure.values())
torque_error = discussion.torque_error_table(MAPS, figure, misprint_terms=list(misprints["term"]), arm=ARM)
print("wrote", save_table(torque_error, "discussion_torque_error"))
torque_error

# %%
printed_err = torque_error.query("torque == 'printed eqs. (6)-(7)' and timing == 'as timed'")
assert (printed_err["max error [% of peak]"] < 1).all()  # small at these speeds ...
ratio = discussion.misprint_speed_ratios(torque_error)
assert ratio.shape == (2,) and ((ratio > 12) & (ratio < 20)).all()  # ... and grows with the speed squared (16x)
only_tau2 = torque_error.query("torque == 'two misprints only' and joint == 2")
assert (only_tau2["max error [N m]"] == 0).all()  # the misprints are in eq. (6) only
print("joint-1 misprint error grows by", ratio.round(2), "(circles, squares) when the speed is 4x")

# %% [markdown]
# ## 4. Gravity: vertical (as published) against horizontal (a real SCARA)
#
# Along the same figure trajectories: peak and RMS torque per joint with
# gravity in the plane of motion (eqs. (4)-(7)) and without it, and the share
# of the published (vertical) torque that is gravity, `G(q)` of eq. (3)
# (`discussion.gravity_table`).

# %%
gravity_table = discussion.gravity_table(MAPS, figure)
print("wrote", save_table(gravity_table, "discussion_gravity"))
gravity_table

# %%
assert np.allclose(figure["circles"][2]["vertical"]["tau1"] - figure["circles"][2]["horizontal"]["tau1"],
                   gravity_torque(figure["circles"][2]["vertical"][["q1", "q2"]].to_numpy(), circles.arm)[:, 0])
assert (gravity_table["RMS horizontal [N m]"] < gravity_table["RMS vertical [N m]"]).all()
assert (gravity_table.loc[gravity_table["joint"] == 2, "horizontal / vertical, RMS [%]"] < 10).all()
sq_run = scara.motion.report(figure["squares"][1], figure["squares"][2]["vertical"], squares)
print(f"squares figure run: nearest approach to a reach limit {sq_run.min_reach_margin_m * 1e3:.2f} mm, "
      f"peak |q1'| {sq_run.peak_qd_radps[0]:.3f} rad/s, peak |q1''| {sq_run.peak_qdd_radps2[0]:.2f} rad/s^2")

# %% [markdown]
# Gravity dominates the published torques: without it, what remains of the
# joint-2 torque is a few per cent. The squares' figure run is the exception
# for joint 1: its PRM path passes a few millimetres outside the unreachable
# inner disc (printed above), where the arm is nearly folded (q2 close to pi)
# and joint 1 must swing fast, so inertia there rivals gravity. Our base keeps
# the exact *shortest* path well inside both reach limits (point 1); a PRM
# path, made of random nodes, need not stay there.

# %%
fig = printed_torques_figure(figure, discussion.printed_torques(figure))
print("wrote", save_figure(fig, "discussion_torques.png"))
plt.show()

# %% [markdown]
# ## 5. The two circles overlap
#
# Radius 0.2 m each, centres 0.2 m apart: the discs overlap in a lens, and
# together form a single obstacle. No path passes between them.

# %%
c1, c2 = circles.obstacles
overlap = discussion.circle_overlap(c1, c2)
print(f"centre distance {overlap.centre_distance_m:.4g} m < sum of radii {overlap.radius_sum_m:.4g} m; "
      f"the circles cross at ({overlap.mid_xy_m[0]:.4g}, {overlap.mid_xy_m[1]:.4g} +- {overlap.half_chord_m:.5f}) m; "
      f"the union spans x from {overlap.union_x_m[0]:.4g} to {overlap.union_x_m[1]:.4g} m")
assert overlap.centre_distance_m < c1.radius + c2.radius
assert np.allclose(overlap.union_x_m, (0.1, 0.7))
assert overlap.lens_in_both  # the lens between the centres is inside both

# %% [markdown]
# ## 6. Path lengths of Tables 1-2 against the exact optimum
#
# A PRM path is a polyline in free space, so its length can only approach the
# exact shortest collision-free length from above. A reported length below
# the optimum proves a collision (or a different map).

# %%
paper_lengths = discussion.paper_length_table(MAPS, optimum)
print("wrote", save_table(paper_lengths, "discussion_paper_lengths"))
paper_lengths

# %%
must = paper_lengths.set_index(["map", "n"])["shorter than optimum: must collide"]
assert must["circles", 100] and must["circles", 1000]  # both circle paths, including the "free" one
assert not must["squares", 100] and not must["squares", 1000]  # the squares' lengths prove nothing
assert round(optimum["circles"].length_m, 6) == 0.892486 and PAPER_TABLES.loc[0, "paper_length_m"] == 0.88845
print(f"the 100-point circle path (paper: collision-free) is "
      f"{(optimum['circles'].length_m - PAPER_TABLES.loc[0, 'paper_length_m']) * 1e3:.3f} mm shorter than the optimum")

# %% [markdown]
# ## 7. Where collisions come from: the edge check, not the number of points
#
# `scara.replication.experiments.collision_rates` over 30 seeds (0 to 29,
# `discussion.DISCUSSION_SEEDS`) per case, k = 10, for n = 100 and 1000 and
# three local planners: `exact` (closed-form segment tests), `discrete 5 cm`
# (points 5 cm apart along each edge) and `nodes-only` (only the nodes are
# checked). It returns one row per run, path included; the rates per case
# are grouped from it (`summarize_collision_runs`). Exact runs try the direct
# start-goal edge first (the planner's default; the obstacles block it), the
# other two do not (`try_direct=False`, the paper's setting: a nodes-only
# check would accept the straight line through the circles). A returned path counts as
# colliding if a point of it, sampled every 0.1 mm, lies deeper than 1e-9 m
# inside an obstacle or out of reach.

# %%
runs = collision_rates(list(MAPS.values()), n_values=(100, 1000), seeds=discussion.DISCUSSION_SEEDS, progress=False)
rates = discussion.discussion_collision_rates(summarize_collision_runs(runs))
print("wrote", save_table(rates, "discussion_collision_rates"))
rates

# %%
assert len(runs) == 2 * 2 * 3 * 30  # maps x n x edge checks x seeds, each planned once
assert (rates.loc[rates["edge_check"] == "exact", "colliding"] == 0).all()  # exact never collides, at any n
assert (rates.loc[rates["edge_check"] == "nodes-only", "colliding"] > 0).all()  # nodes-only always can
worst = rates.loc[rates["colliding_%"].idxmax()]
print(f"exact checks: 0 colliding paths in {int(rates.loc[rates['edge_check'] == 'exact', 'found'].sum())} found; "
      f"worst: {worst['map']}, n = {worst['n']}, {worst['edge_check']}: {worst['colliding']} of {worst['found']}")

# %% [markdown]
# The same runs (the table of runs keeps every path): the lengths of the
# colliding ones, and the shortest of each case, against the paper's
# (`discussion.prm_length_table`).

# %%
lengths = discussion.prm_length_table(runs, optimum)
assert (lengths["colliding"].to_numpy() == rates["colliding"].to_numpy()).all()  # the same runs as above
print("wrote", save_table(lengths, "discussion_prm_lengths"))
lengths

# %%
shortest_colliding_circles = runs.query("map == 'circles' and colliding")["length_m"].min()
shortest_circles = runs.query("map == 'circles' and found")["length_m"].min()
print(f"circles, k = 10: shortest colliding path {shortest_colliding_circles:.5f} m, shortest of all "
      f"{shortest_circles:.5f} m; the paper's 1000-point path: "
      f"{PAPER_TABLES.loc[1, 'paper_length_m']} m, its 100-point path: {PAPER_TABLES.loc[0, 'paper_length_m']} m")
assert shortest_colliding_circles > optimum["circles"].length_m > PAPER_TABLES.loc[1, "paper_length_m"]
assert shortest_circles > PAPER_TABLES.loc[0, "paper_length_m"]

# %% [markdown]
# No k = 10 run comes near the paper's circle lengths, even with nodes-only
# checks: a colliding k-nearest path only cuts a little into an obstacle
# between two close nodes, and still goes around the union of the circles.
# To be as far below the optimum as the paper's 1000-point path is, a path
# must jump *across* the obstacle, which needs long edges. So
# here is k raised to 50 and 300 (n = 1000, circles, seeds 0 to 9,
# `discussion.long_edge_runs`): with
# long edges and no edge check the paths drop well below the optimum; with
# exact checks they approach it from above and never cross it.

# %%
long_edges = discussion.long_edge_table(discussion.long_edge_runs(circles, k_values=(10, 50, 300), n=1000,
                                                                  seeds=discussion.LONG_EDGE_SEEDS))
print("wrote", save_table(long_edges, "discussion_long_edges"))
long_edges

# %%
le = long_edges.set_index(["k", "edge_check"])
assert (long_edges.loc[long_edges["edge_check"] == "exact", "shortest [m]"] > optimum["circles"].length_m).all()
assert le.loc[(300, "nodes-only"), "shortest [m]"] < PAPER_TABLES.loc[1, "paper_length_m"]
assert le.loc[(10, "nodes-only"), "shortest [m]"] > optimum["circles"].length_m
print(f"k = 300, nodes-only: shortest {le.loc[(300, 'nodes-only'), 'shortest [m]']} m, "
      f"median {le.loc[(300, 'nodes-only'), 'median [m]']} m; the paper: {PAPER_TABLES.loc[1, 'paper_length_m']} m")
thin_opt = discussion.thin_circle_optima(circles, radii_m=(0.1, 0.1001))
print(f"if the 0.2 m were the circles' diameter: radius 0.1 m, the circles touch at (0.4, 0.4) and the optimum is "
      f"the straight line, {thin_opt[0.1]:.5f} m; radius 0.1001 m closes that point: optimum {thin_opt[0.1001]:.5f} m")
assert thin_opt[0.1001] < PAPER_TABLES.loc[1, "paper_length_m"] < PAPER_TABLES.loc[0, "paper_length_m"]

# %% [markdown]
# **What this suggests (an inference, not a fact: the paper shows neither its
# code nor its figures).** The paper's circle lengths (both below the exact
# optimum) cannot come from a k-nearest PRM with k = 10 on the published
# obstacles, whatever the edge check: ours never gets below the optimum.
# They fit a connection rule with long edges whose collision test misses
# part of the obstacles. MATLAB's `mobileRobotPRM`, the obvious tool in "M-code",
# connects every pair of nodes within `ConnectionDistance` (default: inf)
# whose straight line is free *in the occupancy grid it is given*; a coarse
# grid, or a grid of obstacles drawn smaller than the published ones, would
# give exactly such paths. The "points too close to the obstacles"
# explanation of the paper does not: with exact edge checks, more points
# never produce a collision (table above). One more reading fits both circle
# lengths: circles of radius just over 0.1 m (0.2 m read as a diameter, the
# touching point closed, as a grid would) have an optimum (printed above)
# just below both of the paper's circle lengths. We cannot decide
# between these without the authors' code.

# %%
fig = collision_examples_figure(MAPS, discussion.collision_examples(runs, n=1000), optimum)
print("wrote", save_figure(fig, "discussion_collisions.png"))
plt.show()

# %% [markdown]
# ## 8. The narrow passage of the squares map
#
# Squares 1 and 3 overlap in y and leave a vertical gap between them, whose
# width and extent follow from their bounding boxes. The exact
# shortest path runs through it. A PRM path uses the gap if it crosses or
# touches the gap's width at y = 0.55 m (the squares block that line
# elsewhere near the gap): the segment that the scenario file marks as the
# map's `[passage]` (`scara.world.passage.Passage.crosses`). Exact edge
# checks, the 30 seeds of point 7.

# %%
sq1, sq2, sq3 = squares.obstacles
gap = discussion.gap_between(sq1, sq3)
waypoints = optimum["squares"].waypoints()
print(f"gap: x from {gap.x_m[0]:.6g} to {gap.x_m[1]:.6g} m ({gap.width_mm:.3f} mm wide), "
      f"y from {gap.y_m[0]:.4g} to {gap.y_m[1]:.4g} m")
print("exact shortest path waypoints [m]:\n", waypoints.round(6))
assert round(gap.width_mm, 3) == 17.845
passage = gap.across(0.55)
assert (passage.from_xy_m, passage.to_xy_m) == (squares.passage.from_xy_m, squares.passage.to_xy_m)
assert np.allclose(waypoints[1], (gap.x_m[0], sq1.bbox[3])) and np.allclose(waypoints[2], (gap.x_m[1], sq3.bbox[2]))

# %%
gap_usage = discussion.gap_usage_table(runs, squares.passage, name="squares", n_values=(100, 1000))
print("wrote", save_table(gap_usage, "discussion_gap_usage"))
gap_usage

# %%
assert gap_usage.loc[1, "through the gap [%]"] > gap_usage.loc[0, "through the gap [%]"]
assert (gap_usage["mean length through the gap [m]"] < gap_usage["mean length around [m]"]).all()

# %%
fig = gap_figure(squares, runs.query("map == 'squares' and edge_check == 'exact' and n == 1000 and found")["path"],
                 waypoints, gap.x_m, gap.y_m, title="squares: PRM paths, n = 1000, exact checks",
                 zoom_title=f"the gap: {gap.width_mm:.3f} mm")
print("wrote", save_figure(fig, "discussion_gap.png"))
plt.show()

# %% [markdown]
# ## 9. What the paper leaves open, and where each choice is set
#
# Values read from the code, not typed in (`discussion.open_choices_table`).

# %%
choices = discussion.open_choices_table(circles, squares)
assert circles.bounds == squares.bounds
print("wrote", save_table(choices, "discussion_open_choices"))
choices

# %% [markdown]
# ## Summary

# %%
summary = discussion.summary_table(
    circles=circles, squares=squares, reach=reach, placements=placements, eq1=eq1, eq1_errors=eq1_errors,
    model_coeffs=ours, torque_error=torque_error, gravity=gravity_table, overlap=overlap, optimum=optimum,
    paper_lengths=paper_lengths, rates=rates, shortest_colliding_circles_m=shortest_colliding_circles,
    long_edges=long_edges, gap=gap, gap_usage=gap_usage)
print("wrote", save_table(summary, "discussion_summary"))
with pd.option_context("display.max_colwidth", None):
    display(summary)
