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
# # 5. Tables 1-2: processing time over 20 repetitions
#
# The paper times its MATLAB implementation over 20 repetitions for each map
# and sample count and reports the mean processing time and a path length
# (it does not say whether the length is from one run or an average). We time
# the same work, sampling, roadmap and query (`scara.plan`), once for each of
# the 20 seeds in `scara.replication.experiments.TABLE_SEEDS`, after one untimed warm-up
# run, and report the mean, standard deviation, minimum and maximum time; the
# mean and standard deviation of the path length over the runs that found a
# path; the length of the figure run (seed `FIGURE_SEED`, Figs. 4-7); and the
# ratio to the exact shortest path. Timings vary from run to run and machine
# to machine: the cells that show them are excluded from the notebook's
# output comparison (tag `nbval-ignore-output`); everything else is
# deterministic. Exact edge checks, with the planner's default of trying the
# direct start-goal edge first (blocked on both maps, so it changes nothing).

# %%
import pandas as pd

import scara
from scara.machine import machine_info
from scara.replication.experiments import (PAPER_MACHINE, TABLE_SEEDS, growth_table, paper_table_files, save_table,
                                           summarize_timings, timing_runs)

maps = [scara.load_scenario(name) for name in ("circles", "squares")]
runs = pd.concat([timing_runs(sc, n_values=(100, 1000), seeds=TABLE_SEEDS) for sc in maps], ignore_index=True)
table = summarize_timings(runs)
print(f"{len(runs)} timed runs: {len(TABLE_SEEDS)} seeds x 2 sample counts x 2 maps")

# %% [markdown]
# ## What does not depend on the machine: found paths and their lengths

# %%
lengths = table[["map", "n", "runs", "found", "colliding_runs", "length_mean_m", "length_std_m", "length_figure_run_m",
                 "ratio_to_optimum_mean", "paper_length_m"]].round(5)
lengths

# %%
assert (table["colliding_runs"] == 0).all()  # exact edges: no run collides
assert (table["ratio_to_optimum_mean"] >= 1).all()
assert (table.loc[table["n"] == 1000, "found"] == len(TABLE_SEEDS)).all()
by_n = table.pivot(index="map", columns="n", values="length_mean_m")
assert list(by_n.index) == ["circles", "squares"]
assert (by_n[1000] < by_n[100]).all()  # more samples, shorter paths, on both maps

# %% [markdown]
# ## Tables 1 and 2, with the paper's numbers beside ours

# %% tags=["nbval-ignore-output"]
info = machine_info()
print(f"ours: Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, networkx {info['networkx']}, "
      f"pandas {info['pandas']}; {info['cpu']}, {info['cores']} cores")
print(f"paper: {PAPER_MACHINE}")
shown = table[["map", "n", "mean_ms", "std_ms", "min_ms", "max_ms", "paper_mean_s", "speed_up", "length_mean_m",
               "length_figure_run_m", "paper_length_m"]]
for stem, rows in paper_table_files(table).items():
    print("wrote", save_table(rows, stem))
shown.round(4)

# %% [markdown]
# The speed-up is the paper's mean time divided by ours: a different
# language, machine and implementation, so it says how cheap the algorithm
# is when written with vectorised exact checks, not that one machine is
# faster. The paper's time grows sevenfold from 100 to 1000 points on the
# squares but only by half on the circles; ours grows roughly in proportion
# to n on both maps.

# %% tags=["nbval-ignore-output"]
growth_table(table).round(2)
