"""Every obstacle kind's own answers (:class:`scara.geometry.obstacles.Obstacle`) against shapely.

shapely (GEOS) is the independent oracle. Each obstacle becomes two shapely
regions (:meth:`~scara.geometry.obstacles.Obstacle.to_shapely`): inscribed,
inside the exact region, and circumscribed, holding it (the same for
polygons, which are exact). An answer is checked where the two regions agree
on it, with a margin of :data:`AMBIGUOUS_M` around the boundary (a thousand
contact tolerances), and each check requires both answers to come up often,
so that it cannot pass by deciding nothing. The obstacles are random circles,
axis-aligned and rotated rectangles, convex polygons and non-convex (star,
U, L and comb) polygons.
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest
import shapely
import shapely.affinity

from scara.geometry.arcs import ArcBatch
from scara.geometry.obstacles import CONTACT_TOL_M, Circle, Polygon, Rectangle

#: Half-width [m] of the band around a boundary where answers are not compared.
AMBIGUOUS_M = 1e-6
#: Segments per quarter circle of the shapely regions (the circumscribed radius is 1.000005 times the exact one).
QUAD_SEGS = 256


def _star(rng, n, center, scale):
    """Simple, generally non-convex: random radii at jittered angles (every gap below pi)."""
    ang = 2 * np.pi * (np.arange(n) + rng.uniform(0, 0.9, n)) / n + rng.uniform(0, 2 * np.pi)
    rad = scale * rng.uniform(0.2, 1.0, n)
    return Polygon(tuple(map(tuple, np.c_[center[0] + rad * np.cos(ang), center[1] + rad * np.sin(ang)])))


def _convex(rng, n, center, scale):
    hull = shapely.convex_hull(shapely.multipoints(np.asarray(center) + scale * rng.uniform(-1, 1, (n, 2))))
    return Polygon(tuple(map(tuple, np.asarray(hull.exterior.coords)[:-1])))


def _obstacles():
    rng = np.random.default_rng(20250611)
    out = {}
    for i in range(4):
        out[f"circle-{i}"] = Circle(tuple(rng.uniform(-0.5, 0.5, 2)), float(rng.uniform(0.02, 0.4)))
    for i, rot in enumerate([0.0, 90.0, -270.0, 30.0, float(rng.uniform(-180, 180)), float(rng.uniform(-180, 180))]):
        out[f"rectangle-{i}-{rot:.0f}deg"] = Rectangle(tuple(rng.uniform(-0.5, 0.5, 2)),
                                                       tuple(rng.uniform(0.02, 0.6, 2)), rot)
    for i in range(4):
        out[f"convex-{i}"] = _convex(rng, int(rng.integers(3, 10)), rng.uniform(-0.3, 0.3, 2), 0.3)
    for i in range(5):
        out[f"star-{i}"] = _star(rng, int(rng.integers(4, 12)), rng.uniform(-0.3, 0.3, 2), 0.35)
    out["U"] = Polygon(((0, 0), (0.3, 0), (0.3, 0.3), (0.2, 0.3), (0.2, 0.1), (0.1, 0.1), (0.1, 0.3), (0, 0.3)))
    out["L"] = Polygon(((0, 0), (0.4, 0), (0.4, 0.2), (0.2, 0.2), (0.2, 0.4), (0, 0.4)))
    out["comb"] = Polygon(tuple((0.1 * x, 0.1 * y) for x, y in ((0, 0), (0, 2), (1, 2), (1, 1), (2, 1), (2, 2), (3, 2),
                                                                  (3, 1), (4, 1), (4, 2), (5, 2), (5, 0))[::-1]))
    return out


OBSTACLES = _obstacles()
IDS = list(OBSTACLES)
KINDS = [OBSTACLES[k] for k in IDS]


def regions(ob, grow_m: float = 0.0, quad_segs: int = QUAD_SEGS):
    """The inscribed and the circumscribed shapely region of ``ob`` grown by ``grow_m``."""
    return ob.to_shapely(grow_m, quad_segs=quad_segs), ob.to_shapely(grow_m, quad_segs=quad_segs, circumscribed=True)


def shapely_signed(shape, pts):
    """GEOS's signed distance [m] of points (N, 2) from the region's boundary, negative inside."""
    d = shapely.distance(shape.boundary, shapely.points(pts))
    return np.where(shapely.contains_xy(shape, pts[:, 0], pts[:, 1]), -d, d)


def around(ob, rng, n, margin=0.5):
    """Points (n, 2) in the obstacle's bounding box grown by ``margin`` times its size on every side."""
    x0, x1, y0, y1 = ob.bbox
    w, h = x1 - x0, y1 - y0
    return np.c_[rng.uniform(x0 - margin * w, x1 + margin * w, n), rng.uniform(y0 - margin * h, y1 + margin * h, n)]


def segments(ob, rng, n=2000):
    """Random segments around the obstacle, a third of them from its corners (its circle's points for a disc)."""
    a = around(ob, rng, n)
    size = max(ob.bbox[1] - ob.bbox[0], ob.bbox[3] - ob.bbox[2])
    b = a + rng.normal(scale=0.5 * size, size=(n, 2))
    k = n // 3
    if len(ob.corners):
        a[:k] = ob.corners[rng.integers(0, len(ob.corners), k)]
    else:
        ((c, r),) = ob.discs
        th = rng.uniform(0, 2 * np.pi, k)
        a[:k] = np.asarray(c) + r * np.c_[np.cos(th), np.sin(th)]
    return a, b


def lines(a, b):
    return shapely.linestrings(np.stack([a, b], axis=1))


def both_common(yes, no, n):
    """Both answers come up in at least one case in twenty: the check decides something."""
    assert yes.sum() >= n // 20 and no.sum() >= n // 20, (int(yes.sum()), int(no.sum()))


def union_length(lo, hi):
    """(N,) the length of the union of each row's intervals ``[lo, hi]`` (empty where ``hi <= lo``)."""
    out = np.zeros(len(lo))
    for i in range(len(lo)):
        total, end = 0.0, -math.inf
        for s, e in sorted((s, e) for s, e in zip(lo[i], hi[i]) if e > s):
            if e > end:
                total += e - max(s, end)
                end = e
        out[i] = total
    return out


# ---- points, extent, shape ------------------------------------------------------------------


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_signed_distance_and_contains(ob):
    rng = np.random.default_rng(1)
    pts = np.concatenate([around(ob, rng, 3000), segments(ob, rng, 600)[0]])
    inner, outer = regions(ob)
    s_in, s_out = shapely_signed(inner, pts), shapely_signed(outer, pts)
    sd = ob.signed_distance(pts)
    assert np.all(s_out - 1e-12 <= sd) and np.all(sd <= s_in + 1e-12)
    assert np.max(s_in - s_out) < 1e-5
    inside, outside = s_in < -CONTACT_TOL_M - AMBIGUOUS_M, s_out > -CONTACT_TOL_M + AMBIGUOUS_M
    both_common(inside, outside, len(pts))
    got = ob.contains(pts)
    assert np.all(got[inside]) and not np.any(got[outside])
    np.testing.assert_array_equal(ob.contains(pts.reshape(2, -1, 2)), got.reshape(2, -1))


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_bbox(ob):
    inner, outer = regions(ob)
    xmin, xmax, ymin, ymax = ob.bbox
    (ix0, iy0, ix1, iy1), (ox0, oy0, ox1, oy1) = inner.bounds, outer.bounds
    assert ox0 - 1e-12 <= xmin <= ix0 + 1e-12 and ix1 - 1e-12 <= xmax <= ox1 + 1e-12
    assert oy0 - 1e-12 <= ymin <= iy0 + 1e-12 and iy1 - 1e-12 <= ymax <= oy1 + 1e-12
    if len(ob.corners):  # polygons are exact
        assert (xmin, ymin, xmax, ymax) == inner.bounds


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_discs_and_corners_make_up_the_shape(ob):
    """A circle is its one disc, with no corners; a polygon's corners are its vertices, counter-clockwise."""
    if isinstance(ob, Circle):
        assert ob.discs == ((ob.center, ob.radius),) and ob.corners.shape == (0, 2)
        return
    assert ob.discs == ()
    if isinstance(ob, Rectangle):
        th = math.radians(ob.rotation_deg)
        u, v = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
        w, h = ob.size[0] / 2, ob.size[1] / 2
        expected = [np.asarray(ob.center) + sx * w * u + sy * h * v for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        np.testing.assert_allclose(ob.corners, expected, rtol=0, atol=1e-15)
        truth = shapely.Polygon(expected)
    else:
        truth = shapely.Polygon(ob.vertices)
    ring = shapely.LinearRing(ob.corners)
    assert ring.is_ccw and shapely.Polygon(ob.corners).symmetric_difference(truth).area < 1e-15


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
@pytest.mark.parametrize("grow_m", [0.0, 0.03])
def test_shapely_shapes_bracket_the_exact_area(ob, grow_m):
    """Inscribed <= exact <= circumscribed: a disc's area pi r^2; a convex polygon grown by rho has Steiner's
    area A + P rho + pi rho^2; a polygon's own shape is exact."""
    inner, outer = regions(ob, grow_m)
    assert inner.is_valid and outer.is_valid and inner.difference(outer).area < 1e-15
    if isinstance(ob, Circle):
        exact = math.pi * (ob.radius + grow_m) ** 2
    else:
        v = ob.corners
        w = np.roll(v, -1, axis=0)
        area = 0.5 * np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1])
        if grow_m == 0:
            assert inner.area == pytest.approx(area, rel=1e-12) and inner.equals(outer)
            return
        if not ob.as_polygon().is_convex:
            return  # Steiner's formula holds for convex sets only
        exact = area + np.sum(np.hypot(*(w - v).T)) * grow_m + math.pi * grow_m**2
    assert inner.area < exact < outer.area and outer.area - inner.area < 1e-4 * exact


# ---- segments and capsules -------------------------------------------------------------------


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
@pytest.mark.parametrize("tol", [CONTACT_TOL_M, 0.01])
def test_segments_hit(ob, tol):
    """Hit where the segment reaches deeper than tol into the inscribed region, free where it does not reach
    that deep into the circumscribed one (shapely's inward buffer is the depth)."""
    rng = np.random.default_rng(2)
    a, b = segments(ob, rng)
    inner, outer = regions(ob)
    ls = lines(a, b)
    deep = shapely.intersects(ls, inner.buffer(-(tol + AMBIGUOUS_M), quad_segs=QUAD_SEGS))
    shallow = ~shapely.intersects(ls, outer.buffer(-(tol - AMBIGUOUS_M), quad_segs=QUAD_SEGS)
                                  if tol > AMBIGUOUS_M else outer)
    both_common(deep, shallow, len(a))
    got = ob.segments_hit(a, b, tol)
    assert got.shape == (len(a),) and got.dtype == bool
    assert np.all(got[deep]) and not np.any(got[shallow])


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_segments_distance(ob):
    rng = np.random.default_rng(3)
    a, b = segments(ob, rng)
    inner, outer = regions(ob)
    ls = lines(a, b)
    lo, hi = shapely.distance(ls, outer), shapely.distance(ls, inner)
    got = ob.segments_distance(a, b)
    assert np.all(lo - 1e-12 <= got) and np.all(got <= hi + 1e-12)
    both_common(got == 0, got > 0, len(a))
    if len(ob.corners):  # polygons are exact
        np.testing.assert_allclose(got, hi, rtol=0, atol=1e-12)


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
@pytest.mark.parametrize("radius_m", [0.0, 0.01, 0.05])
def test_capsules_hit(ob, radius_m):
    """A capsule of radius rho meets the interior iff its axis comes nearer than rho (less the tolerance)."""
    rng = np.random.default_rng(4)
    a, b = segments(ob, rng)
    got = ob.capsules_hit(a, b, radius_m)
    if radius_m == 0:
        np.testing.assert_array_equal(got, ob.segments_hit(a, b))
        return
    inner, outer = regions(ob)
    ls = lines(a, b)
    near = shapely.distance(ls, inner) < radius_m - AMBIGUOUS_M
    far = shapely.distance(ls, outer) > radius_m + AMBIGUOUS_M
    both_common(near, far, len(a))
    assert np.all(got[near]) and not np.any(got[far])


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
@pytest.mark.parametrize("radius_m", [0.0, 0.02])
def test_inside_intervals_measure_the_length_inside(ob, radius_m):
    """The union of the intervals, times the segment's length, is the length of the segment in the region grown
    by rho: between its lengths in the inscribed and the circumscribed regions."""
    rng = np.random.default_rng(5)
    a, b = segments(ob, rng, 1000)
    lo, hi = ob.inside_intervals(a, b, radius_m)
    assert lo.shape == hi.shape and lo.shape[0] == len(a)
    got = union_length(np.clip(lo, 0, 1), np.clip(hi, 0, 1)) * np.hypot(*(b - a).T)
    inner, outer = regions(ob, radius_m)
    ls = lines(a, b)
    least, most = shapely.length(shapely.intersection(ls, inner)), shapely.length(shapely.intersection(ls, outer))
    # GEOS spaces a round corner's vertices up to twice the angle asked for: 1e-7 m covers the chords' sagitta.
    slack = 1e-7 if radius_m else 1e-12
    assert np.all(least - slack <= got) and np.all(got <= most + slack)
    both_common(got > 0, got == 0, len(a))
    if len(ob.corners) and radius_m == 0:
        np.testing.assert_allclose(got, least, rtol=0, atol=1e-12)


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_penetration_is_the_deepest_reach(ob):
    """max over the axis of rho - signed distance: at least its value at dense samples (inscribed region), at most
    that (circumscribed region) plus half the sample spacing (a distance is 1-Lipschitz). NaN: non-convex."""
    rng = np.random.default_rng(6)
    a, b = segments(ob, rng, 240)
    if len(ob.corners) and not ob.as_polygon().is_convex:
        assert np.all(np.isnan(ob.penetration(a, b))) and np.all(np.isnan(ob.penetration(a, b, 0.02)))
        return
    k = 301
    u = np.linspace(0.0, 1.0, k)
    pts = (a[:, None, :] + u[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)
    inner, outer = regions(ob, quad_segs=64)  # a looser bracket (7.5e-5 of the radius) is enough here
    s_in, s_out = (shapely_signed(shape, pts).reshape(len(a), k) for shape in (inner, outer))
    half_step = 0.5 * np.hypot(*(b - a).T) / (k - 1)
    for radius_m in (0.0, 0.02):
        got = ob.penetration(a, b, radius_m)
        low, high = np.max(radius_m - s_in, axis=1), np.max(radius_m - s_out, axis=1)
        assert np.all(low - 1e-12 <= got) and np.all(got <= high + half_step + 1e-12)
        both_common(got > 0, got <= 0, len(a))


# ---- arcs and circles ------------------------------------------------------------------------


def random_arcs(ob, rng, n):
    return ArcBatch(around(ob, rng, n), rng.uniform(0.02, 0.5, n), rng.uniform(-7, 7, n), rng.uniform(-7, 7, n))


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_arcs_enter(ob):
    """Enters where a point of the arc lies deep in the inscribed region; free where the arc (its chords, with
    their sagitta) keeps clear of the circumscribed one."""
    rng = np.random.default_rng(7)
    arcs = random_arcs(ob, rng, 400)
    m = 1001
    th = arcs.theta0_rad[:, None] + arcs.sweep_rad[:, None] * np.linspace(0, 1, m)[None]
    pts = arcs.point_at(th)  # (N, m, 2)
    sagitta = arcs.radius * (1 - np.cos(np.abs(arcs.sweep_rad) / (m - 1) / 2))
    inner, outer = regions(ob, quad_segs=64)
    eroded = inner.buffer(-AMBIGUOUS_M, quad_segs=64)
    deep = shapely.contains_xy(eroded, pts[..., 0], pts[..., 1]).any(axis=1)
    clear = shapely.distance(shapely.linestrings(pts), outer) > sagitta + AMBIGUOUS_M
    both_common(deep, clear, len(arcs))
    got = ob.arcs_enter(arcs)
    assert got.shape == (len(arcs),) and np.all(got[deep]) and not np.any(got[clear])


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_circles_may_enter_is_a_safe_screen(ob):
    """Where a circle is screened out, no point of it lies in the interior; some are screened out, some not."""
    rng = np.random.default_rng(8)
    n = 600
    centers, radii = around(ob, rng, n, margin=2.0), rng.uniform(0.01, 0.6, n)
    got = ob.circles_may_enter(centers, radii)
    both_common(got, ~got, n)
    th = np.linspace(0, 2 * np.pi, 721)
    pts = centers[~got, None, :] + radii[~got, None, None] * np.stack([np.cos(th), np.sin(th)], axis=-1)
    inner, _ = regions(ob)
    assert not np.any(shapely.contains_xy(inner, pts[..., 0], pts[..., 1]))


# ---- motion and pictures ---------------------------------------------------------------------


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_translated_and_anchor(ob):
    offset = np.array([0.37, -0.21])
    moved = ob.translated(offset)
    assert type(moved) is type(ob)
    truth = shapely.affinity.translate(ob.to_shapely(quad_segs=QUAD_SEGS), *offset)
    assert moved.to_shapely(quad_segs=QUAD_SEGS).symmetric_difference(truth).area < 1e-12 * truth.area
    np.testing.assert_allclose(moved.anchor, ob.anchor + offset, rtol=0, atol=1e-15)
    if isinstance(ob, Polygon):  # the mean of the vertices
        np.testing.assert_allclose(ob.anchor, np.mean(np.asarray(truth.exterior.coords)[:-1] - offset, axis=0), rtol=0,
                                   atol=1e-15)
    else:  # the centre: the centroid of a circle or rectangle
        np.testing.assert_allclose(ob.anchor, np.asarray(truth.centroid.coords[0]) - offset, rtol=0,
                                   atol=1e-12)


def outline(patch):
    """The patch's outline in data coordinates as a shapely ring (its Bezier arcs evaluated densely)."""
    path = patch.get_path().transformed(patch.get_patch_transform())
    pts = np.concatenate([segment(np.linspace(0.0, 1.0, 65)) for segment, _ in path.iter_bezier()])
    return shapely.LinearRing(pts)


@pytest.mark.parametrize("ob", KINDS, ids=IDS)
def test_patch_draws_the_shape_and_follows_it(ob):
    """The patch's outline is the shape's boundary (a circle's within matplotlib's Bezier arcs, 3e-4 of the
    radius); moved and, for a disc, grown, it is the boundary of the moved and grown shape."""
    matplotlib.use("Agg")
    patch = ob.patch(facecolor="0.5", alpha=0.4)
    assert patch.get_alpha() == 0.4
    tol = 3e-4 * ob.radius if isinstance(ob, Circle) else 1e-12

    def agree(shape, tol_m):  # each outline within tol_m of the other: the Hausdorff distance, point to line
        drawn, exact = outline(patch), shape.exterior
        assert np.max(shapely.distance(shapely.points(np.asarray(drawn.coords)), exact)) < tol_m
        assert np.max(shapely.distance(shapely.points(np.asarray(exact.coords)), drawn)) < tol_m

    agree(ob.to_shapely(quad_segs=QUAD_SEGS), tol)
    moved = ob.translated((0.1, -0.05))
    moved.update_patch(patch)
    agree(moved.to_shapely(quad_segs=QUAD_SEGS), tol)
    if ob.patch_can_grow:
        moved.update_patch(patch, 0.05)
        agree(moved.to_shapely(0.05, quad_segs=QUAD_SEGS), 3e-4 * (ob.radius + 0.05))
    else:
        with pytest.raises(ValueError, match="grow_m must be 0"):
            moved.update_patch(patch, 0.05)
