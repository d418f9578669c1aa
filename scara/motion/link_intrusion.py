"""How far the arm's links are inside obstacles along a motion (the hand-space planner checks the hand only).

The paper's planner, and :func:`scara.plan`, treat the arm as a point at the
hand: a hand-space path is free for the hand, but the links (base to elbow,
elbow to hand; :func:`scara.geometry.links.link_points`) may sweep through
obstacles. This module measures how much, on samples of a timed motion
(:class:`~scara.motion.trajectory.Trajectory`, by default at 1 kHz, or a
table of :meth:`~scara.motion.trajectory.Trajectory.table`). A link of radius
``rho`` (the scenario's ``link_radius_m``, default 0: segments) is the
capsule around its segment, its *axis*.

Per sample and link (:func:`link_contacts`):

* **meets**: which obstacles' interiors the link meets, exactly as the
  whole-arm planner decides validity
  (:func:`~scara.geometry.links.capsules_blocker`: open obstacles, entering
  deeper than :data:`~scara.geometry.obstacles.CONTACT_TOL_M` counts).
* **inside length** [m]: the length of the link's axis lying inside the union
  of the obstacles' interiors, for ``rho > 0`` inside their dilations by
  ``rho`` (the axis points whose cross-section, the disc of radius ``rho``,
  meets an obstacle's interior). Closed form: the axis ``a + u (b - a)``,
  ``u in [0, 1]``, meets a disc in one interval of ``u`` (a quadratic) and a
  convex polygon in one interval (Cyrus-Beck clipping against its edge
  lines); a non-convex polygon in the intervals between consecutive
  crossings of its edges whose midpoints are inside (even-odd rule). A
  dilated polygon is the union of the polygon, one rectangle per edge (the
  edge swept ``rho`` outwards and inwards) and one disc per vertex, each an
  interval. The intervals of all obstacles are merged (the circles map's two
  discs overlap), so a part inside two obstacles counts once. These merged
  intervals are also returned as sub-segments, for plots that draw the inside
  parts of the links.
* **penetration** [m]: how deep the link reaches into an obstacle, the
  largest ``rho - d(p)`` over the points ``p`` of its axis, with ``d`` the
  signed distance to the obstacle's boundary (negative inside), clipped at 0
  (0: not inside). It is the depth of the capsule's deepest point, the
  distance the link would have to move out locally. A disc of radius ``r``:
  ``rho + r - dist(centre, axis)``. A convex polygon: ``rho + max_u min_i
  (c_i - n_i . p(u))`` if the axis enters it (a concave piecewise-linear
  function of ``u``, largest at an end or where two of its pieces cross, so
  evaluated there), else ``rho - dist(axis, polygon)``. Not computed for a
  non-convex polygon (NaN).

Over the motion (:func:`link_intrusion`, a :class:`LinkIntrusion`): the
*time* during which some link meets an obstacle (each sample stands for the
times nearer to it than to any other sample, so the time is exact up to half
a sample period at each entry and exit), its fraction of the duration, the
worst inside length (the **depth** of the intrusion: the largest length of
link inside obstacles at one instant, both links together) and the largest
penetration, each with the instant at which it occurs.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..geometry.links import capsules_blocker, link_points
from ..geometry.segments import FREE
from ._checks import is_real, positive_number, table_columns
from .trajectory import SAMPLE_RATE_HZ, Trajectory


@dataclasses.dataclass(frozen=True, eq=False)  # array fields: compare the arrays, not the records
class LinkContacts:
    """Per sample of a motion: which link meets which obstacle, and how much of it is inside.

    Arrays over ``N`` samples, 2 links (index 0: link 1, base to elbow; 1:
    link 2, elbow to hand) and ``K`` obstacles (the scenario's order). The
    inside parts are listed flat, one row per merged sub-segment of a link's
    axis inside the obstacles: ``part_sample`` (P,) the sample index,
    ``part_link`` (P,) 1 or 2, ``part_start_m`` and ``part_end_m`` (P, 2)
    its ends in the map [m].
    """

    t_s: np.ndarray  # (N,) sample times [s]
    q_rad: np.ndarray  # (N, 2) joint angles [rad]
    link_radius_m: float
    meets: np.ndarray  # (N, 2, K) bool: link meets the obstacle's interior (capsules_blocker)
    inside_length_m: np.ndarray  # (N, 2) length of each link's axis inside the (dilated) obstacles [m]
    penetration_m: np.ndarray  # (N, 2) deepest reach of each link into an obstacle, 0 if none [m]
    part_sample: np.ndarray
    part_link: np.ndarray
    part_start_m: np.ndarray
    part_end_m: np.ndarray

    @property
    def inside(self) -> np.ndarray:
        """(N,) bool: some link meets some obstacle at the sample."""
        return np.any(self.meets, axis=(1, 2))

    @property
    def blocker(self) -> np.ndarray:
        """(N, 2) int16: per link, the lowest index of an obstacle it meets, or -1 (as :func:`capsules_blocker`)."""
        if self.meets.shape[2] == 0:
            return np.full(self.meets.shape[:2], FREE, dtype=np.int16)
        first = np.argmax(self.meets, axis=2).astype(np.int16)
        return np.where(np.any(self.meets, axis=2), first, np.int16(FREE))

    def weights_s(self) -> np.ndarray:
        """(N,) the time each sample stands for [s]: half the gaps to its neighbours (they add up to the duration)."""
        t = self.t_s
        if len(t) < 2:
            return np.zeros(len(t))
        gaps = np.diff(t)
        return np.concatenate([[0.0], gaps / 2]) + np.concatenate([gaps / 2, [0.0]])

    def summary(self, rate_hz: float | None = None) -> "LinkIntrusion":
        """The figures over the whole motion (:class:`LinkIntrusion`)."""
        t, w = self.t_s, self.weights_s()
        duration = float(t[-1] - t[0])
        inside = self.inside
        per_link = np.any(self.meets, axis=2)  # (N, 2)
        if duration > 0:  # over the weights' sum (the duration up to rounding), so that "always" is exactly 1
            fraction = float(np.sum(w[inside]) / np.sum(w))
            per_link_fraction = tuple(float(np.sum(w[per_link[:, j]]) / np.sum(w)) for j in range(2))
        else:  # one instant: inside or not
            fraction = float(np.any(inside))
            per_link_fraction = tuple(float(np.any(per_link[:, j])) for j in range(2))
        total = self.inside_length_m.sum(axis=1)
        i_len = int(np.argmax(total))
        pen = np.max(self.penetration_m, axis=1)
        if np.all(np.isnan(pen)):
            i_pen, max_pen = None, math.nan
        else:
            i_pen = int(np.nanargmax(pen))
            max_pen = float(pen[i_pen])
        idx = np.flatnonzero(inside)
        met = tuple(int(k) for k in np.flatnonzero(np.any(self.meets, axis=(0, 1))))
        return LinkIntrusion(
            samples=len(t),
            rate_hz=rate_hz,
            duration_s=duration,
            link_radius_m=self.link_radius_m,
            time_inside_s=float(np.sum(w[inside])) if duration > 0 else 0.0,
            fraction_of_time=fraction,
            fraction_of_time_per_link=per_link_fraction,
            first_inside_t_s=float(t[idx[0]]) if len(idx) else None,
            last_inside_t_s=float(t[idx[-1]]) if len(idx) else None,
            obstacles_met=met,
            max_inside_length_m=float(total[i_len]),
            max_inside_length_t_s=float(t[i_len]) if total[i_len] > 0 else None,
            max_inside_length_per_link_m=(float(self.inside_length_m[:, 0].max()),
                                          float(self.inside_length_m[:, 1].max())),
            max_penetration_m=max_pen,
            max_penetration_t_s=float(t[i_pen]) if i_pen is not None and max_pen > 0 else None,
            max_penetration_link=(int(np.nanargmax(self.penetration_m[i_pen])) + 1
                                  if i_pen is not None and max_pen > 0 else None),
        )


@dataclasses.dataclass(frozen=True)
class LinkIntrusion:
    """How much the links are inside obstacles over a motion (the module docstring defines each figure).

    Times are ``None`` where there is nothing to locate (never inside). A
    fraction of 0 means no sample has a link meeting an obstacle's interior.
    """

    samples: int
    rate_hz: float | None  # the sampling rate [Hz]; None for a table's own samples
    duration_s: float
    link_radius_m: float
    time_inside_s: float  # time during which some link meets an obstacle's interior [s]
    fraction_of_time: float  # time_inside_s / duration_s [-]
    fraction_of_time_per_link: tuple[float, float]  # the same for link 1 and link 2 alone [-]
    first_inside_t_s: float | None
    last_inside_t_s: float | None
    obstacles_met: tuple[int, ...]  # indices of the obstacles some link meets at some sample
    max_inside_length_m: float  # depth: largest length of both links together inside obstacles at one sample [m]
    max_inside_length_t_s: float | None
    max_inside_length_per_link_m: tuple[float, float]  # largest inside length of each link alone [m]
    max_penetration_m: float  # deepest reach of a link into an obstacle [m] (NaN: a non-convex polygon only)
    max_penetration_t_s: float | None
    max_penetration_link: int | None  # 1 or 2

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def link_contacts(motion, scenario, *, rate_hz: float | None = None) -> LinkContacts:
    """Per sample of ``motion``: the obstacles each link meets, the inside lengths, penetrations and parts.

    ``motion`` is a :class:`~scara.motion.trajectory.Trajectory`, sampled at
    ``rate_hz`` (default :data:`~scara.motion.trajectory.SAMPLE_RATE_HZ`,
    1 kHz; :meth:`~scara.motion.trajectory.Trajectory.sample_times`), or a
    table of :meth:`~scara.motion.trajectory.Trajectory.table`, used at its
    own samples (columns ``t``, ``q1``, ``q2``; then ``rate_hz`` must be left
    unset). ``scenario`` gives the obstacles, the link radius
    (``link_radius_m``, default 0) and, for a table, the arm; a trajectory's
    own arm must equal the scenario's (the links' positions depend on the base).
    Raises ``ValueError`` naming the argument otherwise.
    """
    obstacles, radius, arm = _scenario_parts(scenario)
    if isinstance(motion, Trajectory):
        if motion.arm != arm:
            raise ValueError(f"motion.arm {motion.arm} differs from scenario.arm {arm}: the links would be placed "
                             f"with another arm than the motion's; use the scenario the motion was timed for")
        rate = SAMPLE_RATE_HZ if rate_hz is None else positive_number("rate_hz", rate_hz,
                                                                      "a positive number of samples per second")
        t = motion.sample_times(rate)
        q = motion.joints(t)[0]
    elif hasattr(motion, "columns"):
        if rate_hz is not None:
            raise ValueError(f"rate_hz applies to a Trajectory; a table is used at its own samples, so leave rate_hz "
                             f"unset, got {rate_hz!r}")
        cols = table_columns(motion, ["t", "q1", "q2"], "motion")
        t, q = cols["t"], np.column_stack([cols["q1"], cols["q2"]])
    else:
        raise ValueError(f"motion must be a scara.motion.Trajectory or its table (Trajectory.table()), "
                         f"got {type(motion).__name__}")
    base, elbow, hand = link_points(q, arm)
    ends = [(base, elbow), (elbow, hand)]
    n, k = len(t), len(obstacles)
    meets = np.zeros((n, 2, k), dtype=bool)
    inside_len = np.zeros((n, 2))
    pen = np.zeros((n, 2))
    parts = []
    for j, (a, b) in enumerate(ends):
        for i, ob in enumerate(obstacles):
            meets[:, j, i] = capsules_blocker(a, b, [ob], radius) != FREE
        starts, stops = inside_intervals(a, b, obstacles, radius)
        frac, group_row, group_s, group_e = _merge(starts, stops)
        length = np.hypot(*(b - a).T)
        inside_len[:, j] = frac * length
        d = b - a
        parts.append((group_row, np.full(len(group_row), j + 1), a[group_row] + group_s[:, None] * d[group_row],
                      a[group_row] + group_e[:, None] * d[group_row]))
        if k:
            pen[:, j] = np.maximum(np.max(np.stack([ob.penetration(a, b, radius) for ob in obstacles]), axis=0), 0.0)
    row, link, p0, p1 = (np.concatenate(x) for x in zip(*parts))
    order = np.lexsort((link, row))
    return LinkContacts(t, q, radius, meets, inside_len, pen, row[order], link[order], p0[order], p1[order])


def link_intrusion(motion, scenario, *, rate_hz: float | None = None) -> LinkIntrusion:
    """How much the links of ``motion`` are inside the obstacles of ``scenario`` (:func:`link_contacts`, summarised).

    For a :class:`~scara.motion.trajectory.Trajectory` the samples are at
    ``rate_hz`` (default 1 kHz); for a table, its own.
    """
    contacts = link_contacts(motion, scenario, rate_hz=rate_hz)
    if isinstance(motion, Trajectory):
        rate_hz = SAMPLE_RATE_HZ if rate_hz is None else float(rate_hz)
    return contacts.summary(rate_hz)


def inside_intervals(a: np.ndarray, b: np.ndarray, obstacles, radius_m: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Intervals of ``u in [0, 1]`` along the segments ``a + u (b - a)`` ((N, 2) each) inside the obstacles.

    Returns ``starts`` and ``stops`` (N, J), clipped to ``[0, 1]``; an
    interval with ``stop <= start`` is empty. Inside means in an obstacle's
    interior, or for ``radius_m > 0`` within ``radius_m`` of it (the module
    docstring; each obstacle's own
    :meth:`~scara.geometry.obstacles.Obstacle.inside_intervals`). The
    intervals may overlap (:func:`merged_length` merges them).
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    pieces = [ob.inside_intervals(a, b, radius_m) for ob in obstacles]
    if not pieces:
        z = np.zeros((len(a), 0))
        return z, z.copy()
    starts = np.concatenate([p[0] for p in pieces], axis=1)
    stops = np.concatenate([p[1] for p in pieces], axis=1)
    return np.clip(starts, 0.0, 1.0), np.clip(stops, 0.0, 1.0)


def merged_length(starts: np.ndarray, stops: np.ndarray) -> np.ndarray:
    """(N,) the total length of the union of each row's intervals (``starts``, ``stops`` (N, J); empty where stop <= start)."""
    return _merge(starts, stops)[0]


def merged_intervals(starts: np.ndarray, stops: np.ndarray) -> list[np.ndarray]:
    """Each row's intervals (``starts``, ``stops`` (N, J)) merged where they overlap: a list of N sorted (k, 2) arrays."""
    _, rows, s, e = _merge(starts, stops)
    return [np.stack([s[rows == i], e[rows == i]], axis=1) for i in range(len(starts))]


def _merge(starts, stops):
    """Union of each row's intervals: its total length (N,) and the merged intervals, flat (row, start, stop).

    Sorted by start, an interval begins a new merged one iff it starts after
    the largest stop so far in its row; rows are kept apart by adding
    ``2 row`` to every value (all lie in ``[0, 1]``), so one running maximum
    serves all rows.
    """
    n = len(starts)
    valid = stops > starts
    rows = np.broadcast_to(np.arange(n)[:, None], starts.shape)[valid]
    s, e = starts[valid], stops[valid]  # row-major: rows in order
    order = np.lexsort((s, rows))
    rows, s, e = rows[order], s[order], e[order]
    if len(s) == 0:
        return np.zeros(n), rows, s, e
    s_off, e_off = s + 2.0 * rows, e + 2.0 * rows
    run = np.maximum.accumulate(e_off)
    new = np.concatenate([[True], s_off[1:] > run[:-1]])
    first = np.flatnonzero(new)
    group_row = rows[first]
    group_s = s[first]
    group_e = np.maximum.reduceat(e, first)
    total = np.zeros(n)
    np.add.at(total, group_row, group_e - group_s)
    return total, group_row, group_s, group_e


def _scenario_parts(scenario):
    obstacles = getattr(scenario, "obstacles", None)
    arm = getattr(scenario, "arm", None)
    if obstacles is None or arm is None:
        raise ValueError(f"scenario must be a scara Scenario (with obstacles and an arm), got {type(scenario).__name__}")
    radius = getattr(scenario, "link_radius_m", 0.0)
    if not (is_real(radius) and math.isfinite(radius) and radius >= 0):
        raise ValueError(f"scenario.link_radius_m must be a finite number >= 0 [m], got {radius!r}")
    return tuple(obstacles), float(radius), arm
