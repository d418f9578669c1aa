"""Plotting helpers: maps, reach, roadmaps and paths (matplotlib, no state of their own).

Each function draws on a given :class:`matplotlib.axes.Axes` and returns it,
so notebooks and the command line compose them freely.
"""

from __future__ import annotations

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

from ..model.arm import Arm

OBSTACLE_STYLE = dict(facecolor="0.55", edgecolor="0.2", linewidth=0.8, zorder=2)


def draw_obstacles(ax, obstacles, **style) -> plt.Axes:
    """Fill every obstacle in grey (``style``: patch properties that replace those of :data:`OBSTACLE_STYLE`),
    each as its own patch (:meth:`~scara.geometry.obstacles.Obstacle.patch`)."""
    style = {**OBSTACLE_STYLE, **style}
    for ob in obstacles:
        ax.add_patch(ob.patch(**style))
    return ax


def draw_reach(ax, arm: Arm, color="tab:blue", label="reach", linestyle="--") -> plt.Axes:
    """The arm's base and the two circles bounding its reachable annulus."""
    for r in (arm.r_min_m, arm.r_max_m):
        ax.add_patch(mpatches.Circle(arm.base_xy_m, r, fill=False, edgecolor=color, linestyle=linestyle, linewidth=1.0, zorder=1))
    ax.plot(*arm.base_xy_m, marker="s", color=color, markersize=6, linestyle="none", label=label, zorder=5)
    return ax


def draw_scenario(ax, scenario, reach: bool = True, title: str | None = None) -> plt.Axes:
    """Obstacles, sampling bounds, start, goal and (optionally) the reach of the arm."""
    b = scenario.bounds
    ax.add_patch(mpatches.Rectangle((b.xmin, b.ymin), b.xmax - b.xmin, b.ymax - b.ymin, fill=False, edgecolor="0.6", linewidth=0.8, linestyle=":"))
    draw_obstacles(ax, scenario.obstacles)
    if reach:
        draw_reach(ax, scenario.arm, label=f"base {tuple(round(v, 3) for v in scenario.arm.base_xy_m)}")
    ax.plot(*scenario.start, "o", color="tab:green", markersize=7, label="start", zorder=6)
    ax.plot(*scenario.goal, "*", color="tab:red", markersize=11, label="goal", zorder=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title if title is not None else scenario.name)
    return ax


def draw_roadmap(ax, roadmap, edge_color="0.75", node_color="0.45", max_edges: int = 20000) -> plt.Axes:
    """Roadmap nodes and edges (edges thinned to ``max_edges`` for very large maps)."""
    pts = roadmap.points
    edges = np.array(list(roadmap.graph.edges()), dtype=int).reshape(-1, 2)
    if len(edges) > max_edges:
        edges = edges[:: int(np.ceil(len(edges) / max_edges))]
    ax.add_collection(LineCollection(pts[edges], colors=edge_color, linewidths=0.4, zorder=1))
    ax.plot(pts[:, 0], pts[:, 1], ".", color=node_color, markersize=2 if len(pts) > 500 else 3, zorder=1)
    return ax


def draw_path(ax, path, color="tab:orange", label="path", linewidth=2.0, **kw) -> plt.Axes:
    """A polyline path [m] (shape (m, 2))."""
    path = np.asarray(path)
    kw.setdefault("linestyle", "-")
    ax.plot(path[:, 0], path[:, 1], color=color, linewidth=linewidth, label=label, zorder=4, **kw)
    return ax


def new_figure(figsize, *grid, pyplot: bool = True, **subplot_kw):
    """``(figure, axes)`` as :func:`matplotlib.pyplot.subplots` makes them.

    ``pyplot=False`` makes a bare :class:`matplotlib.figure.Figure` instead,
    which needs no backend and is not registered with pyplot: what a program
    that only writes files (the command line) wants, since choosing a backend
    is a process-wide setting.
    """
    if pyplot:
        return plt.subplots(*grid, figsize=figsize, **subplot_kw)
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(*grid, **subplot_kw)


def plan_figure(scenario, result, reference=None, title: str | None = None, *, pyplot: bool = True):
    """One figure of a plan: map, reach, roadmap, PRM path and the exact shortest path (``pyplot``: see :func:`new_figure`)."""
    fig, ax = new_figure((6.0, 6.0), pyplot=pyplot)
    draw_scenario(ax, scenario, title=title)
    draw_roadmap(ax, result.roadmap)
    if result.found:
        draw_path(ax, result.path, label=f"PRM path {result.length_m:.4f} m")
    if reference is not None and reference.found:
        draw_path(ax, reference.points(), color="tab:purple", linewidth=1.2, linestyle="--",
                  label=f"shortest path {reference.length_m:.4f} m")
    _frame(ax, scenario, fontsize=7)
    fig.tight_layout()
    return fig


def _frame(ax, scenario, fontsize: float) -> None:
    """Limits 5 cm around the sampling bounds, and the legend."""
    b = scenario.bounds
    ax.set_xlim(b.xmin - 0.05, b.xmax + 0.05)
    ax.set_ylim(b.ymin - 0.05, b.ymax + 0.05)
    ax.legend(loc="upper right", fontsize=fontsize, framealpha=0.9)


#: The four joint-space figures of the paper, per map: quantity, columns, axis label.
JOINT_QUANTITIES = {
    "angles": (("q1", "q2"), "q [rad]"),
    "speeds": (("q1d", "q2d"), "q' [rad/s]"),
    "accelerations": (("q1dd", "q2dd"), "q'' [rad/s$^2$]"),
    "torques": (("tau1", "tau2"), r"$\tau$ [N m]"),
}


def trajectory_figure(table, title: str | None = None, *, pyplot: bool = True):
    """Joint angles, speeds, accelerations and torques against time, in one figure.

    ``table`` has the columns of :data:`scara.motion.COLUMNS`; ``pyplot``: see :func:`new_figure`.
    """
    fig, axes = new_figure((7.0, 9.0), 4, 1, pyplot=pyplot, sharex=True)
    t = table["t"].to_numpy()
    for ax, (cols, label) in zip(axes, JOINT_QUANTITIES.values()):
        for col, color, joint in zip(cols, ("tab:blue", "tab:orange"), ("joint 1", "joint 2")):
            ax.plot(t, table[col].to_numpy(), color=color, linewidth=1.2, label=joint)
        ax.set_ylabel(label)
    return _finish_time_axes(fig, axes, title, legend=True)


def joint_figure(tables: dict, quantity: str, title: str | None = None):
    """One of Figs. 8-15: a joint quantity against time, one panel per joint.

    ``tables`` maps a label (for example the gravity choice) to a trajectory
    table (:data:`scara.motion.COLUMNS`); each is drawn in both panels.
    """
    cols, label = JOINT_QUANTITIES[quantity]
    fig, axes = plt.subplots(2, 1, figsize=(7.0, 5.0), sharex=True)
    styles = ("-", "--", ":", "-.")
    for ax, col, joint in zip(axes, cols, ("joint 1", "joint 2")):
        for (name, table), style in zip(tables.items(), styles):
            ax.plot(table["t"].to_numpy(), table[col].to_numpy(), style, linewidth=1.2, label=name)
        ax.set_ylabel(f"{joint}: {label}")
    return _finish_time_axes(fig, axes, title, legend=len(tables) > 1)


def _finish_time_axes(fig, axes, title, legend: bool):
    """Grid on every panel, time label at the bottom, legend and title on the top panel."""
    for ax in axes:
        ax.grid(alpha=0.3)
    if legend:
        axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    return fig


def paths_figure(scenario, results: dict, reference=None, title: str | None = None, show_roadmap: bool = True):
    """Several plans on one map, side by side: ``results`` maps a panel title to a PlanResult.

    Colliding stretches are not computed here; pass the verdict in the title.
    """
    fig, axes = plt.subplots(1, len(results), figsize=(4.6 * len(results), 4.8), squeeze=False)
    for ax, (name, r) in zip(axes[0], results.items()):
        draw_scenario(ax, scenario, reach=True, title=name)
        if show_roadmap:
            draw_roadmap(ax, r.roadmap)
        if reference is not None and reference.found:
            draw_path(ax, reference.points(), color="tab:purple", linewidth=1.0, linestyle="--",
                      label=f"shortest {reference.length_m:.4f} m")
        if r.found:
            draw_path(ax, r.path, label=f"PRM {r.length_m:.4f} m")
        _frame(ax, scenario, fontsize=6)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


#: File stems of the four joint-space figures, in the paper's order.
MOTION_FIGURES = {"angles": "joint_angles", "speeds": "joint_speeds", "accelerations": "joint_accelerations",
                  "torques": "torques"}
GRAVITY_LABELS = {"vertical": "gravity vertical (published model)", "horizontal": "gravity horizontal (real SCARA)"}


def motion_figures(map_name: str, tables: dict, first_figure: int) -> dict:
    """Figs. 8-11 (``first_figure=8``) or 12-15: file name -> figure.

    ``tables`` maps a gravity choice to its trajectory table; the torques show
    every gravity choice, the kinematic figures the first one (they do not
    depend on gravity).
    """
    out = {}
    first = next(iter(tables))
    for number, (quantity, stem) in enumerate(MOTION_FIGURES.items(), start=first_figure):
        shown = tables if quantity == "torques" else {first: tables[first]}
        fig = joint_figure({GRAVITY_LABELS.get(g, g): t for g, t in shown.items()}, quantity,
                           title=f"Fig. {number}: {quantity}, {map_name} map")
        out[f"fig{number:02d}_{stem}_{map_name}.png"] = fig
    return out


# ---- notebook 1 -------------------------------------------------------------------------------------


def scenario_figure(scenario, title: str, other_arm: Arm | None = None, other_label: str = "base at the origin"):
    """Figs. 2-3: the map, its sampling bounds, start, goal and the reach of its base, beside that of ``other_arm`` (red)."""
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_scenario(ax, scenario, title=title)
    if other_arm is not None:
        draw_reach(ax, other_arm, color="tab:red", label=other_label)
    ax.set_xlim(-0.15, 0.95)
    ax.set_ylim(-0.15, 0.95)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


# ---- notebook 6 -------------------------------------------------------------------------------------


def placement_failures_figure(panels):
    """Failed base placements side by side (README, discrepancy 1).

    ``panels``: (scenario with the base moved, title, optimum without reach
    limits, shortest reachable path) per panel, as from
    :func:`scara.replication.discussion.placement_failure_panels`.
    """
    fig, axes = plt.subplots(1, len(panels), figsize=(11, 5.5))
    for ax, (moved, title, free, ref) in zip(axes, panels):
        draw_scenario(ax, moved, title=title)
        draw_path(ax, free.points(), color="tab:purple", linewidth=1.2, linestyle="--",
                  label=f"optimum without reach limits {free.length_m:.4f} m")
        if ref.found:
            draw_path(ax, ref.points(), label=f"shortest reachable path {ref.length_m:.4f} m")
        ax.set_xlim(-0.15, 0.95)
        ax.set_ylim(-0.15, 0.95)
        ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


def eq1_error_map_figure(q1_rad, q2_rad, error_rad, example_q_rad, example_printed_q1_rad: float):
    """The error of eq. (1) as printed over the joint space (README, discrepancy 2), with the example configuration."""
    fig, ax = plt.subplots(figsize=(7, 3.8))
    im = ax.pcolormesh(q1_rad, q2_rad, error_rad, shading="auto", cmap="viridis")
    fig.colorbar(im, ax=ax, label="|printed eq. (1) - q1| [rad]")
    ax.plot(*example_q_rad, "r*", markersize=10,
            label=f"t = {tuple(np.asarray(example_q_rad).tolist())}: printed {example_printed_q1_rad:.2f} rad")
    ax.set_xlabel("q1 [rad]")
    ax.set_ylabel("q2 [rad]")
    ax.set_title("Error of eq. (1) as printed (base at the origin)")
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    return fig


def printed_torques_figure(figure: dict, printed: dict):
    """Per map (columns): the model's torques under both gravity choices beside the printed eqs. (6)-(7), and their difference.

    ``figure`` maps a map's name to its figure run, as returned by
    :func:`scara.replication.experiments.figure_motion` (plan result,
    trajectory, trajectory tables by gravity choice); ``printed`` to the
    printed torques (K, 2) [N m] along its vertical table.
    """
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex="col")
    for col, name in enumerate(figure):
        vert, horiz = figure[name][2]["vertical"], figure[name][2]["horizontal"]
        printed_tau = printed[name]
        for row, j in enumerate((1, 2)):
            ax = axes[row, col]
            ax.plot(vert["t"], vert[f"tau{j}"], label="model, vertical (eqs. (4)-(5))")
            ax.plot(vert["t"], printed_tau[:, j - 1], "--", label="printed eqs. (6)-(7)")
            ax.plot(horiz["t"], horiz[f"tau{j}"], ":", label="model, horizontal")
            ax.set_ylabel(rf"$\tau_{j}$ [N m]")
            ax.grid(alpha=0.3)
            ax.set_title(f"{name}, joint {j}")
        ax = axes[2, col]
        for j in (1, 2):
            ax.plot(vert["t"], printed_tau[:, j - 1] - vert[f"tau{j}"], label=f"joint {j}")
        ax.set_ylabel("printed - model [N m]")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def collision_examples_figure(scenarios: dict, examples: dict, optimum: dict, n: int = 1000):
    """Per map: an exactly checked run beside the nodes-only run of the same seed that collides (README, discrepancy 7).

    ``examples`` maps a map's name to (exact run, nodes-only run), rows with
    ``seed``, ``length_m`` and ``path``, as from
    :func:`scara.replication.discussion.collision_examples`.
    """
    fig, axes = plt.subplots(1, len(scenarios), figsize=(11, 5.5))
    for ax, name in zip(axes, scenarios):
        ok, hit = examples[name]
        draw_scenario(ax, scenarios[name], title=f"{name}, n = {n}, k = 10: exact against nodes-only")
        draw_path(ax, ok["path"], color="tab:green", label=f"exact, seed {ok['seed']}: {ok['length_m']:.4f} m")
        draw_path(ax, hit["path"], color="tab:red", label=f"nodes-only, seed {hit['seed']}: {hit['length_m']:.4f} m "
                  f"(collides)")
        draw_path(ax, optimum[name].points(), color="tab:purple", linewidth=1.2, linestyle="--",
                  label=f"exact optimum {optimum[name].length_m:.4f} m")
        ax.set_xlim(-0.05, 0.85)
        ax.set_ylim(-0.05, 0.85)
        ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    return fig


def gap_figure(scenario, paths, waypoints, gap_x_m, gap_y_m, title: str, zoom_title: str):
    """PRM paths on a map and, zoomed, in the gap ``gap_x_m`` x ``gap_y_m`` [m], with the exact optimum's ``waypoints`` (README, discrepancy 8)."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
    for ax, panel_title in zip(axes, (title, zoom_title)):
        draw_scenario(ax, scenario, reach=False, title=panel_title)
        for p in paths:
            ax.plot(p[:, 0], p[:, 1], color="tab:orange", alpha=0.35, linewidth=0.8)
        ax.plot(*np.asarray(waypoints).T, "--", color="tab:purple", linewidth=1.5, zorder=4, label="exact optimum")
        if ax is axes[0]:
            ax.legend(loc="upper right", fontsize=7)
    axes[1].set_xlim(gap_x_m[0] - 0.04, gap_x_m[1] + 0.04)
    axes[1].set_ylim(gap_y_m[0] - 0.02, gap_y_m[1] + 0.02)
    axes[1].set_aspect("auto")
    fig.tight_layout()
    return fig
