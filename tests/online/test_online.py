"""Online replanning (scara.online): the update, the search, passive safety, and the loop's record.

Every property is checked against a reference computed another way: the
update against a re-check of every edge without the index (and, in the hand
space, against shapely's distances); the certified joint re-check against
dense sampling of both links; the warm-started A* against networkx's
Dijkstra on the graph without the blocked edges; passive safety against a
dense resampling of every move the arm made, with shapely, at the obstacles'
true places at each instant.
"""

from __future__ import annotations

import dataclasses
import math

import joblib
import networkx as nx
import numpy as np
import pandas as pd
import pytest
import shapely
from hypothesis import given, settings, strategies as st
from shapely.geometry import LineString, Point

from scara.geometry.links import link_points
from scara.geometry.obstacles import Circle, Rectangle
from scara.online.dynamic import DynamicRoadmap
from scara.online.episodes import RING_M, frozen, random_crossings, sweeps_base
from scara.motion.scaling import quintic, quintic_durations, quintic_durations_per_axis
from scara.online.simulate import ONLINE_LIMITS, OnlineSettings, build_online, passive_safe, run_episode, simulate
from scara.world.moving import MovingObstacle
from scara.study.episodes import TIMING_COLUMNS, episode_table
from scara.paths import RESULTS
from scara.planning.prm import plan
from scara.replication import online
from scara.world.scenario import load_scenario
from shapely_oracle import obstacle_shape

TIMING = ["update_ms", "lookup_ms", "recheck_ms", "search_ms", "evade_ms"]


@pytest.fixture(scope="module")
def hand():
    static, dyn = build_online(load_scenario("circles"), "hand", 300, seed=1)
    return static, dyn


@pytest.fixture(scope="module")
def joint():
    static, dyn = build_online(load_scenario("circles"), "joint", 300, seed=1)
    return static, dyn


def _obstacles(draw_xy, radii):
    return [Circle(tuple(xy), r) for xy, r in zip(draw_xy, radii)]


obstacle_lists = st.lists(
    st.tuples(st.floats(-0.2, 1.0), st.floats(-0.2, 1.0), st.floats(0.02, 0.15), st.booleans()),
    min_size=1, max_size=3)


def _make(spec):
    """Circles, and rectangles where the flag says so (rotated 30 degrees: no axis-aligned shortcut)."""
    return [Rectangle((x, y), (2 * r, r), 30.0) if rect else Circle((x, y), r) for x, y, r, rect in spec]


# ---- the update: the index never misses an edge, and the re-check is exact ----------------------------------------


@settings(max_examples=40, deadline=None)
@given(spec=obstacle_lists, margin=st.floats(0.0, 0.2))
def test_hand_update_equals_every_edge_against_shapely(hand, spec, margin):
    _, dyn = hand
    obstacles = _make(spec)
    dyn.update(obstacles, margin)
    a, b = dyn.states[dyn.edge_a], dyn.states[dyn.edge_b]
    # shapely: the segment's distance to each obstacle's polygon (circles as fine polygons: within 1e-4 m)
    shapes = [obstacle_shape(ob) for ob in obstacles]
    d = np.array([min(LineString([p, q]).distance(s) for s in shapes) for p, q in zip(a, b)])
    clear_cut = np.abs(d - margin) > 2e-4  # away from the polygons' approximation of the circles
    assert np.array_equal(dyn.blocked[clear_cut], (d < margin)[clear_cut])
    # and every edge checked without the index, exactly: the index is conservative
    assert np.array_equal(dyn.blocked, ~dyn.edges_clear(a, b, obstacles, margin))


@settings(max_examples=15, deadline=None)
@given(spec=obstacle_lists, margin=st.floats(0.0, 0.1))
def test_joint_update_equals_every_edge_rechecked(joint, spec, margin):
    _, dyn = joint
    obstacles = _make(spec)
    dyn.update(obstacles, margin)
    a, b = dyn.states[dyn.edge_a], dyn.states[dyn.edge_b]
    assert np.array_equal(dyn.blocked, ~dyn.edges_clear(a, b, obstacles, margin))


def test_joint_recheck_never_accepts_what_dense_sampling_rejects(joint):
    """Certified: an accepted edge keeps both links at least the margin (plus link radius) from the obstacle."""
    _, dyn = joint
    rng = np.random.default_rng(3)
    arm = dyn.scenario.arm
    accepted = rejected = 0
    for _ in range(10):
        ob = Circle((float(rng.uniform(0.0, 0.8)), float(rng.uniform(0.0, 0.8))), float(rng.uniform(0.03, 0.12)))
        margin = float(rng.uniform(0.0, 0.08))
        ids = rng.choice(dyn.n_edges, 60, replace=False)
        qa, qb = dyn.states[dyn.edge_a[ids]], dyn.states[dyn.edge_b[ids]]
        ok = dyn.edges_clear(qa, qb, [ob], margin)
        t = np.linspace(0.0, 1.0, 401)
        centre = Point(ob.center)
        for i in np.flatnonzero(ok):
            q = qa[i] + t[:, None] * dyn.space.displacement(qa[i], qb[i])
            base, elbow, hand = link_points(q, arm)
            # the least distance of either link, at 401 instants, to the obstacle (shapely)
            links = np.concatenate([shapely.linestrings(np.stack([base, elbow], axis=1)),
                                    shapely.linestrings(np.stack([elbow, hand], axis=1))])
            dist = float(np.min(shapely.distance(links, centre))) - ob.radius  # shapely: segment to the centre
            assert dist >= margin + dyn.scenario.link_radius_m - 1e-3
        accepted += int(ok.sum())
        rejected += int((~ok).sum())
    assert accepted > 100 and rejected > 10  # both verdicts exercised


def _worst_case_clearance(dyn, qa, qb, duration_s, ob, v_bound, samples=401):
    """The least of ``d(arm at t, ob's present shape) - v_bound * t`` over the quintic move, at dense instants
    (shapely): positive means no obstacle that moves at most ``v_bound`` can meet the moving arm."""
    tau = np.linspace(0.0, 1.0, samples)
    s, _, _ = quintic(tau)
    delta = qb - qa if dyn.space.name == "hand" else dyn.space.displacement(qa, qb)
    q = qa + s[:, None] * delta
    shape = obstacle_shape(ob)
    if dyn.space.name == "hand":
        pts = shapely.points(q)
        d = np.where(shapely.contains(shape, pts), -1.0, shapely.distance(pts, shape))
    else:
        base, elbow, hand = link_points(q, dyn.scenario.arm)
        links = [shapely.linestrings(np.stack([u, w], axis=1)) for u, w in ((base, elbow), (elbow, hand))]
        d = np.minimum(*(shapely.distance(seg, shape) for seg in links)) - dyn.scenario.link_radius_m
    return float(np.min(d - v_bound * duration_s * tau))


def _worst_case_f(dyn, qa, qb, duration_s, obstacles, v_bound, samples=401):
    return min(_worst_case_clearance(dyn, qa, qb, duration_s, ob, v_bound, samples) for ob in obstacles)


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_passive_safety_never_accepts_what_the_worst_case_rejects(hand, joint, space):
    """Every accepted move keeps the arm, at every instant t, farther from each obstacle's present shape than
    v_bound * t (dense sampling, shapely), with one to three circles and rotated rectangles near the arm; and the
    time-resolved test accepts moves that the grown-edge test alone refuses."""
    _, dyn = hand if space == "hand" else joint
    rng = np.random.default_rng(11)
    accepted = rejected = only_timed = 0
    for _ in range(12):
        node = int(rng.integers(0, 300))
        here = dyn.states[node]
        targets = dyn.states[rng.choice(300, 40, replace=False)]
        tip = here if space == "hand" else link_points(here[None], dyn.scenario.arm)[2][0]
        spec = [(*(tip + rng.uniform(-0.12, 0.12, 2)), float(rng.uniform(0.02, 0.06)), bool(rng.integers(2)))
                for _ in range(int(rng.integers(1, 4)))]
        obstacles = _make(spec)
        v_bound = float(rng.uniform(0.1, 0.5))
        t_move = rng.uniform(0.15, 0.8, len(targets))
        ok = passive_safe(dyn, here, targets, t_move, obstacles, v_bound)
        grown = dyn.edges_clear(np.repeat(here[None], len(targets), axis=0), targets, obstacles, v_bound * t_move)
        for i in np.flatnonzero(ok):
            assert _worst_case_f(dyn, here, targets[i], t_move[i], obstacles, v_bound) > -1e-4
        accepted += int(ok.sum())
        rejected += int((~ok).sum())
        only_timed += int((ok & ~grown).sum())
    assert accepted > 50 and rejected > 50 and only_timed > 10  # every verdict exercised


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_passive_safety_is_certified_at_the_boundary(hand, joint, space):
    """Moves that pass a small circle at the edge of what is allowed. The circle is put beside the hand's path,
    at the distance (found by bisection) where the worst case f = clearance - v_bound t of the hand dips to
    ``dip``: a third of the time just below 0 (within 0.1 mm, where only the test's margin between its samples
    can refuse it), else up to 10 mm above. No accepted move may dip below 0 (4001 instants, shapely); and both
    refusals below 0 and acceptances occur."""
    _, dyn = hand if space == "hand" else joint
    rng = np.random.default_rng(23)
    tau = np.linspace(0.0, 1.0, 4001)
    s, _, _ = quintic(tau)
    accepted = refused_below = 0
    for _ in range(200):
        a, b = rng.choice(300, 2, replace=False)
        qa, qb = dyn.states[a], dyn.states[b]
        delta = qb - qa if space == "hand" else dyn.space.displacement(qa, qb)
        q = qa + s[:, None] * delta
        path = q if space == "hand" else link_points(q, dyn.scenario.arm)[2]
        k = int(rng.integers(400, 3600))
        velocity = np.gradient(path, axis=0)[k]
        if np.hypot(*velocity) < 1e-9:
            continue
        normal = np.array([-velocity[1], velocity[0]]) / np.hypot(*velocity) * rng.choice([-1.0, 1.0])
        duration, v_bound = float(rng.uniform(0.2, 0.8)), float(rng.uniform(0.1, 0.5))
        radius = float(rng.uniform(0.002, 0.01))
        dip = float(rng.uniform(-1e-4, 0.0) if rng.integers(3) == 0 else rng.uniform(0.0, 1e-2))

        def worst(gap):  # the hand's f, its least over the move, with the circle ``gap`` off the path at k
            centre = path[k] + normal * (radius + gap)
            return float(np.min(np.hypot(*(path - centre).T) - radius - v_bound * duration * tau))

        lo, hi = 0.0, 1.0
        for _ in range(50):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if worst(mid) < dip else (lo, mid)
        ob = Circle(tuple(path[k] + normal * (radius + hi)), radius)
        ok = bool(passive_safe(dyn, qa, qb[None], [duration], [ob], v_bound)[0])
        if ok:
            accepted += 1
            assert _worst_case_clearance(dyn, qa, qb, duration, ob, v_bound, samples=4001) > -2e-6
        elif dip < 0:
            refused_below += 1
    assert accepted > 10 and refused_below > 10


def test_an_erratic_obstacle_at_the_speed_bound_never_meets_the_moving_arm(hand):
    """Safety rests on the speed bound alone: a circle that roams the arm's own route, heading at the bound for a
    new random point near it every 0.25-0.5 s (so that it turns without warning and the extrapolation is wrong),
    never meets the arm in motion (dense shapely check of every move), though the arm often sets off near it."""
    static, dyn = hand
    dyn.update([], 0.0)  # the property tests before this one leave edges of the shared roadmap blocked
    base = load_scenario("circles")
    nodes = dyn.search(next(iter(dyn.start_names)))
    assert nodes is not None
    route = dyn.states[nodes]
    rng = np.random.default_rng(5)
    v = 0.3
    worst, moves, close = math.inf, 0, 0
    for trial in range(4):
        points, times = [route[len(route) // 2] + rng.uniform(-0.05, 0.05, 2)], [0.0]
        while times[-1] < 12.0:
            aim = route[int(rng.integers(len(route)))] + rng.uniform(-0.05, 0.05, 2)
            step = aim - points[-1]
            leg = float(rng.uniform(0.25, 0.5))
            length = min(np.hypot(*step), v * leg)  # at most the bound
            points.append(points[-1] + step / max(np.hypot(*step), 1e-12) * length)
            times.append(times[-1] + leg)
        m = MovingObstacle(Circle(tuple(points[0]), 0.06), "waypoints", times_s=tuple(times),
                           anchors_m=tuple(map(tuple, points)))
        ep = run_episode(dataclasses.replace(base, moving=(m,)), dyn, static,
                         OnlineSettings(max_time_s=12.0, speed_bound_mps=v))
        assert ep.summary()["contacts_moving"] == 0
        least, n = _dense_check(ep, 40)
        worst, moves = min(worst, least), moves + n
        at_start = ep.log.set_index(np.round(ep.log["t_s"] * 100).astype(int))["clearance_moving0_m"]
        close += sum(at_start[int(round(mv.t0_s * 100))] < 0.2 for mv in ep.moves)
    assert moves > 10 and worst > -1e-4
    # the circle is near when the arm sets off, 0.2 m: less than it can cover in a move of 0.67 s (a version
    # that accepts every move fails this test)
    assert close >= 5


def test_sweeps_base_agrees_with_dense_sampling_of_the_motion():
    """An obstacle over the base (grown by the link radius) at some instant in [0, t_max], sampled densely (shapely:
    the base moved back by the obstacle's displacement, against its shape at t = 0), against the closed form: both
    motion kinds, waypoints that start late or end after t_max, circles and rotated rectangles, a link radius.
    Cases within 2 mm of the boundary are left out; both verdicts must occur. The samples lie at most 0.5 mm of the
    obstacle's travel apart (its top speed over the time step), so the sampled least distance is within 0.25 mm of the
    true one, well inside the 2 mm left out."""
    whole = load_scenario("circles").for_whole_arm()
    base = np.array(whole.arm.base_xy_m)
    rng = np.random.default_rng(17)
    verdicts = []
    for _ in range(150):
        radius = float(rng.uniform(0.0, 0.03))
        sc0 = dataclasses.replace(whole, link_radius_m=radius)
        t_max = float(rng.uniform(1.0, 20.0))
        centre = base + rng.uniform(-0.6, 0.6, 2)
        ob = Rectangle(tuple(centre), (0.08, 0.04), float(rng.uniform(0, 90))) if rng.integers(2) else \
            Circle(tuple(centre), float(rng.uniform(0.02, 0.08)))
        if rng.integers(2):
            m = MovingObstacle(ob, "velocity", velocity_mps=tuple(rng.uniform(-0.3, 0.3, 2)))
        else:
            times = np.cumsum(rng.uniform(0.5, 8.0, int(rng.integers(2, 5))))
            times = times - times[0] + float(rng.uniform(0.0, 3.0))
            pts = centre + np.vstack([[0.0, 0.0], rng.uniform(-0.6, 0.6, (len(times) - 1, 2))])
            m = MovingObstacle(ob, "waypoints", times_s=tuple(times), anchors_m=tuple(map(tuple, pts)))
        t = np.linspace(0.0, t_max, max(2, math.ceil(m.max_speed_mps * t_max / 5e-4)) + 1)
        back = shapely.points(base - (m.anchor_at(t) - m.anchor_at(0.0)))
        shape = obstacle_shape(ob)
        d = np.where(shapely.contains(shape, back), -1.0, shapely.distance(back, shape))
        least = float(d.min())
        if abs(least - radius) < 2e-3:
            continue
        sc = dataclasses.replace(sc0, moving=(m,))
        assert sweeps_base(sc, t_max) == (least < radius)
        verdicts.append(least < radius)
    assert 10 <= sum(verdicts) <= len(verdicts) - 10


def test_update_frees_edges_the_obstacle_has_left(hand):
    _, dyn = hand
    dyn.update([Circle((0.1, 0.65), 0.1)], 0.05)
    before = dyn.blocked.copy()
    dyn.update([Circle((0.7, 0.1), 0.05)], 0.05)
    assert before.any() and not np.any(before & dyn.blocked & ~dyn.blocked)
    dyn.update([], 0.0)
    assert not dyn.blocked.any()


# ---- the search: warm-started A* returns a cheapest path of the blocked graph --------------------------------------


def _graph(dyn, unblocked=False):
    """The dynamic roadmap's edges as a networkx graph (the oracle), each with its weight; only the unblocked ones
    if asked."""
    g = nx.Graph()
    g.add_nodes_from(range(len(dyn.states)))
    keep = ~dyn.blocked if unblocked else np.ones(dyn.n_edges, dtype=bool)
    g.add_weighted_edges_from(zip(dyn.edge_a[keep].tolist(), dyn.edge_b[keep].tolist(), dyn.weight[keep].tolist()))
    return g


def _reference_cost(dyn, source):
    lengths = nx.single_source_dijkstra_path_length(_graph(dyn, unblocked=True), source)
    costs = [lengths[gl] for gl in dyn.goal_nodes if gl in lengths]
    return min(costs) if costs else math.inf


def _path_cost(dyn, path):
    g = _graph(dyn)
    return sum(g[u][v]["weight"] for u, v in zip(path[:-1], path[1:]))


@settings(max_examples=25, deadline=None)
@given(spec=obstacle_lists, margin=st.floats(0.0, 0.1), source=st.integers(0, 299))
def test_search_is_cheapest_on_the_blocked_graph(hand, spec, margin, source):
    _, dyn = hand
    dyn.update(_make(spec), margin)
    best = _reference_cost(dyn, source)
    for heuristic in ("cost-to-go", "distance"):
        path = dyn.search(source, heuristic)
        if math.isinf(best):
            assert path is None
            continue
        assert path[0] == source and path[-1] in dyn.goal_nodes
        assert not dyn.path_blocked(path)
        assert _path_cost(dyn, path) == pytest.approx(best, rel=1e-12, abs=1e-12)


def test_cost_to_go_is_dijkstra_from_the_goal(hand):
    _, dyn = hand
    lengths = nx.multi_source_dijkstra_path_length(_graph(dyn), set(dyn.goal_nodes))
    for node in range(0, len(dyn.states), 7):
        assert dyn.cost_to_go[node] == pytest.approx(lengths.get(node, math.inf), rel=1e-12)


def test_unblocked_search_finds_the_static_plans_cost(hand):
    static, dyn = hand
    dyn.update([], 0.0)
    start = next(s for s, name in dyn.start_names.items() if name == static.start_branch)
    path = dyn.search(start)
    assert _path_cost(dyn, path) == pytest.approx(static.cost, rel=1e-9)


# ---- the loop: passive safety, limits, the record ---------------------------------------------------------------


def _dense_check(episode, samples_per_move=200):
    """The least clearance to any moving obstacle over every move, densely resampled, by shapely: (min, moves)."""
    sc = episode.scenario
    arm = sc.arm
    least = math.inf
    for move in episode.moves:
        t = np.linspace(move.t0_s, move.t0_s + move.duration_s, samples_per_move)
        q = move.at(t)
        for m in sc.moving:
            for ti, qi in zip(t[1:-1], q[1:-1]):  # strictly inside the move: the arm is in motion
                shape = obstacle_shape(m.at(float(ti)))
                if episode.space == "hand":
                    d = shape.distance(Point(qi)) if not shape.contains(Point(qi)) else -1.0
                else:
                    base, elbow, hand = (p[0] for p in link_points(qi[None], arm))
                    d = min(LineString([base, elbow]).distance(shape), LineString([elbow, hand]).distance(shape))
                    d -= sc.link_radius_m
                least = min(least, d)
    return least, len(episode.moves)


@pytest.mark.parametrize("name", ["circles_crossing", "circles_parked"])
def test_hand_episode_never_moves_into_a_contact(name):
    ep = simulate(load_scenario(name), space="hand", n=500)
    s = ep.summary()
    assert s["contacts_moving"] == 0 and s["reached_goal"]
    least, moves = _dense_check(ep, 60)
    assert moves > 10 and least > -1e-4  # shapely's circles are polygons: within 1e-4 m


def test_random_episodes_are_passively_safe(hand):
    static, dyn = hand
    base = load_scenario("circles")
    worst = math.inf
    for seed in range(4):
        ep = run_episode(random_crossings(base, seed, 0.5), dyn, static)
        assert ep.summary()["contacts_moving"] == 0
        worst = min(worst, _dense_check(ep, 25)[0])
    assert worst > -1e-4


def test_joint_episode_never_moves_into_a_contact(joint):
    static, dyn = joint
    ep = run_episode(load_scenario("circles_crossing"), dyn, static, OnlineSettings(max_time_s=8.0))
    assert ep.summary()["contacts_moving"] == 0
    least, moves = _dense_check(ep, 25)
    assert moves > 3 and least > -1e-4


def test_the_per_tick_check_agrees_with_shapely():
    ep = simulate(load_scenario("circles_crossing"), space="hand", n=300, max_time_s=6.0)
    log = ep.log
    m = ep.scenario.moving[0]
    for t, x, y, c in zip(log.t_s[::7], log.x_m[::7], log.y_m[::7], log.clearance_moving0_m[::7]):
        shape = obstacle_shape(m.at(t))
        ref = -shape.exterior.distance(Point(x, y)) if shape.contains(Point(x, y)) else shape.distance(Point(x, y))
        assert c == pytest.approx(ref, abs=2e-4)


def test_moves_stay_within_the_arm_limits_and_rest_between():
    ep = simulate(load_scenario("circles_parked"), space="hand", n=300)
    v_max, a_max = ONLINE_LIMITS["hand"]
    for move in ep.moves:
        t = np.linspace(move.t0_s, move.t0_s + move.duration_s, 101)
        v, a = move.rates(t)
        assert np.max(np.hypot(*v.T)) <= v_max * (1 + 1e-9)
        assert np.max(np.hypot(*a.T)) <= a_max * (1 + 1e-9)
        assert np.allclose(v[[0, -1]], 0.0) and np.allclose(a[[0, -1]], 0.0)  # from rest to rest
    # one move after another, never two at once, each from where the last ended
    for before, after in zip(ep.moves[:-1], ep.moves[1:]):
        assert after.t0_s >= before.t0_s + before.duration_s - 1e-9
        assert np.allclose(after.qa, before.at(before.t0_s + before.duration_s))


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_quintic_durations_are_the_motion_codes_piece_times_bit_for_bit(hand, joint, space):
    """Many moves at once (``quintic_durations_s``), one at a time (``quintic_duration_s``) and the motion code's
    knot times of a one-piece path (:func:`scara.motion.scaling.quintic_durations`, per axis for the joints) give
    the same bits."""
    sp = (hand if space == "hand" else joint)[1].space
    rng = np.random.default_rng(3)
    span = 1.0 if space == "hand" else 4.0  # the joint space's moves wrap the short way round
    qa, qb = rng.uniform(-span, span, (500, 2)), rng.uniform(-span, span, (500, 2))
    qb[:5] = qa[:5]  # moves of length 0
    limits = ONLINE_LIMITS[space]
    many = sp.quintic_durations_s(qa, qb, *limits)
    assert many.shape == (500,) and many.dtype == np.float64
    if space == "hand":
        ref = [quintic_durations([np.hypot(*(b - a))], *limits)[1] for a, b in zip(qa, qb)]
    else:
        ref = [quintic_durations_per_axis(sp.displacement(a, b)[None], *limits)[1] for a, b in zip(qa, qb)]
    assert np.array(ref).tobytes() == many.tobytes()
    one = [sp.quintic_duration_s(a, b, *limits) for a, b in zip(qa, qb)]
    assert all(type(t) is float for t in one) and np.array(one).tobytes() == many.tobytes()
    assert np.all(many[:5] == 0.0) and np.all(many[5:] > 0.0)


def test_parked_obstacle_makes_the_arm_wait_and_says_why():
    ep = simulate(load_scenario("circles_parked"), space="hand", n=500)
    waits = [text for _, kind, text in ep.events if kind == "wait"]
    assert waits and all(text.startswith("waiting: ") for text in waits)
    log = ep.log
    waiting = log[log.state == "waiting"]
    assert len(waiting) > 50 and not waiting.moving.any()
    assert ep.summary()["time_to_goal_s"] > 4.667  # after the obstacle has left the goal


def test_frozen_obstacle_never_moves():
    sc = frozen(load_scenario("circles_crossing"))
    assert sc.obstacles_at(0.0) == sc.obstacles_at(5.0)
    assert sc.moving[0].max_speed_mps == 0.0


def test_no_moving_obstacle_follows_the_static_plan():
    sc = load_scenario("circles")
    ep = simulate(sc, space="hand", n=300)
    static = plan(sc, 300, seed=0)
    visited = [ep.moves[0].a] + [m.b for m in ep.moves]
    assert ep.reached_goal and ep.summary()["replans"] == 1  # the first search only
    assert np.allclose(ep.roadmap.states[visited], static.path)


def test_same_seed_same_bits():
    sc = random_crossings(load_scenario("squares"), 5, 0.5)
    one = simulate(sc, space="hand", n=300).log.drop(columns=TIMING)
    two = simulate(sc, space="hand", n=300).log.drop(columns=TIMING)
    assert one.equals(two)


def test_episode_table_does_not_depend_on_workers():
    kw = dict(maps=("circles",), speeds_mps=(0.5,), episodes=4, n=200,
              settings=OnlineSettings(max_time_s=10.0))
    one = episode_table(jobs=1, **kw).drop(columns=list(TIMING_COLUMNS))
    two = episode_table(jobs=2, **kw).drop(columns=list(TIMING_COLUMNS))
    assert len(one) == 4 and one.equals(two)
    # another set of seeds: episodes 2 and 3 again, the same rows
    later = episode_table(jobs=1, first=2, **(kw | {"episodes": 2})).drop(columns=list(TIMING_COLUMNS))
    assert later["episode"].tolist() == [2, 3] and later.equals(one.iloc[2:].reset_index(drop=True))


# ---- the committed episode tables of notebook 10 -------------------------------------------------------------------

#: The committed tables notebook 10 reads (scara.replication.online.episode_runs) and the arguments it asks for.
COMMITTED_TABLES = {
    "online_episodes": dict(episodes=online.EPISODES),
    "online_slow_arm_episodes": dict(speeds_mps=(0.3,), episodes=online.SLOW_EPISODES, settings=online.SLOW_ARM),
    "online_joint_episodes": dict(speeds_mps=(0.3,), episodes=online.JOINT_EPISODES, space="joint"),
}
#: The rows replanned from each table (30 in the hand space; an episode of the whole arm takes seconds), drawn at random
#: (this seed) among the table's episodes of at most its median number of ticks.
SAMPLE = {"online_episodes": 26, "online_slow_arm_episodes": 4, "online_joint_episodes": 2}
SAMPLE_SEED = 20261


@pytest.fixture(scope="module")
def committed_episodes():
    return {stem: pd.read_parquet(RESULTS / f"{stem}.parquet") for stem in COMMITTED_TABLES}


def test_the_committed_episode_tables_are_the_ones_the_notebook_asks_for(committed_episodes):
    for stem, table in committed_episodes.items():
        args = online.recorded_arguments(table)
        assert args == online.table_arguments(**COMMITTED_TABLES[stem]), stem
        rows = [(m, v, e) for m in args["maps"] for v in args["speeds_mps"]
                for e in range(args["first"], args["first"] + args["episodes"])]
        assert list(zip(table["map"], table["speed_max_mps"], table["episode"])) == rows, stem
        assert (table["space"] == args["space"]).all()


def _replanned(row, args) -> pd.DataFrame:
    """The row's episode run again: :func:`episode_table` of its table's recorded arguments, for that episode only."""
    return episode_table(maps=(row["map"],), speeds_mps=(row["speed_max_mps"],), episodes=1, first=int(row["episode"]),
                         space=args["space"], settings=OnlineSettings(**args["settings"]), n=args["n"],
                         seed=args["seed"])


def test_a_random_sample_of_the_committed_episodes_replans_to_the_same_bits(committed_episodes):
    """Notebook 10 reads these tables instead of running them: each sampled row, run again, is the same bits (but for
    the timings). If this fails the code has changed what an episode gives: delete results/online_*episodes.parquet
    and run make reproduce."""
    rng = np.random.default_rng(SAMPLE_SEED)
    picked = []
    for stem, table in committed_episodes.items():
        pool = table[table["ticks"] <= table["ticks"].median()]
        picked.append(pool.iloc[np.sort(rng.choice(len(pool), SAMPLE[stem], replace=False))].assign(stem=stem))
    sample = pd.concat(picked)
    args = {stem: online.recorded_arguments(t) for stem, t in committed_episodes.items()}
    again = joblib.Parallel(n_jobs=2)(joblib.delayed(_replanned)(row, args[row["stem"]]) for _, row in sample.iterrows())
    timings = list(TIMING_COLUMNS)
    pd.testing.assert_frame_equal(pd.concat(again, ignore_index=True).drop(columns=timings),
                                  sample.drop(columns=timings + ["stem"]).reset_index(drop=True), check_exact=True)


# ---- random episodes and settings ----------------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), vmax=st.floats(0.1, 1.0))
def test_random_crossings_start_outside_and_move_straight(seed, vmax):
    base = load_scenario("circles")
    sc = random_crossings(base, seed, vmax)
    assert sc.obstacles == base.obstacles and sc == random_crossings(base, seed, vmax)
    b = base.bounds
    centre = np.array([(b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2])
    box = shapely.box(b.xmin, b.ymin, b.xmax, b.ymax)
    for m in sc.moving:
        assert m.max_speed_mps <= vmax * (1 + 1e-12)
        assert np.isclose(np.linalg.norm(np.asarray(m.anchors_m[0]) - centre), RING_M)
        assert not obstacle_shape(m.at(0.0)).intersects(box)
        p = np.asarray(m.anchors_m)
        u, w = p[2] - p[0], np.asarray(m.anchor_at(m.times_s[1] + 1.0)) - p[0]
        cross = u[0] * w[1] - u[1] * w[0]
        assert abs(cross) < 1e-9  # on the straight line from the start to the end


@pytest.mark.parametrize("field, value", [("rate_hz", 0), ("rate_hz", math.nan), ("horizon_s", -1.0),
                                          ("speed_bound_mps", -0.1), ("max_time_s", math.inf), ("threat_s", True)])
def test_bad_settings_are_refused_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        OnlineSettings(**{field: value})


def test_a_roadmap_of_another_map_is_refused(hand):
    static, dyn = hand
    with pytest.raises(ValueError, match="fixed obstacles"):
        run_episode(load_scenario("squares"), dyn, static)


def test_dynamic_roadmap_joins_the_ends_like_the_query():
    sc = load_scenario("squares")
    static = plan(sc, 300, seed=4)
    dyn = DynamicRoadmap(static)
    assert len(dyn.start_nodes) == 1 and len(dyn.goal_nodes) == 1
    assert dataclasses.replace(sc).obstacles == dyn.scenario.obstacles
    # every edge of the roadmap graph is in the dynamic graph with the same weight
    graph = _graph(dyn)
    for u, v, w in static.roadmap.graph.edges(data="weight"):
        assert graph[u][v]["weight"] == w
