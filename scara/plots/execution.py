"""Figures of timings and of their execution in MuJoCo (notebook 12): the joints' q, q', q'' and q''' under each
timing, and the tool tip's tracking error over time.

Each returns a new figure (``pyplot=False``: a bare Figure, :func:`scara.plots.maps.new_figure`).
"""

from __future__ import annotations

import numpy as np

from ..motion.jerk import joint_jerk
from .maps import new_figure

#: The rows of :func:`timing_panels_figure`: the quantity, its label, the limit field that bounds it.
ROWS = (("q", "q [rad]", None), ("qd", "q' [rad/s]", "qd_max"), ("qdd", "q'' [rad/s^2]", "qdd_max"),
        ("qddd", "q''' [rad/s^3]", "qddd_max"))
TIMING_COLORS = {"quintic": "0.55", "optimal": "tab:red", "jerk": "tab:blue"}


def timing_panels_figure(trajectories: dict, limits, rate_hz: float = 1000.0, *, title: str | None = None,
                         pyplot: bool = True):
    """q, q', q'' and q''' of joints 1 and 2 (columns) under each timing (``trajectories``: name -> trajectory of the
    same path), the jerk-limited timing's ``limits`` dashed. The jerk is :func:`scara.motion.jerk.joint_jerk`; the
    time-optimal timing's, unbounded where its acceleration steps, is clipped to the panel (its spikes are drawn
    to the edge)."""
    fig, axes = new_figure((11.0, 9.5), 4, 2, pyplot=pyplot, sharex=True, squeeze=False)
    jerk_max = np.array(limits.qddd_max)
    for name, traj in trajectories.items():
        t = traj.sample_times(rate_hz)
        q, qd, qdd = traj.joints(t)
        values = {"q": q, "qd": qd, "qdd": qdd, "qddd": joint_jerk(traj, t)}
        for row, (key, ylabel, field) in enumerate(ROWS):
            for j in range(2):
                ax = axes[row, j]
                y = values[key][:, j]
                if key == "qddd":
                    y = np.clip(y, -3 * jerk_max[j], 3 * jerk_max[j])
                ax.plot(t, y, color=TIMING_COLORS.get(name, None), linewidth=0.9,
                        label=f"{name} ({traj.duration_s:.2f} s)")
                if field is not None and getattr(limits, field) is not None:
                    for sign in (1, -1):
                        ax.axhline(sign * getattr(limits, field)[j], color="k", linestyle="--", linewidth=0.6)
                if j == 0:
                    ax.set_ylabel(ylabel)
                ax.grid(alpha=0.3)
    for j in range(2):
        axes[0, j].set_title(f"joint {j + 1}")
        axes[-1, j].set_xlabel("t [s]")
        axes[3, j].set_ylim(-3.2 * jerk_max[j], 3.2 * jerk_max[j])
    axes[0, 0].legend(fontsize=8, loc="best")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def tracking_figure(runs: dict, *, title: str | None = None, pyplot: bool = True):
    """The tool tip's tracking error [mm] over time in simulation, one line per run (``runs``: label ->
    :class:`scara.execution.run.Execution`), the end of each reference marked."""
    fig, axes = new_figure((9.0, 4.2), 1, 1, pyplot=pyplot, squeeze=False)
    ax = axes[0, 0]
    for label, run in runs.items():
        r = run.result
        color = TIMING_COLORS.get(label, None)
        ax.semilogy(r.t_s, np.maximum(1e3 * r.tip_error_m, 1e-6), color=color, linewidth=0.9,
                    label=f"{label}: largest {1e3 * r.max_tip_error_m:.3f} mm")
        ax.axvline(run.reference_duration_s, color=color or "k", linestyle=":", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tool tip error [mm]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def run_gif(space, execution, gif_path, title: str, *, rate_hz: float = 50.0, fps: float = 10):
    """The simulated arm of ``execution`` (:class:`scara.execution.run.Execution`: MuJoCo's joint state, taken every
    ``1 / rate_hz`` s) moving in real time in ``space``'s cell (a plane map: the cell its robot stands in), written to
    ``gif_path`` by :func:`scara.plots.cell.task_gif`; returns ``(path, number of frames)``."""
    from .cell import task_gif

    scenario = space.scenario if space.scenario.cell is not None else space.scenario.with_robot(execution.robot)
    r = execution.result
    step = max(1, int(round(1.0 / (rate_hz * r.dt_s))))
    return task_gif(scenario, r.q[::step, :3], r.t_s[::step], gif_path, title=title, fps=fps)
