"""A* on a roadmap with a start and a goal attached, without touching the roadmap.

Hart, Nilsson and Raphael, "A formal basis for the heuristic determination
of minimum cost paths", IEEE Trans. Systems Science and Cybernetics 4(2),
1968, doi:10.1109/TSSC.1968.300136.

The query's start and goal are not roadmap nodes: they are two virtual
nodes, ids ``n`` and ``n + 1`` of a roadmap of ``n`` nodes, whose edges are
given as lists. The search reads the roadmap graph's adjacency and never
writes it, so a query leaves the roadmap as it found it and any number of
queries may run on one roadmap at once.

The steps are those of :func:`networkx.astar_path` (networkx 3.6), so the
same path comes out, ties included: a heap of ``(f, counter, node, g,
parent)``, the counter breaking ties in insertion order, each node's
neighbours relaxed in the order of its adjacency dict and then the goal's
virtual edge. It reads ``graph._adj``, the adjacency dict that networkx's own
shortest-path functions read; the weights are read directly from each edge's
``"weight"`` and the heuristic from a list, with no call per edge.
"""

from __future__ import annotations

from heapq import heappop, heappush
from itertools import count

import networkx as nx


def astar_with_ends(graph: nx.Graph, start_links, goal_links, h) -> list[int] | None:
    """The cheapest path from the virtual start to the virtual goal, as node ids, or None.

    ``graph`` has nodes ``0 .. n-1``; ``start_links`` and ``goal_links`` are
    ``[(node, weight), ...]``, the edges of the start (id ``n``) and of the
    goal (id ``n + 1``) in the order they are tried; ``h`` is a list indexed by
    node id up to ``n + 1``: an admissible, consistent estimate of the cost to
    the goal. The path returned starts with ``n`` and ends with ``n + 1``.

    ``enqueued`` keeps only the best cost found so far per node (networkx
    keeps the heuristic beside it, to call its heuristic function once per
    node; here it is a list look-up), which spares one tuple per relaxation.
    """
    adj = graph._adj
    source = len(adj)
    target = source + 1
    to_goal = dict(goal_links).get
    push, pop = heappush, heappop
    c = count()
    queue: list = []
    enqueued: dict[int, float] = {}
    explored: dict[int, int | None] = {source: None}
    next(c)  # the start's own queue entry, in networkx's count
    for v, w in start_links:
        if v in enqueued and enqueued[v] <= w:
            continue
        enqueued[v] = w
        push(queue, (w + h[v], next(c), v, w, source))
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
        for v, data in adj[cur].items():
            ncost = dist + data["weight"]
            if v in enqueued and enqueued[v] <= ncost:
                continue
            enqueued[v] = ncost
            push(queue, (ncost + h[v], next(c), v, ncost, cur))
        w = to_goal(cur)
        if w is not None:
            ncost = dist + w
            if target in enqueued and enqueued[target] <= ncost:
                continue
            enqueued[target] = ncost
            push(queue, (ncost + h[target], next(c), target, ncost, cur))
    return None
