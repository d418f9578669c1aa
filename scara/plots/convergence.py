"""Figures of a convergence sweep (notebook 08): excess length and time against the sample count.

Each ``*_figure`` function takes the per-cell table of
:func:`scara.replication.convergence.summary` and returns a new figure
(``pyplot=False``: a bare :class:`matplotlib.figure.Figure`, see
:func:`scara.plots.maps.new_figure`).
"""

from __future__ import annotations

import pandas as pd

from ..planning.spaces import space_class
from .maps import new_figure

SAMPLER_COLORS = {"uniform": "tab:blue", "halton": "tab:orange", "gaussian": "tab:green", "bridge": "tab:red"}
PLANNER_STYLES = {"prm": "-", "prm*": "--", "lazy-prm": "-.", "lazy-prm*": ":"}


def _order(values, known) -> list:
    return [v for v in known if v in set(values)] + sorted(set(values) - set(known))


def convergence_figure(table: pd.DataFrame, space: str = "hand", *, pyplot: bool = True):
    """Median ``length / optimum - 1`` against ``n`` (log-log), with the 10-90 % band; rows maps, columns planners.

    One line per sampler. In the hand space the axes are logarithmic (cells
    whose median is 0 are left out; the table shows them). In the joint
    space the reference is the grid's, an upper bound of the optimum that a
    PRM path can beat, so the excess is drawn in per cent on a linear axis,
    with the reference as a dashed line at 0.
    """
    log = space_class(space).optimum_kind == "exact"  # an upper bound can be beaten: the excess on a linear axis
    part = table[table["space"] == space]
    maps = _order(part["map"], ("circles", "squares", "narrow"))
    planners = _order(part["planner"], tuple(PLANNER_STYLES))
    fig, axes = new_figure((4.2 * len(planners), 3.4 * len(maps)), len(maps), len(planners), pyplot=pyplot,
                           squeeze=False, sharex=True, sharey=True)
    for i, name in enumerate(maps):
        for j, planner in enumerate(planners):
            ax = axes[i][j]
            cell = part[(part["map"] == name) & (part["planner"] == planner)]
            for sampler in _order(cell["sampler"], tuple(SAMPLER_COLORS)):
                line = cell[cell["sampler"] == sampler].sort_values("n")
                scale = 1.0 if log else 100.0
                good = line[line["excess_median"] > 0] if log else line.dropna(subset=["excess_median"])
                color = SAMPLER_COLORS.get(sampler)
                ax.plot(good["n"], scale * good["excess_median"], "o-", ms=3, color=color, label=sampler)
                band = line[(line["excess_q10"] > 0) & (line["excess_q90"] > 0)] if log else good
                ax.fill_between(band["n"], scale * band["excess_q10"], scale * band["excess_q90"], color=color,
                                alpha=0.15, lw=0)
            ax.set_xscale("log")
            if log:
                ax.set_yscale("log")
            else:
                ax.axhline(0.0, color="k", linestyle="--", linewidth=0.8)
            ax.grid(True, which="both", alpha=0.3)
            ax.set_title(f"{name}: {planner}", fontsize=10)
            if i == len(maps) - 1:
                ax.set_xlabel("samples n")
            if j == 0:
                ax.set_ylabel("length / optimum - 1" if log else "cost / grid reference - 1 [%]")
    axes[0][0].legend(fontsize=8, title="sampler (median, 10-90 %)", title_fontsize=8)
    fig.suptitle(f"{space} space: how the path approaches the optimum")
    fig.tight_layout()
    return fig


def time_figure(table: pd.DataFrame, space: str = "hand", sampler: str = "uniform", *, pyplot: bool = True):
    """Median plan time [s] against ``n`` (log-log), one panel per map, one line per planner."""
    part = table[(table["space"] == space) & (table["sampler"] == sampler)]
    maps = _order(part["map"], ("circles", "squares", "narrow"))
    fig, axes = new_figure((4.2 * len(maps), 3.6), 1, len(maps), pyplot=pyplot, squeeze=False, sharey=True)
    for j, name in enumerate(maps):
        ax = axes[0][j]
        cell = part[part["map"] == name]
        for planner in _order(cell["planner"], tuple(PLANNER_STYLES)):
            line = cell[cell["planner"] == planner].sort_values("n")
            ax.plot(line["n"], line["seconds_median"], marker="o", ms=3, linestyle=PLANNER_STYLES.get(planner, "-"),
                    label=planner)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("samples n")
    axes[0][0].set_ylabel("plan time, median [s]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{space} space, {sampler} sampler: time to plan")
    fig.tight_layout()
    return fig


def passage_figure(passage: pd.DataFrame, name: str = "narrow", planner: str = "prm", *, pyplot: bool = True):
    """Success rate and share of paths through the passage [%] against ``n``, one line per sampler."""
    part = passage[(passage["map"] == name) & (passage["planner"] == planner)]
    fig, axes = new_figure((9.0, 3.6), 1, 2, pyplot=pyplot, squeeze=False, sharex=True)
    for sampler in _order(part["sampler"], tuple(SAMPLER_COLORS)):
        line = part[part["sampler"] == sampler].sort_values("n")
        for ax, column in zip(axes[0], ("success_pct", "through_passage_pct")):
            ax.plot(line["n"], line[column], "o-", ms=3, color=SAMPLER_COLORS.get(sampler), label=sampler)
    for ax, label in zip(axes[0], ("runs that found a path [%]", "found paths through the passage [%]")):
        ax.set_xscale("log")
        ax.set_ylim(-3, 103)
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("samples n")
        ax.set_ylabel(label)
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{name} map, {planner}: the narrow passage")
    fig.tight_layout()
    return fig

