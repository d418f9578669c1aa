"""PRM* and lazy PRM: the neighbour rule, and the lazy planners against their eager twins and an independent search.

The reference for the shortest roadmap path is networkx's own Dijkstra on
the eager roadmap's graph, with one node per valid end configuration joined
to its k nearest roadmap nodes through the exact (or certified) checker and
a super-source and super-sink: none of the planner's search code is used.
"""

import math

import networkx as nx
import numpy as np
import pytest

import scara
from scara.planning.neighbours import KStar
from scara.planning.prm import PLANNERS, LazyPRM, LazyPRMStar, PRMSettings, SettingsError, plan
from scara.world.generators import random_circles

from planning_helpers import grown, roadmap_of


def test_kstar_gives_ompls_numbers_in_two_dimensions():
    # k(n) = ceil(e (1 + 1/2) ln n): 19, 29, 38 at 100, 1000, 10 000 (OMPL's KStarStrategy).
    rule = KStar(2)
    assert [rule.k_for(n) for n in (100, 1000, 10_000)] == [19, 29, 38]
    assert [PRMSettings(n, planner="prm*").k_for(n, 2) for n in (100, 1000, 10_000)] == [19, 29, 38]
    assert PRMSettings(1000, k=7, planner="prm").k_for(1000, 2) == 7
    assert [roadmap_of(scara.load_scenario("circles"), n, planner=p).k for n, p in ((100, "prm*"), (300, "lazy-prm*"),
                                                                                    (100, "prm"))] == [19, 24, 10]


def test_prm_star_candidates_are_the_k_of_n_nearest_by_brute_force():
    sc = scara.load_scenario("circles")
    rm = roadmap_of(sc, 400, planner="prm*", seed=3)
    k = KStar(2).k_for(400)
    d = np.linalg.norm(rm.points[:, None] - rm.points[None], axis=2)
    np.fill_diagonal(d, np.inf)
    nearest = np.argsort(d, axis=1, kind="stable")[:, :k]
    expected = {(min(i, j), max(i, j)) for i in range(400) for j in nearest[i]}
    assert set(zip(rm.candidates.a.tolist(), rm.candidates.b.tolist())) == expected


def test_unknown_planner_is_a_settings_error_naming_it():
    with pytest.raises(SettingsError) as err:
        PRMSettings(100, planner="rrt")
    assert err.value.field == "planner" and "prm*" in str(err.value)


def reference_cost(sc, n, seed, planner, space="hand"):
    """The shortest roadmap path's cost by networkx's Dijkstra on the eager graph plus checked end links."""
    eager = "prm*" if planner.endswith("*") else "prm"
    rm = roadmap_of(sc, n, planner=eager, space=space, seed=seed)
    assert rm.edges.kind == ("exact" if space == "hand" else "certified")
    state_space = rm.space
    g = nx.Graph(rm.graph)
    k = rm.neighbours.k_for(rm.n_nodes)
    for side, value in (("s", sc.start), ("t", sc.goal)):
        states, _ = state_space.end_states(value, side)
        for i, q in enumerate(states):
            if not rm.validity.valid(q[None])[0]:
                continue
            emb = rm.metric.embed(q[None])
            _, idx = rm.metric.knn(rm.tree, emb, k)
            idx = idx.ravel()
            ok = rm.edges.check(np.repeat(q[None], len(idx), axis=0), rm.points[idx]).ok
            w = rm.metric.distance(emb, rm.embedding[idx])
            for v, good, wv in zip(idx.tolist(), ok.tolist(), w.tolist()):
                if good:
                    g.add_edge((side, i), v, weight=wv)
            g.add_edge(side, (side, i), weight=0.0)
    try:
        return nx.dijkstra_path_length(g, "s", "t")
    except (nx.NetworkXNoPath, nx.NodeNotFound):
        return math.inf


@pytest.mark.parametrize("space", ["hand", "joint"])
@pytest.mark.parametrize("twin", [("lazy-prm", "prm"), ("lazy-prm*", "prm*")])
def test_lazy_returns_its_eager_twins_path(space, twin):
    lazy, eager = twin
    for name in ("circles", "squares"):
        sc = scara.load_scenario(name)  # plan() stands the arm where the space plans it (the whole-arm base)
        for seed in range(3):
            e = plan(sc, 600, seed=seed, planner=eager, space=space, try_direct=False)
            z = plan(sc, 600, seed=seed, planner=lazy, space=space, try_direct=False)
            assert e.found and z.found  # 600 samples find a path on both paper maps, in both spaces
            assert abs(z.cost - e.cost) <= 1e-12 * e.cost
            assert abs(z.length_m - e.length_m) <= 1e-12 * e.length_m
            if z.node_path != e.node_path:  # only a tie may differ: the eager path is one of the lazy graph's too
                assert abs(z.cost - e.cost) <= 1e-12 * e.cost
            assert (z.start_branch, z.goal_branch) == (e.start_branch, e.goal_branch) or abs(z.cost - e.cost) <= 1e-12
            # Far fewer checks: the eager planner checks every candidate.
            assert z.edges_checked < e.edges_checked / 10
            assert z.roadmap.edges_checked == 0 and e.roadmap.edges_checked == len(e.roadmap.candidates)


@pytest.mark.parametrize("seed", range(6))
def test_lazy_cost_equals_an_independent_dijkstra_on_random_maps(seed):
    sc = random_circles(8, seed, 0.08)
    for planner in ("lazy-prm", "lazy-prm*"):
        z = plan(sc, 500, seed=seed, planner=planner, try_direct=False)
        ref = reference_cost(sc, 500, seed, planner)
        assert z.found == math.isfinite(ref)
        if z.found:
            assert abs(z.cost - ref) <= 1e-9 * ref
            # Every edge of the path was checked by the exact checker, and accepted.
            ok = z.roadmap.edges.check(z.path[:-1], z.path[1:]).ok
            assert ok.all()


def test_several_goal_configurations_are_all_tried_in_the_joint_space():
    """The joint space has two goal configurations; a planner that aimed at the first only would miss the best.

    The independent Dijkstra joins both and finds the cheapest; the lazy
    planner must match it on every seed (and the eager twin agrees).
    """
    sc = scara.load_scenario("squares")
    branches = set()
    for seed in range(4):
        z = plan(sc, 500, seed=seed, planner="lazy-prm", space="joint", try_direct=False)
        ref = reference_cost(sc, 500, seed, "lazy-prm", space="joint")
        assert z.found and abs(z.cost - ref) <= 1e-9 * ref
        branches.add(z.goal_branch)
    assert branches  # the branch taken is reported


def test_a_lazy_roadmap_remembers_what_it_checked():
    sc = scara.load_scenario("squares")
    prm = grown(sc, 1000, planner="lazy-prm*", try_direct=False, seed=1)
    assert isinstance(prm, LazyPRMStar) and isinstance(prm, LazyPRM) and not prm.eager
    rm = prm.roadmap
    assert not rm.candidates.checked.any() and rm.candidates.ok.all()  # nothing checked before a query
    first = prm.solve(sc.start, sc.goal)
    checked = rm.candidates.checked.copy()
    assert checked.any() and first.found
    again = prm.solve(sc.start, sc.goal)
    # No roadmap edge is checked twice: the second query checks only its own end links (at most one per side).
    assert np.array_equal(rm.candidates.checked, checked)
    assert again.edges_checked <= 2 and again.cost == first.cost
    # The networkx graph holds exactly the candidates not found blocked.
    c = rm.candidates
    assert {tuple(sorted(e)) for e in rm.graph.edges()} == set(zip(c.a[c.ok].tolist(), c.b[c.ok].tolist()))
    assert (~c.ok).sum() > 0 and not (~c.ok & ~c.checked).any()
    assert (c.blocked_by[~c.ok] >= 0).all()


def test_lazy_with_no_path_says_so_like_the_eager_planner():
    # Two walls meet the bounds: start and goal in separate free regions.
    import dataclasses

    from scara.geometry.obstacles import Rectangle

    sc = scara.load_scenario("circles")
    wall = Rectangle((0.25, 0.4), (0.02, 2.0))
    sc = dataclasses.replace(sc, obstacles=(wall,), start=(0.15, 0.4), goal=(0.35, 0.4))
    for planner in PLANNERS:
        r = plan(sc, 300, seed=0, planner=planner)
        assert not r.found and math.isinf(r.cost)
    z = plan(sc, 300, seed=0, planner="lazy-prm")
    assert z.searches >= 1 and z.edges_checked > 0


def test_cli_planner_option(capsys):
    from scara.cli import main

    assert main(["plan", "squares", "--n", "800", "--planner", "lazy-prm*", "--json"]) == 0
    import json

    s = json.loads(capsys.readouterr().out)
    assert s["planner"] == "lazy-prm*" and s["k_in_effect"] == KStar(2).k_for(800)
    assert 0 < s["edges_checked"] < s["roadmap_edges"] / 10
    assert s["ratio_to_optimal"] >= 1 - 1e-12


def test_a_path_through_one_roadmap_node():
    """Start and goal both linked to the same single node: no roadmap edge on the path (a lazy search once failed here)."""
    import dataclasses

    sc = dataclasses.replace(scara.load_scenario("circles"), obstacles=())
    for planner in ("lazy-prm", "prm"):
        r = plan(sc, 1, seed=0, planner=planner, try_direct=False, k=1)
        assert r.found == plan(sc, 1, seed=0, planner="prm", try_direct=False, k=1).found
    # With one node, a found path is start -> node -> goal.
    r = plan(sc, 1, seed=0, planner="lazy-prm", try_direct=False, k=1)
    assert not r.found or len(r.node_path) == 1
    found = [plan(sc, 1, seed=s, planner="lazy-prm", try_direct=False, k=1) for s in range(40)]
    assert any(f.found for f in found)
    for f in found:
        e = plan(sc, 1, seed=f.seed, planner="prm", try_direct=False, k=1)
        assert f.found == e.found and (not f.found or f.cost == e.cost)
