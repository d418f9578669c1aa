"""A probabilistic roadmap held as arrays (PRM pseudo-code lines 1-16), and its networkx view.

Kavraki, Svestka, Latombe and Overmars, "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces", IEEE Trans. Robotics and
Automation 12(4), 1996, doi:10.1109/70.508439; the paper's pseudo-code is the
k-nearest variant of Spong et al. (2020).

**What a roadmap holds.** The nodes as one (n, d) array
(:attr:`Roadmap.points`); every candidate edge, each once, with the edge
checker's verdict and, for a rejected one, the obstacle that blocks it
(:class:`Candidates`); the candidates as a CSR adjacency with their lengths
under the metric (:attr:`Roadmap.adjacency`, :attr:`Roadmap.arc_weight`:
``inf`` for an edge known to be blocked), which every search reads
(:mod:`scara.planning.search`). :attr:`Roadmap.graph` is a
:class:`networkx.Graph` with the same nodes and the usable edges, built
through networkx's public API when it is first asked for: node ``i`` carries
``pos`` (a read-only row of :attr:`~Roadmap.points`, the form networkx's
layouts use), each edge its ``weight``.

**How one is built** (:func:`build`), from the samples in draw order:

1. the samples are numbered in a KD-tree's leaf order so that nearby nodes
   have nearby ids, for memory locality: the nodes, the edges and the
   shortest cost do not depend on it, but where several roadmap paths tie
   for the shortest (common under eq. (9)), the one the search returns does;
2. candidate pairs (lines 9-10): each node and its neighbour rule's ``k``
   nearest under the metric, as undirected pairs, each once
   (:mod:`scara.planning.neighbours`);
3. validate (lines 11-16): the edge checker, chosen once with the problem,
   judges every candidate (an eager planner), or none yet (a lazy one,
   :mod:`scara.planning.lazy`);
4. the CSR adjacency of the candidates, in the order of the sorted pairs.

**Growing.** A roadmap grown from ``n1`` to ``n2`` samples is built again
from all ``n2`` samples (the same stream: :class:`scara.planning.samplers.Stream`),
so that its numbering, its candidates and so its paths are those of a
roadmap built at ``n2`` from the start; the verdicts it already has are
carried over by pair, and only the new candidates are checked. The edge
checkers judge each edge on its own, so carrying a verdict over gives the
bits a fresh check would.

Sizes are given by sample count and ``k``, never by wall time, so the same
seed gives the same roadmap on any machine.
"""

from __future__ import annotations

import dataclasses
import functools
import time

import numpy as np

from .interfaces import FREE
from .neighbours import candidate_pairs
from .search import Adjacency, adjacency, edge_keys


@dataclasses.dataclass(frozen=True)
class Candidates:
    """Every candidate edge of a roadmap, accepted or not.

    ``a``, ``b`` (E,) int64 node ids with ``a < b``, sorted by ``(a, b)``;
    ``ok`` (E,) bool, the edge checker's verdict; ``blocked_by`` (E,) int16,
    as in :class:`~scara.planning.interfaces.EdgeVerdict`; ``checked`` (E,)
    bool: which edges were checked. An eager roadmap checks every one; a lazy
    roadmap (:mod:`scara.planning.lazy`) checks edges as its queries need
    them: ``ok`` is then False only for the edges found blocked so far. The
    arrays are the roadmap's own: a lazy query updates them in place.
    """

    a: np.ndarray
    b: np.ndarray
    ok: np.ndarray
    blocked_by: np.ndarray
    checked: np.ndarray

    @property
    def n_accepted(self) -> int:
        return int(np.count_nonzero(self.ok))

    @functools.cached_property
    def keys(self) -> np.ndarray:
        """Each candidate's :func:`~scara.planning.search.edge_keys` (E,), sorted as the candidates are: an edge's id
        from its two nodes by binary search (:meth:`Roadmap.edge_ids`). Computed once (``a`` and ``b`` never change)."""
        return edge_keys(self.a, self.b)

    def __len__(self) -> int:
        return len(self.a)


class Roadmap:
    """A built roadmap (module docstring): the nodes, every candidate edge, their adjacency, and what a query needs.

    ``problem``: the :class:`~scara.planning.problem.Problem`; ``settings``:
    the :class:`~scara.planning.settings.PRMSettings` (``n`` the node count);
    ``draw_index`` (n,): each node's position in the sample stream;
    ``embedding`` (n, d'): the nodes under the metric, ``tree`` the KD-tree
    over it; ``neighbours``: the neighbour rule; ``n_drawn``: the draws up to
    the last sample; ``validity_checks`` and ``edges_checked``: what the
    sampler and the edge checker spent building it; ``seconds``: per phase.
    """

    def __init__(self, problem, settings, points, draw_index, embedding, tree, candidates: Candidates,
                 neighbours, *, seed, n_drawn: int, validity_checks: int, edges_checked: int, seconds: dict):
        self.problem, self.settings, self.neighbours = problem, settings, neighbours
        self.points, self.draw_index, self.embedding, self.tree = points, draw_index, embedding, tree
        self.candidates = candidates
        self.seed, self.n_drawn = seed, n_drawn
        self.validity_checks, self.edges_checked, self.seconds = validity_checks, edges_checked, seconds
        a, b = candidates.a, candidates.b
        #: (E,) each candidate's length under the metric.
        self.weight = problem.metric.distance(embedding[a], embedding[b])
        #: The candidates' arcs (:class:`~scara.planning.search.Adjacency`).
        self.adjacency: Adjacency = adjacency(len(points), a, b)
        #: (2 E,) each arc's weight, ``inf`` where its edge is known to be blocked.
        self.arc_weight = self.adjacency.arc_weights(self.weight, candidates.ok)
        self._edge_arcs = None
        self._graph = None
        self._graph_blocked = -1

    # ---- what the problem decides ----------------------------------------------------------

    @property
    def space(self):
        return self.problem.space

    @property
    def metric(self):
        return self.problem.metric

    @property
    def validity(self):
        return self.problem.validity

    @property
    def edges(self):
        return self.problem.edges

    # ---- sizes and look-ups ------------------------------------------------------------------

    @property
    def n_nodes(self) -> int:
        return len(self.points)

    @property
    def n_edges(self) -> int:
        """The edges a search may use: the accepted ones (not known to be blocked, in a lazy roadmap)."""
        return self.candidates.n_accepted

    @property
    def k(self) -> int:
        """The neighbour rule's count at this size (what each node and each query end asks the KD-tree for)."""
        return self.neighbours.k_for(self.n_nodes)

    @property
    def k_in_effect(self) -> int:
        """The neighbours each node actually tries: :attr:`k`, but at most ``n - 1`` (there are no more others)."""
        return max(0, min(self.k, self.n_nodes - 1))

    def edge_ids(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The candidate ids of the edges ``u[i] - v[i]`` (each must be a candidate)."""
        return np.searchsorted(self.candidates.keys, edge_keys(u, v))

    def learn(self, ids: np.ndarray, ok: np.ndarray, blocked_by: np.ndarray) -> None:
        """Record the verdicts of the candidates ``ids`` checked after building (a lazy query's)."""
        c = self.candidates
        c.checked[ids] = True
        c.ok[ids] = ok
        c.blocked_by[ids] = blocked_by
        self.arc_weight[self.arcs_of(ids[~np.asarray(ok, dtype=bool)])] = np.inf

    def arcs_of(self, ids: np.ndarray) -> np.ndarray:
        """The positions in :attr:`adjacency` of both arcs of each candidate ``ids``, (2 len(ids),)."""
        if self._edge_arcs is None:
            self._edge_arcs = self.adjacency.edge_arcs()
        return self._edge_arcs[ids].ravel()

    # ---- the networkx view -------------------------------------------------------------------

    @property
    def graph(self):
        """The roadmap as a :class:`networkx.Graph` (module docstring), built on first access and again after a
        lazy query has found more edges blocked."""
        blocked = len(self.candidates) - self.n_edges
        if self._graph is None or self._graph_blocked != blocked:
            import networkx as nx  # networkx loads with the first graph asked for, not with `import scara`

            c = self.candidates
            graph = nx.Graph()
            graph.add_nodes_from((i, {"pos": p}) for i, p in enumerate(read_only(self.points)))
            graph.add_weighted_edges_from(zip(c.a[c.ok].tolist(), c.b[c.ok].tolist(), self.weight[c.ok].tolist()))
            self._graph, self._graph_blocked = graph, blocked
        return self._graph


def read_only(points: np.ndarray) -> np.ndarray:
    """A read-only view of ``points``, whose rows are the nodes' ``pos``."""
    view = np.asarray(points, dtype=float).view()
    view.flags.writeable = False
    return view


def build(problem, settings, neighbours, samples: np.ndarray, *, check: bool, previous: Roadmap | None = None,
          seed=None, n_drawn: int, validity_checks: int, sample_s: float = 0.0) -> Roadmap:
    """The roadmap of ``samples`` (all of them, in draw order), stages 1-4 of the module docstring.

    ``check``: judge every candidate not judged before (eager) or none (lazy).
    ``previous``: a roadmap of the first samples, whose verdicts are carried
    over. ``n_drawn`` and ``validity_checks``: the sampler's counts;
    ``sample_s``: the time it took.
    """
    metric, edges = problem.metric, problem.edges
    t1 = time.perf_counter()
    emb = metric.embed(samples)
    leaf_order = metric.tree(emb).indices
    points, emb = samples[leaf_order], emb[leaf_order]
    tree = metric.tree(emb)
    a, b = candidate_pairs(metric, tree, emb, neighbours.k_for(len(points)))
    t2 = time.perf_counter()
    e = len(a)
    ok, blocked_by, checked = np.ones(e, dtype=bool), np.full(e, FREE, dtype=np.int16), np.zeros(e, dtype=bool)
    if previous is not None:
        _carry_over(previous, leaf_order, a, b, ok, blocked_by, checked)
    checks = 0
    if check:
        todo = np.flatnonzero(~checked)
        verdict = edges.check_indexed(points, a[todo], b[todo])
        ok[todo], blocked_by[todo], checked[todo] = verdict.ok, verdict.blocked_by, True
        checks = len(todo)
    t3 = time.perf_counter()
    edges_checked = checks + (previous.edges_checked if previous is not None else 0)
    roadmap = Roadmap(problem, settings, points, leaf_order, emb, tree, Candidates(a, b, ok, blocked_by, checked),
                      neighbours, seed=seed, n_drawn=n_drawn, validity_checks=validity_checks,
                      edges_checked=edges_checked, seconds={})
    t4 = time.perf_counter()
    roadmap.seconds = {"sample": sample_s, "neighbours": t2 - t1, "edge_check": t3 - t2, "graph": t4 - t3}
    return roadmap


def _carry_over(previous: Roadmap, leaf_order, a, b, ok, blocked_by, checked) -> None:
    """Copy the verdicts of ``previous``'s candidates into those of the new numbering (in place)."""
    new_id = np.empty(len(leaf_order), dtype=np.int64)
    new_id[leaf_order] = np.arange(len(leaf_order))
    old = previous.candidates
    old_keys = edge_keys(new_id[previous.draw_index[old.a]], new_id[previous.draw_index[old.b]])
    keys = edge_keys(a, b)
    pos = np.minimum(np.searchsorted(keys, old_keys), len(keys) - 1)
    found = (keys[pos] == old_keys) & old.checked if len(keys) else np.zeros(len(old_keys), dtype=bool)
    at = pos[found]
    ok[at], blocked_by[at], checked[at] = old.ok[found], old.blocked_by[found], True
