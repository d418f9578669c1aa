"""The motion API under its former name, so that ``scara.trajectory.time_path`` and
``from scara.trajectory import time_path`` keep working; the code lives in :mod:`scara.motion`."""

from .motion.trajectory import (COLUMNS, HAND_ACCEL_MAX_MPS2, HAND_SPEED_MAX_MPS, SAMPLE_RATE_HZ, LimitViolation,
                                MotionReport, Trajectory, check_limits, report, shortcut, time_path)
from .model.arm import jacobian, jacobian_dot_qd

__all__ = ["COLUMNS", "HAND_ACCEL_MAX_MPS2", "HAND_SPEED_MAX_MPS", "SAMPLE_RATE_HZ", "LimitViolation", "MotionReport",
           "Trajectory", "check_limits", "report", "shortcut", "time_path", "jacobian", "jacobian_dot_qd"]
