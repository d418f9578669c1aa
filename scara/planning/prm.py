"""Probabilistic roadmap (PRM) planner (paper section 3.1): settings, query and the whole plan.

Kavraki, Svestka, Latombe and Overmars, "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces", IEEE Trans. Robotics and
Automation 12(4), 1996, doi:10.1109/70.508439.

Building the roadmap (:func:`scara.planning.roadmap.build_roadmap`) is
separate from querying it, so one roadmap serves many queries:

* :func:`query`: if the settings say so (the default) and the edge checker
  accepts the straight edge from start to goal, that edge is the answer (it
  is the shortest under any metric, by the triangle inequality). Otherwise
  the start and the goal are linked to their ``k`` nearest roadmap nodes
  through the same edge checker, and A* (:mod:`scara.planning.search`)
  searches with the metric distance to the goal as heuristic: admissible
  and consistent for any metric by the triangle inequality, so the path
  found is a shortest path in the roadmap. The roadmap is not modified.
* :func:`plan`: build and query, the paper's whole timed run.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .._arrays import check_positive_int, check_seed
from ..geometry.polyline import polyline_length
from .edges import check_discrete_step, check_edge_kind
from .metrics import check_metric
from .roadmap import Candidates, Roadmap, build_roadmap  # noqa: F401  (Roadmap, Candidates: public here too)
from .samplers import check_sampler
from .search import astar_with_ends
from .spaces import CartesianSpace

#: Default neighbour count k [-]; the benchmark and the notebooks use it too.
DEFAULT_K = 10
#: Largest roadmap accepted [nodes]: a plan takes about 2.6 kB per node
#: (257 MB at n = 100 000 in ``make bench``), so this is about 5 GB.
MAX_NODES = 2_000_000
#: Largest n k accepted [-]: the candidate pairs and their work arrays take
#: about 50 bytes each, so this is about 1 GB.
MAX_NEIGHBOUR_PAIRS = 20_000_000


class SettingsError(ValueError):
    """A planner setting is out of range; ``field`` names it (``"n"``, ``"k"``, ``"step_m"``, ...)."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


@dataclasses.dataclass(frozen=True)
class PRMSettings:
    """Everything that determines a roadmap and its queries, besides the space.

    ``step_m`` is the discrete edge check's spacing (None: its default,
    :attr:`scara.planning.edges.DiscreteEdges.DEFAULT_STEP`; the edge checker
    built from the settings holds the step in effect); the other checks ignore it.
    ``try_direct``: try the straight edge from start to goal first. The
    replication's runs with unchecked or coarsely checked edges turn it off
    to keep the paper's setting, in which start and goal join the roadmap only.
    """

    n: int
    k: int = DEFAULT_K
    metric: str = "euclidean"
    sampler: str = "uniform"
    edge_check: str = "exact"
    step_m: float | None = None
    elbow: str = "down"
    try_direct: bool = True

    def __post_init__(self) -> None:
        for name in ("n", "k"):
            _setting(name, check_positive_int, getattr(self, name), name)
        if self.n > MAX_NODES:
            raise SettingsError("n", f"n must be at most {MAX_NODES} (a plan takes about 2.6 kB per node, so "
                                     f"{MAX_NODES} nodes take about 5 GB), got {self.n}")
        if self.n * min(self.k, self.n) > MAX_NEIGHBOUR_PAIRS:
            raise SettingsError("k", f"n k must be at most {MAX_NEIGHBOUR_PAIRS} (about 1 GB of candidate edges), "
                                     f"got n = {self.n}, k = {self.k}")
        for name, check in (("metric", check_metric), ("sampler", check_sampler), ("edge_check", check_edge_kind)):
            _setting(name, check, getattr(self, name))
        if self.edge_check == "discrete" and self.step_m is not None:
            _setting("step_m", check_discrete_step, self.step_m)
        if self.elbow not in ("up", "down"):
            raise SettingsError("elbow", f"elbow must be 'up' or 'down', got {self.elbow!r}")
        if not isinstance(self.try_direct, bool):
            raise SettingsError("try_direct", f"try_direct must be True or False, got {self.try_direct!r}")


def _setting(field: str, check, *args) -> None:
    """Run a check of one setting; its ``ValueError`` becomes a :class:`SettingsError` naming ``field``."""
    try:
        check(*args)
    except ValueError as exc:
        raise SettingsError(field, str(exc)) from None


@dataclasses.dataclass
class PlanResult:
    """The outcome of one query (or one whole plan)."""

    found: bool
    path: np.ndarray  # (m, d) states, start first, goal last; empty if not found
    length_m: float  # hand path length [m] (math.inf if not found)
    cost: float  # path length under the roadmap's metric [m] (math.inf if not found)
    n_nodes: int
    n_edges: int
    seed: int | None
    seconds: dict[str, float]  # per phase, and "total"
    roadmap: Roadmap
    node_path: list[int]  # roadmap node ids along the path, without start and goal
    direct: bool = False  # the path is the straight edge from start to goal

    def summary(self) -> dict:
        """A JSON-ready dict of the result (without the roadmap)."""
        s = self.roadmap.settings
        return {
            "found": self.found,
            "path": self.path.tolist(),
            "length": self.length_m if self.found else None,
            "cost": self.cost if self.found else None,
            "direct": self.direct,
            "n_nodes": self.n_nodes,
            "n_edges": self.n_edges,
            "seed": self.seed,
            "seconds": self.seconds["total"],
            "seconds_by_phase": {k: v for k, v in self.seconds.items() if k != "total"},
            "settings": dataclasses.asdict(s) | {"step_m": self.roadmap.edges.step, "edge_label": self.roadmap.edges.label},
        }


def query(roadmap: Roadmap, start, goal) -> PlanResult:
    """Shortest roadmap path from ``start`` to ``goal`` (both states); see the module docstring.

    Raises ``ValueError`` naming ``start`` or ``goal`` if either is not one
    state of the space, or is not valid (with the reason). Start equal to goal
    gives the zero-length path ``[start, goal]``.
    """
    t0 = time.perf_counter()
    space, metric, settings = roadmap.space, roadmap.metric, roadmap.settings
    ends = np.vstack([_valid_end(space, roadmap.validity, start, "start"),
                      _valid_end(space, roadmap.validity, goal, "goal")])
    end_emb = metric.embed(ends)
    node_path: list[int] | None = None
    direct = bool(np.array_equal(ends[0], ends[1]))
    if not direct and settings.try_direct:
        direct = bool(roadmap.edges.check(ends[:1], ends[1:]).ok[0])
    if direct:
        node_path = []
    else:
        node_path = _search(roadmap, ends, end_emb)
    t1 = time.perf_counter()

    found = node_path is not None
    if found:
        path = np.vstack([ends[:1], roadmap.points[node_path], ends[1:]])
        length = polyline_length(space.hand_path(path))
        emb_path = np.vstack([end_emb[:1], roadmap.embedding[node_path], end_emb[1:]])
        cost = float(np.sum(metric.distance(emb_path[1:], emb_path[:-1])))
    else:
        node_path, path, length, cost = [], np.empty((0, ends.shape[1])), math.inf, math.inf
    seconds = dict(roadmap.seconds, query=t1 - t0)
    seconds["total"] = sum(seconds.values())
    return PlanResult(found, path, length, cost, roadmap.n_nodes, roadmap.n_edges, roadmap.seed, seconds, roadmap,
                      [int(i) for i in node_path], direct)


def _valid_end(space, validity, value, name: str) -> np.ndarray:
    """``value`` as one valid state, or a ``ValueError`` naming ``name`` and saying why not."""
    state = _one_state(space, value, name)
    why = validity.why_invalid(state)
    if why is not None:
        raise ValueError(f"the {name} {tuple(state.tolist())} is not a valid configuration: {why}")
    return state


def _one_state(space, value, name: str) -> np.ndarray:
    states = space.as_states(value, name)
    if states.shape[0] != 1:
        raise ValueError(f"{name} must be one configuration of {space.dim} numbers, got {np.shape(value)}")
    return states[0]


def _search(roadmap: Roadmap, ends: np.ndarray, end_emb: np.ndarray) -> list[int] | None:
    """Link both ends to their k nearest nodes through the edge checker, then A*; the inner node ids or None."""
    metric = roadmap.metric
    k = roadmap.neighbours.k_for(roadmap.n_nodes)
    _, idx = metric.knn(roadmap.tree, end_emb, k)
    owner = np.repeat([0, 1], idx.shape[1])
    nodes = idx.ravel()
    ok = roadmap.edges.check(ends[owner], roadmap.points[nodes]).ok
    weights = metric.distance(end_emb[owner], roadmap.embedding[nodes])
    links = ([], [])
    for o, v, w, good in zip(owner.tolist(), nodes.tolist(), weights.tolist(), ok.tolist()):
        if good:
            links[o].append((v, w))
    # Heuristic: metric distance to the goal, for every node at once (ends last).
    h = metric.distance(np.vstack([roadmap.embedding, end_emb]), end_emb[1]).tolist()
    route = astar_with_ends(roadmap.graph, links[0], links[1], h)
    return None if route is None else route[1:-1]


def plan(scenario, n: int, k: int = DEFAULT_K, *, seed: int | np.random.Generator = 0, metric: str = "euclidean",
         sampler: str = "uniform", edge_check: str = "exact", step_m: float | None = None,
         elbow: str = "down", start=None, goal=None, try_direct: bool = True) -> PlanResult:
    """Build a roadmap on ``scenario`` (hand space) and query it: the paper's whole timed run.

    ``start`` and ``goal`` default to the scenario's. See :class:`PRMSettings`
    for the options, and :func:`scara.planning.roadmap.build_roadmap` and
    :func:`query` for the steps.
    """
    settings = PRMSettings(n, k, metric, sampler, edge_check, step_m, elbow, try_direct)
    check_seed(seed)
    space = CartesianSpace(scenario)
    start = scenario.start if start is None else start
    goal = scenario.goal if goal is None else goal
    for name, value in (("start", start), ("goal", goal)):  # bad ends are errors before any work
        _valid_end(space, space.validity(), value, name)
    roadmap = build_roadmap(space, settings, rng=seed)
    return query(roadmap, start, goal)
