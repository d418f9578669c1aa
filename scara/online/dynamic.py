"""A dynamic roadmap: built once around the fixed obstacles, its edges re-checked against the moving ones.

Kallmann and Mataric, "Motion planning using dynamic roadmaps", ICRA 2004,
doi:10.1109/ROBOT.2004.1307521; Leven and Hutchinson, "A framework for
real-time path planning in changing environments", IJRR 21(12), 2002,
doi:10.1177/0278364902021012001.

* **Built once.** The roadmap of a static plan
  (:func:`scara.online.simulate.build_online`, on the fixed obstacles only), with the query's ends joined as the query
  joins them: each start and goal configuration to its ``k`` nearest nodes
  through the space's certified edge check, plus the direct start-goal edge
  where it is free. Every edge gets an id; the :mod:`scara.online.index`
  lists, per workspace cell, the ids of the edges whose geometry (the space's
  swept body: the hand's segment, or both links swept along a joint edge) can
  enter the cell.
* **The update** (:meth:`DynamicRoadmap.update`): the moving obstacles'
  footprints, each inflated by ``margin_m`` (the distance an obstacle can
  travel within the planning horizon), are looked up in the index, and only
  the edges listed there are checked again, against the inflated obstacles
  alone, by the space's own test (its ``edges_clear``): exactly in the hand
  space (the segment's distance to the obstacle), certified in the joint space
  (conservative advancement with the links' radius grown by the margin,
  :class:`scara.planning.joint.edges.CertifiedJointEdges`). Every other edge
  is clear of the inflated obstacles, so the blocked set is exact (hand) or
  certified (joint), never a guess.
* **The graph** is held as arrays: the edges ``edge_a[e] - edge_b[e]`` in one
  CSR adjacency (:func:`scara.planning.search.adjacency`), each node's
  neighbours in the order of its edges, and a blocked edge an arc of weight
  ``inf``.
* **The search** (:meth:`DynamicRoadmap.search`): A* over the roadmap graph
  without the blocked edges (:func:`scara.planning.search.astar`, from the
  node the arm is at to a virtual goal joined to every goal node at no
  cost), *warm-started* with the static roadmap's cost-to-go: a backward
  Dijkstra from the goal nodes (:func:`scara.planning.search.cost_to_goal`),
  run once per roadmap, gives each node its exact cost to the goal when nothing
  moves. Blocking edges only removes paths, so that cost is an admissible
  and consistent heuristic for the blocked graph (it is exact where the
  blockage does not matter), and A* expands little beyond the path it
  returns. D* Lite
  (Koenig and Likhachev 2002) would reuse more between searches; it is not
  implemented, and the measurements in ``make bench`` say whether it is needed.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..planning.metrics import nearest_distance
from ..planning.query import PlanResult
from ..planning.search import adjacency, astar, cost_to_goal, edge_keys
from .index import DEFAULT_CELL_M, EdgeIndex, edge_index, workspace_grid


#: The re-check's floor [m], where the space's test is certified (the joint space's): an edge along which a link
#: comes this near an obstacle grown by the margin is blocked (the certified check's own floor is 1e-5 m). Blocking a free edge is the only error a
#: floor can make, and a conservative one; near the base, where the grown obstacle touches every edge, the
#: default floor made one update take 0.6-0.9 s.
RECHECK_FLOOR_M = 1e-3


@dataclasses.dataclass
class UpdateTimes:
    """Seconds one update spent per phase, and how many edges it re-checked."""

    lookup_s: float = 0.0
    recheck_s: float = 0.0
    search_s: float = 0.0
    n_rechecked: int = 0

    @property
    def total_s(self) -> float:
        return self.lookup_s + self.recheck_s + self.search_s


class DynamicRoadmap:
    """A static plan's roadmap, its ends joined, indexed by workspace cell, with a blocked flag per edge.

    Nodes ``0 .. n-1`` are the roadmap's, then the start configurations, then
    the goal configurations (:attr:`start_nodes`, :attr:`goal_nodes`).
    :attr:`states` (N, 2) holds every node's state, :attr:`edge_a`,
    :attr:`edge_b` (E,) each edge's end nodes (edge ``e`` has id ``e``),
    :attr:`weight` (E,) its metric length, and :attr:`adjacency` the edges'
    CSR adjacency (:class:`scara.planning.search.Adjacency`). :attr:`blocked`
    (E,) bool: blocked by a moving obstacle at the last :meth:`update`.
    """

    def __init__(self, result: PlanResult, cell_m: float = DEFAULT_CELL_M):
        roadmap = result.roadmap
        space, metric = roadmap.space, roadmap.metric
        self.space, self.scenario = space, space.scenario
        n = roadmap.n_nodes
        sc = self.scenario
        starts, start_names = space.end_states(sc.start, "start")
        goals, goal_names = space.end_states(sc.goal, "goal")
        valid = roadmap.validity.valid
        starts, start_names = _keep(starts, start_names, valid(starts))
        goals, goal_names = _keep(goals, goal_names, valid(goals))
        self.start_nodes = list(range(n, n + len(starts)))
        self.goal_nodes = list(range(n + len(starts), n + len(starts) + len(goals)))
        self.start_names = dict(zip(self.start_nodes, start_names))
        self.goal_names = dict(zip(self.goal_nodes, goal_names))
        self.states = np.vstack([roadmap.points, starts, goals])
        self.metric = metric
        self.embedding = emb = np.vstack([roadmap.embedding, metric.embed(starts), metric.embed(goals)])

        # The ends' links, as the query makes them: k nearest nodes, statically checked; then start-goal direct edges.
        ends_ids = np.array(self.start_nodes + self.goal_nodes)
        _, idx = metric.knn(roadmap.tree, emb[n:], roadmap.k)  # the ends' embedding: the rows after the roadmap's
        ea = np.repeat(ends_ids, idx.shape[1])
        eb = idx.ravel()
        si, gj = np.repeat(self.start_nodes, len(goals)), np.tile(self.goal_nodes, len(starts))
        ea, eb = np.concatenate([ea, si]), np.concatenate([eb, gj])
        ok = roadmap.edges.check(self.states[ea], self.states[eb]).ok
        cand = roadmap.candidates
        a = np.concatenate([cand.a[cand.ok], ea[ok]])
        b = np.concatenate([cand.b[cand.ok], eb[ok]])
        self.edge_a, self.edge_b = a.astype(np.int64), b.astype(np.int64)
        # The roadmap's edges keep the weights it holds; only the ends' links are measured here.
        self.weight = np.concatenate([roadmap.weight[cand.ok], metric.distance(emb[ea[ok]], emb[eb[ok]])])
        self.n_edges = len(a)
        self.adjacency = adjacency(len(self.states), self.edge_a, self.edge_b)
        key = edge_keys(self.edge_a, self.edge_b)
        self._key_order = np.argsort(key, kind="stable")
        self._sorted_keys = key[self._key_order]
        self.blocked = np.zeros(self.n_edges, dtype=bool)
        self.static_edges = roadmap.edges
        self.tree = metric.tree(emb)
        self._near: dict[int, list[int]] = {}
        self._h_distance = None
        self.cost_to_go = self._cost_to_go()
        self._h_padded: dict[str, np.ndarray] = {}  # per heuristic kind, for astar (:meth:`search`)

        t0 = time.perf_counter()
        self.index: EdgeIndex = edge_index(space, self.states[a], self.states[b], workspace_grid(space, cell_m))
        self.index_build_s = time.perf_counter() - t0

    # ---- checks against moving obstacles ---------------------------------------------------

    def edges_clear(self, qa: np.ndarray, qb: np.ndarray, obstacles, margin_m) -> np.ndarray:
        """(N,) bool: the straight edges ``qa[i] -> qb[i]`` stay at least ``margin_m`` from every obstacle.

        ``margin_m``: one distance [m], or one per edge (N,). The space's own
        test (``edges_clear``): exact in the hand space (the segment's
        distance to each obstacle, closed form, is at least the margin),
        certified in the joint space (both links' capsules with their radius
        grown by the margin, the largest one where each edge has its own:
        conservative; the floor :data:`RECHECK_FLOOR_M`).
        """
        qa, qb = np.atleast_2d(qa), np.atleast_2d(qb)
        if not len(obstacles) or len(qa) == 0:
            return np.ones(len(qa), dtype=bool)
        margin = np.broadcast_to(np.asarray(margin_m, dtype=float), (len(qa),))
        return self.space.edges_clear(qa, qb, obstacles, margin, floor_m=RECHECK_FLOOR_M)

    def update(self, obstacles, margin_m: float) -> UpdateTimes:
        """Re-check the edges under the ``obstacles``' footprints, grown by ``margin_m`` [m]; set :attr:`blocked`.

        Returns the time spent on the index lookup and the re-check. Edges
        blocked at the last update and not under any footprint now are free
        again.
        """
        times = UpdateTimes()
        t0 = time.perf_counter()
        boxes = [_grown_box(ob, margin_m) for ob in obstacles]
        ids = self.index.edges_in_boxes(boxes) if boxes else np.empty(0, dtype=np.int64)
        t1 = time.perf_counter()
        blocked = np.zeros(self.n_edges, dtype=bool)
        if len(ids):
            a, b = self.edge_a[ids], self.edge_b[ids]
            blocked[ids] = ~self.edges_clear(self.states[a], self.states[b], obstacles, margin_m)
        self.blocked = blocked
        t2 = time.perf_counter()
        times.lookup_s, times.recheck_s, times.n_rechecked = t1 - t0, t2 - t1, len(ids)
        return times

    # ---- the graph -------------------------------------------------------------------------

    def edge_ids(self, u, v) -> np.ndarray:
        """The ids of the edges ``u[i] - v[i]`` (node ids; each pair must be an edge, in either order)."""
        key = edge_keys(u, v)
        pos = np.searchsorted(self._sorted_keys, key)
        if np.any(pos >= len(self._sorted_keys)) or np.any(self._sorted_keys[np.minimum(pos, self.n_edges - 1)] != key):
            raise KeyError("not an edge of the roadmap")
        return self._key_order[pos]

    def neighbours(self, node: int) -> list[int]:
        """The nodes joined to ``node`` by an edge, in the order of the edges (blocked or not)."""
        adj = self.adjacency
        return adj.indices[adj.indptr[node]:adj.indptr[node + 1]].tolist()

    def path_blocked(self, nodes: list[int]) -> bool:
        """Does any edge of the node path ``nodes`` carry the blocked flag?"""
        if len(nodes) < 2:
            return False
        return bool(np.any(self.blocked[self.edge_ids(nodes[:-1], nodes[1:])]))

    def path_cost(self, nodes: list[int]) -> float:
        """The metric length of the node path ``nodes``, edge by edge."""
        if len(nodes) < 2:
            return 0.0
        return float(sum(self.weight[self.edge_ids(nodes[:-1], nodes[1:])].tolist()))

    # ---- search ----------------------------------------------------------------------------

    def search(self, source: int, heuristic: str = "cost-to-go") -> list[int] | None:
        """The cheapest path from node ``source`` to a goal node avoiding blocked edges (node ids), or None.

        ``heuristic``: ``"cost-to-go"`` (the warm start: the static roadmap's
        exact cost to the goal) or ``"distance"`` (the metric distance to the
        nearest goal configuration, a cold A*: for measurements). Both are
        admissible and consistent, so both return a cheapest path. The search
        is :func:`scara.planning.search.astar` from a virtual start joined to
        ``source`` to a virtual goal joined to every goal node, both at no
        cost, on the arcs of the unblocked edges.
        """
        if heuristic not in ("cost-to-go", "distance"):
            raise ValueError(f"heuristic must be 'cost-to-go' or 'distance', got {heuristic!r}")
        if heuristic not in self._h_padded:
            h = self.cost_to_go if heuristic == "cost-to-go" else self._distance_heuristic()
            # Slots n and n + 1, the virtual start's and goal's: astar asks the heuristic at the graph's nodes and
            # the virtual goal only (its 0 here), never at the virtual start, whose slot holds an unread 0.
            self._h_padded[heuristic] = np.concatenate([h, [0.0, 0.0]])
        h_all = self._h_padded[heuristic]
        arc_weight = self.adjacency.arc_weights(self.weight, ~self.blocked)
        route = astar(self.adjacency, arc_weight, [(int(source), 0.0)], [(g, 0.0) for g in self.goal_nodes],
                      lambda ids: h_all[ids])
        return None if route is None else route[1:-1]

    def connected(self, source: int) -> bool:
        """Does a path of unblocked edges join ``source`` to a goal node? (Connected components, compiled.)"""
        free = ~self.blocked
        n = len(self.states)
        graph = coo_matrix((np.ones(int(free.sum())), (self.edge_a[free], self.edge_b[free])), shape=(n, n))
        _, label = connected_components(graph, directed=False)
        return bool(np.any(label[self.goal_nodes] == label[source]))

    def _cost_to_go(self) -> np.ndarray:
        """(N,) each node's cheapest cost to any goal node over every edge (inf where none, everywhere if there is no
        goal node): :func:`scara.planning.search.cost_to_goal`, a virtual goal joined to every goal node at no cost,
        without its two virtual nodes."""
        goals = np.asarray(self.goal_nodes, dtype=np.int64)
        return cost_to_goal(self.adjacency, self.adjacency.arc_weights(self.weight), goals, np.zeros(len(goals)))[:-2]

    def _distance_heuristic(self) -> np.ndarray:
        if self._h_distance is None:
            self._h_distance = nearest_distance(self.metric, self.embedding, self.embedding[self.goal_nodes])
        return self._h_distance

    def near(self, node: int, count: int) -> list[int]:
        """Up to ``count`` nodes nearest to ``node`` whose straight edge from it the fixed map allows (roadmap edges
        first, then straight edges accepted by the roadmap's own exact or certified check, checked once and kept)."""
        if node not in self._near:
            _, idx = self.metric.knn(self.tree, self.embedding[node][None], count + 1)
            others = [int(v) for v in idx[0] if v != node]
            ok = self.static_edges.check(np.repeat(self.states[node][None], len(others), axis=0),
                                         self.states[others]).ok if others else []
            linked = self.neighbours(node)
            joined = set(linked)
            self._near[node] = linked + [v for v, good in zip(others, ok) if good and v not in joined]
        return self._near[node]


def _keep(states, names, mask):
    keep = np.flatnonzero(mask)
    return states[keep], tuple(names[i] for i in keep)


def _grown_box(obstacle, margin_m: float) -> tuple[float, float, float, float]:
    xmin, xmax, ymin, ymax = obstacle.bbox
    return xmin - margin_m, xmax + margin_m, ymin - margin_m, ymax + margin_m
