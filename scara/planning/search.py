"""Graph search on arrays: a roadmap's adjacency in CSR form, A* with a query's ends attached, and Dijkstra.

Every search of the package runs here, on a graph held as arrays (no
networkx): the PRM's queries, the lazy planners, the online replanner, the
exact references and the base studies.

**The adjacency** (:class:`Adjacency`, :func:`adjacency`). An undirected
graph of ``n`` nodes and ``E`` edges ``a[e] - b[e]`` as ``2 E`` arcs in CSR
form: the arcs out of node ``u`` are ``indptr[u] .. indptr[u + 1]``, to
``indices[i]``, of edge ``arc_edge[i]``. Each node's arcs come in the order
of the edges that join it, which is the order in which
:meth:`networkx.Graph.add_edges_from` fills a node's adjacency, so a search
that relaxes arcs in that order takes the same steps as one run on the
networkx graph built from the same edge list. Arc weights are a separate
array (``inf`` for an arc that may not be used), so a search can run with
edges blocked without rebuilding the adjacency.

**A*** (:func:`astar`; Hart, Nilsson and Raphael, "A formal basis for the
heuristic determination of minimum cost paths", IEEE Trans. Systems Science
and Cybernetics 4(2), 1968, doi:10.1109/TSSC.1968.300136). The query's
start and goal are two virtual nodes, ids ``n`` and ``n + 1``, joined to the
graph by lists of links. The steps are those of
:func:`networkx.astar_path` (networkx 3.6), so the same path comes out, ties
included: a heap of ``(f, counter, node, g, parent)``, the counter breaking
ties in the order of insertion, each node's arcs relaxed in adjacency order
and then the node's link to the goal, a node expanded again only if it is
popped with the cost it is queued with.

*Restricted to what can matter.* Before the interpreted A* runs, the
compiled :func:`scipy.sparse.csgraph.dijkstra` gives every node's cost to
the goal ``d_t`` (:func:`cost_to_goal`), and so the optimum
``C* = min over the start's links of w + d_t``. The A* then pushes no entry
of cost ``g`` for node ``v`` with ``g + d_t(v) > B = C* (1 + NEAR_REL) +
NEAR_ABS``: every path through such an entry is longer than the optimum by
more than the margin. It returns the path it returns without the bound:

* the entries that decide the answer are those with which the nodes of
  shortest paths are expanded, and the target's: each carries its node's
  least cost from the start ``d_s(v)`` (with a consistent heuristic a node's
  first expansion carries its least cost), and ``d_s(v) + d_t(v) = C*`` up
  to rounding, so none is dropped;
* a dropped entry, and every entry pushed through it, has ``g + d_t > B``
  (``d_t(v) <= w(v, x) + d_t(x)``): it is never the entry with which a node
  of a shortest path is expanded, and where it set a node's queued cost, a
  later entry it kept out has ``g + d_t > B`` too;
* dropping entries changes the counters' values but not the order of the
  counters of the entries that remain, which is all the ties compare.

The margin ``NEAR_REL = 1e-9`` is six orders of magnitude above the
rounding of a path's cost (about ``1e-16`` per edge). The tests compare the
bounded search with networkx's own ``astar_path`` on roadmaps of every
metric, ties included.

**Dijkstra** (:func:`dijkstra`): the compiled one, for the references, the
online replanner's cost-to-go and the lazy planners' search on reduced weights
(:func:`reduced_astar`).
"""

from __future__ import annotations

import dataclasses
import math
from heapq import heappop, heappush
from itertools import count

import numpy as np

#: :func:`astar` keeps the entries within this relative margin of the optimum [-] ...
NEAR_REL = 1e-9
#: ... plus this absolute one (in the metric's units), for an optimum of 0.
NEAR_ABS = 1e-12


@dataclasses.dataclass(frozen=True)
class Adjacency:
    """An undirected graph's arcs in CSR form (module docstring): ``indptr`` (n + 1,), ``indices``, ``arc_edge`` (2 E,)."""

    indptr: np.ndarray
    indices: np.ndarray
    arc_edge: np.ndarray

    @property
    def n_nodes(self) -> int:
        return len(self.indptr) - 1

    @property
    def n_edges(self) -> int:
        return len(self.arc_edge) // 2

    def arc_weights(self, edge_weight: np.ndarray, usable: np.ndarray | None = None) -> np.ndarray:
        """Each arc's weight: its edge's, or ``inf`` where ``usable`` (per edge) is False."""
        w = np.asarray(edge_weight, dtype=float)
        if usable is not None:
            w = np.where(usable, w, np.inf)
        return w[self.arc_edge]

    def edge_arcs(self) -> np.ndarray:
        """(E, 2) the positions of each edge's two arcs."""
        pos = np.empty((self.n_edges, 2), dtype=np.int64)
        order = np.argsort(self.arc_edge, kind="stable")
        pos.reshape(-1)[:] = order
        return pos

    def matrix(self, arc_weight: np.ndarray):
        """The arcs as a :class:`scipy.sparse.csr_array` of the given weights (explicit zeros are arcs too)."""
        return adj_matrix(arc_weight, self.indices, self.indptr, self.n_nodes)


def edge_keys(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``(min(u, v) << 32) | max(u, v)`` of each node pair (int64 ids): an undirected edge's key, the same both ways
    round; sorted keys find an edge from its two nodes by binary search."""
    u, v = np.asarray(u, dtype=np.int64), np.asarray(v, dtype=np.int64)
    return (np.minimum(u, v) << 32) | np.maximum(u, v)


def load_compiled() -> None:
    """Import scipy's sparse graphs now (0.1 s the first time), so that no timed phase of a plan pays for it."""
    import scipy.sparse.csgraph  # noqa: F401


def adjacency(n_nodes: int, a: np.ndarray, b: np.ndarray) -> Adjacency:
    """The edges ``a[e] - b[e]`` (``e`` in order) as an :class:`Adjacency` of ``n_nodes`` nodes.

    Arc ``2 e`` runs from ``a[e]`` to ``b[e]`` and arc ``2 e + 1`` back; one
    stable sort by the arcs' tails puts each node's arcs in the order of
    their edges.
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    tail = np.empty(2 * len(a), dtype=np.int64)
    head = np.empty(2 * len(a), dtype=np.int64)
    tail[0::2], tail[1::2] = a, b
    head[0::2], head[1::2] = b, a
    order = np.argsort(tail, kind="stable")
    indptr = np.zeros(n_nodes + 1, dtype=np.int64)
    np.cumsum(np.bincount(tail, minlength=n_nodes), out=indptr[1:])
    return Adjacency(indptr, head[order].astype(np.int32), order >> 1)


def astar(adj: Adjacency, arc_weight: np.ndarray, start_links, goal_links, h, lower=None) -> list[int] | None:
    """The cheapest path from the virtual start (id ``n``) to the virtual goal (id ``n + 1``), or None.

    ``start_links`` and ``goal_links``: ``[(node, weight), ...]``, the links
    of the start and of the goal, in the order they are tried. ``h(nodes)``
    gives the heuristic (an admissible, consistent estimate of the cost to
    the goal) at an array of node ids, ``n + 1`` included. ``lower(nodes)``,
    if given, a lower bound of each node's cost from the start (the metric
    distance from the nearest start state), only to pick the nodes whose
    heuristic is computed. The path returned starts with ``n`` and ends with
    ``n + 1``. The search runs on the nodes that can lie on a near-shortest
    path (module docstring).
    """
    n = adj.n_nodes
    s_node, s_w = _links(start_links)
    g_node, g_w = _links(goal_links)
    if not len(s_node) or not len(g_node):
        return None
    to_goal = cost_to_goal(adj, arc_weight, g_node, g_w)
    best = float(np.min(s_w + to_goal[s_node]))
    if not math.isfinite(best):
        return None
    bound = best * (1.0 + NEAR_REL) + NEAR_ABS
    reach = to_goal[:n] if lower is None else to_goal[:n] + lower(np.arange(n))
    # The nodes a search entry within the bound can reach, with room to spare for rounding (a superset).
    ids = np.concatenate([np.flatnonzero(reach <= bound * (1.0 + NEAR_REL)), [n + 1]])
    return _astar(adj, arc_weight, start_links, goal_links, dict(zip(ids.tolist(), h(ids).tolist())),
                  memoryview(to_goal), bound)


def cost_to_goal(adj: Adjacency, arc_weight: np.ndarray, goal_nodes: np.ndarray, goal_weight: np.ndarray) -> np.ndarray:
    """Each node's cost to the virtual goal (n + 2,): one compiled Dijkstra from it over the goal links and the arcs
    (the graph is undirected, so its arcs serve both ways); ``inf`` where it cannot be reached."""
    n = adj.n_nodes
    # One more row for the start (empty) and one for the goal: its arcs to the goal links.
    indptr = np.concatenate([adj.indptr, adj.indptr[-1] + np.array([0, len(goal_nodes)])])
    indices = np.concatenate([adj.indices, np.asarray(goal_nodes, dtype=np.int32)])
    weight = np.concatenate([arc_weight, goal_weight])
    return dijkstra(adj_matrix(weight, indices, indptr, n + 2), n + 1)


def adj_matrix(weight: np.ndarray, indices: np.ndarray, indptr: np.ndarray, size: int):
    """A :class:`scipy.sparse.csr_array` of CSR arrays (explicit zeros are arcs to csgraph)."""
    from scipy.sparse import csr_array  # scipy.sparse loads with the first search, not with `import scara`

    return csr_array((weight, indices, indptr), shape=(size, size))


def _links(links) -> tuple[np.ndarray, np.ndarray]:
    if not len(links):
        return np.empty(0, dtype=np.int64), np.empty(0)
    node, weight = zip(*links)
    return np.asarray(node, dtype=np.int64), np.asarray(weight, dtype=float)


def _astar(adj: Adjacency, arc_weight: np.ndarray, start_links, goal_links, h: dict, to_goal, bound: float):
    """A* with networkx's steps (module docstring), no entry pushed whose cost plus its node's cost to the goal
    exceeds ``bound``.

    ``h`` (a dict) holds the heuristic of every node such an entry can reach;
    ``to_goal``: each node's cost to the goal. ``enqueued`` keeps the best
    cost queued so far per node; networkx keeps the heuristic beside it to
    call its heuristic function once per node, here a dictionary look-up.
    """
    n = adj.n_nodes
    source, target = n, n + 1
    indptr, indices, weights = memoryview(adj.indptr), memoryview(adj.indices), memoryview(arc_weight)
    to_target = dict(goal_links).get
    push, pop = heappush, heappop
    c = count()
    queue: list = []
    enqueued: dict[int, float] = {}
    explored: dict[int, int | None] = {source: None}
    next(c)  # the start's own queue entry, in networkx's count
    for v, w in start_links:
        if w + to_goal[v] > bound or (v in enqueued and enqueued[v] <= w):
            continue
        enqueued[v] = w
        push(queue, (w + h[v], next(c), v, w, source))
    h_target = h[target]
    while queue:
        _, __, cur, dist, parent = pop(queue)
        if cur == target:
            path = [cur]
            node = parent
            while node is not None:
                path.append(node)
                node = explored[node]
            path.reverse()
            return path
        if cur in explored and enqueued[cur] < dist:
            continue  # a better path to it was queued after this one
        explored[cur] = parent
        lo, hi = indptr[cur], indptr[cur + 1]
        for v, w in zip(indices[lo:hi], weights[lo:hi]):
            ncost = dist + w
            if ncost + to_goal[v] > bound or (v in enqueued and enqueued[v] <= ncost):
                continue  # beyond every near-shortest path (or blocked: inf), or no better than queued
            enqueued[v] = ncost
            push(queue, (ncost + h[v], next(c), v, ncost, cur))
        w = to_target(cur)
        if w is not None:
            ncost = dist + w
            if ncost > bound or (target in enqueued and enqueued[target] <= ncost):
                continue
            enqueued[target] = ncost
            push(queue, (ncost + h_target, next(c), target, ncost, cur))
    return None


#: A bounded search that finds no path tries again with the bound this many times larger, at most
#: :data:`BOUND_TRIES` times (up to 1.8 times the first bound), then without a bound. A bound just
#: short of the cost settles few nodes (about 1 ms at n = 10 000, against 10 ms for the whole roadmap).
BOUND_GROWTH = 1.05
BOUND_TRIES = 12


def reduced_astar(graph, source: int, goal_node: np.ndarray, goal_weight: np.ndarray, goal_h: np.ndarray,
                  goal_ok: np.ndarray, bound: float):
    """A* as the compiled Dijkstra on reduced weights, from ``source`` to the best of several goal links.

    ``graph`` (a sparse matrix) holds the arc weights reduced by a consistent
    heuristic ``h``: ``w(u, v) - h(u) + h(v) >= 0``, on which Dijkstra's
    order is A*'s order on ``g + h`` (Hart, Nilsson and Raphael 1968). A goal
    link from node ``goal_node[j]`` costs ``goal_weight[j]`` and is usable
    where ``goal_ok[j]``; ``goal_h`` is ``h`` at its node. Its ``g + h`` is
    the node's reduced distance plus ``w - h``, never negative (``h`` is at
    most the distance to the goal), so every node whose reduced distance is
    below the best link's value has been settled when that value is within
    the search's ``limit``. The limit starts at ``bound`` and grows by
    :data:`BOUND_GROWTH` while no link is within it, at most
    :data:`BOUND_TRIES` times, then the search runs without one.

    Returns ``(predecessors, best goal link, its g + h)``, or ``best`` None if
    no goal link can be reached at all.
    """
    for attempt in range(BOUND_TRIES + 1):
        limit = bound if attempt < BOUND_TRIES else np.inf
        dist, pred = dijkstra(graph, source, predecessors=True, limit=limit)
        total = np.where(goal_ok, dist[goal_node] + goal_weight - goal_h, np.inf)
        best = int(np.argmin(total))
        value = float(total[best])
        if np.isfinite(value) and value <= limit:
            return pred, best, value
        if not np.isfinite(limit):
            return pred, None, np.inf
        bound = value * (1.0 + 1e-12) if np.isfinite(value) else bound * BOUND_GROWTH
    raise AssertionError("unreachable")  # the last attempt has no bound


def dijkstra(matrix, sources, *, directed: bool = True, predecessors: bool = False, min_only: bool = False,
             limit: float = np.inf):
    """:func:`scipy.sparse.csgraph.dijkstra` from ``sources`` on a sparse ``matrix`` (explicit zeros are arcs).

    Returns the distances (and the predecessors, and with ``min_only`` the
    source each node is reached from), as csgraph does.
    """
    from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

    return csgraph_dijkstra(matrix, directed=directed, indices=sources, return_predecessors=predecessors,
                            min_only=min_only, limit=limit)
