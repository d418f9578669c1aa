"""The whole arm beside the hand alone (notebook 07 and ``python -m scara animate``): plans, motions, comparisons.

The paper plans for the hand as a point (:func:`scara.plan` with
``space="hand"``); its links then cross the obstacles for much of the
motion. The whole-arm plan (``space="joint"``) keeps both links clear, with
certified joint-space edges, from the scenario's whole-arm base
(``[base.whole_arm]``). This module times either plan the way it was
checked (the hand on its straight hand edges, or the arm on its straight
joint edges), and gathers what the notebook shows.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..motion.link_intrusion import link_intrusion
from ..motion.trajectory import time_path
from ..planning.prm import PlanResult, plan

#: Samples per second of the motions handed to the animation and the snapshot figures [Hz].
PANEL_RATE_HZ = 200.0


def time_result(result: PlanResult, scenario, *, elbow: str = "down", gravity: str = "vertical"):
    """The :class:`~scara.motion.trajectory.Trajectory` of a found plan, timed in the space it was planned in.

    Hand space: the hand on the checked polyline, joints by inverse
    kinematics on ``elbow``. Joint space: the arm straight along the
    certified joint edges (the space's topology: the short way round on the
    torus), quintic rest-to-rest under the default joint limits.
    """
    if not result.found:
        raise ValueError("no path was found, so there is no motion to time")
    if result.space == "hand":
        return time_path(result.path, scenario.arm, elbow=elbow, gravity=gravity)
    return time_path(result.path, scenario.arm, space="joint", topology=result.roadmap.space.topology, gravity=gravity)


def samples(trajectory, rate_hz: float = PANEL_RATE_HZ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times [s], configurations [rad] and hand positions [m] of a motion at ``rate_hz``, both ends included."""
    n = max(int(np.ceil(trajectory.duration_s * rate_hz)), 1) + 1
    t = np.linspace(0.0, trajectory.duration_s, n)
    q = trajectory.joints(t)[0]
    return t, q, trajectory.hand(t)[0]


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
        return "hand only (the paper)" if self.space == "hand" else "whole arm (joint space)"


def plan_in_space(scenario, space: str, n: int, *, seed: int = 0, k: int = 10, metric: str = "euclidean",
                  elbow: str = "down", gravity: str = "vertical") -> SpacePlan:
    """Plan on ``scenario`` in ``space`` (the joint space at the whole-arm base), time it, measure the links' intrusion."""
    sc = scenario.for_whole_arm() if space == "joint" else scenario
    result = plan(sc, n, k, seed=seed, metric=metric, space=space)
    if not result.found:
        return SpacePlan(space, sc, result, None, None)
    trajectory = time_result(result, sc, elbow=elbow, gravity=gravity)
    return SpacePlan(space, sc, result, trajectory, link_intrusion(trajectory, sc))


def animation_panels(plans, rate_hz: float = PANEL_RATE_HZ) -> list[tuple]:
    """The panels of :func:`scara.animation.animate_arms`: one per found plan, each with its own scenario (base)."""
    panels = []
    for p in plans:
        if p.trajectory is None:
            continue
        t, q, hand = samples(p.trajectory, rate_hz)
        title = f"{p.label}: {p.trajectory.duration_s:.2f} s, links inside {100 * p.intrusion.fraction_of_time:.0f} %"
        panels.append((title, t, q, hand, p.scenario))
    return panels
