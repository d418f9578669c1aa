"""Animated GIFs of the arm moving over the map, several motions side by side.

Built on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend
chosen, no global settings changed) with
:class:`matplotlib.animation.FuncAnimation` and
:class:`matplotlib.animation.PillowWriter`. The links are drawn as in
:func:`scara.plots.arm.draw_arm`: red where inside an obstacle.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .arm import INSIDE_COLOR, LINK_COLOR, arm_segments, fit_limits
from .maps import draw_path, draw_scenario

#: Default cap on the number of frames (see :func:`frame_times`).
MAX_FRAMES = 400
#: Samples per second of the motions handed to the animation and the snapshot figures [Hz].
PANEL_RATE_HZ = 200.0


def samples(trajectory, rate_hz: float = PANEL_RATE_HZ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times [s], configurations [rad] and hand positions [m] of a motion at ``rate_hz``, both ends included."""
    n = max(int(np.ceil(trajectory.duration_s * rate_hz)), 1) + 1
    t = np.linspace(0.0, trajectory.duration_s, n)
    q = trajectory.joints(t)[0]
    return t, q, trajectory.hand(t)[0]


def motion_panel(label: str, trajectory, intrusion, scenario, rate_hz: float = PANEL_RATE_HZ) -> tuple:
    """A panel of :func:`animate_arms` for one motion: its title (``label``, the duration and the share of the
    time a link is inside an obstacle, from ``intrusion``, a :class:`scara.motion.LinkIntrusion`), its samples
    (:func:`samples`) and the scenario it stands in."""
    t, q, hand = samples(trajectory, rate_hz)
    title = f"{label}: {trajectory.duration_s:.2f} s, links inside {100 * intrusion.fraction_of_time:.0f} %"
    return title, t, q, hand, scenario


def frame_times(duration_s: float, fps: float, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Frame times [s]: ``k / fps`` from 0 up to ``duration_s``, and ``duration_s`` itself last.

    That is ``ceil(duration_s * fps) + 1`` frames (one for a motion of no
    duration). If that exceeds ``max_frames``, ``max_frames`` evenly spaced
    times from 0 to ``duration_s`` instead (the frame rate is lowered, and
    the GIF still plays in real time).
    """
    n = int(math.ceil(duration_s * fps - 1e-9)) + 1 if duration_s > 0 else 1
    if n > max_frames:
        return np.linspace(0.0, duration_s, max_frames)
    return np.minimum(np.arange(n) / fps, duration_s)


def _check_panels(panels, scenario) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray | None, object]]:
    panels = list(panels)
    if not panels:
        raise ValueError("panels is empty: give at least one (title, t_s, q, hand_path)")
    out = []
    for k, panel in enumerate(panels):
        if len(panel) not in (4, 5):
            raise ValueError(f"panel {k} must be (title, t_s, q, hand_path) or (title, t_s, q, hand_path, scenario), "
                             f"got {len(panel)} items")
        title, t, q, hand = panel[:4]
        own = panel[4] if len(panel) == 5 else scenario
        t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)
        if t.ndim != 1 or len(t) == 0:
            raise ValueError(f"panel {k} ({title!r}): t_s must have shape (K,) with K >= 1, got {t.shape}")
        if q.shape != (len(t), 2):
            raise ValueError(f"panel {k} ({title!r}): q must have shape ({len(t)}, 2) to match t_s, got {q.shape}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
            raise ValueError(f"panel {k} ({title!r}): t_s and q must be finite")
        if np.any(np.diff(t) < 0) or t[0] < 0:
            raise ValueError(f"panel {k} ({title!r}): t_s must be non-decreasing from t >= 0")
        if hand is not None:
            hand = np.asarray(hand, dtype=float)
            if hand.ndim != 2 or hand.shape[1] != 2 or len(hand) == 0:
                raise ValueError(f"panel {k} ({title!r}): hand_path must have shape (P, 2) or be None, got {hand.shape}")
        # Unwrapped, so that interpolating between samples turns the short way across +-pi.
        out.append((str(title), t, np.unwrap(q, axis=0), hand, own))
    return out


def _check_path(gif_path) -> Path:
    path = Path(gif_path)
    if path.suffix.lower() != ".gif":
        raise ValueError(f"gif_path must end in .gif, got {str(path)!r}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"cannot write {str(path)!r}: the directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (path.exists() and (path.is_dir() or not os.access(path, os.W_OK))):
        raise ValueError(f"cannot write {str(path)!r}: not writable")
    return path


def _at(t_frames: np.ndarray, t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Configurations (F, 2) at ``t_frames``, linear between samples, held before the first and after the last."""
    if len(t) == 1:
        return np.repeat(q, len(t_frames), axis=0)
    return np.stack([np.interp(t_frames, t, q[:, j]) for j in range(2)], axis=1)


def animate_arms(scenario, panels, gif_path, *, fps: float = 20, max_frames: int = MAX_FRAMES, dpi: float = 80,
                 panel_size_in: float = 4.2, linewidth: float = 3.0) -> tuple[Path, int]:
    """Write a GIF of the arm moving over the map, one panel per motion, side by side.

    ``panels``: a list of ``(title, t_s (K,), q (K, 2) [rad], hand_path (P, 2) [m] or None)``,
    each optionally with a fifth item, the panel's own scenario (for
    example the same map with the arm at its whole-arm base); without it,
    ``scenario``.
    Each panel shows the scenario (obstacles, bounds, start, goal, reach),
    the hand's path if given (dashed), the hand's trail so far and the arm
    at the frame's time, its links red where inside an obstacle (the
    scenario's link radius). Frames are taken at ``fps`` from t = 0 to the
    longest panel's last time (:func:`frame_times`); a shorter motion holds
    its last configuration, and every configuration between samples is
    interpolated linearly (the short way across +-pi). The frame's time is
    printed above the panels. The image is ``panel_size_in * len(panels)``
    by ``panel_size_in + 0.3`` inches at ``dpi``.

    Returns ``(path, number of frames)``. ValueError for ``fps <= 0``,
    ``max_frames < 1``, no panels, shapes that do not match, a path not
    ending in ``.gif`` or a directory that does not exist or is not
    writable.
    """
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure

    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
        raise ValueError(f"fps must be a finite number > 0, got {fps!r}")
    if not (isinstance(max_frames, (int, np.integer)) and max_frames >= 1):
        raise ValueError(f"max_frames must be an integer >= 1, got {max_frames!r}")
    checked = _check_panels(panels, scenario)
    path = _check_path(gif_path)

    duration_s = max(float(t[-1]) for _, t, _, _, _ in checked)
    times = frame_times(duration_s, float(fps), int(max_frames))
    play_fps = float(fps) if len(times) < 2 else (len(times) - 1) / duration_s

    fig = Figure(figsize=(panel_size_in * len(checked), panel_size_in + 0.3), dpi=dpi)
    axes = fig.subplots(1, len(checked), squeeze=False)[0]
    frames = []  # per panel: (outside, inside, joints) per frame
    artists = []
    for ax, (title, t, q, hand, own) in zip(axes, checked):
        arm, obstacles, rho = own.arm, own.obstacles, own.link_radius_m
        draw_scenario(ax, own, reach=True, title=title)
        per_frame = [arm_segments(qk, arm, obstacles, rho) for qk in _at(times, t, q)]
        joints = np.stack([f[2] for f in per_frame])  # (F, 3, 2)
        if hand is not None:
            draw_path(ax, hand, color="tab:orange", linewidth=1.0, linestyle="--", label="hand path", alpha=0.7)
        extent = joints.reshape(-1, 2) if hand is None else np.concatenate([joints.reshape(-1, 2), hand])
        fit_limits(ax, own, extent)
        ax.legend(loc="upper right", fontsize=6, framealpha=0.9)
        outside = LineCollection([], colors=LINK_COLOR, linewidths=linewidth, capstyle="round", zorder=7)
        inside = LineCollection([], colors=INSIDE_COLOR, linewidths=linewidth, capstyle="round", zorder=7.1)
        ax.add_collection(outside)
        ax.add_collection(inside)
        (trail,) = ax.plot([], [], color="tab:orange", linewidth=1.8, zorder=6)
        (elbow,) = ax.plot([], [], "o", color=LINK_COLOR, markersize=4.5, zorder=7.2)
        (tip,) = ax.plot([], [], "o", color=LINK_COLOR, markerfacecolor="white", markersize=4.5, zorder=7.2)
        frames.append((per_frame, joints))
        artists.append((outside, inside, trail, elbow, tip))
    clock = fig.text(0.5, 0.985, "", ha="center", va="top", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))

    def draw(k: int):
        changed = [clock]
        clock.set_text(f"t = {times[k]:.3f} s")
        for (per_frame, joints), (outside, inside, trail, elbow, tip) in zip(frames, artists):
            out_k, in_k, _ = per_frame[k]
            outside.set_segments(list(out_k))
            inside.set_segments(list(in_k))
            trail.set_data(joints[: k + 1, 2, 0], joints[: k + 1, 2, 1])
            elbow.set_data([joints[k, 1, 0]], [joints[k, 1, 1]])
            tip.set_data([joints[k, 2, 0]], [joints[k, 2, 1]])
            changed += [outside, inside, trail, elbow, tip]
        return changed

    anim = FuncAnimation(fig, draw, frames=len(times), init_func=lambda: draw(0), blit=False, cache_frame_data=False,
                         repeat=False)
    anim.save(str(path), writer=PillowWriter(fps=play_fps), dpi=dpi)
    return path, len(times)


__all__ = ["MAX_FRAMES", "animate_arms", "frame_times"]
