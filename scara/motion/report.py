"""What a sampled trajectory can report about itself: tracking, clearances, peaks."""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from ..geometry.polyline import distance_to_polyline
from ..model.arm import distance_from_base, forward_kinematics
from ._checks import table_columns
from .link_intrusion import link_intrusion
from .trajectory import Trajectory

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd


@dataclasses.dataclass(frozen=True)
class MotionReport:
    """Checks the trajectory can report about itself (all from dense samples)."""

    hand_chord_deviation_m: float  # largest distance of FK(q(t)) from the polyline through the waypoints
    min_obstacle_clearance_m: float  # smallest distance to any obstacle (inf with none)
    min_reach_margin_m: float  # smallest distance to either reach circle
    peak_qd_radps: tuple[float, float]
    peak_qdd_radps2: tuple[float, float]
    peak_tau_nm: tuple[float, float]
    duration_s: float
    path_length_m: float  # the hand's path [m]: the polyline through the waypoints; for a joint path, its trace at the table's samples
    # How much the links are inside obstacles at the table's samples (scara.motion.link_intrusion; NaN without a
    # scenario): the share of the motion time during which some link meets an obstacle's interior, and the largest
    # length of link inside obstacles at one sample [m].
    link_inside_fraction_of_time: float = math.nan
    link_inside_max_length_m: float = math.nan

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    def rounded(self, digits: int = 4) -> "pd.Series":
        """The figures as a Series for display: pairs to ``digits`` decimals, scalars to ``digits`` significant."""
        import pandas as pd

        return pd.Series({k: tuple(round(x, digits) for x in v) if isinstance(v, tuple) else float(f"{v:.{digits}g}")
                          for k, v in self.as_dict().items()})


def report(traj: Trajectory, table, scenario=None) -> MotionReport:
    """Summary figures of a sampled trajectory ``table`` (:meth:`Trajectory.table` of ``traj``).

    The hand is recomputed from the table's joint angles by forward
    kinematics, so ``hand_chord_deviation_m`` measures how far the joints put
    the hand from the straight edges between ``traj.waypoints`` (zero up to
    rounding for a hand path; the chords' sag for a joint-space path).
    Raises ``ValueError`` naming ``table`` if it is not a non-empty table
    with the trajectory's columns. With a ``scenario`` the report also says
    how much the links are inside its obstacles at the table's samples
    (:func:`scara.motion.link_intrusion.link_intrusion`): for the paper's
    hand-space plans the hand is free, the links are not.
    """
    cols = table_columns(table, ["q1", "q2", "q1d", "q2d", "q1dd", "q2dd", "tau1", "tau2"])
    q = np.column_stack([cols["q1"], cols["q2"]])
    hand = forward_kinematics(q, traj.arm)
    r = distance_from_base(hand, traj.arm)
    clearance = float(np.min(scenario.clearance(hand))) if scenario is not None and scenario.obstacles else math.inf
    peak = lambda names: tuple(float(np.max(np.abs(cols[c]))) for c in names)  # noqa: E731
    waypoints = traj.waypoints
    inside = (math.nan, math.nan)
    if scenario is not None:
        li = link_intrusion(table, scenario)
        inside = (li.fraction_of_time, li.max_inside_length_m)
    return MotionReport(
        hand_chord_deviation_m=float(np.max(distance_to_polyline(hand, waypoints))),
        min_obstacle_clearance_m=clearance,
        min_reach_margin_m=float(np.min(np.minimum(r - traj.arm.r_min_m, traj.arm.r_max_m - r))),
        peak_qd_radps=peak(["q1d", "q2d"]),
        peak_qdd_radps2=peak(["q1dd", "q2dd"]),
        peak_tau_nm=peak(["tau1", "tau2"]),
        duration_s=traj.duration_s,
        path_length_m=traj.path.hand_length_m(hand),
        link_inside_fraction_of_time=inside[0],
        link_inside_max_length_m=inside[1],
    )
