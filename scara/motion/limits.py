"""Joint limits: which ones a sampled trajectory exceeds, and where.

The paper states no joint limits, and its quintic timing does not enforce
any (it limits the hand); :func:`check_limits` reports what a table would
ask of the joints. :class:`Limits` is the same set of limits as one value,
the input of the time-optimal timing (:mod:`scara.motion.optimal`), and
:func:`active_limits` says which of them binds at each sample: a
time-optimal motion has one active at almost every instant.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._checks import is_real, table_columns


def limit_pair(name: str, value) -> tuple[float, float] | None:
    """``None``, or ``value`` (one number for both joints or a pair (joint 1, joint 2)) as two positive finite floats."""
    if value is None:
        return None
    expected = f"{name} must be None, one number or a pair (joint 1, joint 2) of positive finite numbers"
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    if is_real(value):
        pair = (value, value)
    elif (isinstance(value, np.ndarray) and value.shape == (2,)) or (isinstance(value, (tuple, list)) and len(value) == 2):
        pair = tuple(value)
    else:
        what = f"{len(value)} values" if isinstance(value, (tuple, list, np.ndarray)) else type(value).__name__
        raise ValueError(f"{expected}; got {value!r} ({what})")
    if not all(is_real(v) and math.isfinite(v) and v > 0 for v in pair):
        raise ValueError(f"{expected}; got {value!r}: limits must be positive and finite")
    return float(pair[0]), float(pair[1])


@dataclasses.dataclass(frozen=True)
class Limits:
    """Joint limits, each ``None`` (none), one number for both joints or a pair (joint 1, joint 2).

    Stored as ``None`` or a pair of floats; the constructor rejects anything
    else with a ``ValueError`` naming the field.
    """

    #: Joint speed limit |q'| [rad/s].
    qd_max: tuple[float, float] | None = None
    #: Joint acceleration limit |q''| [rad/s^2].
    qdd_max: tuple[float, float] | None = None
    #: Joint torque limit |tau| [N m].
    tau_max: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, limit_pair(f.name, getattr(self, f.name)))

    def violations(self, table) -> list["LimitViolation"]:
        """:func:`check_limits` of ``table`` against these limits."""
        return check_limits(table, self.qd_max, self.qdd_max, self.tau_max)


@dataclasses.dataclass(frozen=True)
class LimitViolation:
    """One exceeded limit: how far, and over which part of the table."""

    quantity: str  # "qd", "qdd" or "tau"
    joint: int  # 1 or 2
    limit: float  # rad/s, rad/s^2 or N m
    peak: float  # largest |value| in the table, same unit
    first_t_s: float  # first and last sample over the limit [s]
    last_t_s: float
    fraction_of_samples: float  # share of the samples over the limit


_COLUMNS = {"qd": ("q1d", "q2d"), "qdd": ("q1dd", "q2dd"), "tau": ("tau1", "tau2")}


def check_limits(table, qd_max=None, qdd_max=None, tau_max=None) -> list[LimitViolation]:
    """Which joint limits the sampled trajectory ``table`` (:meth:`~scara.motion.trajectory.Trajectory.table`) exceeds, and where.

    Each limit is ``None`` (unchecked), one number for both joints, or a pair
    (joint 1, joint 2), in rad/s, rad/s^2 and N m (:class:`Limits`). Returns
    one :class:`LimitViolation` per exceeded limit; an empty list means all
    hold. A bad limit or table raises ``ValueError`` naming it.
    """
    limits = Limits(qd_max, qdd_max, tau_max)
    each = _each_limit(limits)
    data = table_columns(table, ["t", *(col for _, _, col, _ in each)])
    out = []
    t = data["t"]
    for quantity, j, col, lim in each:
        v = np.abs(data[col])
        over = v > lim
        if np.any(over):
            idx = np.flatnonzero(over)
            out.append(LimitViolation(quantity, j, float(lim), float(np.max(v)), float(t[idx[0]]), float(t[idx[-1]]),
                                      float(over.mean())))
    return out


def _each_limit(limits: Limits) -> list[tuple[str, int, str, float]]:
    """``(quantity, joint, table column, limit)`` for every limit that is set, in :data:`_COLUMNS` order."""
    return [(quantity, j, col, lim) for quantity, cols in _COLUMNS.items()
            if getattr(limits, f"{quantity}_max") is not None
            for j, (col, lim) in enumerate(zip(cols, getattr(limits, f"{quantity}_max")), start=1)]


#: How close to its limit a quantity must be to count as active (:func:`active_limits`): within 2 %.
ACTIVE_TOLERANCE = 0.02


def active_limits(table, limits: Limits, tolerance: float = ACTIVE_TOLERANCE) -> np.ndarray:
    """Which limit is active at each row of ``table``: ``"qd1"``, ``"qdd2"``, ``"tau1"``, ... or ``""`` for none.

    A limit is active where ``|value| >= (1 - tolerance) * limit``; where
    several are, the one nearest to (or furthest over) its limit is named.
    Returns a string array, one entry per row. A bad ``limits`` or table
    raises ``ValueError``.
    """
    if not isinstance(limits, Limits):
        raise ValueError(f"limits must be a scara.motion.Limits, got {type(limits).__name__}")
    if not (is_real(tolerance) and 0 <= tolerance < 1):
        raise ValueError(f"tolerance must be a number in [0, 1), got {tolerance!r}")
    each = _each_limit(limits)
    data = table_columns(table, ["t", *(col for _, _, col, _ in each)])
    if not each:
        return np.full(len(data["t"]), "", dtype="<U4")
    names = [f"{quantity}{j}" for quantity, j, _, _ in each]
    ratios = np.array([np.abs(data[col]) / lim for _, _, col, lim in each])
    best = np.argmax(ratios, axis=0)
    label = np.array(names)[best]
    return np.where(ratios[best, np.arange(ratios.shape[1])] >= 1.0 - tolerance, label, "")


def share_none_active(table, limits: Limits, tolerance: float = ACTIVE_TOLERANCE) -> float:
    """The share of the motion's time during which no limit is active (:func:`active_limits`), from the
    table's samples weighted by the time each stands for (half the gap to each neighbour)."""
    t = table_columns(table, ["t"])["t"]
    if len(t) < 2:
        return 0.0
    weight = np.zeros(len(t))
    gaps = np.diff(t)
    weight[:-1] += gaps / 2
    weight[1:] += gaps / 2
    none = active_limits(table, limits, tolerance) == ""
    return float(np.sum(weight[none]) / np.sum(weight))
