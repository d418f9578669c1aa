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
# # 1. The two scenarios (paper Figs. 2-3)
#
# The paper's maps, exactly as published: two circles of radius 0.2 m, and
# three squares of side 0.3 m, with their start and goal points
# (section 3.2). The paper never says where the arm's base stands. With the
# base at the origin, the arm (L1 + L2 = 0.65 m, |L1 - L2| = 0.05 m) cannot
# reach the published start and goal points, so the base placement is our
# choice, made by one rule for both maps and written in each scenario file.
# This notebook draws both maps with the reachable annulus for our base and
# for a base at the origin.

# %%
import matplotlib.pyplot as plt

import scara
from scara.plots.maps import scenario_figure
from scara.replication.experiments import save_figure, scenario_reach_table, shortest_path_reach_table

circles = scara.load_scenario("circles")
squares = scara.load_scenario("squares")

# %% [markdown]
# ## Reach of the published points
#
# Distance of each start and goal point from a base at the origin and from
# our base, against the reachable interval [0.05, 0.65] m.

# %%
reach = scenario_reach_table((circles, squares))
reach

# %%
assert not reach["reachable"].all()  # the published points are out of reach from the origin ...
assert reach["reachable from our base"].all()  # ... and within reach from our base
assert reach.loc[0, "r from origin [m]"] == 0.8062  # the circles' start
print(f"our bases: circles {circles.arm.base_xy_m} m, squares {squares.arm.base_xy_m} m")

# %% [markdown]
# ## Why the base stands where it does
#
# The rule, from the scenario files: on a 5 cm grid, among base positions at
# least 5 cm clear of every obstacle, take the one that keeps the exact
# shortest collision-free path farthest from both reach limits.

# %%
for sc in (circles, squares):
    print(f"{sc.name}:\n  {sc.base_reason}\n")

# %% [markdown]
# How far the exact shortest path stays inside both reach limits of our base
# (distances from the base computed exactly from the path's segments and
# arcs). The search over the whole grid that picks these bases is in
# notebook 6 (`scara.planning.hand.base_placement.place_base`).

# %%
path_reach = shortest_path_reach_table((circles, squares))
path_reach.round(4)

# %%
assert (path_reach["inside the inner limit by [m]"] > 0.09).all()
assert (path_reach["inside the outer limit by [m]"] > 0.09).all()

# %% [markdown]
# ## Figures 2 and 3
#
# Grey: obstacles. Dotted: the sampling bounds (our choice: the box
# [0, 0.8] x [0, 0.8] m that holds every published point). Blue dashed: the
# reach of our base (inner and outer circle). Red dashed: the reach of a base
# at the origin, which misses the start (and, for the squares, the goal).

# %%
for sc, name in ((circles, "fig02_scenario_circles.png"), (squares, "fig03_scenario_squares.png")):
    fig = scenario_figure(sc, title=f"{sc.name}: {name[:5].replace('fig0', 'Fig. ')}", other_arm=scara.PAPER_ARM)
    print("wrote", save_figure(fig, name))
    plt.show()
