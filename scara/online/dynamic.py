"""A dynamic roadmap: built once around the fixed obstacles, its edges re-checked against the moving ones.

Kallmann and Mataric, "Motion planning using dynamic roadmaps", ICRA 2004,
doi:10.1109/ROBOT.2004.1307521; Leven and Hutchinson, "A framework for
real-time path planning in changing environments", IJRR 21(12), 2002,
doi:10.1177/0278364902021012001.

* **Built once.** The roadmap of a static plan (:func:`scara.planning.prm.plan`
  on the fixed obstacles only), with the query's ends joined as the query
  joins them: each start and goal configuration to its ``k`` nearest nodes
  through the space's certified edge check, plus the direct start-goal edge
  where it is free. Every edge gets an id; the :mod:`scara.online.index`
  lists, per workspace cell, the ids of the edges whose geometry (the hand's
  segment, or both links swept along a joint edge) can enter the cell.
* **The update** (:meth:`DynamicRoadmap.update`): the moving obstacles'
  footprints, each inflated by ``margin_m`` (the distance an obstacle can
  travel within the planning horizon), are looked up in the index, and only
  the edges listed there are checked again, against the inflated obstacles
  alone: exactly in the hand space (the segment's distance to the obstacle,
  :func:`scara.geometry.links.capsules_blocker`), certified in the joint space
  (conservative advancement with the links' radius grown by the margin,
  :class:`scara.planning.joint_edges.CertifiedJointEdges`). Every other edge
  is clear of the inflated obstacles, so the blocked set is exact (hand) or
  certified (joint), never a guess.
* **The search** (:meth:`DynamicRoadmap.search`): A* over the roadmap graph
  without the blocked edges, *warm-started* with the static roadmap's
  cost-to-go: a backward Dijkstra from the goal, run once per roadmap, gives
  each node its exact cost to the goal when nothing moves. Blocking edges
  only removes paths, so that cost is an admissible and consistent
  heuristic for the blocked graph (it is exact where the blockage does not
  matter), and A* expands little beyond the path it returns. D* Lite
  (Koenig and Likhachev 2002) would reuse more between searches; it was not
  built, and the measurements in ``make bench`` say whether it is needed.
"""

from __future__ import annotations

import dataclasses
import math
import time
from heapq import heappop, heappush
from itertools import count

import networkx as nx
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from ..geometry.links import capsules_blocker, link_points, segments_distance
from ..geometry.obstacles import CONTACT_TOL_M
from ..planning.interfaces import FREE
from ..planning.joint_edges import CertifiedJointEdges
from ..planning.joint_validity import ArmValidity
from ..planning.prm import PlanResult
from .index import DEFAULT_CELL_M, EdgeIndex, arm_grid, hand_edge_index, hand_grid, joint_edge_index


#: The joint-space re-check's floor [m]: an edge along which a link comes this near an obstacle grown by the
#: margin is blocked (the certified check's own floor is 1e-5 m). Blocking a free edge is the only error a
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
    :attr:`edge_b` (E,) each edge's end nodes, and :attr:`graph` the
    :class:`networkx.Graph` whose edges carry ``weight`` (the metric length)
    and ``id``. :attr:`blocked` (E,) bool: blocked by a moving obstacle at
    the last :meth:`update`.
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
        ends = np.vstack([starts, goals])
        ends_ids = np.array(self.start_nodes + self.goal_nodes)
        k = roadmap.neighbours.k_for(n)
        _, idx = metric.knn(roadmap.tree, metric.embed(ends), k)
        ea = np.repeat(ends_ids, idx.shape[1])
        eb = idx.ravel()
        si, gj = np.repeat(self.start_nodes, len(goals)), np.tile(self.goal_nodes, len(starts))
        ea, eb = np.concatenate([ea, si]), np.concatenate([eb, gj])
        ok = roadmap.edges.check(self.states[ea], self.states[eb]).ok
        cand = roadmap.candidates
        a = np.concatenate([cand.a[cand.ok], ea[ok]])
        b = np.concatenate([cand.b[cand.ok], eb[ok]])
        self.edge_a, self.edge_b = a.astype(np.int64), b.astype(np.int64)
        weight = metric.distance(emb[a], emb[b])
        self.graph = nx.Graph()
        self.graph.add_nodes_from(range(len(self.states)))
        self.graph.add_edges_from((int(u), int(v), {"weight": float(w), "id": i})
                                  for i, (u, v, w) in enumerate(zip(a.tolist(), b.tolist(), weight.tolist())))
        self.n_edges = len(a)
        self.blocked = np.zeros(self.n_edges, dtype=bool)
        self.static_edges = roadmap.edges
        self.tree = metric.tree(emb)
        self._near: dict[int, list[int]] = {}
        self.cost_to_go = _cost_to_go(len(self.states), a, b, weight, self.goal_nodes)

        t0 = time.perf_counter()
        if space.name == "hand":
            self.index: EdgeIndex = hand_edge_index(self.states[a], self.states[b], hand_grid(sc, cell_m))
        else:
            self.index = joint_edge_index(space, self.states[a], self.states[b], arm_grid(sc, cell_m), sc.link_radius_m)
        self.index_build_s = time.perf_counter() - t0

    # ---- checks against moving obstacles ---------------------------------------------------

    def edges_clear(self, qa: np.ndarray, qb: np.ndarray, obstacles, margin_m) -> np.ndarray:
        """(N,) bool: the straight edges ``qa[i] -> qb[i]`` stay at least ``margin_m`` from every obstacle.

        ``margin_m``: one distance [m], or one per edge (N,). Hand space:
        exact (the segment's distance to each obstacle, closed form, is at
        least the margin). Joint space: certified, both links' capsules with
        their radius grown by the margin (the largest one, where each edge
        has its own: conservative).
        """
        qa, qb = np.atleast_2d(qa), np.atleast_2d(qb)
        if not len(obstacles) or len(qa) == 0:
            return np.ones(len(qa), dtype=bool)
        margin = np.broadcast_to(np.asarray(margin_m, dtype=float), (len(qa),))
        if self.space.name == "hand":
            ok = np.ones(len(qa), dtype=bool)
            for ob in obstacles:
                ok &= segments_distance(qa, qb, ob) >= margin - CONTACT_TOL_M
            # A distance of 0 (meeting the obstacle) passes a zero margin: there the exact segment test decides.
            bare = margin <= CONTACT_TOL_M
            if bare.any():
                ok[bare] &= capsules_blocker(qa[bare], qb[bare], obstacles, 0.0) == FREE
            return ok
        grown = dataclasses.replace(self.scenario, obstacles=tuple(obstacles),
                                    link_radius_m=self.scenario.link_radius_m + float(margin.max()))
        return CertifiedJointEdges(self.space, ArmValidity(grown), floor_m=RECHECK_FLOOR_M).check(qa, qb).ok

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

    def path_blocked(self, nodes: list[int]) -> bool:
        """Does any edge of the node path ``nodes`` carry the blocked flag?"""
        adj = self.graph._adj
        blocked = self.blocked
        return any(blocked[adj[u][v]["id"]] for u, v in zip(nodes[:-1], nodes[1:]))

    # ---- search ----------------------------------------------------------------------------

    def search(self, source: int, heuristic: str = "cost-to-go") -> list[int] | None:
        """The cheapest path from node ``source`` to a goal node avoiding blocked edges (node ids), or None.

        ``heuristic``: ``"cost-to-go"`` (the warm start: the static roadmap's
        exact cost to the goal) or ``"distance"`` (the metric distance to the
        nearest goal configuration, a cold A*: for measurements). Both are
        admissible and consistent, so both return a cheapest path.
        """
        if heuristic == "cost-to-go":
            h = self.cost_to_go
            if not math.isfinite(h[source]):
                return None
        elif heuristic == "distance":
            h = self._distance_heuristic()
        else:
            raise ValueError(f"heuristic must be 'cost-to-go' or 'distance', got {heuristic!r}")
        if not self.connected(source):
            return None
        return _astar(self.graph._adj, source, set(self.goal_nodes), h, self.blocked)

    def connected(self, source: int) -> bool:
        """Does a path of unblocked edges join ``source`` to a goal node? (Connected components in C: a search
        that finds nothing would visit every node it can reach, in Python.)"""
        free = ~self.blocked
        n = len(self.states)
        graph = coo_matrix((np.ones(int(free.sum())), (self.edge_a[free], self.edge_b[free])), shape=(n, n))
        _, label = connected_components(graph, directed=False)
        return bool(np.any(label[self.goal_nodes] == label[source]))

    def _distance_heuristic(self) -> list[float]:
        if not hasattr(self, "_h_distance"):
            emb = self.embedding
            h = np.min([self.metric.distance(emb, emb[g]) for g in self.goal_nodes], axis=0)
            self._h_distance = h.tolist()
        return self._h_distance

    def arm_points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Base, elbow and hand [m] of every node's state (joint space; computed once)."""
        if not hasattr(self, "_arm_points"):
            self._arm_points = link_points(self.states, self.space.arm)
        return self._arm_points

    def near(self, node: int, count: int) -> list[int]:
        """Up to ``count`` nodes nearest to ``node`` whose straight edge from it the fixed map allows (roadmap edges
        first, then straight edges accepted by the roadmap's own exact or certified check, checked once and kept)."""
        if node not in self._near:
            _, idx = self.metric.knn(self.tree, self.embedding[node][None], count + 1)
            others = [int(v) for v in idx[0] if v != node]
            ok = self.static_edges.check(np.repeat(self.states[node][None], len(others), axis=0),
                                         self.states[others]).ok if others else []
            linked = list(self.graph._adj[node])
            self._near[node] = linked + [v for v, good in zip(others, ok) if good and v not in self.graph._adj[node]]
        return self._near[node]

    # ---- geometry for pictures -------------------------------------------------------------

    def edge_hand_segments(self) -> tuple[np.ndarray, np.ndarray]:
        """Each edge's end points in the map plane [m] (the hand's positions at its end configurations)."""
        hand = self.space.hand_path(self.states)
        return hand[self.edge_a], hand[self.edge_b]


def _keep(states, names, mask):
    keep = np.flatnonzero(mask)
    return states[keep], tuple(names[i] for i in keep)


def _grown_box(obstacle, margin_m: float) -> tuple[float, float, float, float]:
    xmin, xmax, ymin, ymax = obstacle.bbox
    return xmin - margin_m, xmax + margin_m, ymin - margin_m, ymax + margin_m


def _cost_to_go(n_nodes: int, a, b, weight, goals: list[int]) -> list[float]:
    """Each node's cheapest cost to any goal node over the edges ``a``-``b`` (inf where none): a backward Dijkstra."""
    # csgraph drops explicit zeros, and an edge of length 0 joins equal states: keep it with the smallest positive length.
    w = np.maximum(np.asarray(weight, dtype=float), np.finfo(float).tiny)
    graph = coo_matrix((w, (a, b)), shape=(n_nodes, n_nodes)).tocsr()
    if not goals:
        return [math.inf] * n_nodes
    dist = dijkstra(graph, directed=False, indices=goals, min_only=True)
    return dist.tolist()


def _astar(adj, source: int, goals: set[int], h, blocked: np.ndarray) -> list[int] | None:
    """A* from ``source`` to the first goal node popped, skipping edges whose ``id`` is blocked; h a list by node id."""
    if source in goals:
        return [source]
    c = count()
    queue = [(h[source], next(c), source, 0.0, None)]
    best = {source: 0.0}
    parent: dict[int, int | None] = {}
    while queue:
        _, __, cur, g, par = heappop(queue)
        if cur in parent:
            continue
        parent[cur] = par
        if cur in goals:
            path = [cur]
            while parent[path[-1]] is not None:
                path.append(parent[path[-1]])
            return path[::-1]
        for v, data in adj[cur].items():
            if v in parent or blocked[data["id"]]:
                continue
            ng = g + data["weight"]
            if ng < best.get(v, math.inf):
                best[v] = ng
                heappush(queue, (ng + h[v], next(c), v, ng, cur))
    return None

