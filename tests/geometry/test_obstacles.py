"""Obstacle geometry against shapely, an independent geometry library."""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon as ShPolygon

import scara
from scara.geometry.obstacles import CONTACT_TOL_M

RNG = np.random.default_rng(20261214)


def random_star_polygon(rng, n):
    """A simple, generally non-convex polygon: random radii at jittered, increasing angles.

    Every angular gap is below pi, so the polygon is star-shaped about its centre.
    """
    ang = 2 * np.pi * (np.arange(n) + rng.uniform(0, 0.9, n)) / n
    rad = rng.uniform(0.05, 0.3, n)
    return np.c_[0.4 + rad * np.cos(ang), 0.4 + rad * np.sin(ang)]


@pytest.mark.parametrize("seed", range(20))
def test_polygon_signed_distance_matches_shapely(seed):
    rng = np.random.default_rng(seed)
    verts = random_star_polygon(rng, int(rng.integers(3, 12)))
    sh = ShPolygon(verts)
    assert sh.is_valid  # star-shaped about (0.4, 0.4), so always simple
    ours = scara.Polygon(tuple(map(tuple, verts)))
    pts = rng.uniform(0.0, 0.8, size=(2000, 2))
    sd = ours.signed_distance(pts)
    dist_boundary = shapely.distance(sh.exterior, shapely.points(pts))
    inside = shapely.contains_xy(sh, pts[:, 0], pts[:, 1])
    np.testing.assert_allclose(np.abs(sd), dist_boundary, atol=1e-12)
    np.testing.assert_array_equal(sd < 0, inside & (dist_boundary > 0))
    np.testing.assert_array_equal(ours.contains(pts), inside & (dist_boundary > CONTACT_TOL_M))


@pytest.mark.parametrize("rotation", [0.0, 17.0, 45.0, 90.0, -123.4])
def test_rotated_rectangle_matches_shapely(rotation):
    rect = scara.Rectangle((0.4, 0.3), (0.3, 0.1), rotation)
    box = shapely.affinity.rotate(shapely.box(0.25, 0.25, 0.55, 0.35), rotation, origin=(0.4, 0.3))
    pts = RNG.uniform(0.0, 0.8, size=(3000, 2))
    inside = shapely.contains_xy(box, pts[:, 0], pts[:, 1])
    np.testing.assert_array_equal(rect.contains(pts), inside)
    np.testing.assert_allclose(
        np.abs(rect.signed_distance(pts)), shapely.distance(box.exterior, shapely.points(pts)), atol=1e-12
    )
    assert math.isclose(ShPolygon(rect.polygon.array).area, 0.03, rel_tol=1e-12)


def test_axis_aligned_rectangle_has_exact_corners():
    rect = scara.Rectangle((0.5, 0.5), (0.2, 0.4), 90.0)
    assert sorted(rect.polygon.vertices) == sorted([(0.7, 0.4), (0.7, 0.6), (0.3, 0.4), (0.3, 0.6)])


def test_circle_contains_is_open():
    c = scara.Circle((0.0, 0.0), 0.2)
    pts = np.array([[0.2, 0.0], [0.2 - 2e-9, 0.0], [0.2 - 1e-10, 0.0], [0.0, 0.0], [0.3, 0.0]])
    np.testing.assert_array_equal(c.contains(pts), [False, True, False, True, False])


def test_polygon_boundary_and_vertices_are_not_inside():
    p = scara.Polygon(((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.5, 0.3), (0.0, 1.0)))  # non-convex
    pts = np.array([[0.0, 0.0], [0.5, 0.0], [0.5, 0.3], [0.5, 0.5], [0.5, 0.2], [0.9, 0.5]])
    np.testing.assert_array_equal(p.contains(pts), [False, False, False, False, True, True])


def test_clockwise_vertices_are_normalised():
    cw = scara.Polygon(((0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)))
    a = cw.array
    assert np.sum(a[:, 0] * np.roll(a[:, 1], -1) - np.roll(a[:, 0], -1) * a[:, 1]) > 0


@pytest.mark.parametrize(
    "verts, fragment",
    [
        (((0, 0), (1, 0)), "at least 3 vertices"),
        (((0, 0), (1, 0), (2, 0)), "zero area"),
        (((0, 0), (1, 1), (1, 0), (0, 1)), "cross each other"),
        (((0, 0), (1, 0), (1, 0), (0, 1)), "repeat"),
        (((0, 0), (1, 0), (float("nan"), 1)), "non-finite"),
    ],
)
def test_bad_polygons_raise(verts, fragment):
    with pytest.raises(ValueError, match=fragment):
        scara.Polygon(verts)


@pytest.mark.parametrize(
    "make",
    [lambda: scara.Circle((0, 0), -1.0), lambda: scara.Circle((0, float("inf")), 1.0),
     lambda: scara.Rectangle((0, 0), (0.0, 1.0)), lambda: scara.Rectangle((0, 0), (1.0, 1.0), float("nan"))],
)
def test_bad_shapes_raise(make):
    with pytest.raises(ValueError):
        make()
