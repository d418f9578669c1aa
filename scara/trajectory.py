"""The motion API under its former name, so that ``scara.trajectory.time_path`` and
``from scara.trajectory import time_path`` keep working; the code lives in :mod:`scara.motion`."""

from .model.arm import jacobian, jacobian_dot_qd
from .motion.limits import Limits, LimitViolation, check_limits
from .motion.path import HandPath, JointPath
from .motion.report import MotionReport, report
from .motion.scaling import HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS
from .motion.shortcut import shortcut
from .motion.trajectory import COLUMNS, MIN_SAMPLES_PER_EDGE, SAMPLE_RATE_HZ, Trajectory, time_path

__all__ = ["COLUMNS", "HAND_ACCEL_MAX_MPS2", "HAND_SPEED_MAX_MPS", "SAMPLE_RATE_HZ", "LimitViolation", "MotionReport",
           "Trajectory", "check_limits", "report", "shortcut", "time_path", "jacobian", "jacobian_dot_qd",
           "Limits", "MIN_SAMPLES_PER_EDGE", "HandPath", "JointPath"]
