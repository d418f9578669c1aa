"""The hand space: the paper's point robot (section 3.2), registered as ``"hand"``.

A configuration is the hand position ``(x, y)`` [m] in the map plane,
sampled in the scenario's bounds, valid where
:class:`~scara.planning.hand.validity.HandValidity` says so (in the box, in
the arm's reach, in no obstacle), joined by straight hand edges. The arm
stands where the scenario's ``[base]`` puts it.

* **Metrics**: eqs. (8)-(11) on hand positions (:class:`scara.planning.metrics.MetricSpace`).
* **Edge checks**: ``"exact"`` (the default: closed-form segment tests,
  :class:`~scara.planning.hand.edges.ExactHandEdges`), ``"discrete"`` (a
  step in metres, default 1 cm), ``"nodes-only"``.
* **Query ends**: the hand position itself, one state, on the branch ``"hand"``.
* **Optimum**: the exact shortest collision-free hand path
  (:func:`scara.planning.hand.reference.shortest_path`), compared with a
  plan's hand length under every metric.
* **Geometric path**: the hand on the polyline
  (:class:`scara.motion.path.HandPath`).
"""

from __future__ import annotations

import numpy as np

from ..._arrays import as_pairs
from ...model.arm import inverse_kinematics
from ...world.scenario import Scenario
from ..edges import DiscreteEdges, NodesOnly
from ..interfaces import Optimum
from ..metrics import METRICS, MetricSpace
from ..registry import register_space
from .edges import ExactHandEdges
from .reference import shortest_path
from .validity import HandValidity


@register_space("hand")
class CartesianSpace:
    """The hand's position in the map plane [m]; the sampling box is the scenario's bounds."""

    dim = 2
    #: What one state is called, in reports; and whether a query end has several states, named by branch
    #: (one state, the hand position itself).
    state_word, branched = "point", False
    #: What a plan in this space is, in a figure's words.
    label = "hand only (the paper)"
    metrics = METRICS
    edge_checks = ("exact", "discrete", "nodes-only")
    periodic = False
    topology = "plane"
    step_unit = "m"
    #: Default step of the discrete edge check [m]: 1 cm, a common choice.
    default_step = 0.01
    #: What a plan is measured by (a :class:`~scara.planning.query.PlanResult` attribute): the hand's length [m],
    #: whatever the metric, as the exact optimum is.
    measure = "length_m"
    #: The optimum oracle's kind: exact (:func:`~scara.planning.hand.reference.shortest_path`), and its unit.
    optimum_kind, optimum_unit = "exact", "m"
    #: The elbow branch matters: the joints follow the hand by inverse kinematics on it (and eqs. (10)-(11) use it).
    uses_elbow = True
    #: A path can be shortcut exactly (:meth:`shortcut`).
    shortcuts = True

    @staticmethod
    def placed(scenario: Scenario) -> Scenario:
        """The scenario with the arm where hand plans stand it: at ``[base]``, as loaded."""
        return scenario

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.arm = scenario.arm
        self.lower = scenario.bounds.lower
        self.upper = scenario.bounds.upper
        self._validity = HandValidity(scenario)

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

    def displacement(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``b - a`` [m]."""
        return np.asarray(b, dtype=float) - np.asarray(a, dtype=float)

    def edge_length(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.hypot(*(b - a).T)

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
        return a + t[:, None] * (b - a)

    def hand_path(self, states: np.ndarray) -> np.ndarray:
        """In this space a configuration is the hand position [m] itself."""
        return np.asarray(states, dtype=float)

    def hand_curve(self, path: np.ndarray) -> np.ndarray:
        """The hand's positions along a path [m]: its states themselves (the edges are straight in the map)."""
        return self.hand_path(path)

    def validity(self) -> HandValidity:
        return self._validity

    def edge_checker(self, kind: str = "exact", step: float | None = None):
        """The local planner (:mod:`scara.planning.hand.edges`, :mod:`scara.planning.edges`): ``"exact"``,
        ``"discrete"`` (``step`` [m], default :attr:`default_step`) or ``"nodes-only"``."""
        if kind == "exact":
            return ExactHandEdges(self.scenario)
        if kind == "discrete":
            return DiscreteEdges(self, self._validity, step)
        if kind == "nodes-only":
            return NodesOnly()
        raise ValueError(f"unknown edge check {kind!r} for the hand space; choose one of: {', '.join(self.edge_checks)}")

    def step_text(self, step: float) -> str:
        """A discrete step [m] for labels, in centimetres: ``"1 cm"``."""
        return f"{step * 100:g} cm"

    def end_states(self, value, name: str) -> tuple[np.ndarray, tuple[str, ...]]:
        """A query end: the hand position itself, (1, 2), on the branch ``"hand"``."""
        states = self.as_states(value, name)
        if states.shape[0] != 1:
            raise ValueError(f"{name} must be one configuration of {self.dim} numbers, got {np.shape(value)}")
        return states, ("hand",)

    def no_end_message(self, name: str, point: tuple, branches: tuple[str, ...], whys: list[str]) -> str:
        """Why the query end ``name`` at ``point`` [m] has no valid state (``whys``: per branch)."""
        return f"the {name} {point} is not a valid configuration: {whys[0]}"

    def configurations(self, path: np.ndarray, elbow: str = "down") -> np.ndarray:
        """The joint angles [rad] along a hand path: inverse kinematics (eqs. (1)-(2)) on ``elbow``'s branch."""
        return inverse_kinematics(path, self.arm, elbow)

    def optimum(self) -> Optimum:
        """The exact shortest collision-free hand path [m] (:func:`~scara.planning.hand.reference.shortest_path`),
        compared with a plan's hand length whatever the metric."""
        ref = shortest_path(self.scenario)
        return Optimum(ref.length_m if ref.found else None, self.optimum_unit, self.optimum_kind, "exact", self.measure,
                       self.metrics, ref)

    def shortcut(self, path: np.ndarray) -> np.ndarray:
        """The path with every corner cut that the exact edge check allows (:func:`scara.motion.shortcut.shortcut`)."""
        from ...motion.shortcut import shortcut  # the motion code loads when a motion is asked for

        return shortcut(path, self.scenario)

    def geometric_path(self, path: np.ndarray):
        """The hand on the polyline ``path`` [m] (:class:`~scara.motion.path.HandPath`; its timing checks that every
        point of it is in the arm's reach)."""
        from ...motion.path import HandPath  # the motion code loads when a motion is asked for

        return HandPath.through(path)
