"""Joint-space planning of the whole arm, checked against independent oracles.

* shapely (GEOS) checks every found joint path, sampled densely edge by edge,
  with forward kinematics and interpolation written out here, not the
  package's geometry (and the path's cost and hand length, recomputed);
* the certified edge check is compared with dense sampling (10 000
  configurations per edge), and so is its per-node variant ``check_indexed``;
* the motion bound behind it is checked on sampled points of both links;
* wrap-around on the torus, and the long way round in a box of limits;
* the query's cost over several start and goal configurations equals a
  networkx shortest path over a graph built here (OMPL's LazyPRM aims at its
  first goal only; this planner must not), including a case where
  an accepted direct edge is not the cheapest and a roadmap path must win;
* the hand space is unchanged, and the errors are the documented ones.
"""

from __future__ import annotations

import dataclasses
import math

import networkx as nx
import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from scara.geometry.obstacles import Circle, Rectangle
from scara.planning.joint.edges import MIN_ADVANCE_M, motion_bounds
from scara.planning.joint.space import JointSpace
from scara.planning.joint.validity import ArmValidity, BaseInObstacleError
from scara.planning.prm import EndError, plan
from scara.world.scenario import load_scenario

BASE_SCENARIO = load_scenario("circles")
L1, L2 = BASE_SCENARIO.arm.l1_m, BASE_SCENARIO.arm.l2_m
TWO_PI = 2.0 * math.pi
ORIGIN = (0.0, 0.0)


# ---- independent helpers (nothing from scara.geometry) -------------------------------------

def wrap_angle(q):
    return (np.asarray(q, dtype=float) + math.pi) % TWO_PI - math.pi


def fk_points(q, base):
    """Base, elbow and hand positions for configurations q (N, 2), written out here."""
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    b = np.broadcast_to(np.asarray(base, dtype=float), (len(q), 2))
    elbow = b + L1 * np.stack([np.cos(q1), np.sin(q1)], axis=1)
    hand = elbow + L2 * np.stack([np.cos(q12), np.sin(q12)], axis=1)
    return b, elbow, hand


def own_displacement(a, b, periodic):
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    return wrap_angle(d) if periodic else d


def dense_edge(a, b, periodic, count):
    """``count`` configurations along the straight joint edge a -> b (the short way on the torus), ends included."""
    t = np.linspace(0.0, 1.0, count)
    q = np.asarray(a, dtype=float) + t[:, None] * own_displacement(a, b, periodic)
    return wrap_angle(q) if periodic else q


def rectangle_polygon(rect: Rectangle) -> shapely.Polygon:
    """The rectangle from its centre, size and rotation, computed here."""
    th = math.radians(rect.rotation_deg)
    u, v = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
    w, h = rect.size[0] / 2.0, rect.size[1] / 2.0
    c = np.asarray(rect.center)
    return shapely.Polygon([c - w * u - h * v, c + w * u - h * v, c + w * u + h * v, c - w * u + h * v])


def shapely_violations(scenario, q) -> list[str]:
    """What shapely finds wrong with configurations q (N, 2): each link against each obstacle."""
    base, elbow, hand = fk_points(q, scenario.arm.base_xy_m)
    rho = scenario.link_radius_m
    problems = []
    for name, p0, p1 in (("link 1", base, elbow), ("link 2", elbow, hand)):
        lines = shapely.linestrings(np.stack([p0, p1], axis=1))
        for i, ob in enumerate(scenario.obstacles):
            if ob.discs:  # a disc: GEOS's exact distance from its centre
                ((center, radius),) = ob.discs
                d = shapely.distance(shapely.Point(center), lines)
                bad = d < radius + rho - 1e-9
            else:
                poly = rectangle_polygon(ob)
                if rho == 0:
                    bad = shapely.relate_pattern(lines, poly, "T********")
                else:
                    bad = shapely.distance(lines, poly) < rho - 1e-9
            for j in np.flatnonzero(bad)[:3]:
                problems.append(f"{name} meets obstacles[{i}] at q = {tuple(np.asarray(q)[j])}")
    return problems


def scenario_with(obstacles, *, rho=0.0, limits=None, base=ORIGIN, start=(0.4, 0.3), goal=(-0.4, -0.3)):
    """The circles map's arm at ``base`` for the hand and the whole arm alike (no ``[base.whole_arm]`` of its own:
    the joint space would stand the arm there)."""
    return dataclasses.replace(BASE_SCENARIO, obstacles=tuple(obstacles), link_radius_m=rho, joint_limits_rad=limits,
                               arm=BASE_SCENARIO.arm.at(base), start=start, goal=goal, whole_arm_base_xy_m=None)


# ---- random maps ----------------------------------------------------------------------------

@st.composite
def obstacles_strategy(draw, rho):
    """2-5 circles and rotated rectangles, each clear of the base (at the origin) by 2 cm more than the link radius."""
    out = []
    for _ in range(draw(st.integers(2, 5))):
        phi = draw(st.floats(-math.pi, math.pi))
        if draw(st.booleans()):
            r = draw(st.floats(0.02, 0.12))
            d = draw(st.floats(r + rho + 0.02, 0.7))
            out.append(Circle((d * math.cos(phi), d * math.sin(phi)), r))
        else:
            w, h = draw(st.floats(0.02, 0.2)), draw(st.floats(0.02, 0.2))
            d = draw(st.floats(math.hypot(w, h) / 2 + rho + 0.02, 0.75))
            rot = draw(st.floats(0.0, 180.0))
            out.append(Rectangle((d * math.cos(phi), d * math.sin(phi)), (w, h), rot))
    return out


limits_strategy = st.tuples(st.tuples(st.floats(-math.pi, -0.5), st.floats(0.5, math.pi)),
                            st.tuples(st.floats(-math.pi, -0.8), st.floats(0.8, math.pi)))


def hand_point_strategy():
    return st.tuples(st.floats(0.1, 0.62), st.floats(-math.pi, math.pi)).map(
        lambda p: (p[0] * math.cos(p[1]), p[0] * math.sin(p[1])))


def has_valid_configuration(scenario, point) -> bool:
    states, _ = JointSpace(scenario).end_states(point, "point")
    return bool(ArmValidity(scenario).valid(states).any())


@st.composite
def planning_problems(draw):
    """A random map with a start and a goal that each have a valid configuration.

    An end drawn without one is replaced by a seeded random point that has one
    (rather than rejected: with joint limits most would be).
    """
    rho = draw(st.sampled_from([0.0, 0.01, 0.02]))
    limits = draw(limits_strategy) if draw(st.booleans()) else None
    sc = scenario_with(draw(obstacles_strategy(rho)), rho=rho, limits=limits)
    ends = []
    for _ in range(2):
        point = draw(hand_point_strategy())
        if not has_valid_configuration(sc, point):
            point = valid_hand_point(sc, np.random.default_rng(draw(st.integers(0, 2**16))))
        assume(point is not None)
        ends.append(point)
    return dataclasses.replace(sc, start=ends[0], goal=ends[1])


def random_map(rng: np.random.Generator, *, limits: bool, rho: float):
    """A seeded map of the same kind (for the tests that loop over maps rather than use hypothesis)."""
    obstacles = []
    for _ in range(int(rng.integers(2, 6))):
        phi = rng.uniform(-math.pi, math.pi)
        if rng.random() < 0.5:
            r = rng.uniform(0.03, 0.12)
            d = rng.uniform(r + rho + 0.02, 0.7)
            obstacles.append(Circle((d * math.cos(phi), d * math.sin(phi)), r))
        else:
            w, h = rng.uniform(0.02, 0.2, 2)
            d = rng.uniform(math.hypot(w, h) / 2 + rho + 0.02, 0.75)
            obstacles.append(Rectangle((d * math.cos(phi), d * math.sin(phi)), (w, h), rng.uniform(0, 180)))
    lim = None
    if limits:
        lim = ((rng.uniform(-math.pi, -1.0), rng.uniform(1.0, math.pi)), (rng.uniform(-math.pi, -0.8), rng.uniform(0.8, math.pi)))
    return scenario_with(obstacles, rho=rho, limits=lim)


def valid_hand_point(scenario, rng: np.random.Generator, tries: int = 500):
    """A random reachable hand position with at least one valid configuration, or None if ``tries`` draws find none."""
    for _ in range(tries):
        r, phi = rng.uniform(0.1, 0.64), rng.uniform(-math.pi, math.pi)
        p = (r * math.cos(phi), r * math.sin(phi))
        if has_valid_configuration(scenario, p):
            return p
    return None


# ---- 1. shapely oracle on found paths ---------------------------------------------------------

def check_path_with_shapely(scenario, result):
    periodic = scenario.joint_limits_rad is None
    path = result.path
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 2
    # The ends are inverse-kinematics configurations of start and goal (forward kinematics written out here).
    hand = fk_points(path[[0, -1]], scenario.arm.base_xy_m)[2]
    assert np.allclose(hand[0], scenario.start, rtol=0, atol=1e-9)
    assert np.allclose(hand[1], scenario.goal, rtol=0, atol=1e-9)
    # The cost under the metric and the hand's length, recomputed here.
    _, elbow, hand = fk_points(path, scenario.arm.base_xy_m)
    metric = result.roadmap.metric.name
    if metric == "euclidean":
        steps = np.linalg.norm(own_displacement(path[:-1], path[1:], periodic), axis=1)
    else:
        de, dh = np.linalg.norm(np.diff(elbow, axis=0), axis=1), np.linalg.norm(np.diff(hand, axis=0), axis=1)
        steps = np.hypot(de, dh) if metric == "arm-sum" else np.maximum(de, dh)
    assert result.cost == pytest.approx(float(np.sum(steps)), rel=1e-12, abs=1e-12)
    trace = np.vstack([fk_points(dense_edge(a, b, periodic, 2000), scenario.arm.base_xy_m)[2]
                       for a, b in zip(path[:-1], path[1:])])
    assert result.length_m == pytest.approx(float(np.sum(np.linalg.norm(np.diff(trace, axis=0), axis=1))), rel=1e-5)
    space = result.roadmap.space
    problems = []
    for a, b in zip(path[:-1], path[1:]):
        q = dense_edge(a, b, periodic, 256)
        # The package's interpolation is the same motion (the short way round on the torus).
        theirs = space.interpolate(np.tile(a, (256, 1)), np.tile(b, (256, 1)), np.linspace(0, 1, 256))
        assert np.allclose(wrap_angle(theirs - q), 0.0, atol=1e-12)
        if not periodic:
            lim = np.asarray(scenario.joint_limits_rad)
            assert np.all((q >= lim[:, 0] - 1e-12) & (q <= lim[:, 1] + 1e-12)), "the path leaves the joint limits"
        problems += shapely_violations(scenario, q)
    assert not problems, problems[:5]


@settings(max_examples=80, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.filter_too_much])
@given(scenario=planning_problems(), metric=st.sampled_from(["euclidean", "arm-sum", "arm-max"]),
       n=st.integers(200, 400), seed=st.integers(0, 2**16), try_direct=st.sampled_from([False, True, False]))
def test_found_joint_paths_are_collision_free_by_shapely(scenario, metric, n, seed, try_direct):
    result = plan(scenario, n, seed=seed, metric=metric, space="joint", try_direct=try_direct)
    assume(result.found)
    event("direct edge" if result.direct else "through the roadmap")
    event("box of limits" if scenario.joint_limits_rad else "torus")
    event(f"link radius {scenario.link_radius_m:g} m")
    check_path_with_shapely(scenario, result)


@pytest.mark.parametrize("metric", ["euclidean", "arm-max"])
def test_found_joint_paths_are_collision_free_by_shapely_without_the_direct_edge(metric):
    """The same oracle on roadmap paths (no direct edge), seeded maps, both topologies and all three radii."""
    rng = np.random.default_rng(2024)
    checked = 0
    for i in range(12):
        sc = random_map(rng, limits=i % 2 == 1, rho=(0.0, 0.01, 0.02)[i % 3])
        sc = dataclasses.replace(sc, start=valid_hand_point(sc, rng), goal=valid_hand_point(sc, rng))
        assert sc.start is not None and sc.goal is not None
        result = plan(sc, 300, seed=i, metric=metric, space="joint", try_direct=False)
        if result.found:
            checked += 1
            assert len(result.path) >= 3
            check_path_with_shapely(sc, result)
    assert checked >= 8


# ---- 2. the certified check against dense sampling ----------------------------------------------

def candidate_edges(scenario, rng, count):
    """``count`` edges with both ends valid: half short (0.01 to 0.5 rad), half between two random valid configurations."""
    space = JointSpace(scenario)
    validity = ArmValidity(scenario)
    lo, hi = space.lower, space.upper

    def valid_configs(m):
        q = lo + (hi - lo) * rng.random((20 * m, 2))
        return q[validity.valid(q)][:m]

    a = valid_configs(count)
    b = valid_configs(count)
    short = np.arange(count) < count // 2
    for i in np.flatnonzero(short):
        for _ in range(1000):
            length = 10 ** rng.uniform(-2, math.log10(0.5))
            ang = rng.uniform(-math.pi, math.pi)
            q = a[i] + length * np.array([math.cos(ang), math.sin(ang)])
            q = wrap_angle(q) if space.periodic else q
            if validity.valid(q[None])[0]:
                b[i] = q
                break
        else:
            raise AssertionError(f"no valid configuration near {a[i]}")
    assert len(a) == len(b) == count
    return a, b


def near_miss_edges(scenario, rng, pool):
    """Among ``pool`` random candidate edges, those whose least clearance is within 5 mm of zero.

    That is: they pass within 5 mm of an obstacle, or touch or enter one
    (capsules: less than 5 mm deep; segments: any depth, their clearance is
    0 inside). Chosen with the package's clearance at 500 configurations per
    edge, only to pick hard cases: the verdicts are judged by dense sampling.
    """
    space, validity = JointSpace(scenario), ArmValidity(scenario)
    a, b = candidate_edges(scenario, rng, pool)
    t = np.linspace(0.0, 1.0, 500)
    q = space.interpolate(np.repeat(a, len(t), axis=0), np.repeat(b, len(t), axis=0), np.tile(t, len(a)))
    c1, c2, _, _ = validity.clearance(q)
    least = np.minimum(c1, c2).reshape(len(a), len(t)).min(axis=1)
    near = np.abs(least) < 5e-3
    return a[near], b[near]


def test_certified_check_never_accepts_a_colliding_edge_and_rarely_rejects_a_free_one(capsys):
    rng = np.random.default_rng(776)
    maps, edges_per_map, samples = 20, 150, 10_000
    counts = {kind: dict(edges=0, free=0, colliding=0, accepted_colliding=0, free_rejected=0)
              for kind in ("random", "near miss")}
    t = np.linspace(0.0, 1.0, samples)
    for i in range(maps):
        sc = random_map(rng, limits=i % 4 == 3, rho=(0.0, 0.01, 0.02, 0.0)[i % 4])
        space = JointSpace(sc)
        validity = ArmValidity(sc)
        checker = space.edge_checker("certified")
        for kind, (a, b) in (("random", candidate_edges(sc, rng, edges_per_map)),
                             ("near miss", near_miss_edges(sc, rng, 300))):
            verdict = checker.check(a, b)
            # check_indexed on the same edges, their ends numbered in a shuffled node array.
            points = np.vstack([a, b])
            order = rng.permutation(len(points))
            inverse = np.argsort(order)
            indexed = checker.check_indexed(points[order], inverse[:len(a)], inverse[len(a):])
            assert np.array_equal(indexed.ok, verdict.ok)
            assert np.array_equal(indexed.blocked_by, verdict.blocked_by)
            c = counts[kind]
            for j in range(len(a)):
                q = space.interpolate(np.tile(a[j], (samples, 1)), np.tile(b[j], (samples, 1)), t)
                dense_free = bool(validity.valid(q).all())
                c["edges"] += 1
                c["free" if dense_free else "colliding"] += 1
                c["accepted_colliding"] += bool(verdict.ok[j]) and not dense_free
                if dense_free and not verdict.ok[j]:
                    c["free_rejected"] += 1
                    # As documented, only a configuration within the floor of an obstacle rejects a free edge:
                    # the least clearance over the dense samples is then at most the floor plus how far a link
                    # can move between two samples.
                    c1, c2, _, _ = validity.clearance(q)
                    slack = max(motion_bounds(space.displacement(a[j], b[j]), L1, L2)) / (samples - 1)
                    assert min(c1.min(), c2.min()) <= MIN_ADVANCE_M + slack, (a[j], b[j])
    with capsys.disabled():
        for kind, c in counts.items():
            print(f"\ncertified check, {kind} edges on {maps} maps: {c['edges']} edges, {c['free']} free by dense "
                  f"sampling ({samples} configurations each), {c['colliding']} colliding; accepted colliding: "
                  f"{c['accepted_colliding']}; free edges rejected: {c['free_rejected']} "
                  f"({100 * c['free_rejected'] / c['free']:.2f} %)", end="")
        print()
    rnd, near = counts["random"], counts["near miss"]
    assert rnd["colliding"] >= 300 and rnd["free"] >= 1000 and near["free"] >= 100 and near["colliding"] >= 50  # every kind well represented
    assert rnd["accepted_colliding"] == near["accepted_colliding"] == 0
    total_free = rnd["free"] + near["free"]
    assert (rnd["free_rejected"] + near["free_rejected"]) / total_free <= 0.01
    assert near["free_rejected"] / near["free"] <= 0.01


# ---- 3. the motion bound -------------------------------------------------------------------

def link_motion_ratios(q, dq, t):
    """Largest displacement over bound (per unit t) of sampled points of each link, over the t samples."""
    along = np.linspace(0.0, 1.0, 21)
    qt = q + t[:, None] * dq
    q1, q12 = qt[:, 0], qt[:, 0] + qt[:, 1]
    u1 = np.stack([np.cos(q1), np.sin(q1)], axis=1)          # (T, 2)
    u12 = np.stack([np.cos(q12), np.sin(q12)], axis=1)
    link1 = along[None, :, None] * L1 * u1[:, None, :]       # (T, P, 2), base at the origin
    link2 = L1 * u1[:, None, :] + along[None, :, None] * L2 * u12[:, None, :]
    b1, b2 = motion_bounds(np.asarray(dq, dtype=float), L1, L2)
    moved1 = np.linalg.norm(link1 - link1[:1], axis=2).max(axis=1)  # (T,)
    moved2 = np.linalg.norm(link2 - link2[:1], axis=2).max(axis=1)
    return moved1, moved2, float(b1), float(b2)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(q=st.tuples(st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi)),
       dq=st.tuples(st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi)))
def test_no_point_of_a_link_moves_farther_than_its_bound(q, dq):
    t = np.linspace(0.0, 1.0, 401)
    moved1, moved2, b1, b2 = link_motion_ratios(np.array(q), np.array(dq), t)
    assert np.all(moved1 <= b1 * t + 1e-12)
    assert np.all(moved2 <= b2 * t + 1e-12)


def test_the_motion_bound_is_nearly_reached():
    rng = np.random.default_rng(11)
    t = np.linspace(0.0, 1.0, 401)
    best1 = best2 = 0.0
    for _ in range(300):
        q, dq = rng.uniform(-math.pi, math.pi, 2), rng.uniform(-math.pi, math.pi, 2)
        moved1, moved2, b1, b2 = link_motion_ratios(q, dq, t)
        assert np.all(moved1 <= b1 * t + 1e-12) and np.all(moved2 <= b2 * t + 1e-12)
        best1 = max(best1, float(np.max(moved1[1:] / (b1 * t[1:]))))
        best2 = max(best2, float(np.max(moved2[1:] / (b2 * t[1:]))))
    assert best1 > 0.9 and best2 > 0.9
    # Where it is reached exactly at the start: links aligned, both joints turning the same way.
    moved1, moved2, b1, b2 = link_motion_ratios(np.array([0.3, 0.0]), np.array([0.2, 0.4]), t[:3])
    assert moved2[1] / (b2 * t[1]) > 0.999


# ---- 4. wrap-around on the torus, the long way in a box -------------------------------------

#: Hand positions at 0.6 m from the base, at 140 and -140 degrees: every pair of their configurations
#: (elbow down q1 = theta - 20.8 deg, elbow up theta + 20.8 deg) is joined the short way across q1 = +-pi.
WRAP_START = (0.6 * math.cos(math.radians(140)), 0.6 * math.sin(math.radians(140)))
WRAP_GOAL = (0.6 * math.cos(math.radians(-140)), 0.6 * math.sin(math.radians(-140)))


def own_ik(p):
    """Both inverse-kinematics configurations of hand position p (base at the origin), written out here."""
    r, theta = math.hypot(*p), math.atan2(p[1], p[0])
    gamma = math.acos((r * r - L1 * L1 - L2 * L2) / (2 * L1 * L2))   # |q2|
    beta = math.acos((L1 * L1 + r * r - L2 * L2) / (2 * L1 * r))     # angle between link 1 and the hand direction
    return [np.array([wrap_angle(theta - beta), gamma]), np.array([wrap_angle(theta + beta), -gamma])]


def total_displacement(space, path):
    return float(np.sum(np.linalg.norm(space.displacement(path[:-1], path[1:]), axis=1)))


def wrap_scenario(limits=None):
    far = (Circle((0.9, 0.9), 0.05),)  # far out of reach: it changes nothing
    return scenario_with(far, limits=limits, start=WRAP_START, goal=WRAP_GOAL)


@pytest.mark.parametrize("try_direct", [True, False])
def test_the_torus_path_takes_the_short_way_across_plus_minus_pi(try_direct):
    sc = wrap_scenario()
    pairs = [(s, g) for s in own_ik(WRAP_START) for g in own_ik(WRAP_GOAL)]
    shortest = min(float(np.linalg.norm(own_displacement(s, g, True))) for s, g in pairs)
    assert shortest < math.pi / 2  # while the long way round is more than 4.1 rad
    result = plan(sc, 400, seed=3, space="joint", try_direct=try_direct)
    assert result.found
    space = result.roadmap.space
    total = total_displacement(space, result.path)
    if try_direct:
        assert result.direct and total == pytest.approx(shortest, abs=1e-9)
        assert result.cost == pytest.approx(shortest, abs=1e-9)
    else:
        assert len(result.path) > 2 and shortest - 1e-9 <= total < math.pi
    dense = np.vstack([dense_edge(a, b, True, 500) for a, b in zip(result.path[:-1], result.path[1:])])
    q1 = dense[:, 0]
    jumps = np.flatnonzero(np.abs(np.diff(q1)) > math.pi)
    assert len(jumps) >= 1
    assert all(abs(q1[j]) > 3.0 and abs(q1[j + 1]) > 3.0 and np.sign(q1[j]) != np.sign(q1[j + 1]) for j in jumps)
    assert q1[0] > 0 > q1[-1]  # from the +pi side to the -pi side


@pytest.mark.parametrize("try_direct", [True, False])
def test_with_limits_the_path_goes_the_long_way_within_them(try_direct):
    limits = ((-math.pi, math.pi), (-math.pi, math.pi))
    sc = wrap_scenario(limits)
    pairs = [(s, g) for s in own_ik(WRAP_START) for g in own_ik(WRAP_GOAL)]
    longway = min(float(np.linalg.norm(g - s)) for s, g in pairs)  # straight in the angles as given
    assert longway > math.pi
    result = plan(sc, 400, seed=3, space="joint", try_direct=try_direct)
    assert result.found
    total = total_displacement(result.roadmap.space, result.path)
    if try_direct:
        assert result.direct and total == pytest.approx(longway, abs=1e-9)
    else:
        assert total >= longway - 1e-9
    dense = np.vstack([dense_edge(a, b, False, 500) for a, b in zip(result.path[:-1], result.path[1:])])
    assert np.all(np.abs(dense) <= math.pi)
    assert np.all(np.abs(np.diff(dense[:, 0])) < 0.1)  # q1 never jumps across +-pi


# ---- 5. several start and goal configurations ---------------------------------------------------

def independent_cost(result, start, goal, branches=("elbow down", "elbow up")):
    """The cheapest start-goal cost over every valid end configuration (of ``branches``), by networkx on a graph built here."""
    rm = result.roadmap
    space, metric, edges = rm.space, rm.metric, rm.edges
    k = rm.k
    g = rm.graph.copy()
    ends = {}
    for side, value in (("s", start), ("g", goal)):
        states, names = space.end_states(value, side)
        for q, name in zip(states, names):
            if rm.validity.valid(q[None])[0] and name in branches:
                ends[(side, name)] = q
    for key, q in ends.items():
        e = metric.embed(q[None])
        d = metric.distance(rm.embedding, e)
        nearest = np.argsort(d, kind="stable")[:k]
        ok = edges.check(np.tile(q, (len(nearest), 1)), rm.points[nearest]).ok
        for v, good in zip(nearest.tolist(), ok.tolist()):
            if good:
                g.add_edge(key, v, weight=float(d[v]))
        g.add_edge("source" if key[0] == "s" else "sink", key, weight=0.0)
    for sk, sq in (ends.items() if rm.settings.try_direct else ()):  # the straight edges, if the query tries them
        for gk, gq in ends.items():
            if sk[0] == "s" and gk[0] == "g" and edges.check(sq[None], gq[None]).ok[0]:
                w = float(metric.distance(metric.embed(sq[None]), metric.embed(gq[None]))[0])
                if not g.has_edge(sk, gk) or g[sk][gk]["weight"] > w:
                    g.add_edge(sk, gk, weight=w)
    try:
        return nx.shortest_path_length(g, "source", "sink", weight="weight"), ends
    except nx.NetworkXNoPath:
        return math.inf, ends


def check_against_networkx(sc, result):
    cost, ends = independent_cost(result, sc.start, sc.goal)
    if not result.found:
        assert cost == math.inf
        return
    assert result.cost == pytest.approx(cost, rel=0, abs=1e-9)
    assert np.array_equal(result.path[0], ends[("s", result.start_branch)])
    assert np.array_equal(result.path[-1], ends[("g", result.goal_branch)])


@pytest.mark.parametrize("metric", ["euclidean", "arm-sum", "arm-max"])
@pytest.mark.parametrize("try_direct", [True, False])
def test_the_query_takes_the_cheapest_of_all_end_configurations(metric, try_direct):
    rng = np.random.default_rng(31)
    branches = set()
    for i in range(6):
        sc = random_map(rng, limits=i == 5, rho=(0.0, 0.01, 0.02)[i % 3])
        sc = dataclasses.replace(sc, start=valid_hand_point(sc, rng), goal=valid_hand_point(sc, rng))
        assert sc.start is not None and sc.goal is not None
        result = plan(sc, 300, seed=i, metric=metric, space="joint", try_direct=try_direct)
        check_against_networkx(sc, result)
        if result.found:
            branches.add((result.start_branch, result.goal_branch))
    assert branches - {("elbow down", "elbow down")}


def test_the_cheapest_pair_may_be_the_second_configuration_of_each_end():
    """Both configurations of both ends are valid, and the cheapest path is elbow up to elbow up.

    Aiming at the first configurations only (elbow down, as OMPL's LazyPRM
    aims at its first goal) would cost more.
    """
    rng = np.random.default_rng(122)
    sc = random_map(rng, limits=False, rho=0.01)
    sc = dataclasses.replace(sc, start=valid_hand_point(sc, rng), goal=valid_hand_point(sc, rng))
    space, validity = JointSpace(sc), ArmValidity(sc)
    for end in (sc.start, sc.goal):
        states, names = space.end_states(end, "end")
        assert names == ("elbow down", "elbow up") and validity.valid(states).all()
    result = plan(sc, 300, seed=0, space="joint")
    assert result.found and (result.start_branch, result.goal_branch) == ("elbow up", "elbow up")
    check_against_networkx(sc, result)
    first_only, _ = independent_cost(result, sc.start, sc.goal, branches=("elbow down",))
    assert first_only > result.cost + 0.01  # 1.717 against 1.679 rad


def test_the_first_configuration_may_be_invalid():
    """The paper's circles map (whole arm): only elbow up is free at the start, only elbow down at the goal."""
    sc = BASE_SCENARIO
    for end, free in ((sc.start, [False, True]), (sc.goal, [True, False])):
        states, _ = JointSpace(sc).end_states(end, "end")
        assert ArmValidity(sc).valid(states).tolist() == free
    result = plan(sc, 300, seed=1, space="joint")
    assert result.found and (result.start_branch, result.goal_branch) == ("elbow up", "elbow down")
    check_against_networkx(sc, result)


def test_an_accepted_direct_edge_does_not_hide_a_cheaper_roadmap_path():
    """Start and goal 7 cm apart with a 1 cm circle between them: both same-branch edges are blocked.

    The elbow-flip edges (down -> up, up -> down) are free but cost about
    3.3 rad; a detour on one branch through the roadmap costs about 0.8 rad.
    """
    sc = scenario_with([Circle((0.45, 0.0), 0.01)], start=(0.45, -0.035), goal=(0.45, 0.035))
    space, checker = JointSpace(sc), JointSpace(sc).edge_checker("certified")
    starts, _ = space.end_states(sc.start, "start")
    goals, _ = space.end_states(sc.goal, "goal")
    same = checker.check(starts, goals).ok                  # down -> down, up -> up
    flip = checker.check(starts, goals[::-1]).ok             # down -> up, up -> down
    assert not same.any() and flip.all()
    roadmap_only = plan(sc, 300, seed=0, space="joint", try_direct=False)
    assert roadmap_only.found and roadmap_only.cost < 1.0
    result = plan(sc, 300, seed=0, space="joint")
    check_against_networkx(sc, result)
    assert result.cost <= roadmap_only.cost + 1e-12


# ---- 6. the hand space is unchanged ----------------------------------------------------------

@pytest.mark.parametrize("name", ["circles", "squares"])
def test_hand_space_is_the_default_and_names_no_branch(name):
    sc = load_scenario(name)
    default = plan(sc, 300, seed=5)
    hand = plan(sc, 300, seed=5, space="hand")
    assert default.found and hand.found
    assert np.array_equal(default.path, hand.path) and default.cost == hand.cost
    assert hand.space == "hand" and hand.start_branch == "hand" and hand.goal_branch == "hand"
    assert np.allclose(hand.path[0], sc.start) and np.allclose(hand.path[-1], sc.goal)


# ---- 7. errors -------------------------------------------------------------------------------

def test_a_base_inside_an_obstacle_is_an_error():
    sc = scenario_with([Circle((0.02, 0.0), 0.05)])
    with pytest.raises(BaseInObstacleError, match=r"obstacles\[0\]"):
        plan(sc, 100, space="joint")
    # Within the link radius of one is the same.
    sc = scenario_with([Rectangle((0.06, 0.0), (0.1, 0.1))], rho=0.02)
    with pytest.raises(BaseInObstacleError, match=r"obstacles\[0\]"):
        plan(sc, 100, space="joint")
    # Neither is an error in the hand space, where only the hand matters.
    assert plan(scenario_with([Circle((0.02, 0.0), 0.05)], start=(0.4, 0.3), goal=(0.3, 0.5)), 50).found


def test_an_end_whose_every_configuration_collides_names_both_branches_and_the_obstacle():
    # The goal (-0.4, -0.3) lies inside obstacles[1]: link 2 of both branches reaches into it.
    sc = scenario_with([Circle((0.5, 0.5), 0.05), Circle((-0.4, -0.3), 0.06)])
    with pytest.raises(ValueError) as info:
        plan(sc, 100, space="joint")
    message = str(info.value)
    assert isinstance(info.value, EndError) and info.value.name == "goal"
    assert "elbow down" in message and "elbow up" in message and "obstacles[1]" in message
    assert "obstacles[0]" not in message
