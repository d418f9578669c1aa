"""From a planned path to a timed motion: path geometry, time scaling, joint quantities and torques.

* :mod:`scara.motion.path`: where (``PathGeometry``; ``HandPath``, the hand on
  a polyline by arc length; ``JointPath``, straight in joint space), and what
  differs between the two: how the hand and the joints follow, which limits
  bound the quintic timing.
* :mod:`scara.motion.scaling`: when (``TimeScaling``; ``QuinticScaling``,
  rest-to-rest minimum jerk per piece).
* :mod:`scara.motion.optimal`: when, as fast as joint speed, acceleration
  and torque limits allow (``OptimalScaling``, TOPP-RA through toppra).
* :mod:`scara.motion.rates`: hand rates to joint rates and back, the singular arm.
* :mod:`scara.motion.trajectory`: ``Trajectory`` = path + scaling on an arm;
  ``time_path``, the table at a rate.
* :mod:`scara.motion.link_intrusion`: how much the links are inside obstacles
  along a motion (the hand-space planner checks only the hand).
* :mod:`scara.motion.limits`, :mod:`scara.motion.report`,
  :mod:`scara.motion.shortcut`: joint limits, summary figures, shortcutting.
"""

from .limits import Limits, LimitViolation, active_limits, check_limits, share_none_active
from .optimal import DEFAULT_LIMITS, InfeasibleLimitsError, OptimalScaling
from .link_intrusion import LinkContacts, LinkIntrusion, link_contacts, link_intrusion
from .path import HandPath, JointPath, PathGeometry
from .report import MotionReport, report
from .scaling import (HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS, JOINT_ACCEL_MAX_RADPS2, JOINT_SPEED_MAX_RADPS,
                      QuinticScaling, TimeScaling)
from .shortcut import shortcut
from .trajectory import COLUMNS, MIN_SAMPLES_PER_EDGE, SAMPLE_RATE_HZ, Trajectory, time_path

__all__ = ["Limits", "LimitViolation", "active_limits", "check_limits", "share_none_active", "DEFAULT_LIMITS",
           "InfeasibleLimitsError", "OptimalScaling", "LinkContacts", "LinkIntrusion", "link_contacts",
           "link_intrusion", "HandPath", "JointPath", "PathGeometry", "MotionReport", "report", "HAND_ACCEL_MAX_MPS2",
           "HAND_SPEED_MAX_MPS", "JOINT_ACCEL_MAX_RADPS2", "JOINT_SPEED_MAX_RADPS", "QuinticScaling", "TimeScaling",
           "shortcut", "COLUMNS", "MIN_SAMPLES_PER_EDGE", "SAMPLE_RATE_HZ", "Trajectory", "time_path"]
