"""Pictures of online episodes (notebook 10): an animation, clearances, update times, motion times.

Every function takes :class:`scara.online.simulate.Episode` objects, already
run; nothing here runs an episode. Like :mod:`scara.plots.animation`, the GIF
is drawn on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend
chosen, no global settings changed); the figures follow
:mod:`scara.plots.maps` (``pyplot=False``: a bare Figure, see
:func:`scara.plots.maps.new_figure`). :func:`replay` reads off the episode's
record which edges are blocked and which plan the arm follows at each frame.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Mapping

import numpy as np

from .animation import _check_path, frame_schedule, write_gif
from .arm import INSIDE_COLOR, LINK_COLOR, arm_segments, fit_limits
from .maps import OBSTACLE_STYLE, draw_scenario, new_figure

#: Edges that became blocked within this time before a frame flash in it [s].
FLASH_S = 0.2
#: Colours: every roadmap edge, the blocked ones, those that just became blocked, the plan, the moving obstacles.
EDGE_COLOR = "0.82"
BLOCKED_COLOR = "#f2b8b8"
FLASH_COLOR = "#ff0000"
PLAN_COLOR = "tab:blue"
MOVING_COLOR = "tab:purple"
TRAIL_COLOR = "tab:orange"
#: Colours of the phases in :func:`update_histogram` and of the states shaded in :func:`clearance_figure`.
PHASE_COLORS = {"update": "0.2", "lookup": "tab:green", "recheck": "tab:orange", "search": "tab:blue"}
STATE_SHADES = {"waiting": ("0.5", 0.25), "evading": ("tab:orange", 0.2)}


# ---- what the log does not hold: the blocked edges and the plan, per tick --------------------------------


def replay(episode, ticks) -> tuple[list[np.ndarray], list[list[int] | None]]:
    """The blocked edges' ids and the plan (node ids, from the node the arm is at or moving to) at each of ``ticks``.

    Both come from the episode's record: the blocked set accumulates
    ``flashes`` (edges newly blocked) and ``freed`` (edges newly free) up to
    the tick, the plan is the last of ``routes`` at or before it.
    ``RuntimeError`` if a blocked set does not have the size the log
    recorded.
    """
    log = episode.log
    ticks = np.asarray(ticks, dtype=np.int64)
    if ticks.size and (ticks.min() < 0 or ticks.max() >= len(log)):
        raise ValueError(f"ticks must lie in 0 .. {len(log) - 1}")
    counts = log["blocked"].to_numpy()
    changes = sorted(set(episode.flashes) | set(episode.freed))
    route_ticks = sorted(episode.routes)
    flags = np.zeros(episode.roadmap.n_edges, dtype=bool)
    blocked, plans = [], []
    done = 0  # changes applied so far
    for f in sorted(ticks.tolist()):
        while done < len(changes) and changes[done] <= f:
            k = changes[done]
            flags[episode.freed.get(k, [])] = False
            flags[episode.flashes.get(k, [])] = True
            done += 1
        ids = np.flatnonzero(flags)
        if len(ids) != counts[f]:
            raise RuntimeError(f"the record at tick {f} gives {len(ids)} blocked edges, the log says {counts[f]}")
        blocked.append(ids)
        k = bisect_right(route_ticks, f) - 1
        plans.append(episode.routes[route_ticks[k]] if k >= 0 else None)
    order = np.argsort(np.argsort(ticks, kind="stable"), kind="stable")
    return [blocked[i] for i in order], [plans[i] for i in order]


def flashed(episode, tick: int, window_s: float = FLASH_S) -> np.ndarray:
    """Ids of the edges that became blocked at a tick within ``window_s`` before ``tick`` (``tick`` included)."""
    span = int(round(window_s * episode.settings.rate_hz))
    got = [ids for k, ids in episode.flashes.items() if tick - span < k <= tick]
    return np.unique(np.concatenate(got)) if got else np.empty(0, dtype=np.int64)


def edge_traces(episode) -> np.ndarray:
    """(E, S, 2) the hand's trace along every roadmap edge [m], as the roadmap's space draws it (its
    ``hand_traces``): straight in the hand space (S = 2), forward kinematics at evenly spaced points along the
    joint edge in the joint space (the short way round)."""
    dyn = episode.roadmap
    return dyn.space.hand_traces(dyn.states[dyn.edge_a], dyn.states[dyn.edge_b])


def plan_trace(episode, q_now, route) -> np.ndarray:
    """(P, 2) the hand's trace [m] from the arm's state ``q_now`` along the plan's nodes ``route`` (empty: none):
    each edge's trace (:func:`edge_traces`) but its last point, then the last node's hand position."""
    if route is None:
        return np.empty((0, 2))
    dyn = episode.roadmap
    states = np.vstack([np.asarray(q_now, dtype=float)[None], dyn.states[route]])
    pieces = dyn.space.hand_traces(states[:-1], states[1:])[:, :-1].reshape(-1, 2)
    return np.vstack([pieces, dyn.space.hand_path(states[-1:])])


# ---- the animation -----------------------------------------------------------------------------------------


class OnlineFrames:
    """The frames of :func:`online_gif`, drawn one at a time: :meth:`render` gives frame ``j`` as an RGB array.

    :attr:`times_s` (F,) is the time each frame shows and :attr:`delays_cs`
    how long it is held (:func:`scara.plots.animation.frame_schedule`: the
    GIF plays in real time), :attr:`ticks` (F,) the tick each frame shows
    (the last at or before its time), :attr:`figure` the bare
    Figure, :attr:`artists` the artists that change from frame to frame
    (``"blocked"``, ``"flash"``, ``"plan"``, ``"trail"``, ``"links"``,
    ``"links_inside"``, ``"elbow"``, ``"hand"``, ``"title"``, and
    ``"moving<j>"``, ``"footprint<j>"`` per moving obstacle).
    ``ValueError`` for ``fps <= 0`` or ``max_frames < 1``.
    """

    def __init__(self, episode, fps: float = 20, max_frames: int = 400, dpi: float = 100, size_in: float = 5.2):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import LineCollection
        from matplotlib.figure import Figure
        from matplotlib.lines import Line2D

        if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a finite number > 0, got {fps!r}")
        if not (isinstance(max_frames, (int, np.integer)) and max_frames >= 1):
            raise ValueError(f"max_frames must be an integer >= 1, got {max_frames!r}")
        self.episode = episode
        log, sc = episode.log, episode.scenario
        self._t = log["t_s"].to_numpy()
        self.times_s, self.delays_cs = frame_schedule(float(self._t[-1]), float(fps), int(max_frames))
        self.ticks = np.minimum(np.floor(self.times_s * episode.settings.rate_hz + 1e-9).astype(np.int64), len(log) - 1)
        self._blocked, self._plans = replay(episode, self.ticks)
        self.traces = edge_traces(episode)
        self._states = log[list(episode.roadmap.space.coordinate_names)].to_numpy()
        self._hand = log[["x_m", "y_m"]].to_numpy()
        self._state = log["state"].to_numpy()
        self._grow = episode.speed_bound_mps * episode.settings.horizon_s
        joints = log[["q1_rad", "q2_rad"]].to_numpy()
        self._arm = [arm_segments(joints[k], sc.arm, sc.obstacles_at(float(self._t[k])), sc.link_radius_m)
                     for k in self.ticks]

        self.figure = fig = Figure(figsize=(size_in, size_in + 0.45), dpi=dpi)
        self._canvas = FigureCanvasAgg(fig)
        ax = fig.subplots()
        draw_scenario(ax, sc, reach=True, title="")
        ax.add_collection(LineCollection(list(self.traces), colors=EDGE_COLOR, linewidths=0.35, zorder=1))
        extent = np.concatenate([np.stack([f[2] for f in self._arm]).reshape(-1, 2), self.traces.reshape(-1, 2)])
        fit_limits(ax, sc, extent)
        handles = [Line2D([], [], color=EDGE_COLOR, lw=1, label="roadmap"),
                   Line2D([], [], color=BLOCKED_COLOR, lw=2, label="blocked"),
                   Line2D([], [], color=FLASH_COLOR, lw=2, label=f"blocked in the last {FLASH_S:g} s"),
                   Line2D([], [], color=PLAN_COLOR, lw=1.6, label="plan"),
                   Line2D([], [], color=TRAIL_COLOR, lw=1.6, label="hand's trail"),
                   Line2D([], [], color=MOVING_COLOR, marker="o", lw=0, alpha=0.6, label="moving obstacle")]
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, fontsize=8,
                  frameon=False)
        title = ax.set_title(f"{sc.name}, {episode.space} space: t = 00.00 s, at goal", fontsize=10)
        fig.tight_layout()

        # What changes: drawn in this order over the static picture, in each frame (so no zorder).
        a = {"blocked": LineCollection([], colors=BLOCKED_COLOR, linewidths=0.8),
             "flash": LineCollection([], colors=FLASH_COLOR, linewidths=2.0)}
        style = {**OBSTACLE_STYLE, "facecolor": MOVING_COLOR, "edgecolor": "indigo", "alpha": 0.55}
        self._movers = []
        for j, m in enumerate(sc.moving):
            a[f"moving{j}"] = ax.add_patch(m.at(0.0).patch(**style))
            if m.obstacle.patch_can_grow:  # the footprint: grown by what it can move within the horizon
                a[f"footprint{j}"] = ax.add_patch(m.at(0.0).patch(fill=False, edgecolor=MOVING_COLOR,
                                                                  linewidth=0.8, linestyle="--"))
            self._movers.append((m, a[f"moving{j}"], a.get(f"footprint{j}")))
        (a["plan"],) = ax.plot([], [], color=PLAN_COLOR, linewidth=1.6)
        (a["trail"],) = ax.plot([], [], color=TRAIL_COLOR, linewidth=1.6)
        a["links"] = LineCollection([], colors=LINK_COLOR, linewidths=3.0, capstyle="round")
        a["links_inside"] = LineCollection([], colors=INSIDE_COLOR, linewidths=3.0, capstyle="round")
        (a["elbow"],) = ax.plot([], [], "o", color=LINK_COLOR, markersize=4.5)
        (a["hand"],) = ax.plot([], [], "o", color=TRAIL_COLOR, markeredgecolor=LINK_COLOR, markersize=6)
        a["title"] = title
        for key in ("blocked", "flash", "links", "links_inside"):
            ax.add_collection(a[key])
        self.artists = a
        for artist in a.values():
            artist.set_animated(True)
        self._canvas.draw()
        self._background = self._canvas.copy_from_bbox(fig.bbox)

    def __len__(self) -> int:
        return len(self.ticks)

    def __getitem__(self, j: int) -> np.ndarray:
        if not 0 <= j < len(self):
            raise IndexError(f"frame {j} of {len(self)}")
        return self.render(j)

    def render(self, j: int) -> np.ndarray:
        """Frame ``j`` as an (H, W, 3) uint8 array: the static picture, then what changes at its tick."""
        a, ep = self.artists, self.episode
        k = int(self.ticks[j])
        t = float(self._t[k])
        a["blocked"].set_segments(list(self.traces[self._blocked[j]]))
        a["flash"].set_segments(list(self.traces[flashed(ep, k)]))
        for m, body, footprint in self._movers:
            ob = m.at(t)
            ob.update_patch(body)
            if footprint is not None:
                ob.update_patch(footprint, self._grow)
        p = plan_trace(ep, self._states[k], self._plans[j])
        a["plan"].set_data(p[:, 0], p[:, 1])
        a["trail"].set_data(self._hand[: k + 1, 0], self._hand[: k + 1, 1])
        out_k, in_k, pts = self._arm[j]
        a["links"].set_segments(list(out_k))
        a["links_inside"].set_segments(list(in_k))
        a["elbow"].set_data([pts[1, 0]], [pts[1, 1]])
        a["hand"].set_data([pts[2, 0]], [pts[2, 1]])
        a["title"].set_text(f"{ep.scenario.name}, {ep.space} space: t = {t:5.2f} s, {self._state[k]}")
        self._canvas.restore_region(self._background)
        for artist in a.values():
            self.figure.draw_artist(artist)
        return np.asarray(self._canvas.buffer_rgba())[..., :3].copy()


def online_gif(episode, path, fps: float = 20, max_frames: int = 400, dpi: float = 100, *,
               size_in: float = 5.2) -> tuple[object, int]:
    """Write a GIF of an online episode; returns ``(path, number of frames drawn)``.

    Each frame shows the map (fixed obstacles, bounds, start, goal, reach),
    every roadmap edge thin and grey (its hand trace: curved for a joint
    edge), the edges blocked now in light red, those that became blocked
    within :data:`FLASH_S` before the frame thick and red (the flash), the
    moving obstacles where they are (a circle also with a dashed ring, grown
    by the distance the planner lets it travel within the horizon: what
    blocks edges), the arm's remaining plan in blue, the hand's trail in
    orange, and the arm: both links (in the hand space from the log's
    inverse kinematics, as in :mod:`scara.plots.animation`), tab:red where inside
    an obstacle where it is then, the hand a dot. The title gives the time
    and the arm's state. Frames are taken at whole centiseconds, about ``fps``
    a second (at most ``max_frames``), and held so that the GIF lasts the
    episode to within half a centisecond
    (:func:`scara.plots.animation.frame_schedule`), each at the last tick at
    or before its time (:class:`OnlineFrames`).

    The static picture is drawn once and each frame only adds what changes
    (blitting on a bare Figure's Agg canvas); Pillow writes the frames with
    one palette (:func:`scara.plots.animation.write_gif`), so that the GIF
    stores only what changes from frame to frame: an episode of 12 s at
    20 fps takes under a megabyte. Pillow merges identical consecutive
    frames (adding their delays), so the file may hold fewer frames.
    ``ValueError`` for ``fps <= 0``, ``max_frames < 1``, or a path that does
    not end in ``.gif`` or cannot be written.
    """
    path = _check_path(path)
    frames = OnlineFrames(episode, fps, max_frames, dpi, size_in)
    return path, write_gif(path, frames, frames.delays_cs)


# ---- figures -----------------------------------------------------------------------------------------------


def _labelled(episodes) -> list[tuple[str, object]]:
    """``episodes``: a mapping label -> Episode, or Episodes (labelled by scenario and space)."""
    if isinstance(episodes, Mapping):
        items = list(episodes.items())
    else:
        items = [(f"{ep.scenario.name}, {ep.space} space", ep) for ep in episodes]
    if not items:
        raise ValueError("give at least one episode")
    return items


def _shade(ax, t, mask, color, alpha, label):
    """Shade the ticks where ``mask`` holds, each over its whole tick (``step="post"``)."""
    if np.any(mask):
        ax.fill_between(t, 0, 1, where=mask, transform=ax.get_xaxis_transform(), color=color, alpha=alpha, lw=0,
                        step="post", label=label)


def clearance_figure(episodes, *, ymax_m: float = 0.3, title: str | None = None, pyplot: bool = True):
    """The arm's clearance against time, one panel per episode: to each moving obstacle, and overall.

    Overall is the least over every obstacle, fixed ones included (black);
    0 is marked; the time the arm waits is shaded grey, the time it evades
    orange; ticks with a contact are red crosses (at rest or moving, as the
    log says). The y axis stops at ``ymax_m`` [m]: what matters is near 0.
    """
    items = _labelled(episodes)
    fig, axes = new_figure((7.5, 2.3 * len(items) + 0.6), len(items), 1, pyplot=pyplot, squeeze=False)
    for ax, (label, ep) in zip(axes[:, 0], items):
        log = ep.log
        t = log["t_s"].to_numpy()
        state = log["state"].to_numpy()
        for j in range(len(ep.scenario.moving)):
            ax.plot(t, log[f"clearance_moving{j}_m"], linewidth=1.2, label=f"to moving obstacle {j}")
        ax.plot(t, log["clearance_m"], color="black", linewidth=0.9, label="overall (every obstacle)")
        ax.axhline(0.0, color=FLASH_COLOR, linewidth=0.8, linestyle="--")
        for name, (color, alpha) in STATE_SHADES.items():
            _shade(ax, t, state == name, color, alpha, name)
        hit = log["contact"].to_numpy()
        if hit.any():
            ax.plot(t[hit], log["clearance_m"].to_numpy()[hit], "x", color=FLASH_COLOR, markersize=4,
                    label=f"contact ({int(hit.sum())} ticks)")
        ax.set_ylim(-0.02, ymax_m)
        ax.set_xlim(0.0, t[-1])
        ax.set_ylabel("clearance [m]")
        ax.set_title(label, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def update_times(log) -> dict[str, np.ndarray]:
    """Per phase, the times [ms] of the ticks that spent any in it: the whole update, the index lookup, the
    re-check, and the search (only at the ticks that searched)."""
    out = {"update": log["update_ms"].to_numpy(), "lookup": log["lookup_ms"].to_numpy(),
           "recheck": log["recheck_ms"].to_numpy(),
           "search": log.loc[log["replanned"], "search_ms"].to_numpy()}
    return {k: v[v > 0] for k, v in out.items()}


def update_histogram(episodes, *, bins: int = 40, title: str | None = None, pyplot: bool = True):
    """Histograms of the update time per tick [ms], log x, one panel per episode, one step line per phase.

    The phases (:func:`update_times`): the whole update, the index lookup,
    the re-check of the edges listed, the A* search (at the ticks that
    searched only). The legend gives each one's median and how many ticks.
    """
    items = _labelled(episodes)
    fig, axes = new_figure((7.5, 2.3 * len(items) + 0.6), len(items), 1, pyplot=pyplot, squeeze=False)
    every = np.concatenate([v for _, ep in items for v in update_times(ep.log).values()])
    lo, hi = (float(every.min()), float(every.max())) if len(every) else (1e-3, 1.0)
    edges = np.geomspace(lo / 1.1, hi * 1.1, bins + 1)
    for ax, (label, ep) in zip(axes[:, 0], items):
        for phase, values in update_times(ep.log).items():
            if not len(values):
                continue
            ax.hist(values, bins=edges, histtype="step", color=PHASE_COLORS[phase], linewidth=1.3,
                    label=f"{phase}: median {np.median(values):.3g} ms ({len(values)} ticks)")
        ax.axvline(1e3 / ep.settings.rate_hz, color=FLASH_COLOR, linestyle="--", linewidth=0.9,
                   label=f"one tick ({1e3 / ep.settings.rate_hz:g} ms)")
        ax.set_xscale("log")
        ax.set_ylabel("ticks")
        ax.set_title(label, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("time spent in the tick [ms]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def motion_time_figure(table, *, title: str | None = None, pyplot: bool = True):
    """Bars of the time to the goal online and with the moving obstacles frozen at their ``t = 0`` place.

    ``table``: one row per case with ``case``, ``online_s`` and
    ``frozen_s`` (:func:`scara.replication.online.case_table`); the
    waiting time, if there is a ``wait_s`` column, is drawn lighter inside
    the online bar (from 0: it is the total waited, not when).
    """
    fig, ax = new_figure((7.0, 0.8 * len(table) + 1.2), pyplot=pyplot)
    y = np.arange(len(table))
    ax.barh(y + 0.2, table["frozen_s"], height=0.38, color="0.6", label="obstacle frozen at t = 0")
    ax.barh(y - 0.2, table["online_s"], height=0.38, color=PLAN_COLOR, label="online")
    if "wait_s" in table:
        ax.barh(y - 0.2, table["wait_s"], height=0.38, color="#9ecae1", label="of which waiting")
    for yi, on, fr in zip(y, table["online_s"], table["frozen_s"]):
        ax.text(on, yi - 0.2, f" {on:.2f} s", va="center", fontsize=8)
        ax.text(fr, yi + 0.2, f" {fr:.2f} s", va="center", fontsize=8)
    ax.set_yticks(y, table["case"])
    ax.invert_yaxis()
    ax.set_xlabel("time to the goal [s]")
    ax.set_xlim(0, 1.18 * float(max(table["online_s"].max(), table["frozen_s"].max())))
    ax.legend(loc="lower right", fontsize=7)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


__all__ = ["FLASH_S", "OnlineFrames", "clearance_figure", "edge_traces", "flashed", "motion_time_figure", "online_gif",
           "plan_trace", "replay", "update_histogram", "update_times"]
