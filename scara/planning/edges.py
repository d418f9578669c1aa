"""Edge checkers: the PRM's local planner ``Delta(q, q')`` (pseudo-code line 12), chosen once per roadmap.

Each is an :class:`~scara.planning.interfaces.EdgeChecker`: built once from
a kind and, for the discrete check, a step; it owns its label (for tables)
and its default step, and checks many edges at once, saying for each
rejected edge which obstacle blocks it.

* :class:`ExactHandEdges` (``"exact"``): closed-form segment tests against
  every obstacle and the arm's reach (:mod:`scara.geometry.segments`);
  never accepts a colliding edge.
* :class:`DiscreteEdges` (``"discrete"``): states spaced at most ``step``
  apart along the edge, ends included, must all be valid; an edge can slip
  past an obstacle between two checked states.
* :class:`NodesOnly` (``"nodes-only"``): only the end points are checked
  (they are roadmap nodes, so already valid): every edge is accepted.

The last two are what let a PRM return a colliding path; the replication
shows how often (README, discrepancy 7).
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry.obstacles import CONTACT_TOL_M
from ..geometry.segments import segments_blocker
from ..world.scenario import Scenario
from .interfaces import FREE, EdgeVerdict

EDGE_CHECKS = ("exact", "discrete", "nodes-only")


def check_edge_kind(kind: str) -> None:
    if kind not in EDGE_CHECKS:
        raise ValueError(f"unknown edge check {kind!r}; choose one of: {', '.join(EDGE_CHECKS)}")


class ExactHandEdges:
    """Exact straight hand edges: closed-form tests against the reach annulus and every obstacle."""

    kind = "exact"
    label = "exact"
    step = None

    def __init__(self, scenario: Scenario, tol_m: float = CONTACT_TOL_M):
        self.scenario = scenario
        self.tol_m = tol_m

    def check(self, a: np.ndarray, b: np.ndarray) -> EdgeVerdict:
        blocked = segments_blocker(a, b, self.scenario.obstacles, self.scenario.arm, self.tol_m)
        return EdgeVerdict(blocked == FREE, blocked)


class DiscreteEdges:
    """States at most ``step`` apart along each straight edge, ends included, must all be valid.

    ``step`` is in the space's own units (metres in the hand space). The work
    is done in chunks of at most :data:`CHUNK_STATES` states, so memory stays
    bounded whatever the step; :data:`MIN_STEP` bounds the work.
    """

    kind = "discrete"
    #: Default step [m]: 1 cm, a common choice.
    DEFAULT_STEP = 0.01
    #: Smallest step accepted [m]: 1 um. Below it an edge of the sampling box's
    #: diagonal needs over a million states, and the exact check is the better tool.
    MIN_STEP = 1e-6
    #: States checked at once (about 50 MB of work arrays).
    CHUNK_STATES = 1_000_000

    #: The step's unit, and the space's certified check (for messages).
    UNIT, CERTIFIED = "m", "exact"

    def __init__(self, space, validity, step: float | None = None):
        step = self.DEFAULT_STEP if step is None else step
        check_discrete_step(step, self.UNIT, self.CERTIFIED)
        self.space, self.validity, self.step = space, validity, float(step)

    @property
    def label(self) -> str:
        return f"discrete {self.step * 100:g} cm"

    def check(self, a: np.ndarray, b: np.ndarray) -> EdgeVerdict:
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        pieces = np.maximum(np.ceil(self.space.edge_length(a, b) / self.step).astype(np.int64), 1)
        blocked = np.full(len(a), FREE, dtype=np.int16)
        ends = np.cumsum(pieces + 1)
        lo = 0
        while lo < len(a):
            # Edges lo .. hi-1 hold at most CHUNK_STATES states (one edge at least).
            start = ends[lo - 1] if lo else 0
            hi = max(int(np.searchsorted(ends, start + self.CHUNK_STATES, side="right")), lo + 1)
            blocked[lo:hi] = self._check_chunk(a[lo:hi], b[lo:hi], pieces[lo:hi])
            lo = hi
        return EdgeVerdict(blocked == FREE, blocked)

    def _check_chunk(self, a, b, pieces) -> np.ndarray:
        counts = pieces + 1
        edge_of = np.repeat(np.arange(len(a)), counts)
        starts = np.cumsum(counts) - counts
        j = np.arange(edge_of.size) - np.repeat(starts, counts)
        t = j / np.repeat(pieces, counts)
        states = self.space.interpolate(a[edge_of], b[edge_of], t)
        bad = np.flatnonzero(~self.validity.valid(states))
        blocked = np.full(len(a), FREE, dtype=np.int16)
        if bad.size:
            # The blocker of each rejected edge: that of its first invalid state.
            edges, first = np.unique(edge_of[bad], return_index=True)
            blocked[edges] = self.validity.blocked_by(states[bad[first]])
        return blocked


class NodesOnly:
    """Accepts every edge: only its end points, roadmap nodes, were checked."""

    kind = "nodes-only"
    label = "nodes-only"
    step = None

    def check(self, a: np.ndarray, b: np.ndarray) -> EdgeVerdict:
        n = len(a)
        return EdgeVerdict(np.ones(n, dtype=bool), np.full(n, FREE, dtype=np.int16))


def check_discrete_step(step, unit: str = "m", instead: str = "exact") -> None:
    """A ``ValueError`` unless ``step`` is a finite number of at least :data:`DiscreteEdges.MIN_STEP`.

    ``unit``: the step's unit in messages (``"m"`` in the hand space, ``"rad"``
    in the joint space); ``instead``: the space's certified check, advised
    for finer steps.
    """
    words = {"m": "metres", "rad": "radians"}.get(unit, unit)
    if isinstance(step, bool) or not isinstance(step, (int, float, np.floating)) or not math.isfinite(step) or step <= 0:
        raise ValueError(f"the discrete edge check needs a positive step in {words}, got {step!r}")
    if step < DiscreteEdges.MIN_STEP:
        raise ValueError(f"the discrete edge check's step must be at least {DiscreteEdges.MIN_STEP:g} {unit}, got {step!r}: "
                         f"finer steps make millions of states per edge (use the {instead} check instead)")
