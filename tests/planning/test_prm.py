"""The PRM planner: determinism, roadmap structure, neighbours, and collision behaviour."""

import dataclasses
import gc
import json
import math
import subprocess
import sys
import weakref

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import scara
from scara.geometry.segments import segments_free
from scara.planning.hand.reference import shortest_path
from scara.planning.hand.space import CartesianSpace
from scara.planning.metrics import METRICS, MetricSpace
from scara.planning.prm import plan
from scara.planning.samplers import sample_free
from scara.planning.search import adjacency, astar
from scara.world.scenario import Bounds, Scenario

from planning_helpers import grown, path_collides, roadmap_of

CIRCLES = scara.load_scenario("circles")
SQUARES = scara.load_scenario("squares")


def test_same_seed_same_path_to_the_bit_in_another_process():
    r = plan(SQUARES, 300, seed=7)
    code = (
        "import scara, sys; from scara.planning.prm import plan; "
        "r = plan(scara.load_scenario('squares'), 300, seed=7); sys.stdout.write(r.path.tobytes().hex())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert r.found and out == r.path.tobytes().hex()
    again = plan(SQUARES, 300, seed=7)
    assert again.path.tobytes() == r.path.tobytes()
    assert plan(SQUARES, 300, seed=8).path.tobytes() != r.path.tobytes()


def test_generator_and_seed_give_the_same_result():
    a = plan(CIRCLES, 200, seed=3)
    b = plan(CIRCLES, 200, seed=np.random.default_rng(3))
    assert np.array_equal(a.path, b.path) and a.seed == 3 and b.seed is None


def test_batched_sampling_equals_one_at_a_time_rejection():
    """Pseudo-code lines 4-8: the kept points are the valid ones of the stream, in order."""
    space = CartesianSpace(CIRCLES)
    pts, drawn = sample_free(space, 50, np.random.default_rng(11))
    rng = np.random.default_rng(11)
    # The sampler draws batches from the same stream; replay it draw by draw.
    stream = space.lower + (space.upper - space.lower) * rng.random((drawn + 10_000, 2))
    valid = stream[CIRCLES.is_free(stream)]
    np.testing.assert_array_equal(pts, valid[:50])


@pytest.mark.parametrize("metric", ["euclidean", "arm-max"])
def test_nodes_are_the_samples_renumbered_so_that_neighbours_have_nearby_ids(metric):
    space = CartesianSpace(CIRCLES)
    rm = roadmap_of(CIRCLES, 2000, metric=metric, seed=4)
    drawn, _ = sample_free(space, 2000, np.random.default_rng(4))
    # The same point set, each point once: a permutation of the draws.
    draw_index = {p: i for i, p in enumerate(map(tuple, drawn.tolist()))}
    draw_id = np.array([draw_index[p] for p in map(tuple, rm.points.tolist())])
    assert np.array_equal(np.sort(draw_id), np.arange(2000))
    np.testing.assert_array_equal(drawn[draw_id], rm.points)
    assert np.array_equal(rm.draw_index, draw_id)  # the roadmap knows each node's place in the stream
    # Leaf order is for locality only: edges join far closer ids than in draw order.
    a, b = np.array(list(rm.graph.edges())).T
    assert 10 * np.median(np.abs(a - b)) < np.median(np.abs(draw_id[a] - draw_id[b]))


def test_roadmap_graph_structure():
    r = plan(SQUARES, 400, k=6, seed=1)
    g = r.roadmap.graph
    assert isinstance(g, nx.Graph) and g.number_of_nodes() == 400 == r.n_nodes
    assert r.n_edges == g.number_of_edges() > 0
    for i, data in g.nodes(data=True):
        assert np.array_equal(data["pos"], r.roadmap.points[i])
    with pytest.raises(ValueError, match="read-only"):
        g.nodes[0]["pos"][0] = 0.5  # a node's position cannot be changed behind the roadmap's back
    for u, v, w in g.edges(data="weight"):
        assert w == pytest.approx(math.dist(g.nodes[u]["pos"], g.nodes[v]["pos"]), abs=1e-15)


def _public_graph(rm):
    """The roadmap's graph as networkx's public API builds it: the nodes, then the accepted candidates in order."""
    c = rm.candidates
    ref = nx.Graph()
    ref.add_nodes_from(range(rm.n_nodes))
    ref.add_weighted_edges_from(zip(c.a[c.ok].tolist(), c.b[c.ok].tolist(), rm.weight[c.ok].tolist()))
    return ref


def _assert_same_graph(graph, ref, points):
    assert list(graph) == list(ref)
    assert {u: dict(nbrs) for u, nbrs in graph.adj.items()} == {u: dict(nbrs) for u, nbrs in ref.adj.items()}
    # The same neighbour order, so searches on either break ties identically.
    assert [list(graph.adj[u]) for u in graph] == [list(ref.adj[u]) for u in ref]
    assert np.array_equal(np.array([p for _, p in graph.nodes(data="pos")]).reshape(points.shape), points)


@pytest.mark.parametrize("planner", ["prm", "lazy-prm"])
@pytest.mark.parametrize("metric", METRICS)
def test_the_roadmap_graph_equals_the_public_networkx_construction(metric, planner):
    prm = grown(SQUARES, 600, seed=5, metric=metric, planner=planner)  # more than CPython's 257 shared small ints
    rm = prm.roadmap
    _assert_same_graph(rm.graph, _public_graph(rm), rm.points)
    c = rm.candidates
    assert np.all(c.a < c.b) and np.all(np.diff(c.keys) > 0)  # each pair once, sorted
    # The weights are the metric's distances between the nodes.
    emb = rm.metric.embed(rm.points)
    np.testing.assert_array_equal(rm.weight, rm.metric.distance(emb[c.a], emb[c.b]))
    if planner == "lazy-prm":
        assert rm.graph.number_of_edges() == len(c)  # nothing is known blocked before a query
        before = rm.graph
        prm.solve()
        assert np.any(c.checked) and not np.all(c.checked)
        assert rm.graph is not before  # built again: the query found edges blocked
        _assert_same_graph(rm.graph, _public_graph(rm), rm.points)
        assert rm.n_edges == rm.graph.number_of_edges() < len(c)
    else:
        assert np.all(c.checked) and rm.graph is rm.graph  # built once


def test_the_adjacency_lists_each_nodes_arcs_in_networkxs_order():
    """CSR arcs in the order networkx's add_edges_from fills each node's adjacency, for any edge order."""
    rng = np.random.default_rng(5)
    n = 600
    a = rng.integers(0, n, 3000)
    b = rng.integers(0, n, 3000)
    keep = a != b
    key = np.unique(np.minimum(a, b)[keep] * n + np.maximum(a, b)[keep])
    a, b = key // n, key % n
    shuffle = rng.permutation(len(a))  # any edge order, not only sorted
    flip = rng.random(len(a)) < 0.5  # either end first
    a, b = np.where(flip, b, a)[shuffle], np.where(flip, a, b)[shuffle]
    adj = adjacency(n, a, b)
    ref = nx.Graph()
    ref.add_nodes_from(range(n))
    ref.add_edges_from(zip(a.tolist(), b.tolist()))
    for u in range(n):
        arcs = slice(adj.indptr[u], adj.indptr[u + 1])
        assert adj.indices[arcs].tolist() == list(ref.adj[u])
        e = adj.arc_edge[arcs]
        assert np.all((a[e] == u) | (b[e] == u)) and np.array_equal(np.where(a[e] == u, b[e], a[e]), adj.indices[arcs])
    assert adj.n_nodes == n and adj.n_edges == len(a)
    pos = adj.edge_arcs()
    assert np.all(adj.arc_edge[pos] == np.arange(len(a))[:, None])


def _nx_astar(n, graph, start_links, goal_links, h):
    """networkx's astar_path on the public graph with a virtual start (id n) and goal (id n + 1).

    A directed copy, so that the virtual start is no node's neighbour and the goal comes after each node's roadmap
    neighbours, as the links are tried by the roadmap's search."""
    d = graph.to_directed()
    d.add_weighted_edges_from((n, v, w) for v, w in start_links)
    d.add_weighted_edges_from((v, n + 1, w) for v, w in goal_links)
    h_of = dict(enumerate(h.tolist())) | {n + 1: 0.0}
    try:
        return nx.astar_path(d, n, n + 1, heuristic=lambda u, _: h_of[u], weight="weight")
    except nx.NetworkXNoPath:
        return None


def _links(rm, states):
    """An end's links as the eager query makes them: each of its states' k nearest nodes, in order, whose edge is free
    (the exact segment test in the hand space, the problem's checker in the joint space); a node reached from several
    states keeps its first place and the cheapest weight (the first on a tie)."""
    sc = rm.problem.scenario
    links: dict[int, float] = {}
    for q in states:
        e = rm.metric.embed(q[None])
        _, near = rm.metric.knn(rm.tree, e, rm.k)
        near = near[0]
        ends = np.repeat(q[None], len(near), axis=0)
        if rm.problem.name == "hand":
            ok = segments_free(ends, rm.points[near], sc.obstacles, sc.arm)
        else:
            ok = rm.edges.check(ends, rm.points[near]).ok
        w = rm.metric.distance(e, rm.embedding[near])
        for v, wv, good in zip(near.tolist(), w.tolist(), ok.tolist()):
            if good and (v not in links or wv < links[v]):
                links[v] = wv
    return list(links.items())


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("space, scenario", [("hand", CIRCLES), ("hand", SQUARES), ("joint", CIRCLES)],
                         ids=["hand-circles", "hand-squares", "joint-circles"])
def test_the_query_path_is_networkxs_astar_path_ties_included(space, scenario, metric):
    prm = grown(scenario, 700 if space == "hand" else 400, seed=6, metric=metric, try_direct=False, space=space)
    rm = prm.roadmap
    graph = rm.graph
    rng = np.random.default_rng(3)
    cand = rng.uniform(0, 0.8, (400, 2))
    ends = [(scenario.start, scenario.goal)] + [tuple(p) for p in cand[scenario.is_free(cand)][:24].reshape(-1, 2, 2)]
    found = 0
    for start, goal in ends:
        try:
            starts, _ = rm.problem.end_states(start, "start")
            goals, _ = rm.problem.end_states(goal, "goal")
        except ValueError:  # a hand position that no configuration of the whole arm reaches freely
            continue
        r = prm.solve(start, goal)
        s_emb, g_emb = rm.metric.embed(starts), rm.metric.embed(goals)
        targets = np.vstack([rm.embedding, s_emb[:1]])
        h = np.min([rm.metric.distance(targets, g) for g in g_emb], axis=0)  # to the nearest goal state
        route = _nx_astar(rm.n_nodes, graph, _links(rm, starts), _links(rm, goals), h)
        assert r.found == (route is not None)
        if route is not None:
            found += 1
            assert r.node_path == route[1:-1]
    assert found >= 10


def _lattice(m: int, rng):
    """A unit-weight m x m grid graph, its edges in a random order and direction, 10 % of them blocked."""
    idx = np.arange(m * m).reshape(m, m)
    a = np.concatenate([idx[:, :-1].ravel(), idx[:-1, :].ravel()])
    b = np.concatenate([idx[:, 1:].ravel(), idx[1:, :].ravel()])
    order = rng.permutation(len(a))
    flip = rng.random(len(a)) < 0.5
    a, b = np.where(flip, b, a)[order], np.where(flip, a, b)[order]
    return a, b, rng.random(len(a)) < 0.1


@pytest.mark.parametrize("seed", range(4))
def test_astar_is_networkxs_on_graphs_full_of_ties(seed):
    """A grid of unit edges has many shortest paths between two nodes: A* must pick networkx's, with a zero
    heuristic (Dijkstra's order) and with a consistent one (the grid distance to the nearest goal link)."""
    rng = np.random.default_rng(seed)
    m = 16
    n = m * m
    a, b, blocked = _lattice(m, rng)
    w = np.ones(len(a))
    graph = nx.Graph()
    graph.add_nodes_from(range(n))
    graph.add_weighted_edges_from(zip(a.tolist(), b.tolist(), w.tolist()))
    graph.remove_edges_from(zip(a[blocked].tolist(), b[blocked].tolist()))
    adj = adjacency(n, a, b)
    arc_weight = adj.arc_weights(w, ~blocked)  # an inf arc is not used, as a missing edge
    backwards = adjacency(n, a[::-1], b[::-1])  # the same graph, each node's arcs in another order
    back_weight = backwards.arc_weights(w[::-1], ~blocked[::-1])
    xy = np.stack(np.divmod(np.arange(n), m), axis=1)
    differs = 0
    for trial in range(12):
        start_links = [(int(v), float(rng.integers(1, 3))) for v in rng.choice(n, 3, replace=False)]
        goal_links = [(int(v), 1.0) for v in rng.choice(n, 3, replace=False)]
        if trial % 2:
            h = np.zeros(n + 1)
        else:
            goal_xy = xy[[v for v, _ in goal_links]]
            h = np.abs(xy[:, None] - goal_xy[None]).sum(axis=-1).min(axis=1).astype(float)
            h = np.append(h, 0.0)  # at the virtual start
        h_of = lambda ids: np.append(h, 0.0)[ids]  # noqa: E731  (and 0 at the virtual goal)
        route = astar(adj, arc_weight, start_links, goal_links, h_of)
        assert route == _nx_astar(n, graph, start_links, goal_links, h)
        differs += astar(backwards, back_weight, start_links, goal_links, h_of) != route
    assert differs > 0  # the ties are real: another arc order picks another of the shortest paths


def test_a_plan_leaves_no_reference_cycle_behind():
    # A cycle through the graph (networkx caches views that point back to it)
    # would keep each roadmap alive until a full collection, which then walks
    # every node: the benchmark's repeated plans paid up to 3 ms each for it.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        r = plan(CIRCLES, 200, seed=1)
        r.summary()
        alive = weakref.ref(r.roadmap.graph)
        del r
        assert alive() is None
    finally:
        if was_enabled:
            gc.enable()


@pytest.mark.parametrize("metric", METRICS)
def test_candidate_edges_are_the_k_nearest_by_brute_force(metric):
    rm = roadmap_of(SQUARES, 150, k=5, metric=metric, edge_check="nodes-only", seed=2)
    ms = MetricSpace(metric, SQUARES.arm)
    emb = ms.embed(rm.points)
    d = ms.distance(emb[:, None, :], emb[None, :, :])
    np.fill_diagonal(d, np.inf)
    near = np.argsort(d, axis=1, kind="stable")[:, :5]
    expected = {tuple(sorted((i, int(j)))) for i in range(150) for j in near[i]}
    assert {tuple(sorted(e)) for e in rm.graph.edges()} == expected
    for u, v, w in rm.graph.edges(data="weight"):
        assert w == pytest.approx(d[u, v], rel=1e-12)


def test_arm_metrics_are_what_eqs_10_11_say():
    ms10, ms11 = MetricSpace("arm-sum", CIRCLES.arm), MetricSpace("arm-max", CIRCLES.arm)
    p, q = np.array([[0.1, 0.5]]), np.array([[0.3, 0.65]])
    arm = CIRCLES.arm
    from scara.model.arm import elbow_position

    e_p = elbow_position(scara.inverse_kinematics(p, arm), arm)
    e_q = elbow_position(scara.inverse_kinematics(q, arm), arm)
    de, dh = np.linalg.norm(e_p - e_q), np.linalg.norm(p - q)
    assert ms10.distance(ms10.embed(p), ms10.embed(q))[0] == pytest.approx(math.hypot(de, dh), rel=1e-14)
    assert ms11.distance(ms11.embed(p), ms11.embed(q))[0] == pytest.approx(max(de, dh), rel=1e-14)


@pytest.mark.parametrize("metric", METRICS)
def test_metric_distances_equal_scipys_on_any_leading_shape(metric):
    from scipy.spatial.distance import cdist

    rng = np.random.default_rng(8)
    ms = MetricSpace(metric, CIRCLES.arm)
    d = 4 if metric.startswith("arm") else 2
    a, b = rng.uniform(-1, 1, (3, 40, d)), rng.uniform(-1, 1, (3, 40, d))
    if metric == "arm-max":  # eq. (11): the larger of the elbow's and the hand's displacement
        ref = np.maximum(np.linalg.norm(a[..., :2] - b[..., :2], axis=-1), np.linalg.norm(a[..., 2:] - b[..., 2:], axis=-1))
    else:
        name = "chebyshev" if metric == "chebyshev" else "euclidean"
        ref = np.array([np.diag(cdist(x, y, name)) for x, y in zip(a, b)])
    np.testing.assert_allclose(ms.distance(a, b), ref, rtol=1e-15, atol=0)
    # The same, to the bit, as numpy's reductions along the last axis.
    diff = a - b
    plain = {"euclidean": lambda: np.sqrt(np.sum(diff * diff, axis=-1)), "chebyshev": lambda: np.max(np.abs(diff), axis=-1)}
    plain["arm-sum"] = plain["euclidean"]
    if metric in plain:  # eq. (11) is no reduction: two hypots
        np.testing.assert_array_equal(ms.distance(a, b), plain[metric]())
    # One point against many: each row as if alone.
    q = b[0, 0]
    expected = [[ms.distance(row[None], q[None])[0] for row in block] for block in a]
    np.testing.assert_array_equal(ms.distance(a, q), expected)


def test_one_roadmap_serves_many_queries_and_is_left_unchanged():
    prm = grown(CIRCLES, 500, seed=0)
    rm = prm.roadmap
    nodes, edges = rm.n_nodes, rm.n_edges
    a = prm.solve(CIRCLES.start, CIRCLES.goal)
    b = prm.solve(CIRCLES.goal, CIRCLES.start)
    c = prm.solve((0.35, 0.75), (0.45, 0.05))
    assert np.array_equal(prm.solve().path, a.path)  # the scenario's query by default
    assert a.found and b.found and c.found
    assert (rm.n_nodes, rm.n_edges) == (nodes, edges)
    assert b.length_m == pytest.approx(a.length_m, rel=1e-12)  # undirected
    assert np.array_equal(c.path[0], [0.35, 0.75]) and np.array_equal(c.path[-1], [0.45, 0.05])


def test_query_rejects_an_invalid_start():
    prm = grown(CIRCLES, 50, seed=0)
    with pytest.raises(ValueError, match="start"):
        prm.solve((0.3, 0.4), CIRCLES.goal)


@pytest.mark.parametrize(
    "kwargs, fragment",
    [({"n": 0}, "n must be a positive integer"), ({"n": 2.5}, "n must be"), ({"k": -1}, "k must be"),
     ({"metric": "manhattan"}, "unknown metric"), ({"sampler": "sobol"}, "unknown sampler"),
     ({"edge_check": "fuzzy"}, "unknown edge check"), ({"edge_check": "discrete", "step": 0.0}, "positive step")],
)
def test_bad_settings_raise(kwargs, fragment):
    args = {"n": 10} | kwargs
    with pytest.raises(ValueError, match=fragment):
        plan(CIRCLES, **args)


def walled_scenario() -> Scenario:
    """A map whose goal is enclosed by a wall: no path exists."""
    arm = dataclasses.replace(scara.PAPER_ARM, l1_m=5.0, l2_m=4.99, base_xy_m=(0.5, -9.0))  # reach irrelevant
    ring = tuple(scara.Rectangle(c, s) for c, s in [((0.7, 0.5), (0.02, 0.6)), ((0.85, 0.79), (0.3, 0.02)),
                                                    ((0.85, 0.21), (0.3, 0.02))])
    return Scenario("walled", "goal boxed in by walls and the bounds", Bounds(0, 1, 0, 1), (0.2, 0.5), (0.9, 0.5),
                    arm, "far away", ring)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_tiny_roadmaps(n):
    open_map = dataclasses.replace(walled_scenario(), name="open", obstacles=())
    r = plan(open_map, n, k=10, seed=0, try_direct=False)
    assert r.n_nodes == n and r.n_edges == n * (n - 1) // 2  # k >= n: everything joins everything
    assert r.found and np.array_equal(r.path[[0, -1]], [open_map.start, open_map.goal])
    assert 3 <= len(r.path) <= n + 2  # without the direct edge, start and goal join the roadmap, never each other
    assert r.length_m == pytest.approx(np.sum(np.hypot(*np.diff(r.path, axis=0).T)), rel=1e-12)
    assert r.length_m >= math.dist(open_map.start, open_map.goal)
    # With it (the default), the straight line on a map without obstacles.
    d = plan(open_map, n, k=10, seed=0)
    assert d.found and d.direct and d.node_path == [] and np.array_equal(d.path, [open_map.start, open_map.goal])
    assert d.length_m == math.dist(open_map.start, open_map.goal) == d.cost


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("scenario", [CIRCLES, SQUARES], ids=["circles", "squares"])
def test_a_star_cost_equals_scipy_dijkstra_on_the_same_roadmap(scenario, metric):
    """Whatever the node numbering and ties, the cost is the roadmap's shortest."""
    import scipy.sparse.csgraph

    prm = grown(scenario, 700, metric=metric, seed=6)
    rm = prm.roadmap
    r = prm.solve(scenario.start, scenario.goal)
    # The query's rule, written out again: the k nearest nodes under the metric, exact edge checks.
    n, ends = len(rm.points), np.array([scenario.start, scenario.goal])
    ends_emb = rm.metric.embed(ends)
    _, near = rm.metric.knn(rm.tree, ends_emb, rm.k)
    rows, cols, weights = [], [], []
    for u, v, w in rm.graph.edges(data="weight"):
        rows.append(u), cols.append(v), weights.append(w)
    for end in range(2):
        ok = segments_free(np.repeat(ends[end : end + 1], len(near[end]), axis=0), rm.points[near[end]],
                           scenario.obstacles, scenario.arm)
        for v in near[end][ok]:
            rows.append(n + end), cols.append(v), weights.append(rm.metric.distance(ends_emb[end], rm.embedding[v]))
    from scipy.sparse import coo_array

    graph = coo_array((weights, (rows, cols)), shape=(n + 2, n + 2))
    best = scipy.sparse.csgraph.dijkstra(graph, directed=False, indices=n)[n + 1]
    assert r.found and r.cost == pytest.approx(best, rel=1e-12)


def test_no_path_when_the_goal_is_walled_off():
    sc = walled_scenario()
    assert np.all(scara.is_reachable(np.array([sc.start, sc.goal]), sc.arm))
    r = plan(sc, 400, seed=0)
    assert not r.found and r.length_m == math.inf and r.path.shape == (0, 2) and r.node_path == []
    assert r.summary()["found"] is False and r.summary()["path_length_m"] is None


# ---- collisions: exact never, nodes-only and coarse discrete sometimes ---------------------------
# Notebook 2 counts them over 100 seeds (results/collision_rates.csv); here the first 30, planned directly.

SEEDS = range(30)


@pytest.fixture(scope="module")
def collision_counts():
    """Colliding paths over 30 seeds for each map, n and edge check (checked by dense points)."""
    counts = {}
    for sc in (CIRCLES, SQUARES):
        for n in (100, 1000):
            for mode, step in (("exact", 0.01), ("nodes-only", 0.01), ("discrete", 0.05)):
                found = colliding = shorter = 0
                for seed in SEEDS:
                    r = plan(sc, n, seed=seed, edge_check=mode, step=step if mode == "discrete" else None,
                             try_direct=False)  # the paper's setting
                    if r.found:
                        found += 1
                        colliding += path_collides(sc, r.path)
                        shorter += r.length_m < shortest_path(sc).length_m - 1e-12
                counts[sc.name, n, mode] = (found, colliding, shorter)
    return counts


@pytest.mark.parametrize("name", ["circles", "squares"])
@pytest.mark.parametrize("n", [100, 1000])
def test_exact_edges_never_give_a_colliding_path(collision_counts, name, n):
    found, colliding, shorter = collision_counts[name, n, "exact"]
    assert found >= 20  # a path most of the time (squares at n = 100: 26 of 30)
    assert colliding == 0 and shorter == 0


# Every case but one: the 5 cm check on the circles map at n = 100 collides in 3 of notebook 2's 100 seeds, none of
# these 30 (it catches most long edges through the circles; notebook 2 asserts its count).
@pytest.mark.parametrize("name, n, mode", [(name, n, mode) for name in ("circles", "squares") for n in (100, 1000)
                                           for mode in ("nodes-only", "discrete")
                                           if (name, n, mode) != ("circles", 100, "discrete")])
def test_unchecked_or_coarse_edges_give_colliding_paths_for_some_seeds(collision_counts, name, n, mode):
    found, colliding, shorter = collision_counts[name, n, mode]
    assert colliding >= 1, collision_counts
    assert shorter <= colliding  # shorter than the optimum implies a collision


# ---- random maps: exact mode is collision-free by an independent check ----------------------------

@st.composite
def random_maps(draw):
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    obstacles = []
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["circle", "rectangle", "polygon"]))
        c = tuple(rng.uniform(0.2, 0.8, 2))
        if kind == "circle":
            obstacles.append(scara.Circle(c, float(rng.uniform(0.03, 0.15))))
        elif kind == "rectangle":
            obstacles.append(scara.Rectangle(c, tuple(rng.uniform(0.03, 0.3, 2)), float(rng.uniform(0, 180))))
        else:
            m = int(rng.integers(4, 9))  # star-shaped about c: angle gaps below pi keep it simple
            ang = 2 * np.pi * (np.arange(m) + rng.uniform(0, 0.9, m)) / m
            rad = rng.uniform(0.03, 0.15, len(ang))
            obstacles.append(scara.Polygon(tuple(zip(c[0] + rad * np.cos(ang), c[1] + rad * np.sin(ang)))))
    base = (float(rng.uniform(0.3, 0.7)), float(rng.uniform(0.3, 0.7)))
    arm = scara.PAPER_ARM.at(base)
    arm = dataclasses.replace(arm, l1_m=0.45, l2_m=0.38)  # reaches 0.07 m to 0.83 m
    sc = Scenario("random", "", Bounds(0, 1, 0, 1), (0.0, 0.0), (0.0, 0.0), arm, "", tuple(obstacles))
    cand = rng.uniform(0, 1, (2000, 2))
    cand = cand[sc.is_free(cand)]
    if len(cand) < 2:
        return sc, None, None
    return sc, tuple(cand[0]), tuple(cand[-1])


@settings(max_examples=60, deadline=None)
@given(m=random_maps(), n=st.sampled_from([50, 200, 600]), seed=st.integers(0, 1000))
def test_exact_paths_on_random_maps_are_free_in_reach_and_not_shorter_than_optimal(m, n, seed):
    sc, start, goal = m
    if start is None:
        return
    r = plan(sc, n, seed=seed, start=start, goal=goal)
    if not r.found:
        return
    assert np.array_equal(r.path[0], start) and np.array_equal(r.path[-1], goal)
    assert not path_collides(sc, r.path)
    ref = shortest_path(dataclasses.replace(sc, start=start, goal=goal))
    assert ref.found and r.length_m >= ref.length_m - 1e-9


def test_summary_is_json_ready():
    s = plan(CIRCLES, 100, seed=0).summary()
    back = json.loads(json.dumps(s))
    assert back["found"] and len(back["path"]) >= 2 and back["roadmap_nodes"] == 100
