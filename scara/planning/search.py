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

*Restricted to the nodes that can matter.* Before the interpreted A* runs,
the compiled :func:`scipy.sparse.csgraph.dijkstra` gives every node's cost
from the start ``d_s`` and to the goal ``d_t``, and so the optimum
``C* = min_v d_s(v) + w(v, goal)``. The A* is then run on the nodes with
``d_s(v) + d_t(v) <= C* (1 + NEAR_REL) + NEAR_ABS`` alone
(:func:`near_shortest`). It returns the path it returns on the whole graph:

* every node of the path A* returns on the whole graph is kept (its cost is
  ``C*`` up to rounding, and it bounds ``d_s + d_t`` at each of its nodes);
* a node ``v`` whose queue entries decide anything is kept: the entry with
  which a node is expanded carries its cost from the start, and it is pushed
  by a neighbour ``u`` with ``d_s(u) + w(u, v) = d_s(v)`` up to rounding,
  so ``d_s(u) + d_t(u) <= d_s(u) + w(u, v) + d_t(v) = d_s(v) + d_t(v)``:
  the nodes on shortest paths push each other, and a dropped node ``u``
  pushes a kept node ``v`` only with a cost worse than ``d_s(v)`` by about
  ``NEAR_REL C*``, an entry that is never expanded (with a consistent
  heuristic a node's first expansion carries its least cost);
* dropping pushes and expansions changes the counters' values but not the
  order of the counters of the entries that remain, which is all the ties
  compare.

The margin ``NEAR_REL = 1e-9`` is six orders of magnitude above the
rounding of a path's cost (about ``1e-16`` per edge). The tests compare the
restricted search with the unrestricted one and with networkx's own
``astar_path`` on roadmaps of every metric, ties included.

**Dijkstra** (:func:`dijkstra`): the compiled one, for the references, the
online replanner's cost-to-go and the lazy planners' bounded search
(:func:`bounded_astar`).
"""

from __future__ import annotations

import dataclasses
import math
from heapq import heappop, heappush
from itertools import count

import numpy as np

#: :func:`near_shortest` keeps the nodes within this relative margin of the optimum [-] ...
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
        from scipy.sparse import csr_array  # scipy.sparse loads with the first search, not with `import scara`

        n = self.n_nodes
        return csr_array((arc_weight, self.indices, self.indptr), shape=(n, n))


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


def astar(adj: Adjacency, arc_weight: np.ndarray, start_links, goal_links, h) -> list[int] | None:
    """The cheapest path from the virtual start (id ``n``) to the virtual goal (id ``n + 1``), or None.

    ``start_links`` and ``goal_links``: ``[(node, weight), ...]``, the links
    of the start and of the goal, in the order they are tried. ``h(nodes)``
    gives the heuristic (an admissible, consistent estimate of the cost to
    the goal) at an array of node ids, ``n`` and ``n + 1`` included. The path
    returned starts with ``n`` and ends with ``n + 1``. The search is
    restricted to :func:`near_shortest`'s nodes (module docstring).
    """
    n = adj.n_nodes
    keep = near_shortest(adj, arc_weight, start_links, goal_links)
    if keep is None:
        return None
    ids = np.concatenate([keep, [n + 1]])
    return _astar(adj, arc_weight, start_links, goal_links, dict(zip(ids.tolist(), h(ids).tolist())))


def near_shortest(adj: Adjacency, arc_weight: np.ndarray, start_links, goal_links) -> np.ndarray | None:
    """The nodes ``v`` with ``d_s(v) + d_t(v) <= C* (1 + NEAR_REL) + NEAR_ABS`` (module docstring), or None if the
    goal cannot be reached. ``d_s`` and ``d_t`` come from one compiled Dijkstra run from each virtual end."""
    from scipy.sparse import csr_array
    from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

    n = adj.n_nodes
    s_node, s_w = _links(start_links)
    g_node, g_w = _links(goal_links)
    if not len(s_node) or not len(g_node):
        return None
    # Two more rows: the start's arcs to its links, and the goal's to its links (run backwards from the goal).
    indptr = np.concatenate([adj.indptr, adj.indptr[-1] + np.array([len(s_node), len(s_node) + len(g_node)])])
    indices = np.concatenate([adj.indices, s_node.astype(np.int32), g_node.astype(np.int32)])
    weight = np.concatenate([arc_weight, s_w, g_w])
    graph = csr_array((weight, indices, indptr), shape=(n + 2, n + 2))
    d_s, d_t = csgraph_dijkstra(graph, directed=True, indices=[n, n + 1])
    best = float(np.min(d_s[g_node] + g_w))
    if not math.isfinite(best):
        return None
    return np.flatnonzero(d_s[:n] + d_t[:n] <= best * (1.0 + NEAR_REL) + NEAR_ABS)


def _links(links) -> tuple[np.ndarray, np.ndarray]:
    if not len(links):
        return np.empty(0, dtype=np.int64), np.empty(0)
    node, weight = zip(*links)
    return np.asarray(node, dtype=np.int64), np.asarray(weight, dtype=float)


def _astar(adj: Adjacency, arc_weight: np.ndarray, start_links, goal_links, h: dict) -> list[int] | None:
    """A* with networkx's steps (module docstring) over the nodes that ``h`` (a dict) holds.

    ``enqueued`` keeps the best cost queued so far per node; networkx keeps
    the heuristic beside it to call its heuristic function once per node,
    here a dictionary look-up that also tells whether the node is searched.
    """
    n = adj.n_nodes
    source, target = n, n + 1
    indptr, indices, weights = memoryview(adj.indptr), memoryview(adj.indices), memoryview(arc_weight)
    to_goal = dict(goal_links).get
    h_of = h.get
    push, pop = heappush, heappop
    c = count()
    queue: list = []
    enqueued: dict[int, float] = {}
    explored: dict[int, int | None] = {source: None}
    next(c)  # the start's own queue entry, in networkx's count
    for v, w in start_links:
        hv = h_of(v)
        if hv is None or (v in enqueued and enqueued[v] <= w):
            continue
        enqueued[v] = w
        push(queue, (w + hv, next(c), v, w, source))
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
            if v in enqueued:
                if enqueued[v] <= ncost:
                    continue
                hv = h[v]
            else:
                hv = h_of(v)
                if hv is None:
                    continue  # not a node of the search
            enqueued[v] = ncost
            push(queue, (ncost + hv, next(c), v, ncost, cur))
        w = to_goal(cur)
        if w is not None:
            ncost = dist + w
            if target in enqueued and enqueued[target] <= ncost:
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
