"""Notebook 10's computations: online replanning around moving obstacles (beyond the paper, its future work).

The loop itself is :mod:`scara.online` (:func:`scara.online.simulate.simulate`;
the episode table is :mod:`scara.study.episodes`). Here: the bundled moving
scenarios run once each, beside the same scenario with its moving obstacles
frozen where they are at ``t = 0`` (:func:`scara.online.episodes.frozen`);
what the notebook tabulates about them; the GIFs; the episode tables, read
from the committed ones where they are the tables asked for
(:func:`episode_runs`), saved and summed up in words.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..online.episodes import frozen
from ..online.simulate import DEFAULT_SPACE, OnlineSettings, simulate
from ..study.episodes import TIMING_COLUMNS, episode_table, holds_base
from ..paths import RESULTS, results_dir
from ..world.scenario import load_scenario

#: The bundled scenarios with moving obstacles, and the spaces each is run in.
CASES = (("circles_crossing", "hand"), ("circles_parked", "hand"), ("circles_crossing", "joint"))
#: The roadmap of every episode: n nodes, seed (the paper's figure size for n = 1000).
ROADMAP_N, ROADMAP_SEED = 1000, 0
#: The episode tables: episodes per map and speed set (hand space); the slow arm's; the joint space's (a glimpse:
#: a joint episode takes about 6 s, and the notebook's budget is a few minutes).
EPISODES, SLOW_EPISODES, JOINT_EPISODES = 100, 20, 10
#: The offline timing's hand limits (notebook 3: 0.25 m/s, 1 m/s^2), slower than the obstacles.
SLOW_ARM = OnlineSettings(speed_max=0.25, accel_max=1.0)
#: The columns of :func:`case_table` that hold timings (they differ from run to run).
CASE_TIMING_COLUMNS = ("update_p50_ms", "update_p99_ms", "update_max_ms", "lookup_p50_ms", "recheck_p50_ms",
                       "search_median_ms", "index_build_s")


@dataclasses.dataclass
class Case:
    """One bundled scenario in one space: the online episode and the one with the moving obstacles frozen."""

    name: str
    space: str
    online: object  # scara.online.simulate.Episode
    still: object  # the same, the moving obstacles frozen at their t = 0 place

    @property
    def label(self) -> str:
        return f"{self.name}, {self.space} space"

    @property
    def gif_name(self) -> str:
        """``anim_online_<scenario>.gif`` in the default space (the hand's), ``anim_online_<scenario>_<space>.gif`` in
        any other (``_joint`` for the joint space)."""
        tag = "" if self.space == DEFAULT_SPACE else f"_{self.space}"
        return f"anim_online_{self.name}{tag}.gif"


def run_cases(cases=CASES, n: int = ROADMAP_N, seed: int = ROADMAP_SEED, settings: OnlineSettings | None = None,
              **options) -> list[Case]:
    """Each case run online and frozen (:func:`scara.online.simulate.simulate`, the same roadmap: ``n``, ``seed``)."""
    out = []
    for name, space in cases:
        sc = load_scenario(name)
        online = simulate(sc, space=space, n=n, seed=seed, settings=settings, **options)
        still = simulate(frozen(sc), space=space, n=n, seed=seed, settings=settings, **options)
        out.append(Case(name, space, online, still))
    return out


def episodes(cases) -> dict:
    """Label -> online episode (what the figures of :mod:`scara.plots.online` take)."""
    return {c.label: c.online for c in cases}


def case_table(cases) -> pd.DataFrame:
    """One row per case: the outcome online and frozen, waits, evasions, contacts, clearances, update times.

    ``online_s`` and ``frozen_s``: the time to the goal [s] (NaN if not
    reached); ``min_clearance_moving_m``: the least clearance to any moving
    obstacle; the update times (:data:`CASE_TIMING_COLUMNS`) are the
    percentiles over the episode's ticks.
    """
    rows = []
    for c in cases:
        s, f = c.online.summary(), c.still.summary()
        log = c.online.log
        moving_cols = [k for k in log.columns if k.startswith("clearance_moving")]
        searched = log.loc[log["replanned"], "search_ms"]
        rows.append({
            "case": c.label, "scenario": c.name, "space": c.space,
            "reached_goal": s["reached_goal"], "frozen_reached_goal": f["reached_goal"],
            "online_s": _or_nan(s["time_to_goal_s"]), "frozen_s": _or_nan(f["time_to_goal_s"]),
            "wait_s": s["wait_time_s"], "evasions": s["evasions"], "replans": s["replans"],
            "contacts_moving": s["contacts_moving"], "contacts_standing": s["contacts_standing"],
            "min_clearance_moving_m": float(log[moving_cols].min().min()) if moving_cols else np.inf,
            "min_clearance_m": s["min_clearance_m"], "speed_bound_mps": s["speed_bound_mps"],
            "roadmap_edges": s["roadmap_edges"], "index_entries": s["index_entries"],
            "update_p50_ms": s["update_ms"]["p50"], "update_p99_ms": s["update_ms"]["p99"],
            "update_max_ms": s["update_ms"]["max"], "lookup_p50_ms": s["phase_ms_median"]["lookup"],
            "recheck_p50_ms": s["phase_ms_median"]["recheck"],
            "search_median_ms": float(searched.median()) if len(searched) else np.nan,
            "index_build_s": s["index_build_s"],
        })
    table = pd.DataFrame(rows)
    table.insert(table.columns.get_loc("wait_s"), "delay_s", table["online_s"] - table["frozen_s"])
    return table


def _or_nan(value) -> float:
    return np.nan if value is None else float(value)


def events_table(case) -> pd.DataFrame:
    """The online episode's events, ``t_s``, ``kind``, ``text``, without the run of identical replans in a row
    (kept: the first of each run, with how many it stands for)."""
    ev = pd.DataFrame(case.online.events, columns=["t_s", "kind", "text"])
    run = (ev["text"] != ev["text"].shift()).cumsum()
    out = ev.groupby(run, sort=False).agg(t_s=("t_s", "first"), kind=("kind", "first"), text=("text", "first"),
                                          times=("text", "size"))
    out["t_s"] = out["t_s"].round(2)
    return out.reset_index(drop=True)


def write_gifs(cases, out_dir=None, **options) -> pd.DataFrame:
    """:func:`scara.plots.online.online_gif` of each case's online episode into ``out_dir`` (default
    ``results/``); one row per GIF: file, frames drawn, frames stored, size [MB]."""
    from PIL import Image

    from ..plots.online import online_gif

    out_dir = Path(out_dir) if out_dir is not None else results_dir()
    rows = []
    for c in cases:
        path, frames = online_gif(c.online, out_dir / c.gif_name, **options)
        with Image.open(path) as im:
            stored = im.n_frames
        rows.append({"file": c.gif_name, "frames": frames, "frames_stored": stored,
                     "size_MB": round(path.stat().st_size / 1e6, 2)})
    return pd.DataFrame(rows)


def save_episodes(table: pd.DataFrame, stem: str) -> str:
    """Write ``results/<stem>.parquet`` and ``results/<stem>.csv``; return the stem.

    The Parquet file keeps ``table.attrs`` (:func:`episode_runs` records there the arguments the table was made with).
    """
    out = results_dir()
    table.to_parquet(out / f"{stem}.parquet", index=False)
    table.to_csv(out / f"{stem}.csv", index=False)
    return stem


#: The key of ``DataFrame.attrs`` (kept in the Parquet file) under which :func:`episode_runs` records the arguments.
ARGUMENTS_KEY = "episode_table"


def table_arguments(**arguments) -> dict:
    """The arguments of :func:`scara.study.episodes.episode_table` that decide its rows, defaults filled in, as JSON
    values: ``settings`` as its fields (the defaults' where None); without ``jobs`` and ``progress``, which change
    only how the rows are run (the same bits for any number of workers)."""
    bound = inspect.signature(episode_table).bind(**arguments)
    bound.apply_defaults()
    args = {k: v for k, v in bound.arguments.items() if k not in ("jobs", "progress")}
    args["settings"] = dataclasses.asdict(args["settings"] or OnlineSettings())
    return json.loads(json.dumps(args))  # tuples become lists, as the file gives them back


def recorded_arguments(table: pd.DataFrame) -> dict | None:
    """The arguments an episode table was made with (:func:`table_arguments`), as recorded in it; None if not."""
    text = table.attrs.get(ARGUMENTS_KEY)
    return None if text is None else json.loads(text)


def episode_runs(stem: str, committed: Path = RESULTS, **arguments) -> pd.DataFrame:
    """:func:`scara.study.episodes.episode_table` of ``arguments``, read from the committed table if it is that one.

    ``committed/<stem>.parquet`` (the repository's ``results/``) is read if
    it records the same :func:`table_arguments`; else the table is run. Either
    way it is saved as ``results/<stem>.*`` (:func:`save_episodes`; under
    ``make test`` a scratch folder), with its arguments recorded in the
    Parquet file. So ``make reproduce`` runs a table only when its arguments
    change or its file is deleted. That the committed rows are what the code
    gives is tested on a random sample of them (``tests/online/test_online.py``).
    """
    wanted = table_arguments(**arguments)
    source = Path(committed) / f"{stem}.parquet"
    if source.is_file():
        table = pd.read_parquet(source)
        if recorded_arguments(table) == wanted:
            if results_dir().resolve() != Path(committed).resolve():
                save_episodes(table, stem)
            return table
    table = episode_table(**arguments)
    table.attrs[ARGUMENTS_KEY] = json.dumps(wanted, sort_keys=True)
    save_episodes(table, stem)
    return table


def without_timings(table: pd.DataFrame) -> pd.DataFrame:
    """``table`` without its timing columns (:data:`scara.study.episodes.TIMING_COLUMNS`, :data:`CASE_TIMING_COLUMNS`):
    what is the same from run to run."""
    drop = [c for c in table.columns if c in TIMING_COLUMNS or c in CASE_TIMING_COLUMNS]
    return table.drop(columns=drop)


def timing_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per map and speed set of an episode table: the medians over the episodes of each episode's update-time
    median and 99th percentile, the phases' medians and the search's; and the slowest update of all [ms]."""
    g = table.groupby(["map", "speed_max_mps"], sort=False)
    out = g.agg(update_p50_ms=("update_p50_ms", "median"), update_p99_ms=("update_p99_ms", "median"),
                update_max_ms=("update_max_ms", "max"), lookup_p50_ms=("lookup_p50_ms", "median"),
                recheck_p50_ms=("recheck_p50_ms", "median"), search_median_ms=("search_median_ms", "median"))
    return out.reset_index()


def report(shares: pd.DataFrame, title: str) -> str:
    """The share table in words: per map and speed set, the share that reaches the goal and that waits, and the
    contacts while moving and while standing (in how many episodes)."""
    lines = [title]
    for _, r in shares.iterrows():
        lines.append(f"  {r['map']}, obstacles up to {r['speed_max_mps']:g} m/s, {r['episodes']} episodes: "
                     f"{100 * r['reached_goal']:.0f} % reach the goal, {100 * r['waited']:.0f} % wait; "
                     f"contacts while moving: {r['contacts_moving']} ticks; while standing: "
                     f"{r['contacts_standing']} ticks in {r['episodes_standing_contact']} of {r['episodes']} episodes")
    return "\n".join(lines)


def standing_contacts(table: pd.DataFrame) -> pd.DataFrame:
    """The episodes of an episode table in which an obstacle ran into the arm at rest."""
    cols = ["map", "speed_max_mps", "episode", "reached_goal", "time_to_goal_s", "waited", "wait_time_s", "evasions",
            "contacts_standing", "min_clearance_m"] + (["sweeps_base"] if holds_base(table) else [])
    return table.loc[table["contacts_standing"] > 0, cols].reset_index(drop=True)


def standing_requirement(shares: pd.DataFrame, speed_mps: float = 0.3) -> str:
    """Whether the requirement "no contact even at rest with obstacles up to ``speed_mps``" holds, in words."""
    rows = shares[shares["speed_max_mps"] == speed_mps]
    hit = rows[rows["contacts_standing"] > 0]
    if rows.empty:
        return f"no episodes with obstacles up to {speed_mps:g} m/s"
    if hit.empty:
        return f"requirement met: no contact at rest with obstacles up to {speed_mps:g} m/s"
    where = "; ".join(f"{r['map']}: {r['contacts_standing']} ticks in {r['episodes_standing_contact']} of "
                      f"{r['episodes']} episodes" + (f", {r['standing_contact_sweeping_base']} of them with a circle "
                                                      f"over the base" if "standing_contact_sweeping_base" in r else "")
                      for _, r in hit.iterrows())
    return f"requirement NOT met: an obstacle up to {speed_mps:g} m/s ran into the arm at rest ({where})"
