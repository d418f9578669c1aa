"""Exact segment-collision tests (:mod:`scara.geometry.segments`) against independent oracles.

Semantics under test (module docstrings): obstacles are open sets; a segment
collides only if it enters an obstacle deeper than ``CONTACT_TOL_M`` (1e-9 m),
so touching a boundary (tangent, corner, running along an edge) is free.
``segments_free`` also requires the segment to stay in the arm's annulus
``r_min <= |p - base| <= r_max``.

Oracles, independent of the module's arithmetic:

* polygons: GEOS (shapely) exact predicates. A segment collides iff its
  interior meets the polygon's interior, ``relate_pattern(line, poly,
  'T********')``. Random comparisons leave out only the segments whose
  penetration depth is ambiguous at the tolerance scale: those that meet the
  interior but never reach the polygon eroded by ``AMBIGUOUS_M`` (a negative
  buffer). Segments the oracle calls free have depth exactly 0 and are always
  compared.
* circles and the reach annulus: the exact point-to-segment distance of GEOS
  (``shapely.distance(Point, LineString)``), cross-checked against a root test
  of the quadratic ``|a + t d - c|^2 = r^2``; cases within ``AMBIGUOUS_M`` of
  the radius are left out of the random comparison.

Near-boundary cases (tangents, corners, edges, tolerance-scale depths) are
constructed with known answers below.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from scara.model.arm import PAPER_ARM, Arm
from scara.geometry.segments import (
    segments_free,
    segments_hit_circle,
    segments_hit_convex_polygon,
    segments_hit_obstacle,
    segments_hit_polygon,
    segments_in_reach,
)
from scara.geometry.obstacles import CONTACT_TOL_M, Circle, Polygon, Rectangle

#: Half-width [m] of the band around a boundary where random comparisons are
#: not made (a thousand times the contact tolerance).
AMBIGUOUS_M = 1e-6

#: Random segments compared per obstacle family (filled in by the tests, used
#: only for the report printed with ``pytest -s``).
N_COMPARED: dict[str, int] = {}


def _count(kind: str, n: int) -> None:
    N_COMPARED[kind] = N_COMPARED.get(kind, 0) + int(n)


# --------------------------------------------------------------------------
# Shapes
# --------------------------------------------------------------------------


def poly(vertices) -> Polygon:
    return Polygon(tuple(map(tuple, np.asarray(vertices, dtype=float))))


def is_convex(shape) -> bool:
    return shape.as_polygon().is_convex


SQUARE = poly([(0, 0), (1, 0), (1, 1), (0, 1)])
# U: two arms x in [0, 1] and [2, 3] up to y = 3 on a base y in [0, 1];
# notch (outside) [1, 2] x [1, 3]; reflex corners (1, 1) and (2, 1).
U_SHAPE = poly([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
# L: [0, 2] x [0, 1] plus [0, 1] x [1, 2]; reflex corner (1, 1).
L_SHAPE = poly([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
# Comb with three teeth, given clockwise (normalised by Polygon).
COMB = poly([(0, 0), (0, 2), (1, 2), (1, 1), (2, 1), (2, 2), (3, 2), (3, 1), (4, 1), (4, 2), (5, 2), (5, 0)][::-1])


def random_star_polygon(rng, n, center=(0.4, 0.4)):
    """Simple, generally non-convex: random radii at sorted angles."""
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(0.05, 0.3, n)
    return np.c_[center[0] + rad * np.cos(ang), center[1] + rad * np.sin(ang)]


def random_convex_polygon(rng, n):
    hull = shapely.convex_hull(shapely.multipoints(rng.uniform(0.1, 0.7, size=(n, 2))))
    return np.asarray(hull.exterior.coords)[:-1]


# --------------------------------------------------------------------------
# Oracles
# --------------------------------------------------------------------------


def lines_of(a, b):
    return shapely.linestrings(np.stack([a, b], axis=1))


def polygon_oracle(a, b, obstacle):
    """``(hit, ambiguous)``: hit = the segment's interior meets the open polygon
    (exact GEOS predicate); ambiguous = hit, yet the segment never gets
    ``AMBIGUOUS_M`` deep."""
    sh = shapely.Polygon(obstacle.as_polygon().array)
    assert sh.is_valid
    lines = lines_of(a, b)
    hit = shapely.relate_pattern(lines, sh, "T********")
    eroded = sh.buffer(-AMBIGUOUS_M, quad_segs=32)
    deep = shapely.intersects(lines, eroded)
    assert not np.any(deep & ~hit)  # consistency of the oracle itself
    return hit, hit & ~deep


def distance_to_segments(point, a, b):
    """Exact (GEOS) distance from ``point`` to each segment ``ab``."""
    return shapely.distance(shapely.Point(point), lines_of(a, b))


def quadratic_enters_open_disc(a, b, c, r):
    """Does ``a + t (b - a)``, t in [0, 1], enter the open disc? Via the roots of
    ``|a + t d - c|^2 - r^2 = A t^2 + 2 B t + C``."""
    d = b - a
    f = a - np.asarray(c, dtype=float)
    A = np.sum(d * d, axis=1)
    B = np.sum(d * f, axis=1)
    C = np.sum(f * f, axis=1) - r * r
    end = C + 2 * B + A  # value at t = 1
    with np.errstate(divide="ignore", invalid="ignore"):
        t_star = -B / A
    vertex_inside = (A > 0) & (t_star > 0) & (t_star < 1) & (B * B - A * C > 0)
    return (C < 0) | (end < 0) | vertex_inside


def mixed_segments(rng, n, vertices, margin=0.3):
    """Random segments around a polygon: uniform in an enlarged bounding box,
    with one or both ends at vertices, and short ones near random boundary
    points. Zero-length segments are dropped."""
    v = np.asarray(vertices, dtype=float)
    lo, hi = v.min(axis=0), v.max(axis=0)
    span = hi - lo
    a = rng.uniform(lo - margin * span, hi + margin * span, size=(n, 2))
    b = rng.uniform(lo - margin * span, hi + margin * span, size=(n, 2))
    q = n // 8
    a[: 2 * q] = v[rng.integers(0, len(v), 2 * q)]  # one end at a vertex
    b[:q] = v[rng.integers(0, len(v), q)]  # both ends at vertices
    i = rng.integers(0, len(v), 2 * q)
    on_edge = v[i] + rng.uniform(0, 1, (2 * q, 1)) * (np.roll(v, -1, axis=0)[i] - v[i])
    scale = 0.03 * float(span.max())
    a[2 * q : 4 * q] = on_edge + rng.normal(scale=scale, size=(2 * q, 2))
    b[2 * q : 4 * q] = on_edge + rng.normal(scale=scale, size=(2 * q, 2))
    keep = np.any(a != b, axis=1)
    return a[keep], b[keep]


def grid_segments(lo, hi, step):
    """Every segment between two distinct points of a square grid (exact
    coordinates): many pass exactly through vertices and along edges."""
    g = np.arange(lo, hi + step / 2, step)
    pts = np.array([(x, y) for x in g for y in g])
    i, j = np.triu_indices(len(pts), k=1)
    return pts[i], pts[j]


def assert_matches_polygon_oracle(a, b, obstacle, got, kind, max_ambiguous=0.02):
    hit, ambiguous = polygon_oracle(a, b, obstacle)
    assert ambiguous.mean() <= max_ambiguous, f"{ambiguous.sum()} ambiguous of {len(a)}"
    # The sample must exercise both answers.
    assert 0.05 < hit.mean() < 0.95, hit.mean()
    keep = ~ambiguous
    bad = np.flatnonzero(keep & (got != hit))
    assert bad.size == 0, (
        f"{bad.size} disagreements with shapely, e.g. a={a[bad[0]].tolist()} b={b[bad[0]].tolist()} "
        f"oracle hit={bool(hit[bad[0]])}"
    )
    _count(kind, keep.sum())


# --------------------------------------------------------------------------
# Random comparisons: polygons
# --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(8))
def test_random_star_polygon_matches_shapely(seed):
    rng = np.random.default_rng(1000 + seed)
    p = poly(random_star_polygon(rng, int(rng.integers(4, 13))))
    a, b = mixed_segments(rng, 3000, p.array)
    got = segments_hit_polygon(a, b, p)
    assert_matches_polygon_oracle(a, b, p, got, "non-convex (random star)")
    # Dispatch (convex or not) gives the same answers as the general routine.
    np.testing.assert_array_equal(segments_hit_obstacle(a, b, p), got)


@pytest.mark.parametrize("shape", [U_SHAPE, L_SHAPE, COMB], ids=["U", "L", "comb"])
def test_named_nonconvex_polygon_matches_shapely(shape):
    assert not is_convex(shape)
    rng = np.random.default_rng(7)
    a, b = mixed_segments(rng, 4000, shape.array)
    got = segments_hit_obstacle(a, b, shape)
    assert_matches_polygon_oracle(a, b, shape, got, "non-convex (U, L, comb)")


@pytest.mark.parametrize(
    "shape, step",
    [(U_SHAPE, 0.5), (L_SHAPE, 0.25), (COMB, 0.5), (SQUARE, 0.125), (Rectangle((0.5, 0.25), (0.5, 0.25), 90.0), 0.125)],
    ids=["U", "L", "comb", "square", "rect90"],
)
def test_grid_segments_exact_degenerate_cases(shape, step):
    """All segments between grid points: the grid contains every vertex, so
    thousands of segments pass exactly through corners, end on edges or run
    along them. Coordinates are exact binary fractions, so the oracle's answer
    is exact and no depth is ambiguous."""
    v = shape.as_polygon().array
    lo, hi = float(v.min()) - step, float(v.max()) + step
    a, b = grid_segments(lo, hi, step)
    hit, ambiguous = polygon_oracle(a, b, shape)
    assert not ambiguous.any()
    np.testing.assert_array_equal(segments_hit_obstacle(a, b, shape), hit)
    np.testing.assert_array_equal(segments_hit_polygon(a, b, shape.as_polygon()), hit)
    if is_convex(shape.as_polygon()):
        np.testing.assert_array_equal(segments_hit_convex_polygon(a, b, shape.as_polygon()), hit)
    _count("grid (exact degenerate)", len(a))


@pytest.mark.parametrize("seed", range(8))
def test_random_convex_polygon_matches_shapely(seed):
    rng = np.random.default_rng(2000 + seed)
    p = poly(random_convex_polygon(rng, int(rng.integers(3, 15))))
    assert is_convex(p)
    a, b = mixed_segments(rng, 10000, p.array)
    got = segments_hit_convex_polygon(a, b, p)
    assert_matches_polygon_oracle(a, b, p, got, "convex polygon")
    np.testing.assert_array_equal(segments_hit_obstacle(a, b, p), got)


@pytest.mark.parametrize("rotation", [0.0, 17.0, 45.0, 90.0, -123.4, 200.0])
def test_rotated_rectangle_matches_shapely(rotation):
    rng = np.random.default_rng(int(10000 + rotation * 10))
    rect = Rectangle((0.4, 0.3), (0.3, 0.1), rotation)
    a, b = mixed_segments(rng, 10000, rect.polygon.array)
    got = segments_hit_obstacle(a, b, rect)
    assert_matches_polygon_oracle(a, b, rect, got, "rotated rectangle")


@pytest.mark.parametrize("seed", range(6))
def test_convex_and_general_polygon_routines_agree(seed):
    """Liang-Barsky and the general split-at-boundary routine implement the same
    predicate; on convex shapes they must agree (outside the tolerance band)."""
    rng = np.random.default_rng(3000 + seed)
    if seed % 2:
        p = Rectangle((0.4, 0.3), (0.3, 0.1), float(rng.uniform(-180, 180))).polygon
    else:
        p = poly(random_convex_polygon(rng, int(rng.integers(3, 15))))
    a, b = mixed_segments(rng, 2500, p.array)
    convex = segments_hit_convex_polygon(a, b, p)
    general = segments_hit_polygon(a, b, p)
    hit, ambiguous = polygon_oracle(a, b, p)
    keep = ~ambiguous
    np.testing.assert_array_equal(convex[keep], general[keep])
    np.testing.assert_array_equal(convex[keep], hit[keep])
    _count("convex: Liang-Barsky vs general", keep.sum())


@pytest.mark.parametrize("rotation", [0.0, 90.0, 33.3, -150.0])
def test_rectangle_slab_and_liang_barsky_agree_everywhere(rotation):
    """The slab routine for rectangles and Liang-Barsky on the rectangle's polygon
    are two implementations of one predicate: they must agree on every segment,
    including ones on grid points through corners and along edges."""
    rng = np.random.default_rng(int(rotation * 10) % 2**32)
    rect = Rectangle((0.4, 0.3), (0.3, 0.1), rotation)
    a, b = mixed_segments(rng, 4000, rect.polygon.array)
    grid = np.array([(x, y) for x in np.linspace(0.1, 0.7, 7) for y in np.linspace(0.1, 0.5, 5)])
    ga, gb = np.repeat(grid, len(grid), axis=0), np.tile(grid, (len(grid), 1))
    a, b = np.vstack([a, ga, rect.polygon.array]), np.vstack([b, gb, np.roll(rect.polygon.array, -1, axis=0)])
    np.testing.assert_array_equal(
        segments_hit_obstacle(a, b, rect), segments_hit_convex_polygon(a, b, rect.polygon)
    )


# --------------------------------------------------------------------------
# Random comparisons: circles and reach
# --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(5))
def test_random_circle_matches_exact_distance(seed):
    rng = np.random.default_rng(4000 + seed)
    c = rng.uniform(-0.5, 0.5, 2)
    r = float(rng.uniform(0.05, 0.3))
    n = 20000
    a = c + rng.uniform(-2 * r, 2 * r, (n, 2))
    b = c + rng.uniform(-2 * r, 2 * r, (n, 2))
    # A quarter start on (a rounded point of) the circle, a quarter are short
    # segments near it.
    q = n // 4
    ang = rng.uniform(0, 2 * np.pi, 2 * q)
    ring = c + r * np.c_[np.cos(ang), np.sin(ang)]
    a[:q] = ring[:q]
    a[q : 2 * q] = ring[q:] + rng.normal(scale=0.02 * r, size=(q, 2))
    b[q : 2 * q] = ring[q:] + rng.normal(scale=0.05 * r, size=(q, 2))
    a[-10:] = b[-10:]  # a few zero-length segments too

    dist = distance_to_segments(c, a, b)
    expected = dist < r - CONTACT_TOL_M
    ambiguous = np.abs(dist - r) < AMBIGUOUS_M
    quad = quadratic_enters_open_disc(a, b, c, r)
    keep = ~ambiguous
    assert keep.mean() > 0.7
    assert 0.2 < expected[keep].mean() < 0.8
    np.testing.assert_array_equal(quad[keep], expected[keep])  # the two oracles agree

    circle = Circle(tuple(c), r)
    got = segments_hit_circle(a, b, c, r)
    np.testing.assert_array_equal(got[keep], expected[keep])
    np.testing.assert_array_equal(segments_hit_obstacle(a, b, circle), got)
    np.testing.assert_array_equal(segments_free(a, b, [circle]), ~got)
    _count("circle", keep.sum())


REACH_ARMS = [PAPER_ARM, PAPER_ARM.at((0.3, -0.2)), Arm(l1_m=0.2, l2_m=0.5, base_xy_m=(-1.0, 0.5)), Arm(l1_m=0.4, l2_m=0.4)]


@pytest.mark.parametrize("arm", REACH_ARMS, ids=["paper", "paper-moved", "l1<l2", "l1=l2"])
def test_random_reach_matches_exact_distance(arm):
    rng = np.random.default_rng(5000)
    base = np.asarray(arm.base_xy_m)
    n = 20000
    a = base + rng.uniform(-1.1, 1.1, (n, 2)) * arm.r_max_m
    b = base + rng.uniform(-1.1, 1.1, (n, 2)) * arm.r_max_m
    q = n // 4  # short segments near the base, many crossing the inner disc
    a[:q] = base + rng.uniform(-3, 3, (q, 2)) * max(arm.r_min_m, 0.02)
    b[:q] = base + rng.uniform(-3, 3, (q, 2)) * max(arm.r_min_m, 0.02)

    base_pt = shapely.Point(base)
    ra = shapely.distance(base_pt, shapely.points(a))
    rb = shapely.distance(base_pt, shapely.points(b))
    d_line = distance_to_segments(base, a, b)
    expected = (ra <= arm.r_max_m) & (rb <= arm.r_max_m) & (d_line >= arm.r_min_m)
    ambiguous = (
        (np.abs(ra - arm.r_max_m) < AMBIGUOUS_M)
        | (np.abs(rb - arm.r_max_m) < AMBIGUOUS_M)
        | (np.abs(d_line - arm.r_min_m) < AMBIGUOUS_M)
    )
    keep = ~ambiguous
    assert 0.1 < expected[keep].mean() < 0.9
    got = segments_in_reach(a, b, arm)
    np.testing.assert_array_equal(got[keep], expected[keep])
    np.testing.assert_array_equal(segments_free(a, b, [], arm), got)
    if arm.r_min_m > 0:  # some reachable-ended segments cross the inner disc
        ends_ok = keep & (ra <= arm.r_max_m) & (rb <= arm.r_max_m) & (ra >= arm.r_min_m) & (rb >= arm.r_min_m)
        assert np.any(ends_ok & ~expected)
    _count("reach annulus", keep.sum())


def test_random_scene_segments_free_matches_oracles():
    """Several obstacles of every kind plus the arm: free iff in reach and no
    obstacle's oracle reports a hit."""
    arm = PAPER_ARM.at((0.1, 0.05))
    obstacles = [
        Circle((0.35, 0.2), 0.1),
        Rectangle((-0.2, 0.3), (0.3, 0.15), 30.0),
        poly([(0.2, -0.4), (0.45, -0.35), (0.3, -0.15)]),
        Polygon(tuple((0.1 * x - 0.5, 0.1 * y - 0.4) for x, y in U_SHAPE.vertices)),
    ]
    rng = np.random.default_rng(6000)
    n = 5000
    a = rng.uniform(-0.7, 0.8, (n, 2))
    b = a + rng.normal(scale=0.25, size=(n, 2))
    base = np.asarray(arm.base_xy_m)
    ra, rb = np.hypot(*(a - base).T), np.hypot(*(b - base).T)
    d_line = distance_to_segments(base, a, b)
    expected = (ra <= arm.r_max_m) & (rb <= arm.r_max_m) & (d_line >= arm.r_min_m)
    ambiguous = (np.abs(ra - arm.r_max_m) < AMBIGUOUS_M) | (np.abs(rb - arm.r_max_m) < AMBIGUOUS_M)
    ambiguous |= np.abs(d_line - arm.r_min_m) < AMBIGUOUS_M
    for ob in obstacles:
        if ob.discs:  # a disc: GEOS's exact distance from its centre
            ((center, radius),) = ob.discs
            dist = distance_to_segments(center, a, b)
            hit = dist < radius
            ambiguous |= np.abs(dist - radius) < AMBIGUOUS_M
        else:
            hit, amb = polygon_oracle(a, b, ob)
            ambiguous |= amb
        expected &= ~hit
    keep = ~ambiguous
    got = segments_free(a, b, obstacles, arm)
    assert got.shape == (n,) and got.dtype == bool
    assert 0.1 < expected[keep].mean() < 0.9
    np.testing.assert_array_equal(got[keep], expected[keep])
    # Order of the obstacles does not matter.
    np.testing.assert_array_equal(segments_free(a, b, obstacles[::-1], arm), got)
    _count("scene (segments_free)", keep.sum())


# --------------------------------------------------------------------------
# Constructed cases: circle
# --------------------------------------------------------------------------

# Centre and radius are exact binary fractions, so tangents are exact.
CIRCLE = Circle((0.5, 0.25), 0.25)
_D45 = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4)])
_T45 = np.asarray(CIRCLE.center) + CIRCLE.radius * _D45  # a rounded point on the circle

CIRCLE_CASES = [
    # (id, a, b, expected hit); the exact-distance oracle is checked too, except
    # for the tolerance-band cases (ids containing "tol") and the rounded
    # tangent (a tangent point computed with cos/sin is off by ~1e-17 m).
    ("tangent", (0.0, 0.5), (1.0, 0.5), False),
    ("tangent-1e-6-inward", (0.0, 0.5 - 1e-6), (1.0, 0.5 - 1e-6), True),
    ("tangent-0.5e-9-inward-within-tol", (0.0, 0.5 - 0.5e-9), (1.0, 0.5 - 0.5e-9), False),
    ("tangent-2e-9-inward-beyond-tol", (0.0, 0.5 - 2e-9), (1.0, 0.5 - 2e-9), True),
    ("tangent-45deg-rounded", tuple(_T45 + 0.3 * _D45[::-1] * (-1, 1)), tuple(_T45 - 0.3 * _D45[::-1] * (-1, 1)), False),
    ("tangent-45deg-1e-6-inward", tuple(_T45 - 1e-6 * _D45 + 0.3 * _D45[::-1] * (-1, 1)), tuple(_T45 - 1e-6 * _D45 - 0.3 * _D45[::-1] * (-1, 1)), True),
    ("chord-through-centre", (0.0, 0.25), (1.0, 0.25), True),
    ("chord-off-centre", (0.2, 0.0), (0.9, 0.45), True),
    ("ends-on-circle-radially", (1.5, 0.25), (0.75, 0.25), False),
    ("ends-on-circle-from-below", (0.5, -0.5), (0.5, 0.0), False),
    ("ends-1e-6-inside", (0.5, -0.5), (0.5, 1e-6), True),
    ("starts-on-circle-outward", (0.5, 0.5), (0.7, 0.9), False),
    ("wholly-inside", (0.4, 0.2), (0.6, 0.3), True),
    ("line-crosses-but-segment-stops-short", (1.0, 0.25), (2.0, 0.25), False),
    ("line-crosses-behind-start", (0.5, 0.6), (0.5, 1.0), False),
    ("zero-length-inside", (0.5, 0.3), (0.5, 0.3), True),
    ("zero-length-outside", (1.0, 1.0), (1.0, 1.0), False),
    ("zero-length-on-circle", (0.75, 0.25), (0.75, 0.25), False),
]


@pytest.mark.parametrize("a, b, expected", [c[1:] for c in CIRCLE_CASES], ids=[c[0] for c in CIRCLE_CASES])
def test_circle_constructed(a, b, expected, request):
    a2, b2 = np.array([a], dtype=float), np.array([b], dtype=float)
    if "tol" not in request.node.callspec.id and "rounded" not in request.node.callspec.id:
        dist = distance_to_segments(CIRCLE.center, a2, b2)[0] if a != b else np.hypot(*np.subtract(a, CIRCLE.center))
        assert (dist < CIRCLE.radius) == expected
    assert segments_hit_circle(a2, b2, CIRCLE.center, CIRCLE.radius)[0] == expected
    assert segments_hit_obstacle(a2, b2, CIRCLE)[0] == expected
    assert segments_free(a2, b2, [CIRCLE])[0] == (not expected)


# --------------------------------------------------------------------------
# Constructed cases: polygons
# --------------------------------------------------------------------------

ROT_RECT = Rectangle((0.3, 0.2), (0.4, 0.2), 30.0)
SQUARE_RECT = Rectangle((0.5, 0.5), (1.0, 1.0))

# (id, obstacle, a, b, expected hit, check against shapely). The shapely check
# is skipped only where the depth is positive but at most the tolerance (the
# oracle cannot see the tolerance) or rounded (floating-point corners).
POLYGON_CASES = [
    # Square [0, 1]^2, as a Polygon and as a Rectangle.
    *[
        (f"{name}-{sid}", ob, a, b, hit, check)
        for name, ob in (("square", SQUARE), ("square-rect", SQUARE_RECT))
        for sid, a, b, hit, check in [
            ("through-one-corner-from-outside", (0.5, 1.5), (1.5, 0.5), False, True),
            ("ends-at-corner-from-outside", (2.0, 2.0), (1.0, 1.0), False, True),
            ("starts-at-corner-outward", (1.0, 1.0), (2.0, 3.0), False, True),
            ("starts-at-corner-inward", (1.0, 1.0), (0.5, 0.75), True, True),
            ("along-edge-exactly", (0.0, 0.0), (1.0, 0.0), False, True),
            ("along-edge-part", (0.25, 0.0), (0.75, 0.0), False, True),
            ("along-edge-and-beyond-both-ends", (-0.5, 0.0), (1.5, 0.0), False, True),
            ("along-edge-and-beyond-one-end", (0.5, 1.0), (2.0, 1.0), False, True),
            ("along-edge-1e-6-inside", (-0.5, 1e-6), (1.5, 1e-6), True, True),
            ("along-edge-0.5e-9-inside-within-tol", (-0.5, 0.5e-9), (1.5, 0.5e-9), False, False),
            ("along-edge-2e-9-inside-beyond-tol", (-0.5, 2e-9), (1.5, 2e-9), True, False),
            ("diagonal-corner-to-corner", (0.0, 0.0), (1.0, 1.0), True, True),
            ("diagonal-extended", (-1.0, -1.0), (2.0, 2.0), True, True),
            ("anti-diagonal-through-two-corners", (-1.0, 2.0), (2.0, -1.0), True, True),
            ("ends-on-edge-from-outside", (0.5, -1.0), (0.5, 0.0), False, True),
            ("ends-1e-6-inside", (0.5, -1.0), (0.5, 1e-6), True, True),
            ("ends-1.5e-9-inside-beyond-tol", (0.5, -1.0), (0.5, 1.5e-9), True, False),
            ("ends-0.5e-9-inside-within-tol", (0.5, -1.0), (0.5, 0.5e-9), False, False),
            ("crossing", (-0.5, 0.3), (1.5, 0.6), True, True),
            ("wholly-inside", (0.2, 0.2), (0.8, 0.7), True, True),
            ("wholly-outside", (1.2, -0.5), (2.0, 1.5), False, True),
            ("zero-length-inside", (0.5, 0.5), (0.5, 0.5), True, False),
            ("zero-length-outside", (1.5, 0.5), (1.5, 0.5), False, False),
            ("zero-length-on-edge", (1.0, 0.5), (1.0, 0.5), False, False),
            ("zero-length-at-corner", (1.0, 1.0), (1.0, 1.0), False, False),
        ]
    ],
    # L shape: reflex corner (1, 1); outside quadrant there is x > 1, y > 1.
    ("L-touches-reflex-corner-from-outside", L_SHAPE, (2.0, 2.0), (1.0, 1.0), False, True),
    ("L-through-reflex-corner-into-interior", L_SHAPE, (2.0, 2.0), (0.5, 0.5), True, True),
    ("L-vertex-to-vertex-through-concavity", L_SHAPE, (2.0, 1.0), (1.0, 2.0), False, True),
    ("L-vertex-to-vertex-through-interior", L_SHAPE, (0.0, 0.0), (1.0, 1.0), True, True),
    ("L-vertex-to-vertex-via-reflex-corner", L_SHAPE, (2.0, 0.0), (0.0, 2.0), True, True),
    ("L-collinear-edge-partial-overlap-outside", L_SHAPE, (1.5, 1.0), (2.5, 1.0), False, True),
    ("L-collinear-edge-overlap-into-interior", L_SHAPE, (0.5, 1.0), (1.5, 1.0), True, True),
    ("L-along-both-reflex-edges", L_SHAPE, (1.0, 2.0), (1.0, 1.0), False, True),
    # U shape: notch [1, 2] x [1, 3], reflex corners (1, 1) and (2, 1).
    ("U-touches-reflex-corner-from-notch", U_SHAPE, (1.5, 2.0), (1.0, 1.0), False, True),
    ("U-touches-other-reflex-corner", U_SHAPE, (1.5, 2.5), (2.0, 1.0), False, True),
    ("U-through-reflex-corner-into-base", U_SHAPE, (1.5, 1.5), (0.5, 0.5), True, True),
    ("U-inside-notch", U_SHAPE, (1.2, 2.0), (1.8, 2.6), False, True),
    ("U-notch-wall-to-wall", U_SHAPE, (1.0, 2.0), (2.0, 2.0), False, True),
    ("U-notch-wall-to-wall-plus-1e-6", U_SHAPE, (1.0 - 1e-6, 2.0), (2.0 + 1e-6, 2.0), True, True),
    ("U-notch-clips-left-arm", U_SHAPE, (1.5, 2.0), (0.9, 2.9), True, True),
    ("U-across-notch-and-both-arms", U_SHAPE, (0.5, 2.0), (2.5, 2.0), True, True),
    ("U-above-opening", U_SHAPE, (0.5, 3.5), (2.5, 3.5), False, True),
    ("U-along-top-edges-and-opening", U_SHAPE, (-1.0, 3.0), (4.0, 3.0), False, True),
    ("U-along-top-1e-6-below", U_SHAPE, (-1.0, 3.0 - 1e-6), (4.0, 3.0 - 1e-6), True, True),
    ("U-vertex-to-vertex-through-interior", U_SHAPE, (0.0, 0.0), (2.0, 1.0), True, True),
    ("U-vertex-to-vertex-anti-diagonal", U_SHAPE, (0.0, 3.0), (3.0, 0.0), True, True),
    ("U-vertex-to-vertex-through-notch", U_SHAPE, (1.0, 3.0), (2.0, 1.0), False, True),
    ("U-vertex-to-vertex-across-opening", U_SHAPE, (1.0, 3.0), (2.0, 3.0), False, True),
    ("U-vertex-to-vertex-along-notch-floor", U_SHAPE, (1.0, 1.0), (2.0, 1.0), False, True),
    ("U-vertex-to-vertex-notch-then-right-arm", U_SHAPE, (1.0, 1.0), (3.0, 3.0), True, True),
    ("U-collinear-floor-into-right-arm", U_SHAPE, (1.5, 1.0), (2.5, 1.0), True, True),
    ("U-collinear-wall-and-beyond", U_SHAPE, (2.0, 2.0), (2.0, 4.0), False, True),
    ("U-collinear-bottom-partial", U_SHAPE, (-1.0, 0.0), (1.0, 0.0), False, True),
    ("U-collinear-wall-into-base", U_SHAPE, (1.0, 0.5), (1.0, 2.0), True, True),
    ("U-ends-1.5e-9-inside-beyond-tol", U_SHAPE, (0.5, -1.0), (0.5, 1.5e-9), True, False),
    ("U-along-bottom-2e-9-inside-beyond-tol", U_SHAPE, (-1.0, 2e-9), (4.0, 2e-9), True, False),
    ("U-along-bottom-0.5e-9-inside-within-tol", U_SHAPE, (-1.0, 0.5e-9), (4.0, 0.5e-9), False, False),
    ("U-zero-length-in-arm", U_SHAPE, (0.5, 2.0), (0.5, 2.0), True, False),
    ("U-zero-length-in-notch", U_SHAPE, (1.5, 2.0), (1.5, 2.0), False, False),
    ("U-zero-length-at-reflex-corner", U_SHAPE, (1.0, 1.0), (1.0, 1.0), False, False),
]


def _verdicts(a, b, ob):
    """Every implementation's answer to 'does segment ab collide with ob?'."""
    a2, b2 = np.array([a], dtype=float), np.array([b], dtype=float)
    p = ob.as_polygon()
    out = {
        "segments_hit_polygon": bool(segments_hit_polygon(a2, b2, p)[0]),
        "segments_hit_obstacle": bool(segments_hit_obstacle(a2, b2, ob)[0]),
        "not segments_free": not bool(segments_free(a2, b2, [ob])[0]),
    }
    if is_convex(p):
        out["segments_hit_convex_polygon"] = bool(segments_hit_convex_polygon(a2, b2, p)[0])
    return out


def assert_all_say(a, b, ob, expected):
    verdicts = _verdicts(a, b, ob)
    assert verdicts == dict.fromkeys(verdicts, expected)


@pytest.mark.parametrize(
    "ob, a, b, expected, check", [c[1:] for c in POLYGON_CASES], ids=[c[0] for c in POLYGON_CASES]
)
def test_polygon_constructed(ob, a, b, expected, check):
    if check:  # the stated answer is also the exact oracle's
        hit, _ = polygon_oracle(np.array([a], float), np.array([b], float), ob)
        assert bool(hit[0]) == expected
    elif a == b:  # zero length: the point oracle
        sh = shapely.Polygon(ob.as_polygon().array)
        inside = shapely.contains_xy(sh, *a) and sh.exterior.distance(shapely.Point(a)) > CONTACT_TOL_M
        assert inside == expected
    assert_all_say(a, b, ob, expected)


def _tangent_at_corner(rect: Rectangle, k: int, inward: float):
    """A segment through corner ``k`` perpendicular to the centre-corner
    diagonal (a supporting line touching only that corner), moved ``inward``
    metres toward the centre."""
    corner = rect.polygon.array[k]
    n = corner - np.asarray(rect.center)
    n /= np.hypot(*n)
    t = np.array([-n[1], n[0]])
    p = corner - inward * n
    return tuple(p + 0.2 * t), tuple(p - 0.2 * t)


@pytest.mark.parametrize("k", range(4))
def test_rotated_rectangle_grazing_corner(k):
    a, b = _tangent_at_corner(ROT_RECT, k, 0.0)
    assert_all_say(a, b, ROT_RECT, False)  # grazes: free
    a, b = _tangent_at_corner(ROT_RECT, k, 1e-6)
    assert_all_say(a, b, ROT_RECT, True)  # clips the corner
    a, b = _tangent_at_corner(ROT_RECT, k, 1e-5)  # deep enough for the oracle
    hit, ambiguous = polygon_oracle(np.array([a]), np.array([b]), ROT_RECT)
    assert hit[0] and not ambiguous[0]
    assert_all_say(a, b, ROT_RECT, True)
    # Ending exactly at the computed corner, coming from outside along the diagonal.
    corner = ROT_RECT.polygon.array[k]
    out = tuple(2 * corner - np.asarray(ROT_RECT.center))
    assert_all_say(out, tuple(corner), ROT_RECT, False)


def _corner_clip(h: float):
    """A segment clipping the convex corner (0, 0) of a shape whose interior
    near it is x > 0, y > 0, along the line x + 2 y = 2 h. Its chord runs from
    (2h, 0) to (0, h); the depth min(x, y) along it peaks at (2h/3, 2h/3), so
    the penetration depth is exactly 2h/3 (the other edges are far away)."""
    d = np.array([2.0, -1.0])
    a = np.array([2 * h, 0.0]) + 0.25 * d
    b = np.array([0.0, h]) - 0.25 * d
    return tuple(a), tuple(b)


@pytest.mark.parametrize(
    "depth, expected",
    [(0.5e-9, False), (0.9e-9, False), (1.8e-9, True), (5e-9, True), (1e-6, True)],
)
def test_corner_clip_depth_tolerance(depth, expected):
    """Clipping a corner: free below the tolerance, a collision beyond it (for
    the square via both routines and for the U shape via the general one)."""
    a, b = _corner_clip(1.5 * depth)
    for ob in (SQUARE, U_SHAPE):
        assert_all_say(a, b, ob, expected)


@pytest.mark.parametrize("depth, expected", [(0.9e-9, False), (1.2e-9, True), (1.5e-9, True)])
@pytest.mark.parametrize("ob", [SQUARE, SQUARE_RECT], ids=["polygon", "rectangle"])
def test_convex_corner_clip_resolves_tolerance(ob, depth, expected):
    """For convex shapes (Liang-Barsky, exact in the tolerance) the answer flips
    right at CONTACT_TOL_M, also through the dispatch and segments_free."""
    a, b = _corner_clip(1.5 * depth)
    a2, b2 = np.array([a]), np.array([b])
    assert segments_hit_convex_polygon(a2, b2, ob.as_polygon())[0] == expected
    assert segments_hit_obstacle(a2, b2, ob)[0] == expected
    assert segments_free(a2, b2, [ob])[0] == (not expected)


def test_nonconvex_corner_clip_just_beyond_tolerance_collides():
    """The deepest point of the clip is neither an end nor a midpoint of a piece between cuts.

    A test of the pieces' midpoint depth only would call this free; the
    capsule-gap test sees the true depth.
    """
    a, b = _corner_clip(2.25e-9)  # penetration depth 1.5e-9 m > CONTACT_TOL_M
    a2, b2 = np.array([a]), np.array([b])
    assert segments_hit_convex_polygon(a2, b2, SQUARE)[0]  # convex routine: collides
    assert not segments_free(a2, b2, [U_SHAPE])[0]  # non-convex U, same corner: collides too


# --------------------------------------------------------------------------
# Constructed cases: reach
# --------------------------------------------------------------------------

_RMIN, _RMAX = PAPER_ARM.r_min_m, PAPER_ARM.r_max_m
REACH_CASES = [
    # (id, a, b relative to the base, expected free)
    ("through-inner-disc-both-ends-reachable", (-0.3, 0.01), (0.3, 0.01), False),
    ("through-base", (-0.3, 0.0), (0.3, 0.0), False),
    ("tangent-to-inner-disc", (-0.3, _RMIN), (0.3, _RMIN), True),
    ("tangent-to-inner-disc-1e-6-inward", (-0.3, _RMIN - 1e-6), (0.3, _RMIN - 1e-6), False),
    ("ends-on-inner-circle", (0.3, 0.3), (_RMIN, 0.0), True),
    ("ends-inside-inner-disc", (0.3, 0.3), (0.01, 0.01), False),
    ("one-end-beyond-r_max", (_RMAX + 0.01, 0.0), (0.3, 0.3), False),
    ("both-ends-beyond-r_max", (0.7, 0.0), (0.0, 0.7), False),
    ("one-end-1e-9-beyond-r_max", (_RMAX + 1e-9, 0.0), (0.3, 0.3), False),
    ("one-end-exactly-at-r_max", (_RMAX, 0.0), (0.3, 0.3), True),
    ("chord-of-outer-disc-in-annulus", (_RMAX, 0.0), (0.0, _RMAX), True),
    ("wholly-in-annulus", (0.2, 0.1), (0.4, -0.3), True),
]


@pytest.mark.parametrize("base", [(0.0, 0.0), (0.25, -0.5)], ids=["base-origin", "base-moved"])
@pytest.mark.parametrize("a, b, expected", [c[1:] for c in REACH_CASES], ids=[c[0] for c in REACH_CASES])
def test_reach_constructed(a, b, expected, base):
    arm = PAPER_ARM.at(base)
    a2 = np.array([a], dtype=float) + base
    b2 = np.array([b], dtype=float) + base
    assert segments_in_reach(a2, b2, arm)[0] == expected
    assert segments_free(a2, b2, [], arm)[0] == expected
    assert segments_free(a2, b2, [], None)[0]  # without an arm, reach is not checked


def test_reach_with_equal_links_has_no_inner_hole():
    arm = Arm(l1_m=0.4, l2_m=0.4, base_xy_m=(0.1, 0.2))
    assert arm.r_min_m == 0.0
    a, b = np.array([[-0.5, 0.2]]), np.array([[0.7, 0.2]])  # straight through the base
    assert segments_free(a, b, [], arm)[0]
    assert not segments_free(a, b, [], PAPER_ARM.at((0.1, 0.2)))[0]


# --------------------------------------------------------------------------
# Interface
# --------------------------------------------------------------------------


def test_segments_free_shapes_and_single_segment():
    obstacles = [CIRCLE, SQUARE_RECT, U_SHAPE]
    rng = np.random.default_rng(8)
    a = rng.uniform(-1, 4, (50, 2))
    b = rng.uniform(-1, 4, (50, 2))
    out = segments_free(a, b, obstacles)
    assert out.shape == (50,) and out.dtype == np.bool_
    assert 0 < out.sum() < 50
    # A single (2,) segment, as plain lists, gives the same answer as row i.
    for i in range(50):
        single = segments_free(a[i].tolist(), b[i].tolist(), obstacles)
        assert single.shape == (1,) and single.dtype == np.bool_
        assert single[0] == out[i]
    arm = PAPER_ARM.at((1.5, 1.5))
    single = segments_free((1.5, 2.0), (2.0, 1.5), [], arm)
    assert single.shape == (1,) and single[0]
    assert not segments_free((1.5, 2.0), (1.5, 1.0), [], arm)[0]  # passes over the base
    # No segments, no obstacles.
    assert segments_free(np.zeros((0, 2)), np.zeros((0, 2)), obstacles, PAPER_ARM).shape == (0,)
    assert segments_free(a, b, []).all()


@pytest.mark.parametrize(
    "a, b",
    [(np.zeros((3, 2)), np.zeros((2, 2))), (np.zeros((3, 3)), np.zeros((3, 3))), (np.zeros((2, 2, 2)), np.zeros((2, 2, 2)))],
    ids=["different-N", "three-columns", "3-d"],
)
def test_segments_free_rejects_bad_shapes(a, b):
    with pytest.raises(ValueError):
        segments_free(a, b, [CIRCLE])
