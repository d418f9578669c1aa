"""Joint-space metrics: the periodic KD-tree answers exactly what brute force over the short way round does."""

import math

import numpy as np
import pytest

import scara
from scara.geometry.links import link_points
from scara.planning.joint.space import JointSpace, wrap
from scara.planning.prm import plan


def brute_knn(space_metric, points, queries, k, distance):
    d = distance(queries[:, None, :], points[None, :, :])
    idx = np.argsort(d, axis=1, kind="stable")[:, :k]
    return np.take_along_axis(d, idx, axis=1), idx


def torus_distance(a, b, p):
    diff = np.abs(a - b)
    diff = np.minimum(diff, 2 * math.pi - diff)
    return np.max(diff, axis=-1) if p == math.inf else np.sqrt(np.sum(diff**2, axis=-1))


@pytest.mark.parametrize("name, p", [("euclidean", 2.0), ("chebyshev", math.inf)])
def test_periodic_knn_matches_brute_force_on_the_torus(name, p):
    space = JointSpace(scara.load_scenario("circles"))
    rng = np.random.default_rng(3)
    points = space.sample_uniform(rng, 500)
    queries = wrap(np.vstack([space.sample_uniform(rng, 50), [[math.pi - 1e-3, -math.pi + 1e-3], [-math.pi, 0.0]]]))
    metric = space.metric(name)
    tree = metric.tree(metric.embed(points))
    dist, idx = metric.knn(tree, metric.embed(queries), 8)
    ref_d, _ = brute_knn(metric, points, queries, 8, lambda a, b: torus_distance(a, b, p))
    assert np.allclose(dist, ref_d, atol=1e-12)
    # The distances the planner sums agree with the brute-force ones for the neighbours found.
    assert np.allclose(metric.distance(metric.embed(queries)[:, None, :], metric.embed(points)[idx]), dist, atol=1e-12)
    # Across the seam: the nearest neighbour of a point just below +pi can be one just above -pi.
    assert np.any(np.abs(points[idx[-2], 0] - queries[-2, 0]) > math.pi)


def test_arm_metrics_are_elbow_and_hand_displacements():
    space = JointSpace(scara.load_scenario("circles"))
    rng = np.random.default_rng(4)
    a, b = space.sample_uniform(rng, 200), space.sample_uniform(rng, 200)
    _, ea, ha = link_points(a, space.arm)
    _, eb, hb = link_points(b, space.arm)
    de, dh = np.linalg.norm(ea - eb, axis=1), np.linalg.norm(ha - hb, axis=1)
    for name, ref in (("arm-sum", np.hypot(de, dh)), ("arm-max", np.maximum(de, dh))):  # eqs. (10), (11)
        m = space.metric(name)
        assert np.allclose(m.distance(m.embed(a), m.embed(b)), ref, atol=1e-12)


def test_box_space_does_not_wrap(tmp_path):
    import dataclasses

    sc = dataclasses.replace(scara.load_scenario("circles"), joint_limits_rad=((-3.0, 3.0), (-2.5, 2.5)))
    space = JointSpace(sc)
    assert space.topology == "box" and np.allclose(space.lower, [-3.0, -2.5]) and np.allclose(space.upper, [3.0, 2.5])
    a, b = np.array([[2.9, 0.0]]), np.array([[-2.9, 0.0]])
    assert np.allclose(space.displacement(a, b), [[-5.8, 0.0]])  # the long way: the limits forbid the short one
    m = space.metric("euclidean")
    assert np.isclose(m.distance(m.embed(a), m.embed(b))[0], 5.8)
    # A plan between q1 = 2.9 and -2.9 rad (q2 = 0.6, the elbow-down branch only: q2 >= 0.1), on an open map: the
    # short way round crosses q1 = pi, outside the limits; the box plans the long way, 5.8 rad, inside them.
    ends = [tuple(float(v) for v in scara.forward_kinematics((q1, 0.6), sc.arm)) for q1 in (2.9, -2.9)]
    across = dataclasses.replace(sc, obstacles=(), bounds=scara.world.scenario.Bounds(-1.0, 1.0, -1.0, 1.5),
                                 start=ends[0], goal=ends[1], joint_limits_rad=((-3.0, 3.0), (0.1, 2.5)))
    r = plan(across, 300, seed=1, space="joint")
    assert r.found and r.cost == pytest.approx(5.8, rel=1e-12)
    lo, hi = np.array(across.joint_limits_rad).T
    assert np.all((r.path >= lo) & (r.path <= hi))
    wrapped = plan(dataclasses.replace(across, joint_limits_rad=None), 300, seed=1, space="joint")
    assert wrapped.found and wrapped.cost < 1.0  # on the torus, the short way round
