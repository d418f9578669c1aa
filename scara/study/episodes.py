"""The episode table: many random episodes per map and speed set, one row each.

:func:`episode_table` builds one roadmap per map (:func:`scara.online.simulate.build_online`), runs the
episodes of :func:`scara.online.episodes.random_crossings` on it for seeds ``0 .. episodes - 1``, and
returns one row per episode: the outcome, contacts, waits, replans and update-time percentiles, and whether
a circle passes over the arm's base (:func:`scara.online.episodes.sweeps_base`: unavoidable for the whole arm).
:func:`share_table` summarises it per map and speed set. The episodes run in chunks (about
:data:`CHUNKS_PER_SET` per map and speed set: each chunk builds its roadmap once) on the study runner
(:class:`scara.study.runner.Runner`: joblib's loky, one thread per worker, the workers capped at the chunks
and the cores); each depends only on its seed, and the rows are put in task order, so the table, timing
columns aside, is the same bits for any number of workers.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..online.episodes import random_crossings, sweeps_base
from ..online.simulate import DEFAULT_SPACE, OnlineSettings, build_online, run_episode
from ..planning.spaces import space_class
from ..world.scenario import load_scenario
from .runner import Runner, chunks, progress_bar

#: The columns that hold timings (they differ from run to run; everything else is the same bits).
TIMING_COLUMNS = ("update_p50_ms", "update_p99_ms", "update_max_ms", "lookup_p50_ms", "recheck_p50_ms",
                  "search_median_ms")
#: Chunks per map and speed set (each builds the map's roadmap once, so few and large).
CHUNKS_PER_SET = 10


def _chunk(map_name: str, space: str, speed_max_mps: float, seeds, settings: OnlineSettings | None, n: int, seed: int):
    base = load_scenario(map_name)
    static, dyn = build_online(base, space, n, seed=seed)
    rows = []
    whole = base.for_whole_arm()  # the whole arm where whole-arm plans stand it, whatever the space here
    for s in seeds:
        episode = random_crossings(base, int(s), speed_max_mps)
        ep = run_episode(episode, dyn, static, settings)
        summary = ep.summary()
        log = ep.log
        searched = log.loc[log["replanned"], "search_ms"]
        rows.append({
            "map": map_name, "space": space, "speed_max_mps": speed_max_mps, "episode": int(s),
            "reached_goal": summary["reached_goal"], "time_to_goal_s": summary["time_to_goal_s"],
            "waited": summary["waited"], "wait_time_s": summary["wait_time_s"], "evasions": summary["evasions"],
            "contacts_moving": summary["contacts_moving"], "contacts_standing": summary["contacts_standing"],
            "min_clearance_m": summary["min_clearance_m"], "replans": summary["replans"], "ticks": summary["ticks"],
            "update_p50_ms": summary["update_ms"]["p50"], "update_p99_ms": summary["update_ms"]["p99"],
            "update_max_ms": summary["update_ms"]["max"], "lookup_p50_ms": summary["phase_ms_median"]["lookup"],
            "recheck_p50_ms": summary["phase_ms_median"]["recheck"],
            "search_median_ms": float(searched.median()) if len(searched) else float("nan"),
            # a circle passes over the whole arm's base before the episode ends: the whole arm cannot avoid it (no
            # bearing on a body without the base, the hand's)
            "sweeps_base": sweeps_base(dataclasses.replace(whole, moving=episode.moving), float(log["t_s"].iloc[-1])),
        })
    return rows


def episode_table(maps=("circles", "squares"), speeds_mps=(0.3, 0.5), episodes: int = 100, *, space: str = DEFAULT_SPACE,
                  settings: OnlineSettings | None = None, n: int = 1000, seed: int = 0, first: int = 0, jobs: int = 1,
                  progress=False):
    """One row per episode, maps x speed sets x episodes (the module docstring); a :class:`pandas.DataFrame`.

    ``seed``: the roadmap's; episode ``e`` draws its circles from seed ``e``, for ``e`` in ``first ..
    first + episodes - 1`` (a set of episodes other than the notebook's). ``jobs``: worker processes.
    ``progress``: a tqdm bar over the chunks.
    """
    import pandas as pd

    size = max(1, episodes // CHUNKS_PER_SET)
    tasks = [(m, space, v, seeds, settings, n, seed) for m in maps for v in speeds_mps
             for seeds in chunks(range(first, first + episodes), size)]
    parts = [None] * len(tasks)
    with Runner(jobs, n_tasks=len(tasks)) as runner, \
            progress_bar(len(tasks), desc="episodes", unit="chunk", progress=bool(progress)) as bar:
        for i, got in runner.map(_chunk, tasks):
            parts[i] = got
            bar.update(1)
    return pd.DataFrame([row for got in parts for row in got])


def share_table(table):
    """Per map and speed set: episodes, the shares that reach the goal and that wait, contacts, update times;
    in a space whose body holds the arm's base (the joint space's: ``base_in_body``), how many episodes have a circle
    pass over the base, and how many of the episodes with a standing contact are among them."""
    g = table.groupby(["map", "speed_max_mps"], sort=False)
    out = g.agg(episodes=("episode", "size"), reached_goal=("reached_goal", "mean"), waited=("waited", "mean"),
                contacts_moving=("contacts_moving", "sum"), contacts_standing=("contacts_standing", "sum"),
                episodes_standing_contact=("contacts_standing", lambda c: int(np.count_nonzero(c))),
                time_to_goal_median_s=("time_to_goal_s", "median"), replans_median=("replans", "median"),
                update_p50_ms=("update_p50_ms", "median"), update_p99_ms=("update_p99_ms", "median"))
    if holds_base(table):
        hit = table.assign(hit=(table["contacts_standing"] > 0) & table["sweeps_base"]).groupby(
            ["map", "speed_max_mps"], sort=False)["hit"].sum()
        out.insert(out.columns.get_loc("episodes_standing_contact") + 1, "episodes_sweeping_base",
                   g["sweeps_base"].sum().astype(int))
        out.insert(out.columns.get_loc("episodes_sweeping_base") + 1, "standing_contact_sweeping_base",
                   hit.astype(int))
    return out.reset_index()


def holds_base(table) -> bool:
    """Every row of an episode table is of a space whose body holds the arm's base (``base_in_body``): there
    ``sweeps_base`` says which contacts no motion could avoid."""
    return all(space_class(name).base_in_body for name in table["space"].unique())
