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
query does not check them again (:attr:`~scara.planning.roadmap.Candidates.checked`). The links of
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
(OMPL's LazyPRM aims at its first goal only).

**Search.** A* with the metric distance to the nearest goal configuration
``h`` as heuristic, run as Dijkstra's algorithm on reduced weights
(:func:`scara.planning.search.reduced_astar`) over the roadmap's CSR
adjacency of every candidate, in which a blocked edge weighs ``inf``. Each
lazy round starts from the last round's cost (the cost only grows from
round to round).
"""

from __future__ import annotations

import numpy as np

from .metrics import nearest_distance
from .search import adj_matrix, reduced_astar

#: The first round's bound on ``g + h``: this many times the heuristic at the start; a later round's:
#: this many times the last round's cost.
FIRST_BOUND = 1.1
NEXT_BOUND = 1.003


class _Links:
    """One side's links, from its end configurations to their nearest nodes: end index, node, weight, what is known."""

    def __init__(self, roadmap, emb: np.ndarray, k: int):
        _, idx = roadmap.metric.knn(roadmap.tree, emb, k)
        self.end = np.repeat(np.arange(len(emb)), idx.shape[1])
        self.node = idx.ravel().astype(np.int64)
        self.weight = roadmap.metric.distance(emb[self.end], roadmap.embedding[self.node])
        self.checked = np.zeros(len(self.end), dtype=bool)
        self.ok = np.ones(len(self.end), dtype=bool)


def lazy_search(roadmap, edges, starts, goals, start_emb, goal_emb):
    """Search, check the path, repeat (see the module docstring).

    Returns ``((start index, inner node ids, goal index, cost) or None, searches)``:
    the result in the form of the eager :func:`scara.planning.query.link_search`,
    and the number of searches run. ``edges`` is the (counting) edge checker.
    """
    metric, cand, n, adj = roadmap.metric, roadmap.candidates, roadmap.n_nodes, roadmap.adjacency
    start_links, goal_links = _Links(roadmap, start_emb, roadmap.k), _Links(roadmap, goal_emb, roadmap.k)
    n_starts = len(starts)
    # The heuristic: distance to the nearest goal configuration, at every node and start configuration.
    h = nearest_distance(metric, np.vstack([roadmap.embedding, start_emb]), goal_emb)

    # The search graph: the roadmap's arcs, then one row per start configuration (ids n ...), then a
    # source (id n + n_starts) with an arc to each start configuration; weights reduced by h.
    order = np.argsort(start_links.end, kind="stable")
    start_pos = np.empty(len(order), dtype=np.int64)  # each start link's arc position
    arcs = len(adj.indices)
    start_pos[order] = arcs + np.arange(len(order))
    counts = np.bincount(start_links.end, minlength=n_starts)
    size = n + n_starts + 1
    indptr = np.concatenate([adj.indptr, adj.indptr[-1] + np.cumsum(counts), [adj.indptr[-1] + len(order) + n_starts]])
    indices = np.concatenate([adj.indices, start_links.node[order].astype(np.int32),
                              np.arange(n, n + n_starts, dtype=np.int32)])
    reduced = np.empty(len(indices))
    tail = np.repeat(np.arange(n), np.diff(adj.indptr))
    # >= 0 up to rounding; inf stays inf.
    np.maximum(roadmap.arc_weight - h[tail] + h[adj.indices], 0.0, out=reduced[:arcs])
    starts_of = np.repeat(np.arange(n, n + n_starts), counts)
    reduced[arcs:arcs + len(order)] = np.maximum(start_links.weight[order] - h[starts_of] + h[start_links.node[order]], 0.0)
    reduced[arcs + len(order):] = h[n:n + n_starts]  # the source's arcs: 0 - 0 + h(start configuration)
    graph = adj_matrix(reduced, indices, indptr, size)
    points = roadmap.points
    goal_h = h[goal_links.node]

    searches = 0
    bound = FIRST_BOUND * float(np.min(h[n:]))
    while True:
        searches += 1
        pred, best, total = reduced_astar(graph, size - 1, goal_links.node, goal_links.weight, goal_h,
                                          goal_links.ok, bound)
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
        path_edges = roadmap.edge_ids(nodes[:-1], nodes[1:])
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
        roadmap.learn(unknown, verdict.ok[:len(unknown)], verdict.blocked_by[:len(unknown)])
        blocked = unknown[~verdict.ok[:len(unknown)]]
        graph.data[roadmap.arcs_of(blocked)] = np.inf
        rest = ok[len(unknown):]
        if check_start:
            start_links.checked[s_link], start_links.ok[s_link] = True, rest.pop(0)
            if not start_links.ok[s_link]:
                graph.data[start_pos[s_link]] = np.inf
        if check_goal:
            goal_links.checked[best], goal_links.ok[best] = True, rest.pop(0)
