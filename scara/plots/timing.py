"""Figures of time-optimal motions (notebook 09): the joints against their limits, and the phase plane.

Both take :class:`scara.replication.time_optimal.TimingCase` objects (or
anything with ``optimal``, a :class:`~scara.motion.trajectory.Trajectory`
timed by :class:`~scara.motion.optimal.OptimalScaling`, ``quintic``,
``phase`` and ``label``) and
return a new figure (``pyplot=False``: a bare Figure, see
:func:`scara.plots.maps.new_figure`).
"""

from __future__ import annotations

import numpy as np

from ..motion.limits import active_limits
from .maps import JOINT_QUANTITIES, new_figure

JOINT_COLORS = ("tab:blue", "tab:orange")
#: The limit each row of :data:`scara.plots.maps.JOINT_QUANTITIES` is held to (angles: none).
ROW_LIMITS = {"angles": None, "speeds": "qd", "accelerations": "qdd", "torques": "tau"}


def limits_figure(cases, rate_hz: float = 1000.0, *, title: str | None = None, pyplot: bool = True):
    """q, q', q'' and tau against time, one column per case, the limits dashed and the active limit shaded.

    In each row, the time where that row's limit is active for a joint
    (within 2 %, :func:`scara.motion.limits.active_limits`) is shaded in the
    joint's colour; the angles have no limit. The quintic motion of the same
    plan is drawn thin and grey for comparison.
    """
    cases = list(cases)
    fig, axes = new_figure((4.8 * len(cases) + 0.8, 9.5), 4, len(cases), pyplot=pyplot, sharex="col", sharey="row",
                           squeeze=False)
    for col, case in enumerate(cases):
        traj = case.optimal
        limits = traj.scaling.limits
        table = traj.table(rate_hz)
        quintic = case.quintic.table(rate_hz)
        t = table["t"].to_numpy()
        active = active_limits(table, limits)
        for row, (name, (columns, ylabel)) in enumerate(JOINT_QUANTITIES.items()):
            ax = axes[row, col]
            quantity = ROW_LIMITS[name]
            for j, (column, color) in enumerate(zip(columns, JOINT_COLORS)):
                ax.plot(quintic["t"], quintic[column], color="0.6", linewidth=0.6,
                        label="quintic" if j == 0 else None)
                ax.plot(t, table[column], color=color, linewidth=1.1, label=f"joint {j + 1}")
                if quantity is None:
                    continue
                limit = getattr(limits, f"{quantity}_max")[j]
                for sign in (1, -1):
                    ax.axhline(sign * limit, color=color, linestyle="--", linewidth=0.8)
                on = active == f"{quantity}{j + 1}"
                ax.fill_between(t, 0, 1, where=on, transform=ax.get_xaxis_transform(), color=color, alpha=0.18,
                                lw=0, step="mid")
            if col == 0:
                ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
        axes[0, col].set_title(f"{case.label}\n{traj.duration_s:.2f} s (quintic {case.quintic.duration_s:.2f} s)",
                               fontsize=9)
        axes[-1, col].set_xlabel("t [s]")
    axes[0, 0].legend(loc="best", fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def phase_plane_figure(cases, *, title: str | None = None, pyplot: bool = True):
    """The path speed s' against the path coordinate s, with the speed limit curve, one panel per case.

    ``s`` runs along the whole path (in m for a hand path, rad for a joint
    path), edge after edge; on each edge the motion starts and ends at rest.
    The speed limit curve is the largest ``s'`` at which the limits can hold
    at all (toppra's feasible sets); the time-optimal ``s'`` touches it or
    rides the largest acceleration up to it and the largest deceleration
    down to rest.
    """
    cases = list(cases)
    fig, axes = new_figure((5.0 * len(cases), 3.6), 1, len(cases), pyplot=pyplot, squeeze=False)
    for ax, case in zip(axes[0], cases):
        scaling = case.phase
        unit = case.optimal.path.unit
        start = np.concatenate([[0.0], np.cumsum(scaling.lengths)])
        for i, (s, sd, limit) in enumerate(scaling.phase_plane()):
            ax.plot(start[i] + s, sd, color="tab:blue", linewidth=1.0, label="time-optimal s'" if i == 0 else None)
            if limit is not None:
                ax.plot(start[i] + s, np.minimum(limit, 1e6), color="tab:red", linewidth=0.9,
                        label="speed limit curve" if i == 0 else None)
        top = max(float(np.max(sd)) for _, sd, _ in scaling.phase_plane())
        curve = max((float(np.max(limit)) for _, _, limit in scaling.phase_plane() if limit is not None), default=top)
        ax.set_ylim(0.0, 1.05 * min(max(curve, top), 4.0 * top))  # the curve can run far above the motion
        ax.set_xlabel(f"s [{unit}] along the path")
        ax.set_ylabel(f"s' [{unit}/s]")
        ax.set_title(case.label, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
