"""Moving obstacles in scenario files: ``[[moving]]``, :mod:`scara.world.moving`.

The positions are checked against closed forms worked out by hand from the files, the translated shapes
against shapely (GEOS) and against the original shape moved back, and every bad motion is refused with a
message that names the field.
"""

import math

import numpy as np
import pytest
import shapely
import shapely.affinity
from hypothesis import given, settings
from hypothesis import strategies as st

import scara
from scara.geometry.obstacles import Circle, Polygon, Rectangle
from scara.world.moving import MovingObstacle



def test_the_crossing_circle_moves_down_at_0_3_mps():
    sc = scara.load_scenario("circles_crossing")
    assert len(sc.moving) == 1 and sc.obstacles == scara.load_scenario("circles").obstacles
    m = sc.moving[0]
    assert m.kind == "velocity" and m.obstacle == Circle((0.2, 1.2), 0.15)
    assert m.max_speed_mps == pytest.approx(0.3, rel=1e-15)
    for t, y in ((0.0, 1.2), (1.0, 0.9), (2.0, 0.6), (4.5, -0.15)):
        assert m.at(t).center == pytest.approx((0.2, y), abs=1e-12)
        assert m.at(t).radius == 0.15
    # It crosses the paper's hand path (n = 1000, seed 0), and never covers the base.
    path = scara.plan(sc, 1000, seed=0).path
    t = np.linspace(0.0, 5.0, 501)
    centers = m.anchor_at(t)
    hits = np.hypot(*(path[None, :, :] - centers[:, None, :]).transpose(2, 0, 1)) < 0.15
    assert hits.any(axis=1).any()
    nearest = np.min(np.hypot(*(centers - sc.arm.base_xy_m).T))  # the line x = 0.2 passes 0.25 m from the base
    assert 0.25 - 1e-12 <= nearest < 0.2501 and nearest - m.obstacle.radius > 0.0999


def test_the_parked_circle_rests_on_the_goal():
    sc = scara.load_scenario("circles_parked")
    m = sc.moving[0]
    assert m.kind == "waypoints" and m.max_speed_mps == pytest.approx(0.3, rel=1e-12)
    expected = {-1.0: 0.9, 0.0: 0.9, 5.0 / 6.0: 0.65, 1.6666666666666667: 0.4, 3.0: 0.4, 5.5: 0.65, 9.0: 0.9}
    for t, x in expected.items():
        assert m.at(t).center == pytest.approx((x, 0.1), abs=1e-12), t
    goal = np.array(sc.goal)
    covered = [bool(m.at(t).contains(goal)) for t in (1.45, 1.55, 4.8, 4.9)]
    assert covered == [False, True, True, False]  # covered from 1.5 s to 4.833 s (the radius is 0.05 m)


def test_obstacles_at_lists_the_fixed_then_the_moving():
    sc = scara.load_scenario("circles_parked")
    now = sc.obstacles_at(3.0)
    assert now[:2] == sc.obstacles and now[2] == Circle((0.4, 0.1), 0.05)
    assert scara.load_scenario("circles").obstacles_at(3.0) == scara.load_scenario("circles").obstacles


SHAPES = [Circle((0.3, 0.2), 0.1), Rectangle((0.1, -0.2), (0.3, 0.1), 25.0),
          Polygon(((0.0, 0.0), (0.4, 0.0), (0.4, 0.3), (0.2, 0.1), (0.0, 0.3)))]


@pytest.mark.parametrize("shape", SHAPES, ids=["circle", "rectangle", "polygon"])
def test_translated_shapes_agree_with_shapely_and_with_the_original_moved_back(shape):
    offset = np.array([0.37, -0.21])
    moved = shape.translated(offset)
    assert type(moved) is type(shape)
    np.testing.assert_allclose(moved.anchor, shape.anchor + offset, atol=1e-15)
    pts = np.random.default_rng(4).uniform(-0.6, 1.0, size=(4000, 2))
    np.testing.assert_array_equal(moved.contains(pts), shape.contains(pts - offset))
    ref = shapely.affinity.translate(shape.to_shapely(), *offset)
    d = moved.signed_distance(pts)
    clear = np.abs(d) > 2e-4  # away from the boundary (the buffered circle is a 1024-gon)
    np.testing.assert_array_equal((d < 0)[clear], shapely.contains_xy(ref, pts[:, 0], pts[:, 1])[clear])


@settings(max_examples=60, deadline=None)
@given(times=st.lists(st.floats(-5.0, 20.0), min_size=2, max_size=6, unique=True),
       t=st.floats(-10.0, 30.0), seed=st.integers(0, 2**16))
def test_waypoint_motion_is_piecewise_linear_and_held_at_the_ends(times, t, seed):
    times = sorted(times)
    if min(np.diff(times)) < 1e-6:
        return
    pts = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(len(times), 2))
    start = np.array([np.interp(0.0, times, pts[:, 0]), np.interp(0.0, times, pts[:, 1])])
    m = MovingObstacle(Circle(tuple(start), 0.1), "waypoints", times_s=tuple(times), anchors_m=tuple(map(tuple, pts)))
    got = m.anchor_at(t)
    if t <= times[0]:
        np.testing.assert_allclose(got, pts[0], atol=1e-12)
    elif t >= times[-1]:
        np.testing.assert_allclose(got, pts[-1], atol=1e-12)
    else:
        i = int(np.searchsorted(times, t)) - 1
        w = (t - times[i]) / (times[i + 1] - times[i])
        np.testing.assert_allclose(got, (1 - w) * pts[i] + w * pts[i + 1], atol=1e-9)
    speeds = np.hypot(*np.diff(pts, axis=0).T) / np.diff(times)
    assert math.isclose(m.max_speed_mps, float(np.max(speeds)), rel_tol=1e-12)


CIRCLE = 'type = "circle"\ncenter = [0.9, 0.1]\nradius = 0.1\n'


@pytest.mark.parametrize("block, match", [
    (CIRCLE + "waypoints = [[0, 0.9, 0.1], [2, 0.4, 0.1], [2, 0.4, 0.2]]\n",
     r"moving\[0\]\.waypoints: waypoint times must increase strictly: waypoint 2 at t = 2 s"),
    (CIRCLE + "waypoints = [[0, 0.9, 0.1], [-1, 0.4, 0.1]]\n", r"moving\[0\]\.waypoints: waypoint times must increase"),
    (CIRCLE + "velocity = [nan, 0.0]\n", r"moving\[0\]\.velocity\[0\]: must be finite, got nan"),
    (CIRCLE + "velocity = [0.1, inf]\n", r"moving\[0\]\.velocity\[1\]: must be finite, got inf"),
    (CIRCLE + "waypoints = [[0, 0.9, nan], [1, 0.4, 0.1]]\n", r"moving\[0\]\.waypoints\[0\]\[2\]: must be finite"),
    (CIRCLE + "velocity = [0.1]\n", r"moving\[0\]\.velocity: must be a list of two numbers"),
    (CIRCLE + "velocity = [0.1, 0]\nwaypoints = [[0, 0.9, 0.1], [1, 0.4, 0.1]]\n",
     r"moving\[0\]: needs exactly one motion.*got velocity and waypoints"),
    (CIRCLE, r"moving\[0\]: needs exactly one motion.*got none"),
    (CIRCLE + "waypoints = [[0, 0.9, 0.1]]\n", r"moving\[0\]\.waypoints: must be a list of at least two"),
    (CIRCLE + "waypoints = [[0, 0.9, 0.1, 5], [1, 0.4, 0.1]]\n", r"moving\[0\]\.waypoints\[0\]: must be \[t, x, y\]"),
    (CIRCLE + "waypoints = [[0, 0.8, 0.1], [1, 0.4, 0.1]]\n",
     r"moving\[0\]\.waypoints: the waypoints put the anchor at \(0\.8, 0\.1\) m at t = 0, but the obstacle is "
     r"written at \(0\.9, 0\.1\) m"),
    (CIRCLE + "speed = 3\nvelocity = [0.1, 0]\n", r"moving\[0\]\.speed: unknown field"),
    ('type = "circle"\ncenter = [0.9, 0.1]\nradius = -1\nvelocity = [0.1, 0]\n', r"moving\[0\]\.radius: must be positive"),
    ('type = "blob"\nvelocity = [0.1, 0]\n', r"moving\[0\]\.type: unknown obstacle type 'blob'"),
    ('type = "circle"\ncenter = [0.4, 0.7]\nradius = 0.05\nvelocity = [0.1, 0]\n',
     r"start: \(0\.4, 0\.7\) lies inside moving\[0\] \(circle\) at t = 0"),
])
def test_bad_motions_are_refused_naming_the_field(scenario_file, circles_toml, block, match):
    with pytest.raises(scara.ScenarioError, match=match):
        scara.load_scenario(scenario_file(circles_toml + "\n[[moving]]\n" + block))


def test_moving_must_be_an_array_of_tables(scenario_file, circles_toml):
    path = scenario_file(circles_toml.replace('start = [0.4, 0.7]', 'moving = 3\nstart = [0.4, 0.7]'))
    with pytest.raises(scara.ScenarioError, match=r"moving: must be an array of tables"):
        scara.load_scenario(path)


def test_a_top_level_key_after_a_moving_header_is_named_as_misplaced(scenario_file, circles_toml):
    text = circles_toml.replace('start = [0.4, 0.7]\n', '') + "\n[[moving]]\n" + CIRCLE + \
        "velocity = [0.1, 0]\nstart = [0.4, 0.7]\n"
    path = scenario_file(text)
    with pytest.raises(scara.ScenarioError, match=r"moving\[0\]\.start: unknown field.*after a \[\[moving\]\] header"):
        scara.load_scenario(path)


def test_a_rectangle_and_a_polygon_move_too(scenario_file, circles_toml):
    block = ('[[moving]]\ntype = "rectangle"\ncenter = [0.9, 0.1]\nsize = [0.1, 0.05]\nrotation_deg = 30\n'
             'velocity = [-0.1, 0.0]\n[[moving]]\ntype = "polygon"\nvertices = [[0.9, 0.0], [1.0, 0.0], [1.0, 0.3]]\n'
             'waypoints = [[0, 0.9666666666666667, 0.1], [2, 0.5666666666666667, 0.1]]\n')
    sc = scara.load_scenario(scenario_file(circles_toml + "\n" + block))
    rect, tri = (m.at(1.0) for m in sc.moving)
    assert rect == Rectangle((0.8, 0.1), (0.1, 0.05), 30.0)
    np.testing.assert_allclose(tri.vertices, [[0.7, 0.0], [0.8, 0.0], [0.8, 0.3]], atol=1e-12)
