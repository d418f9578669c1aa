"""Lazy PRM and lazy PRM* (Bohlin and Kavraki 2000): check an edge only when a shortest path needs it.

Bohlin and Kavraki, "Path planning using lazy PRM", ICRA 2000,
doi:10.1109/ROBOT.2000.844107.

The roadmap is built as the eager planner builds it (the same samples, the
same candidate edges, :mod:`scara.planning.roadmap`), but no candidate is
checked: every one is assumed free. A query then

1. joins every valid start and goal configuration to its ``k`` nearest
   nodes, unchecked too;
2. finds a shortest path from any start configuration to any goal
   configuration over the edges not known to be blocked;
3. checks the path's edges not checked before, all at once, with the
   roadmap's edge checker; if all are free, that path is the answer;
   otherwise the blocked ones are marked and it searches again (2), until a
   free path is found or no path is left.

What a query learns of the roadmap's edges stays in the roadmap: a later
query does not check them again (:attr:`Candidates.checked`). The links of
the query's ends are the query's own.

**The same path as the eager twin.** The eager planner searches the graph
``G`` of the candidates that its checker accepts; the lazy one ends on a
path all of whose edges the same checker accepts, found as a shortest path
of a graph ``G'`` that holds every edge of ``G`` (only edges the checker
rejects are ever removed from ``G'``). A shortest path of ``G'`` that lies
in ``G`` is a shortest path of ``G``, so both planners return paths of the
same cost, and the same path unless two shortest paths tie.

**Several goals.** Each end configuration keeps its own links, and the goal
is the best of all the goal configurations' links that are not known to be
blocked: a blocked link of one configuration falls back to the others'
(OMPL's LazyPRM aims at its first goal only, ompl issue 776).

**Search.** A* with the metric distance to the nearest goal configuration
``h`` as heuristic, run as Dijkstra's algorithm on reduced weights
``w(u, v) - h(u) + h(v)`` (a consistent ``h`` makes them non-negative, and
Dijkstra's order on them is A*'s order on ``g + h``; Hart, Nilsson and
Raphael 1968), so that the compiled :func:`scipy.sparse.csgraph.dijkstra`
does the work. Its ``limit`` stops the search at a bound ``L`` on ``g + h``:
a path found within it that costs at most ``L`` is a shortest one; if none
is, ``L`` grows and the search runs again. Each lazy round starts from the
last round's cost (the cost only grows from round to round). The candidates
are held as one sparse matrix with both directions of every edge (built with
the roadmap), a blocked edge weighs ``inf``, and the networkx graph of the
roadmap (:attr:`LazyRoadmap.graph`, the candidates not known to be blocked)
is built only when asked for.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .interfaces import FREE
from .roadmap import Roadmap, graph_from_edges


class LazyRoadmap(Roadmap):
    """A roadmap whose candidate edges are checked only when a query's shortest path uses them.

    :attr:`candidates` holds what is known: ``checked`` says which edges were
    checked, ``ok`` is False for the edges found blocked (True for every
    other one, checked or not) and ``blocked_by`` names their obstacle.
    :attr:`matrix` is the search graph. :attr:`graph` (networkx) is built on
    demand from the candidates not known to be blocked.
    """

    @property
    def graph(self):
        known_blocked = int(np.count_nonzero(~self.candidates.ok))
        cached = self.__dict__.get("_graph_cache")
        if cached is None or cached[0] != known_blocked:
            c = self.candidates
            a, b = c.a[c.ok], c.b[c.ok]
            graph = graph_from_edges(self.points, a, b, self.metric.distance(self.embedding[a], self.embedding[b]))
            self.__dict__["_graph_cache"] = cached = (known_blocked, graph)
        return cached[1]

    @graph.setter
    def graph(self, value) -> None:  # the dataclass constructor sets it; a lazy roadmap builds its own
        if value is not None:
            raise ValueError("a lazy roadmap builds its graph from its candidates")


@dataclasses.dataclass(frozen=True)
class SearchMatrix:
    """Both directions of every candidate edge in CSR form: arc ``i`` runs from ``source[i]`` to ``indices[i]``.

    ``forward[e]`` and ``backward[e]`` are the arc positions of edge ``e``'s
    two directions; ``weight`` (arcs) the metric's lengths, ``inf`` once the
    edge is blocked; ``keys`` the edges' ``(a << 32) | b``, sorted (an edge's
    id from its two nodes by binary search).
    """

    indptr: np.ndarray
    indices: np.ndarray
    source: np.ndarray
    forward: np.ndarray
    backward: np.ndarray
    weight: np.ndarray
    keys: np.ndarray

    def block(self, edges: np.ndarray) -> None:
        self.weight[self.forward[edges]] = np.inf
        self.weight[self.backward[edges]] = np.inf


def search_matrix(n_nodes: int, a: np.ndarray, b: np.ndarray, weight: np.ndarray) -> SearchMatrix:
    """The candidates (sorted by ``(a, b)``, ``a < b``) as a :class:`SearchMatrix` on ``n_nodes`` nodes.

    Row ``r`` holds the arcs ``r -> a[e]`` of the edges with ``b[e] = r``
    first, then the arcs ``r -> b[e]`` of those with ``a[e] = r``: ``a`` is
    sorted already, so one stable sort of ``b`` places every arc.
    """
    e = len(a)
    n_back = np.bincount(b, minlength=n_nodes)
    n_fwd = np.bincount(a, minlength=n_nodes)
    indptr = np.zeros(n_nodes + 1, dtype=np.int64)
    np.cumsum(n_back + n_fwd, out=indptr[1:])
    fwd_first = np.cumsum(n_fwd) - n_fwd  # the first edge with a[e] = r
    forward = indptr[a] + n_back[a] + (np.arange(e) - fwd_first[a])
    by_b = np.argsort(b, kind="stable")
    back_first = np.cumsum(n_back) - n_back
    backward = np.empty(e, dtype=np.int64)
    backward[by_b] = indptr[b[by_b]] + (np.arange(e) - back_first[b[by_b]])
    indices = np.empty(2 * e, dtype=np.int32)
    indices[forward], indices[backward] = b, a
    source = np.repeat(np.arange(n_nodes, dtype=np.int32), np.diff(indptr))
    arc_weight = np.empty(2 * e)
    arc_weight[forward] = arc_weight[backward] = weight
    return SearchMatrix(indptr, indices, source, forward, backward, arc_weight, (a << 32) | b)


class _Links:
    """One side's links, from its end configurations to their nearest nodes: end index, node, weight, what is known."""

    def __init__(self, roadmap, emb: np.ndarray, k: int):
        _, idx = roadmap.metric.knn(roadmap.tree, emb, k)
        self.end = np.repeat(np.arange(len(emb)), idx.shape[1])
        self.node = idx.ravel().astype(np.int64)
        self.weight = roadmap.metric.distance(emb[self.end], roadmap.embedding[self.node])
        self.checked = np.zeros(len(self.end), dtype=bool)
        self.ok = np.ones(len(self.end), dtype=bool)


#: A search whose bound finds no path tries again with the bound this many times larger, at most
#: :data:`BOUND_TRIES` times (up to 1.8 times the first bound), then without a bound. A bound just
#: short of the cost settles few nodes (about 1 ms at n = 10 000, against 10 ms for the whole roadmap).
BOUND_GROWTH = 1.05
BOUND_TRIES = 12
#: The first round's bound on ``g + h``: this many times the heuristic at the start; a later round's:
#: this many times the last round's cost.
FIRST_BOUND = 1.1
NEXT_BOUND = 1.003


def lazy_search(roadmap: LazyRoadmap, edges, starts, goals, start_emb, goal_emb):
    """Search, check the path, repeat (see the module docstring).

    Returns ``((start index, inner node ids, goal index, cost) or None, searches)``:
    the result in the form of the eager :func:`scara.planning.prm._search`,
    and the number of searches run. ``edges`` is the (counting) edge checker.
    """
    from scipy.sparse import csr_matrix

    metric, cand, n, m = roadmap.metric, roadmap.candidates, roadmap.n_nodes, roadmap.matrix
    k = roadmap.neighbours.k_for(n)
    start_links, goal_links = _Links(roadmap, start_emb, k), _Links(roadmap, goal_emb, k)
    n_starts = len(starts)
    # The heuristic: distance to the nearest goal configuration, at every node and start configuration.
    targets = np.vstack([roadmap.embedding, start_emb])
    h = metric.distance(targets, goal_emb[0])
    for g in goal_emb[1:]:
        h = np.minimum(h, metric.distance(targets, g))

    # The search graph: the roadmap's arcs, then one row per start configuration (ids n ...), then a
    # source (id n + n_starts) with an arc to each start configuration; weights reduced by h.
    order = np.argsort(start_links.end, kind="stable")
    start_pos = np.empty(len(order), dtype=np.int64)  # each start link's arc position
    start_pos[order] = len(m.indices) + np.arange(len(order))
    counts = np.bincount(start_links.end, minlength=n_starts)
    size = n + n_starts + 1
    indptr = np.concatenate([m.indptr, m.indptr[-1] + np.cumsum(counts), [m.indptr[-1] + len(order) + n_starts]])
    indices = np.concatenate([m.indices, start_links.node[order].astype(np.int32),
                              np.arange(n, n + n_starts, dtype=np.int32)])
    reduced = np.empty(len(indices))
    arcs = len(m.indices)
    # >= 0 up to rounding; inf stays inf.
    np.maximum(m.weight - h[m.source] + h[m.indices], 0.0, out=reduced[:arcs])
    starts_of = np.repeat(np.arange(n, n + n_starts), counts)
    reduced[arcs:arcs + len(order)] = np.maximum(start_links.weight[order] - h[starts_of] + h[start_links.node[order]], 0.0)
    reduced[arcs + len(order):] = h[n:n + n_starts]  # the source's arcs: 0 - 0 + h(start configuration)
    graph = csr_matrix((reduced, indices, indptr), shape=(size, size))
    keys = m.keys
    points = roadmap.points
    goal_h = h[goal_links.node]

    searches = 0
    bound = FIRST_BOUND * float(np.min(h[n:]))
    while True:
        searches += 1
        pred, best, total = _bounded_search(graph, size - 1, goal_links, goal_h, bound)
        if best is None:
            return None, searches
        bound = NEXT_BOUND * total  # the next round's cost is at least this round's
        inner = [int(goal_links.node[best])]
        while pred[inner[-1]] < n:
            inner.append(int(pred[inner[-1]]))
        si = int(pred[inner[-1]]) - n
        inner.reverse()
        gj = int(goal_links.end[best])
        s_link = int(np.flatnonzero((start_links.end == si) & (start_links.node == inner[0]))[0])
        nodes = np.asarray(inner, dtype=np.int64)
        u, v = np.minimum(nodes[:-1], nodes[1:]), np.maximum(nodes[:-1], nodes[1:])
        path_edges = np.searchsorted(keys, (u << 32) | v)
        # Check what is not known yet: the roadmap edges, the start link, the goal link.
        unknown = path_edges[~cand.checked[path_edges]]
        a_states, b_states = [points[cand.a[unknown]]], [points[cand.b[unknown]]]
        check_start, check_goal = not start_links.checked[s_link], not goal_links.checked[best]
        if check_start:
            a_states.append(starts[si:si + 1])
            b_states.append(points[inner[0]:inner[0] + 1])
        if check_goal:
            a_states.append(goals[gj:gj + 1])
            b_states.append(points[inner[-1]:inner[-1] + 1])
        if not (len(unknown) or check_start or check_goal):
            emb = roadmap.embedding[inner]
            cost = (float(start_links.weight[s_link]) + float(np.sum(metric.distance(emb[1:], emb[:-1])))
                    + float(goal_links.weight[best]))
            return (si, inner, gj, cost), searches
        verdict = edges.check(np.vstack(a_states), np.vstack(b_states))
        ok = verdict.ok.tolist()
        cand.checked[unknown] = True
        cand.ok[unknown] = verdict.ok[:len(unknown)]
        cand.blocked_by[unknown] = verdict.blocked_by[:len(unknown)]
        blocked = unknown[~verdict.ok[:len(unknown)]]
        m.block(blocked)
        graph.data[m.forward[blocked]] = np.inf
        graph.data[m.backward[blocked]] = np.inf
        rest = ok[len(unknown):]
        if check_start:
            start_links.checked[s_link], start_links.ok[s_link] = True, rest.pop(0)
            if not start_links.ok[s_link]:
                graph.data[start_pos[s_link]] = np.inf
        if check_goal:
            goal_links.checked[best], goal_links.ok[best] = True, rest.pop(0)


def _bounded_search(graph, source: int, goal_links: _Links, goal_h: np.ndarray, bound: float):
    """A* (Dijkstra on reduced weights) from ``source`` with growing bounds on ``g + h``.

    Returns ``(predecessors, best goal link, its g + h)``, or ``best`` None if
    no goal link can be reached at all. A goal link's ``g + h`` is the
    reduced distance of its node plus ``w - h`` at the node, which is never
    negative (``h`` is the distance to the nearest goal configuration), so
    every node whose reduced distance is below the best link's value has
    been settled when that value is within the bound.
    """
    from scipy.sparse.csgraph import dijkstra

    for attempt in range(BOUND_TRIES + 1):
        limit = bound if attempt < BOUND_TRIES else np.inf
        dist, pred = dijkstra(graph, directed=True, indices=source, return_predecessors=True, limit=limit)
        total = np.where(goal_links.ok, dist[goal_links.node] + goal_links.weight - goal_h, np.inf)
        best = int(np.argmin(total))
        value = float(total[best])
        if np.isfinite(value) and value <= limit:
            return pred, best, value
        if not np.isfinite(limit):
            return pred, None, np.inf
        bound = value * (1.0 + 1e-12) if np.isfinite(value) else bound * BOUND_GROWTH
    raise AssertionError("unreachable")  # the last attempt has no bound


def unchecked_candidates(a: np.ndarray):
    """``(ok, blocked_by, checked)`` of candidates none of which is checked yet: all assumed free."""
    e = len(a)
    return np.ones(e, dtype=bool), np.full(e, FREE, dtype=np.int16), np.zeros(e, dtype=bool)
