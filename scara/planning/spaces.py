"""State spaces: where the planner's configurations live (:class:`~scara.planning.interfaces.StateSpace`).

The paper (section 3.2) plans for the hand, a point in the map plane.
:class:`CartesianSpace` is that space: a configuration is the hand position
``(x, y)`` [m], sampled in the scenario's bounds, valid where
:class:`~scara.planning.validity.HandValidity` says so, joined by straight
hand edges. The planner knows it only through the protocol, so a joint
space can take its place.
"""

from __future__ import annotations

import numpy as np

from .._arrays import as_pairs
from ..world.scenario import Scenario
from .edges import DiscreteEdges, ExactHandEdges, NodesOnly, check_edge_kind
from .metrics import METRICS, MetricSpace
from .validity import HandValidity


class CartesianSpace:
    """The hand's position in the map plane [m]; the sampling box is the scenario's bounds."""

    name = "hand"
    dim = 2
    metrics = METRICS

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.arm = scenario.arm
        self.lower = scenario.bounds.lower
        self.upper = scenario.bounds.upper
        self._validity = HandValidity(scenario)

    # ---- the protocol --------------------------------------------------------------------

    def sample_uniform(self, rng: np.random.Generator, count: int) -> np.ndarray:
        return self.from_unit(rng.random((count, self.dim)))

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        return self.lower + (self.upper - self.lower) * u

    def as_states(self, value, name: str) -> np.ndarray:
        """Hand positions (N, 2) [m]; a ``ValueError`` naming ``name`` for any other shape or a non-finite value."""
        return as_pairs(value, name).reshape(-1, 2)

    def metric(self, name: str, elbow: str = "down") -> MetricSpace:
        """Eqs. (8)-(11) on hand positions (:mod:`scara.planning.metrics`); eqs. (10)-(11) use ``elbow``'s branch."""
        return MetricSpace(name, self.scenario.arm, elbow)

    def edge_length(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.hypot(*(b - a).T)

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
        return a + t[:, None] * (b - a)

    def hand_path(self, states: np.ndarray) -> np.ndarray:
        """In this space a configuration is the hand position [m] itself."""
        return np.asarray(states, dtype=float)

    def validity(self) -> HandValidity:
        return self._validity

    def edge_checker(self, kind: str = "exact", step: float | None = None):
        """The local planner (:mod:`scara.planning.edges`): ``"exact"``, ``"discrete"`` (``step`` [m]) or ``"nodes-only"``."""
        check_edge_kind(kind)
        if kind == "exact":
            return ExactHandEdges(self.scenario)
        if kind == "discrete":
            return DiscreteEdges(self, self._validity, step)
        return NodesOnly()

    def end_states(self, value, name: str) -> tuple[np.ndarray, tuple[str, ...]]:
        """A query end: the hand position itself, (1, 2), on the branch ``"hand"``."""
        states = self.as_states(value, name)
        if states.shape[0] != 1:
            raise ValueError(f"{name} must be one configuration of {self.dim} numbers, got {np.shape(value)}")
        return states, ("hand",)

    # ---- conveniences (the planner does not use them) ------------------------------------

    def valid_points(self, points: np.ndarray) -> np.ndarray:
        """Which points may become roadmap nodes (the validity checker's ``valid``)."""
        return self._validity.valid(points)

    def valid_edges(self, a: np.ndarray, b: np.ndarray, edge_check: str = "exact", step_m: float | None = None) -> np.ndarray:
        """Which straight edges ``a[i] -> b[i]`` the named local planner accepts."""
        return self.edge_checker(edge_check, step_m).check(a, b).ok
