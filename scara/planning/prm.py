"""Probabilistic roadmap (PRM) planner (paper section 3.1).

Kavraki, Svestka, Latombe and Overmars, "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces", IEEE Trans. Robotics and
Automation 12(4), 1996, doi:10.1109/70.508439; the paper's pseudo-code is the
k-nearest variant of Spong et al. (2020).

Building the roadmap is separate from querying it, so one roadmap serves many
queries:

1. :func:`build_roadmap`: sample ``n`` valid configurations (pseudo-code lines
   4-8, :mod:`scara.sampling`), numbered in a KD-tree's leaf order so that
   nearby nodes have nearby ids (for memory locality: the nodes, the edges
   and the shortest cost do not depend on it, but where several roadmap
   paths tie for the shortest, which is common under eq. (9), the one A*
   returns does); find each one's ``k`` nearest neighbours with a
   KD-tree under the chosen metric (lines 9-10, :mod:`scara.metrics`); keep
   the undirected edges that the local planner accepts (lines 11-16,
   :meth:`scara.space.CartesianSpace.valid_edges`). The roadmap is a
   :class:`networkx.Graph`: node ``i`` carries ``pos`` (its configuration,
   here the hand position [m], as a read-only row of ``Roadmap.points``, the
   form networkx's own layouts use) and each edge its ``weight``, the length
   under the metric [m].
2. :func:`query`: connect the start and the goal to their ``k`` nearest
   roadmap nodes through the same local planner, then search with A*
   (:func:`networkx.astar_path`), whose heuristic is the metric distance to
   the goal: admissible for any metric by the triangle inequality, so the
   path found is a shortest path in the roadmap.

Sizes are given by sample count and ``k``, never by wall time, so the same
seed gives the same roadmap and path on any machine.
"""

from __future__ import annotations

import contextlib
import dataclasses
import gc
import math
import time

import networkx as nx
import numpy as np

from .metrics import MetricSpace, check_metric
from .samplers import check_sampler, sample_free
from .spaces import DEFAULT_STEP_M, CartesianSpace, check_edge_check

#: Default neighbour count k [-]; the benchmark and the notebooks use it too.
DEFAULT_K = 10


@dataclasses.dataclass(frozen=True)
class PRMSettings:
    """Everything that determines a roadmap, besides the space."""

    n: int
    k: int = DEFAULT_K
    metric: str = "euclidean"
    sampler: str = "uniform"
    edge_check: str = "exact"
    step_m: float = DEFAULT_STEP_M
    elbow: str = "down"

    def __post_init__(self) -> None:
        for name in ("n", "k"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}")
        check_metric(self.metric)
        check_sampler(self.sampler)
        check_edge_check(self.edge_check, self.step_m)
        if self.elbow not in ("up", "down"):
            raise ValueError(f"elbow must be 'up' or 'down', got {self.elbow!r}")


@dataclasses.dataclass
class Roadmap:
    """A built roadmap: the graph plus what a query needs to attach to it."""

    graph: nx.Graph
    points: np.ndarray  # (n, d) node configurations
    space: CartesianSpace
    settings: PRMSettings
    metric: MetricSpace
    embedding: np.ndarray  # (n, d') node coordinates for the KD-tree
    tree: object  # scipy.spatial.cKDTree over ``embedding``
    seed: int | None
    n_drawn: int  # candidates drawn to get n valid samples
    seconds: dict[str, float]

    @property
    def n_nodes(self) -> int:
        return self.graph.number_of_nodes()

    @property
    def n_edges(self) -> int:
        # Not graph.number_of_edges(): it sums a DegreeView, which networkx
        # caches on the graph, and the view's reference back to the graph
        # makes a cycle that only the cyclic garbage collector can free.
        return sum(map(len, self.graph._adj.values())) // 2  # no self-loops in a roadmap


@dataclasses.dataclass
class PlanResult:
    """The outcome of one query (or one whole plan)."""

    found: bool
    path: np.ndarray  # (m, 2) hand positions [m], start first, goal last; empty if not found
    length_m: float  # hand path length [m] (math.inf if not found)
    cost: float  # path length under the roadmap's metric [m] (math.inf if not found)
    n_nodes: int
    n_edges: int
    seed: int | None
    seconds: dict[str, float]  # per phase, and "total"
    roadmap: Roadmap
    node_path: list[int]  # roadmap node ids along the path, without start and goal

    def summary(self) -> dict:
        """A JSON-ready dict of the result (without the roadmap)."""
        s = self.roadmap.settings
        return {
            "found": self.found,
            "path": self.path.tolist(),
            "length": self.length_m if self.found else None,
            "cost": self.cost if self.found else None,
            "n_nodes": self.n_nodes,
            "n_edges": self.n_edges,
            "seed": self.seed,
            "seconds": self.seconds["total"],
            "seconds_by_phase": {k: v for k, v in self.seconds.items() if k != "total"},
            "settings": dataclasses.asdict(s),
        }


def build_roadmap(space: CartesianSpace, settings: PRMSettings, *, rng: int | np.random.Generator = 0) -> Roadmap:
    """Sample, connect and check: pseudo-code lines 1-16."""
    seed = int(rng) if isinstance(rng, (int, np.integer)) else None
    gen = np.random.default_rng(rng)
    metric = MetricSpace(settings.metric, space.arm, settings.elbow)
    seconds = {}

    t0 = time.perf_counter()
    points, n_drawn = sample_free(space, settings.n, gen, settings.sampler)
    t1 = time.perf_counter()
    emb = metric.embed(points)
    # Number the nodes in the KD-tree's leaf order, so that neighbours have
    # nearby ids and the edge checks, the graph build and the search walk
    # memory in order (at n = 100 000 the graph build takes half the time);
    # then index them afresh. The node set is unchanged.
    leaf_order = metric.tree(emb).indices
    points, emb = points[leaf_order], emb[leaf_order]
    tree = metric.tree(emb)
    _, idx = metric.knn(tree, emb, settings.k + 1)  # +1: each point is its own nearest
    a, b = unique_pairs(idx, len(points))
    t2 = time.perf_counter()
    ok = space.valid_edges(points[a], points[b], settings.edge_check, settings.step_m)
    a, b = a[ok], b[ok]
    t3 = time.perf_counter()
    weight = metric.distance(emb[a], emb[b])
    graph = graph_from_edges(points, a, b, weight)
    t4 = time.perf_counter()
    seconds.update(sample=t1 - t0, neighbours=t2 - t1, edge_check=t3 - t2, graph=t4 - t3)
    return Roadmap(graph, points, space, settings, metric, emb, tree, seed, n_drawn, seconds)


def query(roadmap: Roadmap, start, goal) -> PlanResult:
    """Shortest roadmap path from ``start`` to ``goal`` (both configurations).

    Start and goal join the graph temporarily as nodes ``n`` and ``n + 1``,
    each linked to its ``k`` nearest roadmap nodes by edges that pass the
    roadmap's local planner; the graph is restored afterwards.
    """
    t0 = time.perf_counter()
    space, settings, metric = roadmap.space, roadmap.settings, roadmap.metric
    ends = np.array([start, goal], dtype=float)
    if not np.all(space.valid_points(ends)):
        bad = "start" if not space.valid_points(ends[:1])[0] else "goal"
        raise ValueError(f"the {bad} {tuple(ends[0 if bad == 'start' else 1])} is not a valid configuration")
    n = len(roadmap.points)
    s_id, g_id = n, n + 1
    end_emb = metric.embed(ends)
    _, idx = metric.knn(roadmap.tree, end_emb, settings.k)
    owner = np.repeat([0, 1], idx.shape[1])
    nodes = idx.ravel()
    ok = space.valid_edges(ends[owner], roadmap.points[nodes], settings.edge_check, settings.step_m)
    weights = metric.distance(end_emb[owner], roadmap.embedding[nodes])
    graph = roadmap.graph
    end_pos = read_only(ends)
    graph.add_node(s_id, pos=end_pos[0])
    graph.add_node(g_id, pos=end_pos[1])
    try:
        graph.add_weighted_edges_from(
            (s_id if o == 0 else g_id, int(v), float(w)) for o, v, w, good in zip(owner, nodes, weights, ok) if good
        )
        # Heuristic: metric distance to the goal, for every node at once.
        h = metric.distance(np.vstack([roadmap.embedding, end_emb]), end_emb[1]).tolist()
        try:
            with gc_paused():
                # Every roadmap edge has a weight: read it directly, not through
                # the data.get(name, 1) that weight="weight" stands for (a few
                # per cent faster; an edge added without a weight is an error
                # here, not a length of 1).
                node_path = nx.astar_path(graph, s_id, g_id, heuristic=lambda u, _g: h[u], weight=_edge_weight)
            found = True
        except nx.NetworkXNoPath:
            node_path, found = [], False
    finally:
        graph.remove_nodes_from([s_id, g_id])
    t1 = time.perf_counter()

    if found:
        inner = node_path[1:-1]
        path = np.vstack([ends[:1], roadmap.points[inner], ends[1:]])
        hand = space.hand_path(path)
        length = float(np.sum(np.hypot(*np.diff(hand, axis=0).T)))
        emb_path = np.vstack([end_emb[:1], roadmap.embedding[inner], end_emb[1:]])
        cost = float(np.sum(metric.distance(emb_path[1:], emb_path[:-1])))
    else:
        inner, path, length, cost = [], np.empty((0, ends.shape[1])), math.inf, math.inf
    seconds = dict(roadmap.seconds, query=t1 - t0)
    seconds["total"] = sum(seconds.values())
    return PlanResult(found, path, length, cost, roadmap.n_nodes, roadmap.n_edges, roadmap.seed, seconds, roadmap, [int(i) for i in inner])


def plan(scenario, n: int, k: int = DEFAULT_K, *, seed: int | np.random.Generator = 0, metric: str = "euclidean",
         sampler: str = "uniform", edge_check: str = "exact", step_m: float = DEFAULT_STEP_M,
         elbow: str = "down", start=None, goal=None) -> PlanResult:
    """Build a roadmap on ``scenario`` and query it: the paper's whole timed run.

    ``start`` and ``goal`` default to the scenario's. See :class:`PRMSettings`
    for the options and :func:`build_roadmap` and :func:`query` for the steps.
    """
    settings = PRMSettings(n, k, metric, sampler, edge_check, step_m, elbow)
    roadmap = build_roadmap(CartesianSpace(scenario), settings, rng=seed)
    return query(roadmap, scenario.start if start is None else start, scenario.goal if goal is None else goal)


def unique_pairs(idx: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Undirected edges ``(a < b)`` of the k-nearest relation, each once, sorted by ``(a, b)``."""
    i = np.repeat(np.arange(n, dtype=np.int64), idx.shape[1])
    j = idx.ravel().astype(np.int64)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    key = ((lo << 32) | hi)[(lo != hi) & (hi < n)]  # no self matches, no "missing" index n
    key.sort()
    key = key[np.concatenate(([True], key[1:] != key[:-1]))] if key.size else key
    return key >> 32, key & 0xFFFFFFFF


def _edge_weight(_u, _v, data: dict) -> float:
    return data["weight"]


def graph_from_edges(points: np.ndarray, a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> nx.Graph:
    """The roadmap as a :class:`networkx.Graph`, built fast.

    Equal to ``G.add_nodes_from((i, {"pos": p}) for i, p in enumerate(P))``,
    ``P`` a read-only view of ``points``, followed by
    ``G.add_weighted_edges_from(zip(a, b, weight))``, neighbour order included
    (a test checks it), but two to three times as fast: one plain loop over the
    edges fills networkx's dict-of-dict-of-dict adjacency directly, with one
    attribute dict shared by both directions of an edge, as networkx does,
    and none of networkx's per-edge checks and attribute merging. Each node id
    is one Python int, shared by every entry that names it.

    The cyclic garbage collector is paused meanwhile: it would otherwise scan
    the growing graph again and again, for nothing, since nothing is freed.
    Positions are numpy rows rather than tuples because the collector tracks
    every tuple made at run time, and so every dict holding one, while numpy
    arrays and dicts of them are not tracked: that leaves one tracked object
    per node instead of three (measured at n = 10 000, the collector's time
    per plan fell from 15 to 8 ms). Each node's adjacency dict stays tracked
    whatever it holds.
    """
    n = len(points)
    with gc_paused():
        id_objects = np.arange(n).astype(object)
        ids = id_objects.tolist()
        adj = [{} for _ in range(n)]
        for u, v, w in zip(a.tolist(), id_objects[b].tolist(), weight.tolist()):
            adj[u][v] = adj[v][ids[u]] = {"weight": w}
        graph = nx.Graph()
        graph._node.update(zip(ids, [{"pos": p} for p in read_only(points)]))
        graph._adj.update(zip(ids, adj))
    return graph


def read_only(points: np.ndarray) -> np.ndarray:
    """A read-only view of ``points``, whose rows are the nodes' ``pos``."""
    view = np.asarray(points, dtype=float).view()
    view.flags.writeable = False
    return view


@contextlib.contextmanager
def gc_paused():
    """Pause Python's cyclic garbage collector in a block that frees nothing.

    Building a large roadmap, and searching it, allocate hundreds of thousands
    of containers that stay alive; each collection triggered meanwhile would
    walk the whole graph again (at n = 100 000 this tripled the search time).
    Reference counting still frees everything as usual.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
