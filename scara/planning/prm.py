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
  The lazy planners (``planner="lazy-prm"``, ``"lazy-prm*"``,
  :mod:`scara.planning.lazy`) search the unchecked candidates instead,
  check the edges of the path found, and search again without the blocked
  ones; their roadmap keeps what they learn of its edges.
* :func:`plan`: build and query, the paper's whole timed run.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .._arrays import check_positive_int, check_seed
from ..geometry.polyline import polyline_length
from .edges import EDGE_CHECKS, check_discrete_step
from .metrics import check_metric
from .neighbours import neighbour_rule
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

    ``step_m`` is the discrete edge check's spacing in the hand space (None:
    its default, :attr:`scara.planning.edges.DiscreteEdges.DEFAULT_STEP`; the
    edge checker built from the settings holds the step in effect), and
    ``step_rad`` its spacing in the joint space (None:
    :data:`scara.planning.joint_space.DEFAULT_STEP_RAD`); the other checks
    ignore them. ``edge_check`` is ``"exact"`` (hand space), ``"certified"``
    (joint space), ``"discrete"`` or ``"nodes-only"`` (either).
    ``try_direct``: try the straight edge from start to goal first. The
    replication's runs with unchecked or coarsely checked edges turn it off
    to keep the paper's setting, in which start and goal join the roadmap only.
    ``planner`` (:data:`PLANNERS`): ``"prm"``, the paper's, each node tries its
    ``k`` nearest; ``"prm*"``, ``k(n) = ceil(e (1 + 1/d) ln n)`` instead of
    ``k`` (:class:`~scara.planning.neighbours.KStar`); ``"lazy-prm"`` and
    ``"lazy-prm*"``, the same roadmaps with edges checked only when a
    shortest path uses them (:mod:`scara.planning.lazy`).
    """

    n: int
    k: int = DEFAULT_K
    metric: str = "euclidean"
    sampler: str = "uniform"
    edge_check: str = "exact"
    step_m: float | None = None
    elbow: str = "down"
    try_direct: bool = True
    step_rad: float | None = None
    planner: str = "prm"

    def __post_init__(self) -> None:
        for name in ("n", "k"):
            _setting(name, check_positive_int, getattr(self, name), name)
        _setting("planner", check_planner, self.planner)
        if self.n > MAX_NODES:
            raise SettingsError("n", f"n must be at most {MAX_NODES} (a plan takes about 2.6 kB per node, so "
                                     f"{MAX_NODES} nodes take about 5 GB), got {self.n}")
        k = self.k_for(self.n)
        if self.n * min(k, self.n) > MAX_NEIGHBOUR_PAIRS:
            field, said = ("n", f"{self.planner}'s k(n) = {k}") if self.planner.endswith("*") else ("k", f"k = {k}")
            raise SettingsError(field, f"n k must be at most {MAX_NEIGHBOUR_PAIRS} (about 1 GB of candidate edges), "
                                       f"got n = {self.n}, {said}")
        for name, check in (("metric", check_metric), ("sampler", check_sampler), ("edge_check", check_any_edge_kind)):
            _setting(name, check, getattr(self, name))
        if self.edge_check == "discrete" and self.step_m is not None:
            _setting("step_m", check_discrete_step, self.step_m)
        if self.edge_check == "discrete" and self.step_rad is not None:
            _setting("step_rad", check_discrete_step, self.step_rad, "rad", "certified")
        if self.elbow not in ("up", "down"):
            raise SettingsError("elbow", f"elbow must be 'up' or 'down', got {self.elbow!r}")
        if not isinstance(self.try_direct, bool):
            raise SettingsError("try_direct", f"try_direct must be True or False, got {self.try_direct!r}")

    @property
    def lazy(self) -> bool:
        """The planner checks edges only when a shortest path uses them."""
        return self.planner.startswith("lazy")

    def k_for(self, n_nodes: int) -> int:
        """The neighbour count in effect for a roadmap of ``n_nodes`` nodes (every space here has d = 2)."""
        return neighbour_rule(self.planner, self.k, 2).k_for(n_nodes)


#: The planners :class:`PRMSettings` accepts.
PLANNERS = ("prm", "prm*", "lazy-prm", "lazy-prm*")


def check_planner(planner: str) -> None:
    if planner not in PLANNERS:
        raise ValueError(f"unknown planner {planner!r}; choose one of: {', '.join(PLANNERS)}")


def check_any_edge_kind(kind: str) -> None:
    """An edge check of either space: those of the hand space and ``"certified"`` (joint space)."""
    kinds = EDGE_CHECKS + ("certified",)
    if kind not in kinds:
        raise ValueError(f"unknown edge check {kind!r}; choose one of: {', '.join(kinds)}")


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
    cost: float  # path length under the roadmap's metric [m, or rad for joint angles] (math.inf if not found)
    n_nodes: int
    n_edges: int
    seed: int | None
    seconds: dict[str, float]  # per phase, and "total"
    roadmap: Roadmap
    node_path: list[int]  # roadmap node ids along the path, without start and goal
    direct: bool = False  # the path is the straight edge from start to goal
    start_branch: str = "hand"  # which configuration of the start the path leaves from ("elbow up", ...)
    goal_branch: str = "hand"
    edges_checked: int = 0  # edge checks spent, building and querying (the direct edge and the ends' links included)
    searches: int = 1  # graph searches the query ran (a lazy planner searches again after each rejected path)

    @property
    def space(self) -> str:
        """``"hand"`` or ``"joint"``: the space the path's states live in."""
        return self.roadmap.space.name

    def summary(self) -> dict:
        """A JSON-ready dict of the result (without the roadmap)."""
        s = self.roadmap.settings
        return {
            "found": self.found,
            "space": self.space,
            "path": self.path.tolist(),
            "length": self.length_m if self.found else None,
            "cost": self.cost if self.found else None,
            "direct": self.direct,
            "start_branch": self.start_branch if self.found else None,
            "goal_branch": self.goal_branch if self.found else None,
            "n_nodes": self.n_nodes,
            "n_edges": self.n_edges,
            "planner": s.planner,
            "k_used": self.roadmap.neighbours.k_for(self.n_nodes),
            "edges_checked": self.edges_checked,
            "validity_checks": self.roadmap.validity_checks,
            "searches": self.searches,
            "seed": self.seed,
            "seconds": self.seconds["total"],
            "seconds_by_phase": {k: v for k, v in self.seconds.items() if k != "total"},
            "settings": dataclasses.asdict(s) | {"step_m" if self.space == "hand" else "step_rad": self.roadmap.edges.step,
                                                 "edge_label": self.roadmap.edges.label},
        }


class EndError(ValueError):
    """A query end (start or goal) has no valid configuration; ``name`` is ``"start"`` or ``"goal"``."""

    def __init__(self, name: str, message: str):
        super().__init__(message)
        self.name = name


def query(roadmap: Roadmap, start, goal) -> PlanResult:
    """Shortest roadmap path from ``start`` to ``goal``; see the module docstring.

    In the hand space ``start`` and ``goal`` are hand positions, each one
    state. In the joint space they are hand positions too, and each has up to
    two configurations (elbow down and elbow up,
    :meth:`scara.planning.joint_space.JointSpace.end_states`): every valid
    one is joined, and the path is the cheapest between any start
    configuration and any goal configuration (the A* heuristic is the
    distance to the nearest goal configuration, still admissible and
    consistent). The result names the branch each end took.

    Raises :class:`EndError` (a ``ValueError``) naming ``start`` or ``goal``
    if either is not one point of the space, or has no valid configuration
    (with the reason for each branch). Start equal to goal gives the
    zero-length path ``[start, goal]``.
    """
    t0 = time.perf_counter()
    space, metric, settings = roadmap.space, roadmap.metric, roadmap.settings
    starts, start_names = _valid_ends(space, roadmap.validity, start, "start")
    goals, goal_names = _valid_ends(space, roadmap.validity, goal, "goal")
    start_emb, goal_emb = metric.embed(starts), metric.embed(goals)
    edges = _CountedEdges(roadmap.edges)
    searches = 0
    route = _same_end(starts, goals)
    if route is None and settings.try_direct:
        route = _direct(roadmap, edges, starts, goals, start_emb, goal_emb)
    if route is not None and route[4]:  # a direct edge that nothing can beat
        route = route[:3]
    else:
        if settings.lazy:
            from .lazy import lazy_search

            searched, searches = lazy_search(roadmap, edges, starts, goals, start_emb, goal_emb)
        else:
            searched, searches = _search(roadmap, edges, starts, goals, start_emb, goal_emb), 1
        if searched is not None and (route is None or searched[3] < route[3]):
            route = searched
        route = None if route is None else route[:3]
    t1 = time.perf_counter()

    found = route is not None
    si, node_path, gj = route if found else (0, [], 0)
    if found:
        path = np.vstack([starts[si:si + 1], roadmap.points[node_path], goals[gj:gj + 1]])
        length = polyline_length(hand_curve(space, path))
        emb_path = np.vstack([start_emb[si:si + 1], roadmap.embedding[node_path], goal_emb[gj:gj + 1]])
        cost = float(np.sum(metric.distance(emb_path[1:], emb_path[:-1])))
    else:
        path, length, cost = np.empty((0, starts.shape[1])), math.inf, math.inf
    seconds = dict(roadmap.seconds, query=t1 - t0)
    seconds["total"] = sum(seconds.values())
    return PlanResult(found, path, length, cost, roadmap.n_nodes, roadmap.n_edges, roadmap.seed, seconds, roadmap,
                      [int(i) for i in node_path], found and not node_path, start_names[si], goal_names[gj],
                      roadmap.edges_checked + edges.count, searches)


class _CountedEdges:
    """An edge checker that counts the edges it is asked about (a query's :attr:`PlanResult.edges_checked`)."""

    def __init__(self, edges):
        self.edges, self.count = edges, 0

    def check(self, a: np.ndarray, b: np.ndarray):
        self.count += len(a)
        return self.edges.check(a, b)


#: Joint-space edges are traced for the hand's length at this spacing [rad]: the chords then fall short of the
#: hand's arc length by a few parts in a million (3e-6 measured on edges through q2 = 0).
HAND_TRACE_STEP_RAD = 0.002


def hand_curve(space, path: np.ndarray) -> np.ndarray:
    """The hand's positions along ``path`` [m]: the states themselves in the hand space; traced along each joint edge."""
    if space.name == "hand" or len(path) < 2:
        return space.hand_path(path)
    pieces = np.maximum(np.ceil(space.edge_length(path[:-1], path[1:]) / HAND_TRACE_STEP_RAD).astype(int), 1)
    edge = np.repeat(np.arange(len(pieces)), pieces)
    t = (np.arange(edge.size) - np.repeat(np.cumsum(pieces) - pieces, pieces)) / np.repeat(pieces, pieces)
    states = np.vstack([space.interpolate(path[edge], path[edge + 1], t), path[-1:]])
    return space.hand_path(states)


def _valid_ends(space, validity, value, name: str) -> tuple[np.ndarray, tuple[str, ...]]:
    """The valid states of a query end and their branch names, or an :class:`EndError` saying why there is none."""
    try:
        states, names = space.end_states(value, name)
    except ValueError as exc:
        raise EndError(name, str(exc)) from None
    whys = [validity.why_invalid(q) for q in states]
    keep = [i for i, why in enumerate(whys) if why is None]
    if not keep:
        if names == ("hand",):
            raise EndError(name, f"the {name} {tuple(states[0].tolist())} is not a valid configuration: {whys[0]}")
        point = tuple(float(v) for v in np.asarray(value, dtype=float).ravel())
        reasons = "; ".join(f"{branch}: {why}" for branch, why in zip(names, whys))
        raise EndError(name, f"the {name} {point} m has no collision-free configuration of the whole arm ({reasons})")
    return states[keep], tuple(names[i] for i in keep)


def check_ends(space, start, goal) -> None:
    """:class:`EndError` unless both ``start`` and ``goal`` have a valid configuration in ``space``."""
    for name, value in (("start", start), ("goal", goal)):
        _valid_ends(space, space.validity(), value, name)


def _same_end(starts: np.ndarray, goals: np.ndarray):
    """``(i, [], j, 0.0, True)`` for the first start configuration equal to a goal configuration (length 0, unbeatable), or None."""
    for i, s in enumerate(starts):
        for j, g in enumerate(goals):
            if np.array_equal(s, g):
                return i, [], j, 0.0, True
    return None


def _direct(roadmap: Roadmap, edges, starts, goals, start_emb, goal_emb):
    """The cheapest accepted straight edge from a start to a goal configuration: ``(i, [], j, cost, unbeatable)``, or None.

    With one start and one goal (the hand space) an accepted direct edge is
    the shortest path under any metric (triangle inequality). With several,
    it is only known to be the shortest if no other pair's distance is less.
    """
    si, gj = np.repeat(np.arange(len(starts)), len(goals)), np.tile(np.arange(len(goals)), len(starts))
    ok = edges.check(starts[si], goals[gj]).ok
    if not ok.any():
        return None
    dist = roadmap.metric.distance(start_emb[si], goal_emb[gj])
    best = int(np.flatnonzero(ok)[np.argmin(dist[ok])])
    return int(si[best]), [], int(gj[best]), float(dist[best]), bool(dist[best] <= dist.min())


def _search(roadmap: Roadmap, edges, starts, goals, start_emb, goal_emb):
    """Link every end configuration to its k nearest nodes through the edge checker, then A*.

    Returns ``(start index, inner node ids, goal index, cost)`` or None. The
    virtual start's edge to a node is the cheapest of the start
    configurations' edges to it (the first on a tie), and likewise for the goal.
    """
    metric = roadmap.metric
    k = roadmap.neighbours.k_for(roadmap.n_nodes)
    ends = np.vstack([starts, goals])
    end_emb = np.vstack([start_emb, goal_emb])
    _, idx = metric.knn(roadmap.tree, end_emb, k)
    owner = np.repeat(np.arange(len(ends)), idx.shape[1])
    nodes = idx.ravel()
    ok = edges.check(ends[owner], roadmap.points[nodes]).ok
    weights = metric.distance(end_emb[owner], roadmap.embedding[nodes])
    n_starts = len(starts)
    best: tuple[dict, dict] = ({}, {})  # node -> (weight, end index), per side
    for o, v, w, good in zip(owner.tolist(), nodes.tolist(), weights.tolist(), ok.tolist()):
        if good:
            side, end = (0, o) if o < n_starts else (1, o - n_starts)
            if v not in best[side] or w < best[side][v][0]:
                best[side][v] = (w, end)
    links = [[(v, w) for v, (w, _) in side.items()] for side in best]
    # Heuristic: metric distance to the nearest goal configuration, for every node at once (ends last).
    targets = np.vstack([roadmap.embedding, start_emb[:1], goal_emb[:1]])
    h = metric.distance(targets, goal_emb[0])
    for g in goal_emb[1:]:
        h = np.minimum(h, metric.distance(targets, g))
    route = astar_with_ends(roadmap.graph, links[0], links[1], h.tolist())
    if route is None:
        return None
    inner = route[1:-1]  # never empty: the virtual ends are joined only through roadmap nodes
    w_start, si = best[0][inner[0]]
    w_goal, gj = best[1][inner[-1]]
    emb = roadmap.embedding[inner]
    cost = w_start + float(np.sum(metric.distance(emb[1:], emb[:-1]))) + w_goal
    return si, inner, gj, cost


def plan(scenario, n: int, k: int = DEFAULT_K, *, seed: int | np.random.Generator = 0, metric: str = "euclidean",
         sampler: str = "uniform", edge_check: str | None = None, step_m: float | None = None,
         elbow: str = "down", start=None, goal=None, try_direct: bool = True, space: str = "hand",
         step_rad: float | None = None, planner: str = "prm") -> PlanResult:
    """Build a roadmap on ``scenario`` and query it: the paper's whole timed run.

    ``space``: ``"hand"`` (the paper's point robot, :class:`CartesianSpace`)
    or ``"joint"`` (the whole arm,
    :class:`~scara.planning.joint_space.JointSpace`; the scenario's base is
    used as it is, see :meth:`scara.world.scenario.Scenario.for_whole_arm`).
    ``edge_check`` defaults to the space's certified check: ``"exact"`` in the
    hand space, ``"certified"`` in the joint space. ``planner``: ``"prm"``,
    ``"prm*"``, ``"lazy-prm"`` or ``"lazy-prm*"`` (:data:`PLANNERS`; the
    starred ones ignore ``k``). ``start`` and ``goal``
    (hand positions [m]) default to the scenario's. See :class:`PRMSettings`
    for the options, and :func:`scara.planning.roadmap.build_roadmap` and
    :func:`query` for the steps.
    """
    state_space = make_space(scenario, space)
    wrong_step = {"hand": ("step_rad", step_rad, "step_m [m]"), "joint": ("step_m", step_m, "step_rad [rad]")}[space]
    if wrong_step[1] is not None:
        raise SettingsError(wrong_step[0], f"{wrong_step[0]} is the other space's discrete step; with space={space!r} "
                                           f"give {wrong_step[2]}")
    if edge_check is None:
        edge_check = "exact" if space == "hand" else "certified"
    settings = PRMSettings(n, k, metric, sampler, edge_check, step_m, elbow, try_direct, step_rad, planner)
    check_seed(seed)
    try:
        state_space.edge_checker(settings.edge_check, None)
    except ValueError as exc:
        raise SettingsError("edge_check", str(exc)) from None
    start = scenario.start if start is None else start
    goal = scenario.goal if goal is None else goal
    check_ends(state_space, start, goal)  # bad ends are errors before any work
    roadmap = build_roadmap(state_space, settings, rng=seed)
    return query(roadmap, start, goal)


SPACES = ("hand", "joint")


def make_space(scenario, space: str):
    """The named state space on ``scenario``: ``"hand"`` or ``"joint"`` (a :class:`SettingsError` naming ``space`` otherwise).

    The joint space raises :class:`~scara.planning.joint_validity.BaseInObstacleError`
    (a ``ValueError``) if the base stands inside an obstacle.
    """
    if space == "hand":
        return CartesianSpace(scenario)
    if space == "joint":
        from .joint_space import JointSpace

        return JointSpace(scenario)
    raise SettingsError("space", f"space must be one of: {', '.join(SPACES)}; got {space!r}")
