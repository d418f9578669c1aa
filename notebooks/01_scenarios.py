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
import numpy as np
import matplotlib.pyplot as plt

import scara
from scara.replication.experiments import save_figure
from scara.plotting import draw_reach, draw_scenario

circles = scara.load_scenario("circles")
squares = scara.load_scenario("squares")

# %% [markdown]
# ## Reach of the published points
#
# Distance of each start and goal point from a base at the origin and from
# our base, against the reachable interval [0.05, 0.65] m.

# %%
rows = []
for sc in (circles, squares):
    for label, p in (("start", sc.start), ("goal", sc.goal)):
        d0 = float(scara.model.arm.distance_from_base(p, scara.PAPER_ARM))
        d1 = float(scara.model.arm.distance_from_base(p, sc.arm))
        rows.append((sc.name, label, p, round(d0, 4), bool(scara.is_reachable(p, scara.PAPER_ARM)), round(d1, 4),
                     bool(scara.is_reachable(p, sc.arm))))
import pandas as pd

reach = pd.DataFrame(rows, columns=["map", "point", "xy [m]", "r from origin [m]", "reachable", "r from our base [m]",
                                    "reachable from our base"])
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

# %%
for sc in (circles, squares):
    ref = scara.shortest_path(sc)
    pts = ref.points(step_m=1e-4)
    r = scara.model.arm.distance_from_base(pts, sc.arm)
    print(f"{sc.name}: shortest path {ref.length_m:.4f} m, {r.min():.3f} to {r.max():.3f} m from the base "
          f"(margins {r.min() - sc.arm.r_min_m:.3f} m inside, {sc.arm.r_max_m - r.max():.3f} m outside)")
    assert r.min() - sc.arm.r_min_m > 0.09 and sc.arm.r_max_m - r.max() > 0.09

# %% [markdown]
# ## Figures 2 and 3
#
# Grey: obstacles. Dotted: the sampling bounds (our choice: the box
# [0, 0.8] x [0, 0.8] m that holds every published point). Blue dashed: the
# reach of our base (inner and outer circle). Red dashed: the reach of a base
# at the origin, which misses the start (and, for the squares, the goal).

# %%
for sc, name in ((circles, "fig02_scenario_circles.png"), (squares, "fig03_scenario_squares.png")):
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_scenario(ax, sc, title=f"{sc.name}: {name[:5].replace('fig0', 'Fig. ')}")
    draw_reach(ax, scara.PAPER_ARM, color="tab:red", label="base at the origin")
    ax.set_xlim(-0.15, 0.95)
    ax.set_ylim(-0.15, 0.95)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    print("wrote", save_figure(fig, name))
    plt.show()
