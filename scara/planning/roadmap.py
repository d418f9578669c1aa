"""Building a probabilistic roadmap in stages (PRM pseudo-code lines 1-16).

Kavraki, Svestka, Latombe and Overmars, "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces", IEEE Trans. Robotics and
Automation 12(4), 1996, doi:10.1109/70.508439; the paper's pseudo-code is the
k-nearest variant of Spong et al. (2020).

1. **Sample** ``n`` valid states (lines 4-8): the settings' registered
   sampler (:mod:`scara.planning.samplers`) with the space's validity checker.
   They are then numbered in a KD-tree's leaf order so that nearby nodes have
   nearby ids, for memory locality: the nodes, the edges and the shortest
   cost do not depend on it, but where several roadmap paths tie for the
   shortest (common under eq. (9)), the one the search returns does.
2. **Candidate pairs** (lines 9-10): each node and its neighbour rule's
   ``k`` nearest under the metric, as undirected pairs, each once
   (:mod:`scara.planning.neighbours`).
3. **Validate** (lines 11-16): the edge checker, chosen once, judges every
   candidate; all of them are kept in :class:`Candidates`, with the verdict
   and, for a rejected one, the obstacle that blocks it. Lazy planners and
   replanning need the rejected ones.
4. **Graph**: the accepted candidates as a :class:`networkx.Graph`, the
   public artefact. Node ``i`` carries ``pos`` (its state, a read-only row of
   :attr:`Roadmap.points`, the form networkx's layouts use), each edge its
   ``weight``, the length under the metric.

Sizes are given by sample count and ``k``, never by wall time, so the same
seed gives the same roadmap on any machine.
"""

from __future__ import annotations

import dataclasses
import time

import networkx as nx
import numpy as np

from .._arrays import check_seed
from .interfaces import EdgeChecker, Metric, NeighbourRule, StateSpace, ValidityChecker
from .neighbours import candidate_pairs, neighbour_rule
from .samplers import make_sampler


@dataclasses.dataclass(frozen=True)
class Candidates:
    """Every candidate edge of a roadmap (stage 3), accepted or not.

    ``a``, ``b`` (E,) int64 node ids with ``a < b``, sorted by ``(a, b)``;
    ``ok`` (E,) bool, the edge checker's verdict; ``blocked_by`` (E,) int16,
    as in :class:`~scara.planning.interfaces.EdgeVerdict`. ``checked`` (E,)
    bool: which edges were checked, or None if all were (an eager roadmap).
    A lazy roadmap (:mod:`scara.planning.lazy`) checks edges as its queries
    need them: ``ok`` is then False only for the edges found blocked so far.
    """

    a: np.ndarray
    b: np.ndarray
    ok: np.ndarray
    blocked_by: np.ndarray
    checked: np.ndarray | None = None

    @property
    def n_accepted(self) -> int:
        return int(np.count_nonzero(self.ok))

    def __len__(self) -> int:
        return len(self.a)


@dataclasses.dataclass
class Roadmap:
    """A built roadmap: the graph, every candidate edge, and what a query needs to attach to it."""

    graph: nx.Graph
    points: np.ndarray  # (n, d) node states
    space: StateSpace
    settings: object  # scara.planning.prm.PRMSettings
    metric: Metric
    embedding: np.ndarray  # (n, d') node coordinates for the KD-tree
    tree: object  # scipy.spatial.cKDTree over ``embedding``
    seed: int | None
    n_drawn: int  # candidates drawn to get n valid samples
    seconds: dict[str, float]
    candidates: Candidates
    validity: ValidityChecker
    edges: EdgeChecker
    neighbours: NeighbourRule
    validity_checks: int = 0  # validity checks the sampler spent
    edges_checked: int = 0  # edge checks spent building (every candidate for an eager roadmap, none for a lazy one)

    @property
    def n_nodes(self) -> int:
        return len(self.points)

    @property
    def n_edges(self) -> int:
        return self.candidates.n_accepted


def build_roadmap(space: StateSpace, settings, *, rng: int | np.random.Generator = 0) -> Roadmap:
    """Sample, connect and check: the stages above, on ``space`` with ``settings`` (a :class:`PRMSettings`)."""
    check_seed(rng)
    seed = int(rng) if isinstance(rng, (int, np.integer)) else None
    gen = np.random.default_rng(rng)
    validity = space.validity()
    edges = space.edge_checker(settings.edge_check, settings.step_rad if space.name == "joint" else settings.step_m)
    neighbours = neighbour_rule(settings.planner, settings.k, space.dim)
    metric = space.metric(settings.metric, settings.elbow)

    t0 = time.perf_counter()
    sampler = make_sampler(settings.sampler, space, validity, gen)
    points, n_drawn = sampler.sample(settings.n)
    t1 = time.perf_counter()
    points, emb = locality_order(metric, points)
    tree = metric.tree(emb)
    a, b = candidate_pairs(metric, tree, emb, neighbours.k_for(len(points)))
    t2 = time.perf_counter()
    if settings.lazy:  # stage 3 skipped: every candidate kept unchecked, and the lazy search's matrix built
        from .lazy import LazyRoadmap, search_matrix, unchecked_candidates

        kind, graph, checks, t3 = LazyRoadmap, None, 0, t2  # no edge checked: no edge-check time
        candidates = Candidates(a, b, *unchecked_candidates(a))
        matrix = search_matrix(len(points), a, b, metric.distance(emb[a], emb[b]))
    else:
        # A checker that works per node (the certified joint check: each node's clearance once) says so.
        check_indexed = getattr(edges, "check_indexed", None)
        verdict = check_indexed(points, a, b) if check_indexed else edges.check(points[a], points[b])
        kind, checks = Roadmap, len(a)
        candidates = Candidates(a, b, verdict.ok, verdict.blocked_by)
        t3 = time.perf_counter()
        a, b = a[verdict.ok], b[verdict.ok]
        graph = graph_from_edges(points, a, b, metric.distance(emb[a], emb[b]))
    t4 = time.perf_counter()
    seconds = {"sample": t1 - t0, "neighbours": t2 - t1, "edge_check": t3 - t2, "graph": t4 - t3}
    roadmap = kind(graph, points, space, settings, metric, emb, tree, seed, n_drawn, seconds, candidates, validity,
                   edges, neighbours, sampler.validity_checks, checks)
    if settings.lazy:
        roadmap.matrix = matrix
    return roadmap


def locality_order(metric: Metric, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``points`` and their embedding, renumbered in a KD-tree's leaf order (the node set is unchanged).

    Neighbours then have nearby ids, and the edge checks, the graph build and
    the search walk memory in order (at n = 100 000 the graph build takes
    half the time it takes in draw order).
    """
    emb = metric.embed(points)
    leaf_order = metric.tree(emb).indices
    return points[leaf_order], emb[leaf_order]


def graph_from_edges(points: np.ndarray, a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> nx.Graph:
    """The roadmap as a :class:`networkx.Graph`, built fast.

    Equal to ``G.add_nodes_from((i, {"pos": p}) for i, p in enumerate(P))``,
    ``P`` a read-only view of ``points``, followed by
    ``G.add_weighted_edges_from(zip(a, b, weight))``, neighbour order included
    (a test checks it against that public construction, and
    ``requirements.txt`` pins networkx), but two to three times as fast: one
    plain loop over the edges fills networkx's dict-of-dict-of-dict adjacency
    (``graph._adj``, ``graph._node``) directly, with one attribute dict shared
    by both directions of an edge, as networkx does, and none of networkx's
    per-edge checks and attribute merging. Each node id is one Python int,
    shared by every entry that names it.

    The garbage collector is left alone (no process-wide switch), so the
    build is arranged to give it little to do. Positions are numpy rows
    rather than tuples because Python's cyclic garbage collector tracks every
    tuple made at run time, and so every dict holding one, while numpy arrays
    and dicts of them are not tracked: that leaves one tracked object per node
    (its adjacency dict) instead of three.
    """
    n = len(points)
    id_objects = np.arange(n).astype(object)
    ids = id_objects.tolist()
    adj = [{} for _ in range(n)]
    # Every edge dict first, then the adjacency: an empty dict, or one of
    # floats, is not tracked by the collector, and the adjacency dicts become
    # tracked only when the first edge dict goes in. Allocating all edge dicts
    # before that lets the collections they trigger run while no adjacency
    # dict is tracked yet, and the filling loop allocates nothing, so the
    # collector never rescans a half-built graph (at n = 100 000 this spares
    # two to four full collections of the whole process per roadmap).
    data = [{"weight": w} for w in weight.tolist()]
    for u, v, d in zip(id_objects[a].tolist(), id_objects[b].tolist(), data):
        adj[u][v] = adj[v][u] = d
    graph = nx.Graph()
    graph._node.update(zip(ids, [{"pos": p} for p in read_only(points)]))
    graph._adj.update(zip(ids, adj))
    return graph


def read_only(points: np.ndarray) -> np.ndarray:
    """A read-only view of ``points``, whose rows are the nodes' ``pos``."""
    view = np.asarray(points, dtype=float).view()
    view.flags.writeable = False
    return view
