"""Animated GIFs of the arm moving over the map, several motions side by side.

Built on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend
chosen, no global settings changed): the static picture is drawn once, each
frame adds what changes (blitting on the Figure's Agg canvas), and Pillow
writes the frames (:func:`write_gif`) with delays in whole centiseconds, as
a GIF stores them, chosen so that the GIF plays in real time
(:func:`frame_schedule`). The links are drawn as in
:func:`scara.plots.arm.draw_arm`: red where inside an obstacle.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .arm import INSIDE_COLOR, LINK_COLOR, arm_segments, limits_box
from .maps import draw_path, draw_scenario

#: Default cap on the number of frames (see :func:`frame_schedule`).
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


#: Frames sampled to choose a GIF's palette (:func:`write_gif`).
PALETTE_SAMPLES = 12
#: The shortest frame delay a GIF can rely on [cs]: browsers show shorter ones (0 or 1 cs) as 10 cs.
MIN_DELAY_CS = 2


def frame_schedule(duration_s: float, fps: float, max_frames: int = MAX_FRAMES) -> tuple[np.ndarray, np.ndarray]:
    """Frame times [s] and frame delays [cs] of a GIF that plays a motion of ``duration_s`` in real time.

    A GIF stores each frame's delay in whole centiseconds, so the frames are
    taken at whole centiseconds: the step is ``s = round(100 / fps)`` cs (at
    least :data:`MIN_DELAY_CS`, and at least ``ceil(D / max_frames)`` so that
    there are at most ``max_frames`` frames), where ``D = round(100
    duration_s)`` is the duration in centiseconds. Frame ``k`` shows the
    motion at ``k s / 100`` s and is held ``s`` cs, for ``k = 0 .. K - 1``,
    ``K = ceil(D / s)``; the last frame shows the motion's end
    (``duration_s``) and is held for what is left, ``D - (K - 1) s`` cs (a
    remainder under :data:`MIN_DELAY_CS` is added to the frame before, which
    then becomes the last). The delays sum to ``D``: the GIF lasts the
    motion's duration to within half a centisecond, at any frame rate (a
    motion shorter than :data:`MIN_DELAY_CS` cs: one frame, its end, held
    :data:`MIN_DELAY_CS` cs).
    """
    total_cs = int(round(100 * duration_s))
    if total_cs < MIN_DELAY_CS:
        return np.array([float(duration_s)]), np.array([MIN_DELAY_CS])
    step = max(int(round(100 / fps)), MIN_DELAY_CS, math.ceil(total_cs / max_frames))
    count = math.ceil(total_cs / step)
    if count > 1 and total_cs - (count - 1) * step < MIN_DELAY_CS:
        count -= 1
    delays = np.full(count, step)
    delays[-1] = total_cs - (count - 1) * step
    times = np.arange(count) * step / 100
    times[-1] = duration_s
    return times, delays


def write_gif(path: Path, frames, delays_cs, palette_samples: int = PALETTE_SAMPLES) -> int:
    """Write ``frames`` (a sequence of (H, W, 3) uint8 arrays, indexable, with ``len``) as a looping GIF; frame ``j``
    is held ``delays_cs[j]`` centiseconds. Returns the number of frames given.

    Every frame is quantized to one palette, taken from ``palette_samples``
    frames evenly spread, so that unchanged pixels keep their index and the
    GIF stores only what changes from frame to frame (Pillow's delta frames).
    Pillow merges identical consecutive frames, adding their delays, so the
    file may hold fewer frames; the delays still sum to ``sum(delays_cs)``.
    """
    from PIL import Image

    n = len(frames)
    sample = np.unique(np.linspace(0, n - 1, min(n, palette_samples)).round().astype(int))
    palette = Image.fromarray(np.concatenate([frames[int(j)] for j in sample])).quantize(
        256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    images = [Image.fromarray(frames[j]).quantize(palette=palette, dither=Image.Dither.NONE) for j in range(n)]
    images[0].save(path, save_all=True, append_images=images[1:], duration=[10 * int(d) for d in delays_cs], loop=0,
                   optimize=True)
    return n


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


def shared_limits(boxes) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Per panel, x and y limits [m] of one common width and height (the largest of ``boxes``), each centred on its
    own box ``((xmin, xmax), (ymin, ymax))``: panels of equal size then draw at the same metres per pixel."""
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 2, 2)
    half = (boxes[:, :, 1] - boxes[:, :, 0]).max(axis=0) / 2
    centre = boxes.mean(axis=2)
    return [((c[0] - half[0], c[0] + half[0]), (c[1] - half[1], c[1] + half[1])) for c in centre]


class ArmFrames:
    """The frames of :func:`animate_arms`, drawn one at a time: ``frames[j]`` is frame ``j`` as an RGB array.

    :attr:`times_s` (F,) is the motion time each frame shows and
    :attr:`delays_cs` (F,) how long it is held (:func:`frame_schedule`),
    :attr:`figure` the bare Figure and :attr:`axes` its panels. Every panel
    has the same limits' width and height (:func:`shared_limits`) and the same
    size, so all draw at the same metres per pixel. ``ValueError`` as
    :func:`animate_arms`.
    """

    def __init__(self, scenario, panels, *, fps: float = 20, max_frames: int = MAX_FRAMES, dpi: float = 100,
                 panel_size_in: float = 4.2, linewidth: float = 3.0, fontsize: float = 8.0):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.collections import LineCollection
        from matplotlib.figure import Figure

        if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be a finite number > 0, got {fps!r}")
        if not (isinstance(max_frames, (int, np.integer)) and max_frames >= 1):
            raise ValueError(f"max_frames must be an integer >= 1, got {max_frames!r}")
        checked = _check_panels(panels, scenario)
        duration_s = max(float(t[-1]) for _, t, _, _, _ in checked)
        self.times_s, self.delays_cs = frame_schedule(duration_s, float(fps), int(max_frames))

        boxes, self._frames = [], []  # per panel: (outside, inside, joints) per frame, and the joints (F, 3, 2)
        for _, t, q, hand, own in checked:
            per_frame = [arm_segments(qk, own.arm, own.obstacles, own.link_radius_m)
                         for qk in _at(self.times_s, t, q)]
            joints = np.stack([f[2] for f in per_frame])
            extent = joints.reshape(-1, 2) if hand is None else np.concatenate([joints.reshape(-1, 2), hand])
            boxes.append(limits_box(own, extent))
            self._frames.append((per_frame, joints))
        limits = shared_limits(boxes)
        (x0, x1), (y0, y1) = limits[0]
        height_in = (panel_size_in - 0.6) * min(max((y1 - y0) / (x1 - x0), 0.5), 1.5) + 1.6

        self.figure = fig = Figure(figsize=(panel_size_in * len(checked), height_in), dpi=dpi)
        self._canvas = FigureCanvasAgg(fig)
        self.axes = fig.subplots(1, len(checked), squeeze=False)[0]
        for ax, (title, _, _, hand, own), (xlim, ylim) in zip(self.axes, checked, limits):
            draw_scenario(ax, own, reach=True, title=title)
            ax.title.set_fontsize(fontsize + 1)
            ax.tick_params(labelsize=fontsize)
            ax.xaxis.label.set_fontsize(fontsize)
            ax.yaxis.label.set_fontsize(fontsize)
            if hand is not None:
                draw_path(ax, hand, color="tab:orange", linewidth=1.0, linestyle="--", label="hand path", alpha=0.7)
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=fontsize, frameon=False)
        self._clock = fig.text(0.5, 0.99, "", ha="center", va="top", fontsize=fontsize + 2)
        fig.tight_layout(rect=(0, 0, 1, 0.96))

        self._artists = []  # per panel: what changes from frame to frame, drawn over the static picture
        for ax in self.axes:
            outside = ax.add_collection(LineCollection([], colors=LINK_COLOR, linewidths=linewidth, capstyle="round"))
            inside = ax.add_collection(LineCollection([], colors=INSIDE_COLOR, linewidths=linewidth,
                                                      capstyle="round"))
            (trail,) = ax.plot([], [], color="tab:orange", linewidth=1.8)
            (elbow,) = ax.plot([], [], "o", color=LINK_COLOR, markersize=4.5)
            (tip,) = ax.plot([], [], "o", color=LINK_COLOR, markerfacecolor="white", markersize=4.5)
            self._artists.append((trail, outside, inside, elbow, tip))
        for artist in [self._clock, *(a for panel in self._artists for a in panel)]:
            artist.set_animated(True)
        self._canvas.draw()
        self._background = self._canvas.copy_from_bbox(fig.bbox)

    def __len__(self) -> int:
        return len(self.times_s)

    def __getitem__(self, j: int) -> np.ndarray:
        """Frame ``j`` as an (H, W, 3) uint8 array: the static picture, then the arms and trails at its time."""
        if not 0 <= j < len(self):
            raise IndexError(f"frame {j} of {len(self)}")
        self._canvas.restore_region(self._background)
        self._clock.set_text(f"t = {self.times_s[j]:.2f} s")
        self.figure.draw_artist(self._clock)
        for (per_frame, joints), (trail, outside, inside, elbow, tip) in zip(self._frames, self._artists):
            out_j, in_j, _ = per_frame[j]
            outside.set_segments(list(out_j))
            inside.set_segments(list(in_j))
            trail.set_data(joints[: j + 1, 2, 0], joints[: j + 1, 2, 1])
            elbow.set_data([joints[j, 1, 0]], [joints[j, 1, 1]])
            tip.set_data([joints[j, 2, 0]], [joints[j, 2, 1]])
            for artist in (trail, outside, inside, elbow, tip):
                artist.axes.draw_artist(artist)
        return np.asarray(self._canvas.buffer_rgba())[..., :3].copy()


def animate_arms(scenario, panels, gif_path, *, fps: float = 20, max_frames: int = MAX_FRAMES, dpi: float = 100,
                 panel_size_in: float = 4.2, linewidth: float = 3.0, fontsize: float = 8.0) -> tuple[Path, int]:
    """Write a GIF of the arm moving over the map, one panel per motion, side by side, in real time.

    ``panels``: a list of ``(title, t_s (K,), q (K, 2) [rad], hand_path (P, 2) [m] or None)``,
    each optionally with a fifth item, the panel's own scenario (for
    example the same map with the arm at its whole-arm base); without it,
    ``scenario``.
    Each panel shows the scenario (obstacles, bounds, start, goal, reach),
    the hand's path if given (dashed), the hand's trail so far and the arm
    at the frame's time, its links red where inside an obstacle (the
    scenario's link radius), with its legend below it. Every panel is drawn
    at the same scale (:class:`ArmFrames`). Frames are taken at whole
    centiseconds, about ``fps`` a second, from t = 0 to the longest panel's
    last time, and held so that the GIF lasts that time to within half a
    centisecond (:func:`frame_schedule`); a shorter motion holds its last
    configuration, and every configuration between samples is interpolated
    linearly (the short way across +-pi). The frame's time is printed above
    the panels. The image is ``panel_size_in`` inches wide per panel, and
    as high as the panels' shared limits need, at ``dpi``; text is
    ``fontsize`` points.

    Returns ``(path, number of frames)``. ValueError for ``fps <= 0``,
    ``max_frames < 1``, no panels, shapes that do not match, a path not
    ending in ``.gif`` or a directory that does not exist or is not
    writable.
    """
    path = _check_path(gif_path)
    frames = ArmFrames(scenario, panels, fps=fps, max_frames=max_frames, dpi=dpi, panel_size_in=panel_size_in,
                       linewidth=linewidth, fontsize=fontsize)
    return path, write_gif(path, frames, frames.delays_cs)


__all__ = ["MAX_FRAMES", "MIN_DELAY_CS", "PALETTE_SAMPLES", "ArmFrames", "animate_arms", "frame_schedule", "shared_limits", "write_gif"]
