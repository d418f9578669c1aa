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


def limit_values(name: str, value, n: int | None = None) -> tuple[float, ...] | None:
    """``None``, or ``value`` as ``n`` positive finite floats, one per axis: one number for every axis, or ``n``
    numbers. ``n=None``: a pair (joint 1, joint 2) of the planar arm from one number, or two or more numbers
    (one per axis of a joint path with further axes, :class:`scara.motion.path.JointPath`)."""
    if value is None:
        return None
    count = "a pair (joint 1, joint 2) or one per axis" if n is None else ("a pair (joint 1, joint 2)" if n == 2
                                                                          else f"{n}, one per axis")
    expected = f"{name} must be None, one number or {count} of positive finite numbers"
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    fits = (lambda k: k >= 2) if n is None else (lambda k: k == n)
    if is_real(value):
        pair = (value,) * (2 if n is None else n)
    elif (isinstance(value, np.ndarray) and value.ndim == 1 and fits(len(value))) or (
            isinstance(value, (tuple, list)) and fits(len(value))):
        pair = tuple(value)
    else:
        what = f"{len(value)} values" if isinstance(value, (tuple, list, np.ndarray)) else type(value).__name__
        raise ValueError(f"{expected}; got {value!r} ({what})")
    if not all(is_real(v) and math.isfinite(v) and v > 0 for v in pair):
        raise ValueError(f"{expected}; got {value!r}: limits must be positive and finite")
    return tuple(float(v) for v in pair)


@dataclasses.dataclass(frozen=True)
class Limits:
    """Joint limits, each ``None`` (none), one number for both joints or a pair (joint 1, joint 2).

    Stored as ``None`` or a tuple of floats; the constructor rejects anything
    else with a ``ValueError`` naming the field. A joint path with further
    axes than the planar arm's two (:class:`scara.motion.path.JointPath`,
    the four-axis robot's ``(q1, q2, d3)``) takes speed and acceleration
    limits with one value per axis, each in its axis's unit (m/s and m/s^2
    for ``d3``); torques are the planar two-link dynamics' (eqs. (3)-(5)), so
    ``tau_max`` is a pair and applies to the planar arm's paths only.
    """

    #: Joint speed limit |q'| [rad/s; m/s for a length axis].
    qd_max: tuple[float, ...] | None = None
    #: Joint acceleration limit |q''| [rad/s^2; m/s^2 for a length axis].
    qdd_max: tuple[float, ...] | None = None
    #: Joint torque limit |tau| [N m], joints 1 and 2.
    tau_max: tuple[float, float] | None = None
    #: Joint jerk limit |q'''| [rad/s^3; m/s^3 for a length axis]: the jerk-limited timing's
    #: (:mod:`scara.motion.jerk`); the other timings do not take it.
    qddd_max: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            n = 2 if f.name == "tau_max" else None
            object.__setattr__(self, f.name, limit_values(f.name, getattr(self, f.name), n))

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


#: The trajectory table's column of each quantity for axis ``j`` (1, 2, ...).
_COLUMNS = {"qd": "q{j}d", "qdd": "q{j}dd", "tau": "tau{j}"}


def check_limits(table, qd_max=None, qdd_max=None, tau_max=None) -> list[LimitViolation]:
    """Which joint limits the sampled trajectory ``table`` (:meth:`~scara.motion.trajectory.Trajectory.table`) exceeds, and where.

    Each limit is ``None`` (unchecked), one number for both joints, or a pair
    (joint 1, joint 2), in rad/s, rad/s^2 and N m, or one per axis for a
    table with further axes (:class:`Limits`). Returns
    one :class:`LimitViolation` per exceeded limit; an empty list means all
    hold. A bad limit or table raises ``ValueError`` naming it.
    """
    n = _table_axes(table)
    limits = Limits(limit_values("qd_max", qd_max, n), limit_values("qdd_max", qdd_max, n),
                    limit_values("tau_max", tau_max, 2))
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


def _table_axes(table) -> int:
    """How many joint axes a trajectory table holds (columns ``q1``, ``q2``, ...; 2 for anything else)."""
    cols = getattr(table, "columns", ())
    n = 2
    while f"q{n + 1}" in cols:
        n += 1
    return n


def _each_limit(limits: Limits) -> list[tuple[str, int, str, float]]:
    """``(quantity, joint, table column, limit)`` for every limit that is set, in :data:`_COLUMNS` order."""
    return [(quantity, j, column.format(j=j), lim) for quantity, column in _COLUMNS.items()
            if getattr(limits, f"{quantity}_max") is not None
            for j, lim in enumerate(getattr(limits, f"{quantity}_max"), start=1)]


#: How close to its limit a quantity must be to count as active (:func:`active_limits`): within 2 %.
ACTIVE_TOLERANCE = 0.02


def active_limits(table, limits: Limits, tolerance: float = ACTIVE_TOLERANCE) -> np.ndarray:
    """Which limit is active at each row of ``table``: ``"qd1"``, ``"qdd2"``, ``"tau1"``, ... or ``""`` for none
    (:func:`active_from_ratios` of the table's columns; a jerk limit has no column and is not looked at).

    Returns a string array, one entry per row. A bad ``limits`` or table
    raises ``ValueError``.
    """
    if not isinstance(limits, Limits):
        raise ValueError(f"limits must be a scara.motion.Limits, got {type(limits).__name__}")
    each = _each_limit(limits)
    data = table_columns(table, ["t", *(col for _, _, col, _ in each)])
    ratios = {}
    for quantity, j, col, lim in each:
        ratios.setdefault(quantity, []).append(np.abs(data[col]) / lim)
    return active_from_ratios({k: np.column_stack(v) for k, v in ratios.items()}, len(data["t"]), tolerance)


def active_from_ratios(ratios: dict, n: int, tolerance: float = ACTIVE_TOLERANCE) -> np.ndarray:
    """Which limit is active at each of ``n`` samples, from each limit's ratio ``|value| / limit``: ``ratios`` maps
    a quantity (``"qd"``, ``"qdd"``, ``"qddd"``, ``"tau"``) to an (n, d) array, joint ``j`` in column ``j - 1``.

    A limit is active where its ratio is at least ``1 - tolerance``; where
    several are, the one nearest to (or furthest over) its limit is named
    (``"qdd2"``: joint 2's acceleration), ``""`` where none is.
    """
    if not (is_real(tolerance) and 0 <= tolerance < 1):
        raise ValueError(f"tolerance must be a number in [0, 1), got {tolerance!r}")
    if not ratios:
        return np.full(n, "", dtype="<U5")
    names = [f"{quantity}{j}" for quantity, r in ratios.items() for j in range(1, r.shape[1] + 1)]
    stacked = np.column_stack(list(ratios.values())).T
    best = np.argmax(stacked, axis=0)
    label = np.array(names)[best]
    return np.where(stacked[best, np.arange(stacked.shape[1])] >= 1.0 - tolerance, label, "")


def share_none_active(table, limits: Limits, tolerance: float = ACTIVE_TOLERANCE) -> float:
    """The share of the motion's time during which no limit is active (:func:`active_limits`), from the
    table's samples weighted by the time each stands for (:func:`share_of_time`)."""
    t = table_columns(table, ["t"])["t"]
    return share_of_time(t, active_limits(table, limits, tolerance) == "")


def share_of_time(t, mask) -> float:
    """The share of the time spanned by the samples at ``t`` (increasing) [s] during which ``mask`` holds, each
    sample standing for half the gap to each neighbour (0 for fewer than two samples)."""
    t = np.asarray(t, dtype=float)
    if len(t) < 2:
        return 0.0
    weight = np.zeros(len(t))
    gaps = np.diff(t)
    weight[:-1] += gaps / 2
    weight[1:] += gaps / 2
    return float(np.sum(weight[np.asarray(mask)]) / np.sum(weight))
