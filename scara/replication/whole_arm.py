"""The whole arm beside the hand alone (notebook 07): plans, motions, comparisons, the base study.

The paper plans for the hand as a point (:func:`scara.plan` with
``space="hand"``); its links then cross the obstacles for much of the
motion. The whole-arm plan (``space="joint"``) keeps both links clear, with
certified joint-space edges, from the scenario's whole-arm base
(``[base.whole_arm]``). Either plan is timed the way it was checked
(:meth:`scara.planning.query.PlanResult.trajectory`: the hand on its
straight hand edges, or the arm on its straight joint edges); this module
gathers what the notebook shows; :mod:`scara.plots.whole_arm` draws it.
"""

from __future__ import annotations

import dataclasses

from typing import TYPE_CHECKING

import numpy as np

from ..plots.animation import PANEL_RATE_HZ, motion_panel, samples
from ..motion.link_intrusion import link_intrusion
from ..planning.joint.base_placement import base_study, place_whole_arm_base
from ..planning.joint.space import JointSpace
from ..planning.prm import PlanResult, plan

if TYPE_CHECKING:  # pandas loads where a table is first built
    import pandas as pd



@dataclasses.dataclass
class SpacePlan:
    """One map's plan in one space, its motion and how much its links are inside obstacles."""

    space: str
    scenario: object  # the scenario as planned (the whole-arm base for the joint space)
    result: PlanResult
    trajectory: object
    intrusion: object  # scara.motion.link_intrusion.LinkIntrusion

    @property
    def label(self) -> str:
        """What the plan is, in a figure's words (the space's :attr:`label`)."""
        return self.result.problem.space.label


def plan_in_space(scenario, space: str, n: int, *, seed: int = 0, k: int = 10, metric: str = "euclidean",
                  elbow: str = "down", gravity: str = "vertical") -> SpacePlan:
    """Plan on ``scenario`` in ``space`` (where the space stands the arm), time it, measure the links' intrusion."""
    result = plan(scenario, n, k, seed=seed, metric=metric, space=space)
    sc = result.problem.scenario
    if not result.found:
        return SpacePlan(space, sc, result, None, None)
    trajectory = result.trajectory(elbow=elbow, gravity=gravity)
    return SpacePlan(space, sc, result, trajectory, link_intrusion(trajectory, sc))


def animation_panels(plans, rate_hz: float = PANEL_RATE_HZ) -> list[tuple]:
    """The panels of :func:`scara.plots.animation.animate_arms`: one per found plan, each with its own scenario (base)."""
    return [motion_panel(p.label, p.trajectory, p.intrusion, p.scenario, rate_hz) for p in plans
            if p.trajectory is not None]


# ---- notebook 07's tables ------------------------------------------------------------------------------------

#: The notebook's sizes: the figure runs at n = 1000 (the benchmark's size), the reference ratios at both.
FIGURE_N = 1000
RATIO_NS = (1000, 10_000)
RATIO_SEEDS = tuple(range(20))
#: Cells per joint of the reference and of the C-space figures.
REFERENCE_CELLS = 1024


def intrusion_table(comparisons) -> "pd.DataFrame":
    """How much the links of each comparison's hand-only plan are inside obstacles, per elbow branch (1 kHz samples).

    The plan is the comparison's own (:func:`compare_spaces`), timed on each
    branch (the comparison's motion is the elbow-down one).
    """
    import pandas as pd

    rows = []
    for comparison in comparisons:
        p = comparison.hand
        for elbow in ("down", "up"):
            traj = p.trajectory if elbow == p.trajectory.elbow else p.result.trajectory(elbow=elbow)
            li = p.intrusion if elbow == p.trajectory.elbow else link_intrusion(traj, p.scenario)
            rows.append({"map": comparison.name, "elbow": elbow, "duration_s": traj.duration_s,
                         "time_inside_s": li.time_inside_s, "fraction_of_time": li.fraction_of_time,
                         "fraction_link1": li.fraction_of_time_per_link[0],
                         "fraction_link2": li.fraction_of_time_per_link[1],
                         "max_inside_length_m": li.max_inside_length_m, "at_t_s": li.max_inside_length_t_s,
                         "max_penetration_m": li.max_penetration_m})
    return pd.DataFrame(rows)


def hand_only_joint_curve(trajectory, rate_hz: float = PANEL_RATE_HZ) -> np.ndarray:
    """The hand-only motion's configurations [rad], wrapped to ``[-pi, pi)``, for drawing over the C-obstacles."""
    q = samples(trajectory, rate_hz)[1]
    return (q + np.pi) % (2 * np.pi) - np.pi


def reference_ratios(scenario, reference, ns=RATIO_NS, seeds=RATIO_SEEDS) -> "pd.DataFrame":
    """Joint-space PRM cost (joint metric, certified) over the grid reference's, per n: median and range over seeds.

    The reference is an upper bound on the optimum within its resolution (a
    16-connected path may be up to ``reference.factor`` times a straight one),
    so ratios slightly below 1 are possible and mean the PRM beat the grid.
    """
    import pandas as pd

    rows = []
    for n in ns:
        costs, found = [], 0
        for seed in seeds:
            r = plan(scenario, n, seed=seed, space="joint")
            if r.found:
                found += 1
                costs.append(r.cost)
        ratio = np.array(costs) / reference.cost_rad
        rows.append({"map": scenario.name, "n": n, "found": f"{found}/{len(seeds)}",
                     "reference_rad": reference.cost_rad, "median_cost_rad": float(np.median(costs)),
                     "ratio_median": float(np.median(ratio)), "ratio_min": float(ratio.min()),
                     "ratio_max": float(ratio.max()), "grid_factor": reference.factor})
    return pd.DataFrame(rows)


def motion_table(plans) -> "pd.DataFrame":
    """Duration, hand path length and peak joint rates and torques of each plan's motion, both gravity choices."""
    import dataclasses as dc

    import pandas as pd

    rows = []
    for p in plans:
        for gravity in ("vertical", "horizontal"):
            traj = dc.replace(p.trajectory, gravity=gravity)
            table = traj.table()
            peak = table.abs().max()
            rows.append({"map": p.scenario.name, "plan": p.label, "gravity": gravity, "duration_s": traj.duration_s,
                         "hand_length_m": p.result.length_m, "links_inside_fraction": p.intrusion.fraction_of_time,
                         "peak_q1d_radps": peak["q1d"], "peak_q2d_radps": peak["q2d"],
                         "peak_q1dd_radps2": peak["q1dd"], "peak_q2dd_radps2": peak["q2dd"],
                         "peak_tau1_nm": peak["tau1"], "peak_tau2_nm": peak["tau2"]})
    return pd.DataFrame(rows)


# ---- notebook 07's comparisons: one per map -------------------------------------------------------------------


@dataclasses.dataclass
class SpaceComparison:
    """One map's hand-only and whole-arm plans, and the joint-space references behind the C-space figures.

    ``reference``: the grid reference at the whole-arm base; ``at_hand_base``:
    the grid (free cells only matter) at the hand-space base, or None where
    the two bases coincide. :mod:`scara.plots.whole_arm` draws it.
    """

    name: str
    scenario: object
    hand: SpacePlan
    joint: SpacePlan
    reference: object
    at_hand_base: object | None

    @property
    def same_base(self) -> bool:
        return self.at_hand_base is None

    def hand_curve_rad(self) -> np.ndarray:
        """The hand-only motion's joint curve (:func:`hand_only_joint_curve`, 200 Hz) [rad]."""
        return hand_only_joint_curve(self.hand.trajectory)

    def curve_inside_share(self) -> float:
        """The share of the hand-only plan's joint samples (200 Hz) that lie in C-obstacle cells of their base's grid."""
        grid = self.reference if self.same_base else self.at_hand_base
        curve = self.hand_curve_rad()
        h = np.asarray(grid.resolution_rad)
        cell = np.floor((curve - np.asarray(grid.lower_rad)) / h).astype(int) % grid.cells
        return float(np.mean(~grid.free[cell[:, 0], cell[:, 1]]))

    def animation_panels(self) -> list[tuple]:
        """The GIF's panels (:func:`animation_panels`): the hand-only plan, then the whole-arm plan."""
        return animation_panels([self.hand, self.joint])


def compare_spaces(scenario, n: int = FIGURE_N, seed: int = 0, cells: int = REFERENCE_CELLS) -> SpaceComparison:
    """Plan ``scenario`` in both spaces (:func:`plan_in_space`) and compute the grid references of the C-space figures."""
    hand = plan_in_space(scenario, "hand", n, seed=seed)
    joint = plan_in_space(scenario, "joint", n, seed=seed)
    whole = joint.scenario
    reference = joint.result.problem.space.reference(cells)  # the joint plan's space, on ``whole``
    at_hand = None if whole.arm.base_xy_m == scenario.arm.base_xy_m else JointSpace(scenario).reference(cells)
    return SpaceComparison(scenario.name, scenario, hand, joint, reference, at_hand)


@dataclasses.dataclass
class BaseStudy:
    """(e) One map's base study and the rule's choice of the whole-arm base."""

    scenario: object
    table: object  # pandas.DataFrame, scara.planning.joint.base_placement.base_study
    chosen: object  # scara.planning.joint.base_placement.WholeArmBase

    def summary(self) -> str:
        t, c = self.table, self.chosen
        run = t[t["reachable"] & t["clear"]]
        return (f"{self.scenario.name}: {int(t['reachable'].sum())} bases in reach, {len(run)} clear, "
                f"{int(run['found'].sum())} with a whole-arm motion; chosen {c.base_xy_m}: {c.coarse_cost_rad:.4f} rad "
                f"(coarse grid), {c.full_cost_rad:.4f} rad (1024 cells)")

    def save_table(self, out_dir) -> str:
        """Write the study to ``whole_arm_bases_<map>.csv`` in ``out_dir`` (CSV only: over 2000 rows); the name."""
        from pathlib import Path

        name = f"whole_arm_bases_{self.scenario.name}.csv"
        self.table.to_csv(Path(out_dir) / name, index=False)
        return name


def study_bases(scenario) -> BaseStudy:
    """The base study of ``scenario`` (:func:`~scara.planning.joint.base_placement.base_study`) and the rule's choice."""
    table = base_study(scenario)
    return BaseStudy(scenario, table, place_whole_arm_base(scenario, table=table))
