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
# # 8. How close to optimal, how fast: PRM, PRM*, lazy PRM* and four samplers
#
# Beyond the paper. The paper's Tables 1-2 have one run per setting, from
# which it concludes that 1000 points give a shorter path than 100. Here
# every setting is run over seeds, and each path is measured against the
# optimum:
#
# * **planners**: PRM with k = 10 (the paper's), PRM* (k(n) = ceil(e (1 +
#   1/d) ln n)) and lazy PRM* (the same roadmap, edges checked only on the
#   paths its searches find), `scara.planning.prm`, `scara.planning.lazy`;
# * **samplers**: uniform, Halton, Gaussian (Boor et al. 1999) and the bridge
#   test (Hsu et al. 2003), `scara.planning.samplers`;
# * **maps**: circles, squares and `narrow`, whose only route runs through a
#   4 mm slit in a wall (`data/scenarios/narrow.toml`);
# * **spaces**: the hand (the paper's point robot), and the whole arm in
#   joint space on the paper's two maps (the narrow map has no whole-arm
#   route).
#
# The optimum is the exact shortest hand path in the hand space
# (`scara.planning.hand.reference`); in the joint space it is the 1024 x 1024
# grid reference, an upper bound of the optimum within 2.75 %, so a PRM can
# come out below it (a ratio under 1).
#
# **One sweep's output.** Every number below comes from one run of the
# sweep runner (`python -m scara sweep`, `scara.study.sweep`) on the spec
# `data/sweeps/convergence.toml`: `make reproduce`'s size, n to 10 000 in
# the hand space and 3000 in the joint space, 10 seeds per cell, about 4
# minutes on 2 cores. The full study (n = 100 to 100 000, 10 values, 50 seeds;
# hours on 2 cores, minutes on a cluster) is `data/sweeps/convergence_full.toml`:
# run it with `python -m scara sweep data/sweeps/convergence_full.toml --jobs N
# --out results/convergence_full_runs.parquet` (or `--scheduler tcp://HOST:8786`
# for a Dask cluster), then this notebook with
# `SCARA_SWEEP_SPEC=data/sweeps/convergence_full.toml`. The runs are kept in
# `results/<spec>_runs.parquet` (and `.csv`), committed; a rerun resumes and
# skips the runs already there, so `make reproduce` runs only the runs that
# file lacks (none: delete it to run the whole sweep anew), and `make test`,
# which writes into a scratch folder, starts from a copy of it
# (`scara.replication.convergence.resume_path`). Rows that are not runs of
# the spec (another seed, another grid) are dropped and run again.
# `tests/replication/test_convergence.py` replans a random sample of the committed runs
# and checks that they are the same bits, the timings aside. Seeds: each run's seed is spawned from one
# `numpy.random.SeedSequence` by its position in the grid; every planner of a
# cell gets the same seed, so the three planners are compared on the same
# samples. Timings depend on the machine: the cells that show them are
# excluded from the notebook's output comparison (tag `nbval-ignore-output`).

# %%
import pandas as pd

from scara.plots.convergence import convergence_figure, passage_figure, time_figure
from scara.replication.convergence import (first_within, lazy_twins, paper_claim, passage_table, resume_path, slopes,
                                           spec_path, summary)
from scara.replication.experiments import save_figure, save_table
from scara.study.sweep import load_spec, run_sweep

SPEC = spec_path()
runs = run_sweep(load_spec(SPEC), jobs=2, out=resume_path(SPEC), progress=False)
table = summary(runs)
print(f"{SPEC.name}: {len(runs)} runs, {int(runs['found'].sum())} found a path; {len(table)} cells")
print(runs.groupby(["space", "map"]).size().to_string())

# %% [markdown]
# ## The excess length, per planner, sampler and n
#
# `length / optimum - 1` over the runs that found a path: the median and the
# 10-90 % band over the seeds. A cell with no found path is blank.

# %%
hand = table.query("space == 'hand'")
excess = hand.pivot_table(index=["map", "planner", "sampler"], columns="n", values="excess_median")
save_table(table.drop(columns=["seconds_median"]), "convergence_summary")
excess.mul(100).round(2)

# %%
fig = convergence_figure(table, "hand")
save_figure(fig, "convergence_hand.png")

# %%
assert (runs.loc[(runs["space"] == "hand") & runs["found"], "ratio"] >= 1 - 1e-9).all()  # no path beats the optimum
# PRM* converges and the paper's PRM (k = 10) does not: at n = 10 000 (uniform samples) PRM* is within 1 %,
# PRM stays 4 % above the optimum on both paper maps.
assert (excess.loc[(["circles", "squares"], "prm*", "uniform"), 10_000] < 0.01).all()
assert (excess.loc[(["circles", "squares"], "prm", "uniform"), 10_000] > 0.03).all()

# %% [markdown]
# **Fitted slopes.** The least-squares slope of log10(median excess) against
# log10(n), from n = 500 on. With uniform samples PRM*'s excess falls about
# as n^-0.45 on both paper maps; PRM's (k = 10) about as n^-0.2, and at
# n = 10 000 it is still 4 % above the optimum: a fixed k does not make PRM
# asymptotically optimal (Karaman and Frazzoli 2011), and these numbers do
# not show it converging.

# %%
excess_slopes = slopes(hand, "excess_median", min_n=500)
save_table(excess_slopes, "convergence_excess_slopes")
excess_slopes.pivot_table(index=["map", "planner"], columns="sampler", values="slope").round(2)

# %%
by_line = excess_slopes.set_index(["map", "planner", "sampler"])["slope"]
assert (by_line.loc[(["circles", "squares"], "prm*", "uniform")] < -0.3).all()
assert (by_line.loc[(["circles", "squares"], "prm", "uniform")] > -0.3).all()

# %% [markdown]
# **The smallest n within 1 % of the optimum** (median over the seeds that
# found a path; blank: no n of this sweep reaches it).

# %%
within = first_within(hand, 0.01)
save_table(within, "convergence_within_1pct")
within.pivot_table(index=["map", "planner"], columns="sampler", values="n_within", dropna=False)

# %% [markdown]
# ## The paper's claim, tested: "1000 points give a shorter path than 100"
#
# Per map, space and planner, with uniform samples: a one-sided Mann-Whitney
# U test (`scipy.stats.mannwhitneyu`) of "the lengths at n = 1000 are
# stochastically smaller than at n = 100", over the seeds. A run that found no
# path counts as infinitely long. In the joint space the length is the plan's
# joint-space cost [rad], which that planner minimises.

# %%
claim = paper_claim(runs)
save_table(claim, "convergence_paper_claim")
claim.round(5)

# %%
p = claim.set_index(["map", "space", "planner"])["p_value"]
assert (p.loc[(["circles", "squares"], "hand", ["prm", "prm*", "lazy-prm*"])] < 0.01).all()  # the claim holds in the hand space

# %% [markdown]
# In the hand space the claim holds on both paper maps for every planner
# (p < 0.01 with 10 seeds each). On the narrow map it holds for PRM*
# (p = 0.04) only through success: no run finds the slit at n = 100, three
# in ten do at n = 1000. In the joint space the claim is not supported at 10
# seeds (p = 0.04 to 0.60): PRM*'s cost at n = 100 already lies within 0.2 %
# of the grid reference (below it on the squares map), and that of the
# paper's PRM (k = 10) does not fall between n = 100 and 1000.

# %% [markdown]
# ## The whole arm: joint-space cost against the grid reference

# %%
joint = table.query("space == 'joint'")
joint.pivot_table(index=["map", "planner", "sampler"], columns="n", values="excess_median").mul(100).round(2)

# %%
fig = convergence_figure(table, "joint")
save_figure(fig, "convergence_joint.png")

# %% [markdown]
# The joint-space figure has a linear axis, in per cent, since costs fall
# below the grid reference (an upper bound of the optimum, the dashed line at
# 0): PRM* from n = 300 on, by up to 1 %. The bridge test finds no
# whole-arm path at all (success below): its samples crowd the edges of the
# C-obstacles and leave the wide free regions empty.

# %%
success = table.pivot_table(index=["space", "map", "planner", "sampler"], columns="n", values="success_rate")
save_table(success.reset_index(), "convergence_success")
success.mul(100).round(0)

# %% [markdown]
# ## The narrow passage
#
# The `narrow` map's only route runs through a 4 mm slit; the squares map's
# shortest path runs through a 17.8 mm gap, and it has detours. Per sampler
# and n: the share of runs that found a path, and of found paths that go
# through the passage (the `[passage]` marker of each scenario file).

# %%
passage = passage_table(runs)
save_table(passage, "convergence_passage")
passage.pivot_table(index=["map", "planner", "sampler"], columns="n", values="success_pct").round(0)

# %%
passage.pivot_table(index=["map", "planner", "sampler"], columns="n", values="through_passage_pct").round(0)

# %%
fig = passage_figure(passage, "narrow", "prm*")
save_figure(fig, "convergence_narrow.png")

# %%
narrow = passage.query("map == 'narrow'").set_index(["planner", "sampler", "n"])
assert (narrow["through_passage_pct"].dropna() == 100).all()  # the slit is the only route
assert narrow.loc[("prm*", "uniform", 10_000), "success_pct"] >= 50
assert narrow.loc[("prm*", "bridge", 10_000), "success_pct"] == 0

# %% [markdown]
# A surprise, shown rather than explained away: the bridge test alone finds
# the slit best at n = 500 to 2000 and then stops finding any path at
# n = 5000 and 10 000. Its samples lie where obstacles (or the bounds) are
# close on two sides; as n grows each node's k nearest neighbours are all
# nearby bridge samples, and the clusters along the wall, the slit and the
# box edges no longer join each other or the start and the goal, which lie
# in open space. Hsu et al. mix the bridge test with uniform samples; the
# sampler here is the pure test, as OMPL's
# `BridgeTestValidStateSampler` define it.

# %% [markdown]
# ## Lazy PRM*: the same paths for far fewer edge checks
#
# Each lazy PRM* run against the PRM* run of the same seed (the same
# samples): whether both found a path, the largest relative difference of
# their lengths, and the median ratio of their edge checks and plan times.

# %%
twins = lazy_twins(runs)
save_table(twins, "convergence_lazy_twins")
twins[["map", "space", "pairs", "same_found_pct", "length_diff_max", "checks_ratio_median"]]

# %%
assert (twins["same_found_pct"] == 100).all() and (twins["length_diff_max"] <= 1e-12).all()
assert (twins["checks_ratio_median"] >= 10).all()

# %% tags=["nbval-ignore-output"]
lazy_twins(runs, by=("map", "space", "n")).pivot_table(index=["map", "space"], columns="n",
                                                        values="time_ratio_median").round(2)

# %% [markdown]
# Plan time, eager PRM* over lazy PRM* (above; machine-dependent). Lazy
# wins where the eager check of every candidate is the cost: on the circles
# map and in the joint space from n = 300 on, on the squares map from a few
# thousand samples. It loses where its repeated searches cost more than the
# checks they spare: at small n on the squares map, and on the narrow map
# wherever most runs find no path, since it then searches, checks and
# searches again until every route is known to be blocked.

# %% [markdown]
# ## Time against n

# %% tags=["nbval-ignore-output"]
fig = time_figure(table, "hand")
save_figure(fig, "convergence_time_hand.png")
time_slopes = slopes(hand, "seconds_median", min_n=1000)
save_table(time_slopes, "convergence_time_slopes")
time_slopes.query("sampler == 'uniform'").round(2)

# %% tags=["nbval-ignore-output"]
save_table(table[["map", "space", "planner", "sampler", "n", "seconds_median", "edges_checked_median",
                  "validity_checks_median"]], "convergence_time")
table.pivot_table(index=["space", "map", "planner"], columns="n", values="seconds_median").round(3)

# %% [markdown]
# The validity checks each sampler spends for its n valid samples (medians;
# deterministic):

# %%
hand.pivot_table(index=["map", "sampler"], columns="n", values="validity_checks_median",
                 aggfunc="first").astype(int)
