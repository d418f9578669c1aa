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
# # 2. PRM paths in Cartesian space (paper Figs. 4-7)
#
# The paper's runs: 100 and 1000 samples on both maps. Ours use the same
# sample counts, k = 10 nearest neighbours, the Euclidean metric of eq. (8),
# uniform sampling in the bounds, one fixed seed
# (`scara.replication.experiments.FIGURE_SEED`, chosen before any run), and the
# **exact** edge check: every straight edge is tested in closed form against
# every obstacle and the arm's reach. Each figure also shows the exact
# shortest collision-free path (dashed purple), the yardstick: a PRM path can
# only be longer, unless it collides.
#
# The direct start-goal edge, which the planner tries first by default, stays
# on for these exact runs: on both maps the obstacles block it, so it changes
# nothing. The unchecked and coarsely checked runs further down turn it off
# (`try_direct=False`, the paper's setting, in which start and goal join the
# roadmap only): a nodes-only check would accept the straight line through
# the obstacles (`scara.replication.experiments.replication_plan`).

# %%
import matplotlib.pyplot as plt

import scara
from scara.plots.maps import paths_figure, plan_figure
from scara.replication.experiments import (FIGURE_RUNS, FIGURE_SEED, RATE_SEEDS, collision_rates, edge_check_panels,
                                           figure_plans, figure_runs_table, save_figure, save_table,
                                           summarize_collision_runs)

maps = {name: scara.load_scenario(name) for name in ("circles", "squares")}
optimum = {name: scara.shortest_path(sc) for name, sc in maps.items()}
for name, ref in optimum.items():
    print(f"{name}: exact shortest collision-free path {ref.length_m:.6f} m through {len(ref.waypoints())} waypoints")

# %% [markdown]
# ## Figures 4-7: exact edge checks

# %%
runs = figure_plans(maps, seed=FIGURE_SEED)
for (name, n), r in runs.items():
    fig = plan_figure(maps[name], r, optimum[name], title=f"Fig. {FIGURE_RUNS[name, n]}: {name}, n = {n}, exact edges")
    print("wrote", save_figure(fig, f"fig{FIGURE_RUNS[name, n]:02d}_prm_{name}_n{n}.png"))
    plt.show()

# %%
figure_runs = figure_runs_table(maps, runs, optimum)
save_table(figure_runs, "figs04-07_runs")
figure_runs

# %%
assert figure_runs["found"].all()
assert not figure_runs["collides"].any()  # exact edges: no collision, at 100 or 1000 samples
assert (figure_runs["ratio"] >= 1.0).all()  # never shorter than the optimum

# %% [markdown]
# Our paths are longer than the paper's, and ours never collide. The paper's
# 100-point circle path (0.88845 m) is *shorter* than the exact optimum
# (0.892486 m), so it cannot be collision-free, although the paper presents it
# as such (see notebook 6). The 1000-point paths come closer to the optimum,
# as a PRM's should.
#
# ## The same runs with unchecked and coarsely checked edges
#
# Same seed, hence the same samples; only the local planner differs:
# `nodes-only` accepts every edge between two free samples, `discrete`
# checks points every 5 cm along each edge (a quarter of a circle's radius).

# %%
for name, n in FIGURE_RUNS:
    panels = edge_check_panels(maps[name], n, seed=FIGURE_SEED, exact=runs[name, n])
    fig = paths_figure(maps[name], panels, optimum[name], title=f"{name}, n = {n}, seed {FIGURE_SEED}",
                       show_roadmap=False)
    print("wrote", save_figure(fig, f"edge_checks_{name}_n{n}.png"))
    plt.show()

# %% [markdown]
# ## How often each edge check returns a colliding path
#
# Over 100 seeds per map, sample count and edge check. A path "collides" if
# any point of it, checked every 0.1 mm, lies more than 1e-9 m inside an
# obstacle or outside the arm's reach (a check independent of the exact
# segment tests).

# %%
rate_runs = collision_rates(list(maps.values()), n_values=(100, 1000), seeds=RATE_SEEDS, progress=False)
rates = summarize_collision_runs(rate_runs)
save_table(rates, "collision_rates", floatfmt=".3g")
rates

# %%
assert len(rate_runs) == 2 * 2 * 3 * len(RATE_SEEDS)  # one row per map, n, edge check and seed
exact = rates.query("edge_check == 'exact'")
assert (exact["colliding"] == 0).all() and (exact["shorter_than_optimum"] == 0).all()
unchecked = rates.query("edge_check == 'nodes-only'")
assert (unchecked["colliding"] > 0).all()  # at both sample counts, on both maps
assert (rates.query("edge_check == 'discrete 5 cm'")["colliding"] > 0).all()  # the 5 cm check misses some too
print(f"over {len(RATE_SEEDS)} seeds: exact edges never collide; nodes-only edges collide in "
      f"{unchecked['colliding_%'].min():.0f}% to {unchecked['colliding_%'].max():.0f}% of the runs")

# %% [markdown]
# At n = 1000 most roadmap edges are shorter than 5 cm (samples lie about
# 2 cm apart), so the 5 cm check sees only their end points and behaves like
# `nodes-only`; at n = 100 it still catches most long edges through the
# circles.
#
# The paper explains its 1000-point collisions by "points too close to the
# obstacles". With exact edge checks the number of samples does not matter:
# no path collides, at 100 or 1000 points. What produces colliding paths is
# the local planner: unchecked edges collide often at both sample counts,
# and a 5 cm step misses thin corners and the 17.8 mm gap between squares 1
# and 3. How deep they cut is in `median_depth_mm`. That the paper's 1000-point
# paths collide while its 100-point ones mostly did not (except the circle
# path, see notebook 6) suggests edges checked at a coarse resolution, the
# likely cause, not the density of samples.
