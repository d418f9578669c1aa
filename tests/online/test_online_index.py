"""The cell-to-edge index of dynamic roadmaps (:mod:`scara.online.index`), against independent references.

* **Conservative**: points sampled densely along hand segments, and along both links of joint edges at many
  ``t`` (with points ``radius_m`` around them), lie in cells listed for their edge; forward kinematics,
  the short way round the torus and the cells of a point are written out here. Roadmap edges, edges through
  the torus seam, the long way round in a box of limits, links lying on grid lines, and random edges
  (hypothesis).
* **Not too loose**: a hand segment's cells are shapely's exact set (box/segment intersection), up to
  one cell; a joint edge that does not move lists no cell farther than ``sqrt(2) radius`` from its links.
* **Lookups** equal a brute-force scan of every edge's listed cells against the boxes; boxes off the grid give
  nothing, a box over everything gives every edge; the moving circle's real hits are all returned.
* The build in small chunks gives the same index as in one piece.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import scara.online.index as index_module
from scara.online.index import DEFAULT_CELL_M, CellGrid, EdgeIndex, edge_index, workspace_grid
from scara.planning.hand.space import CartesianSpace
from scara.planning.joint.space import JointSpace
from scara.planning.prm import plan
from scara.world.scenario import load_scenario

CIRCLES = load_scenario("circles")
WHOLE_ARM = CIRCLES.for_whole_arm()
HAND = CartesianSpace(CIRCLES)


def hand_edge_index(a, b, grid):
    """The index of hand segments (the hand space's edges)."""
    return edge_index(HAND, a, b, grid)


def hand_grid(scenario, cell_m):
    return workspace_grid(CartesianSpace(scenario), cell_m)


def arm_grid(scenario, cell_m):
    return workspace_grid(JointSpace(scenario), cell_m)
L1, L2 = CIRCLES.arm.l1_m, CIRCLES.arm.l2_m
TWO_PI = 2.0 * math.pi


# ---- independent helpers ------------------------------------------------------------------------------

def fk(q, base):
    """Base, elbow and hand positions (N, 2) for configurations q (N, 2), written out here."""
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    b = np.broadcast_to(np.asarray(base, dtype=float), (len(q), 2))
    elbow = b + L1 * np.stack([np.cos(q1), np.sin(q1)], axis=1)
    return b, elbow, elbow + L2 * np.stack([np.cos(q12), np.sin(q12)], axis=1)


def short_way(qa, qb):
    d = np.asarray(qb, dtype=float) - np.asarray(qa, dtype=float)
    return (d + math.pi) % TWO_PI - math.pi


def point_cells(p, grid: CellGrid):
    """Flat id of a cell whose closed square holds each point (N, 2), and whether the point is in the grid."""
    p = np.asarray(p, dtype=float)
    u = (p[:, 0] - grid.x0_m) / grid.cell_m
    v = (p[:, 1] - grid.y0_m) / grid.cell_m
    inside = (u >= 0) & (u <= grid.nx) & (v >= 0) & (v <= grid.ny)
    ix = np.clip(np.floor(u), 0, grid.nx - 1).astype(np.int64)  # a point on the far edge: the last cell holds it
    iy = np.clip(np.floor(v), 0, grid.ny - 1).astype(np.int64)
    return ix * grid.ny + iy, inside


def listed(idx: EdgeIndex) -> np.ndarray:
    """(n_edges, n_cells) bool: which cells the index lists for each edge, from its CSR arrays."""
    m = np.zeros((idx.n_edges, idx.grid.n_cells), dtype=bool)
    m[idx.edge_ids, np.repeat(np.arange(idx.grid.n_cells), np.diff(idx.indptr))] = True
    return m


def cell_boxes(grid: CellGrid):
    """(n_cells, 4) (xmin, xmax, ymin, ymax) of every cell, in flat id order, and their shapely boxes."""
    ix, iy = np.divmod(np.arange(grid.n_cells), grid.ny)
    x0, y0 = grid.x0_m + ix * grid.cell_m, grid.y0_m + iy * grid.cell_m
    b = np.stack([x0, x0 + grid.cell_m, y0, y0 + grid.cell_m], axis=1)
    return b, shapely.box(b[:, 0], b[:, 2], b[:, 1], b[:, 3])


def brute_force(idx: EdgeIndex, boxes) -> np.ndarray:
    """The edges with a listed cell whose closed square overlaps a closed box: every edge, every cell, every box."""
    cb, _ = cell_boxes(idx.grid)
    m = listed(idx)
    hit = np.zeros(idx.grid.n_cells, dtype=bool)
    for xmin, xmax, ymin, ymax in boxes:
        hit |= (cb[:, 0] <= xmax) & (cb[:, 1] >= xmin) & (cb[:, 2] <= ymax) & (cb[:, 3] >= ymin)
    return np.flatnonzero(m[:, hit].any(axis=1))


def check_csr(idx: EdgeIndex):
    assert idx.indptr.dtype == np.int64 and idx.edge_ids.dtype == np.int64
    assert idx.indptr[0] == 0 and np.all(np.diff(idx.indptr) >= 0) and idx.indptr[-1] == idx.n_entries
    for c in range(idx.grid.n_cells):
        run = idx.edge_ids[idx.indptr[c]:idx.indptr[c + 1]]
        assert np.all(np.diff(run) > 0), "sorted, each once"
    assert idx.n_entries == 0 or (idx.edge_ids.min() >= 0 and idx.edge_ids.max() < idx.n_edges)


def assert_points_covered(idx: EdgeIndex, edge, points):
    """Every point (in the grid) lies in a cell listed for its edge."""
    cells, inside = point_cells(points, idx.grid)
    m = listed(idx)
    missing = inside & ~m[np.asarray(edge), cells]
    assert not missing.any(), f"{missing.sum()} points in unlisted cells, e.g. edge {np.asarray(edge)[missing][:3]}"


def joint_samples(qa, qb, base, radius_m, t, s, dq=None):
    """Points (with their edge) along both links at the parameters t, at fractions s along each link, and
    8 points at radius_m around each when radius_m > 0."""
    dq = short_way(qa, qb) if dq is None else dq
    E = len(qa)
    q = qa[:, None, :] + t[None, :, None] * dq[:, None, :]  # (E, T, 2)
    b, e, h = fk(q.reshape(-1, 2), base)
    pts = np.concatenate([b[:, None] + s[None, :, None] * (e - b)[:, None],
                          e[:, None] + s[None, :, None] * (h - e)[:, None]], axis=1)  # (E*T, 2S, 2)
    pts = pts.reshape(E, -1, 2)
    if radius_m > 0:
        ang = np.arange(8) * (math.pi / 4) + 0.1
        ring = radius_m * np.stack([np.cos(ang), np.sin(ang)], axis=1)
        pts = (pts[:, :, None, :] + np.concatenate([[[0.0, 0.0]], ring])[None, None]).reshape(E, -1, 2)
    edge = np.repeat(np.arange(E), pts.shape[1])
    return edge, pts.reshape(-1, 2)


# ---- roadmaps -----------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def hand_roadmap():
    rm = plan(CIRCLES, 1000, seed=0).roadmap
    ok = rm.candidates.ok
    return rm.points[rm.candidates.a[ok]], rm.points[rm.candidates.b[ok]]


@pytest.fixture(scope="module")
def hand_index(hand_roadmap):
    return hand_edge_index(*hand_roadmap, hand_grid(CIRCLES, DEFAULT_CELL_M))


@pytest.fixture(scope="module")
def joint_roadmap():
    rm = plan(WHOLE_ARM, 1000, seed=0, space="joint").roadmap
    ok = rm.candidates.ok
    return rm.space, rm.points[rm.candidates.a[ok]], rm.points[rm.candidates.b[ok]]


@pytest.fixture(scope="module")
def joint_index(joint_roadmap):
    space, qa, qb = joint_roadmap  # the links as capsules of 1 cm; the grid covers the reach grown by that
    return edge_index(space, qa, qb, arm_grid(dataclasses.replace(WHOLE_ARM, link_radius_m=0.01), DEFAULT_CELL_M), 0.01)


# ---- the grid -----------------------------------------------------------------------------------------

def test_the_grids_cover_the_bounds_and_the_reach():
    g = hand_grid(CIRCLES, 0.05)
    assert (g.x0_m, g.y0_m, g.cell_m, g.nx, g.ny) == (0.0, 0.0, 0.05, 16, 16) and g.n_cells == 256
    g = hand_grid(CIRCLES, 0.03)  # 0.8 / 0.03 = 26.7: 27 cells, the last one past the bounds
    assert (g.nx, g.ny) == (27, 27) and g.x0_m + 26 * 0.03 < 0.8 <= g.x0_m + 27 * 0.03
    sc = dataclasses.replace(WHOLE_ARM, link_radius_m=0.02)
    g = arm_grid(sc, 0.05)
    reach = L1 + L2 + 0.02
    bx, by = sc.arm.base_xy_m
    assert g.x0_m == pytest.approx(bx - reach) and g.y0_m == pytest.approx(by - reach)
    assert g.x0_m + g.nx * g.cell_m >= bx + reach and g.x0_m + (g.nx - 1) * g.cell_m < bx + reach
    assert g.y0_m + g.ny * g.cell_m >= by + reach and g.nx == g.ny == 27


@pytest.mark.parametrize("bad", [0.0, -0.05, math.inf, math.nan])
def test_a_bad_cell_size_is_refused(bad):
    with pytest.raises(ValueError, match="cell_m"):
        hand_grid(CIRCLES, bad)
    with pytest.raises(ValueError, match="nx"):
        CellGrid(0.0, 0.0, 0.05, 0, 3)


GRID = CellGrid(-0.1, 0.2, 0.05, 7, 5)
COORD = st.one_of(st.floats(-0.3, 0.8), st.integers(-6, 14).map(lambda k: -0.1 + 0.05 * k))  # some on grid lines


@settings(max_examples=150, deadline=None, derandomize=True)
@given(COORD, COORD, st.one_of(st.floats(-0.1, 0.7), st.integers(-6, 14).map(lambda k: 0.2 + 0.05 * k)),
       st.one_of(st.floats(-0.1, 0.7), st.integers(-6, 14).map(lambda k: 0.2 + 0.05 * k)))
def test_cells_in_box_are_the_cells_shapely_finds_overlapping(x1, x2, y1, y2):
    xmin, xmax, ymin, ymax = min(x1, x2), max(x1, x2), min(y1, y2), max(y1, y2)
    got = GRID.cells_in_box(xmin, xmax, ymin, ymax)
    _, boxes = cell_boxes(GRID)
    box = shapely.box(xmin, ymin, xmax, ymax)
    want = np.flatnonzero(shapely.intersects(boxes, box))
    assert np.all(np.diff(got) > 0) and np.isin(want, got).all()
    extra = np.setdiff1d(got, want)  # only cells within the rounding guard (1 nm) of the box
    assert np.all(shapely.distance(boxes[extra], box) <= index_module.GUARD_M * 1.01), extra
    assert GRID.cells_in_box(xmax + 1e-3, xmin, ymin, ymax).size == 0  # an empty box


def test_boxes_off_the_grid_give_nothing():
    right = GRID.x0_m + GRID.nx * GRID.cell_m
    for box in [(-1.0, -0.2, 0.0, 1.0), (right + 1e-6, 2.0, 0.0, 1.0), (0.0, 0.1, -1.0, 0.1999), (0.0, 0.1, 0.46, 0.9)]:
        assert GRID.cells_in_box(*box).size == 0, box
    assert GRID.cells_in_box(right, 2.0, 0.32, 0.32).tolist() == [6 * 5 + 2]  # touching the far side: the last column
    assert GRID.cells_in_box(right, 2.0, 0.3, 0.3).tolist() == [6 * 5 + 1, 6 * 5 + 2]  # and a row line: two rows
    assert GRID.cells_in_box(-9.0, 9.0, -9.0, 9.0).tolist() == list(range(GRID.n_cells))


# ---- hand edges ---------------------------------------------------------------------------------------

def test_hand_points_lie_in_listed_cells_on_the_roadmap(hand_roadmap, hand_index):
    a, b = hand_roadmap
    check_csr(hand_index)
    s = np.linspace(0.0, 1.0, 65)
    pts = (a[:, None] + s[None, :, None] * (b - a)[:, None]).reshape(-1, 2)
    edge = np.repeat(np.arange(len(a)), len(s))
    assert point_cells(pts, hand_index.grid)[1].all()  # the bounds' grid holds every hand edge
    assert_points_covered(hand_index, edge, pts)


def exact_cells(a, b, grid):
    """(E, n_cells) bool: shapely's closed segment meets closed square."""
    _, boxes = cell_boxes(grid)
    geoms = [shapely.Point(p) if np.array_equal(p, q) else shapely.LineString([p, q]) for p, q in zip(a, b)]
    return shapely.intersects(np.array(geoms)[:, None], boxes[None, :])


def dilate(m, grid):
    """Each (E, n_cells) row grown by one cell (the 8 neighbours)."""
    g = m.reshape(len(m), grid.nx, grid.ny)
    out = g.copy()
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            sh = np.zeros_like(g)
            sh[:, max(dx, 0):grid.nx + min(dx, 0), max(dy, 0):grid.ny + min(dy, 0)] = \
                g[:, max(-dx, 0):grid.nx - max(dx, 0), max(-dy, 0):grid.ny - max(dy, 0)]
            out |= sh
    return out.reshape(len(m), -1)


def test_hand_cells_are_shapelys_exact_set_on_the_roadmap(hand_roadmap, hand_index):
    a, b = hand_roadmap
    mine, exact = listed(hand_index), exact_cells(a, b, hand_index.grid)
    assert not (exact & ~mine).any()
    np.testing.assert_array_equal(mine, exact)  # the guard (1 nm) adds no cell on these edges
    assert 1.0 < hand_index.n_entries / len(a) < 2.0  # 1.51 measured


@st.composite
def hand_segments(draw):
    """Segments in and around a grid, with ends on grid lines and corners (grazing) some of the time."""
    cell = draw(st.sampled_from([0.05, 0.037]))
    grid = CellGrid(0.0, 0.0, cell, 9, 7)
    on_line = st.integers(-1, 10).map(lambda k: k * cell)
    x = st.one_of(st.floats(-0.05, 9 * cell + 0.05), on_line)
    y = st.one_of(st.floats(-0.05, 7 * cell + 0.05), on_line)
    n = draw(st.integers(1, 6))
    a = np.array([[draw(x), draw(y)] for _ in range(n)])
    b = np.array([[draw(x), draw(y)] if draw(st.booleans()) else a[i] + draw(st.sampled_from(
        [(0.0, 0.0), (cell, cell), (3 * cell, -cell), (0.0, 2 * cell), (cell, 0.0)])) for i in range(n)])
    return grid, a, b


@settings(max_examples=120, deadline=None, derandomize=True)
@given(hand_segments())
def test_random_hand_segments_are_covered_and_within_a_cell_of_exact(case):
    grid, a, b = case
    idx = hand_edge_index(a, b, grid)
    check_csr(idx)
    s = np.linspace(0.0, 1.0, 201)
    pts = (a[:, None] + s[None, :, None] * (b - a)[:, None]).reshape(-1, 2)
    assert_points_covered(idx, np.repeat(np.arange(len(a)), len(s)), pts)
    mine, exact = listed(idx), exact_cells(a, b, grid)
    assert not (exact & ~mine).any(), "a cell the segment meets is missing"
    far = mine & ~dilate(exact, grid)  # beyond one cell of the exact set: only the guard's cells at the grid's rim
    _, boxes = cell_boxes(grid)
    for i, j in zip(*np.nonzero(far)):
        seg = shapely.Point(a[i]) if np.array_equal(a[i], b[i]) else shapely.LineString([a[i], b[i]])
        assert shapely.distance(boxes[j], seg) <= index_module.GUARD_M, "a listed cell is more than one cell off"


def test_grazing_hand_segments():
    grid = CellGrid(0.0, 0.0, 0.05, 4, 4)
    a = np.array([[0.0, 0.05], [0.05, 0.0], [0.0, 0.0], [0.1, 0.1], [0.2, 0.0]])
    b = np.array([[0.2, 0.05], [0.05, 0.2], [0.2, 0.2], [0.1, 0.1], [0.2, 0.2]])
    m = listed(hand_edge_index(a, b, grid)).reshape(5, 4, 4)
    # Along the line y = 0.05: both rows 0 and 1, all columns; along x = 0.05: both columns 0 and 1.
    assert m[0].sum() == 8 and m[0][:, :2].all() and m[1].sum() == 8 and m[1][:2, :].all()
    # The diagonal through corners: every cell touching it (the corners' four neighbours), 10 cells.
    assert m[2].sum() == 10 and all(m[2][i, i] for i in range(4)) and m[2][0, 1] and m[2][1, 0] and not m[2][0, 2]
    assert m[3].sum() == 4 and m[3][1:3, 1:3].all()  # a point on a corner: its four cells
    assert m[4].sum() == 4 and m[4][3].all()  # along the grid's right edge: the last column only


# ---- joint edges --------------------------------------------------------------------------------------

def test_joint_points_lie_in_listed_cells_on_the_roadmap(joint_roadmap, joint_index):
    space, qa, qb = joint_roadmap
    check_csr(joint_index)
    rng = np.random.default_rng(3)
    pick = rng.choice(len(qa), 300, replace=False)
    t = np.concatenate([[0.0, 1.0], rng.random(40)])
    edge, pts = joint_samples(qa[pick], qb[pick], WHOLE_ARM.arm.base_xy_m, 0.01, t, np.linspace(0, 1, 15))
    assert point_cells(pts, joint_index.grid)[1].all()
    sub = EdgeIndex(joint_index.grid, *_restrict(joint_index, pick))
    assert_points_covered(sub, edge, pts)


def _restrict(idx: EdgeIndex, edges):
    """CSR arrays of the index kept to the given edges, renumbered 0 .. len(edges) - 1."""
    new = np.full(idx.n_edges, -1)
    new[edges] = np.arange(len(edges))
    cell = np.repeat(np.arange(idx.grid.n_cells), np.diff(idx.indptr))
    keep = new[idx.edge_ids] >= 0
    cell, e = cell[keep], new[idx.edge_ids[keep]]
    order = np.lexsort((e, cell))
    indptr = np.concatenate([[0], np.cumsum(np.bincount(cell, minlength=idx.grid.n_cells))]).astype(np.int64)
    return indptr, e[order].astype(np.int64), len(edges)


SPACE = JointSpace(WHOLE_ARM)
BASE = WHOLE_ARM.arm.base_xy_m


def test_joint_edges_through_the_seam_go_the_short_way():
    qa = np.array([[math.pi - 0.05, -math.pi + 0.1], [math.pi - 0.2, 0.3], [-math.pi + 0.01, math.pi - 0.01]])
    qb = np.array([[-math.pi + 0.05, math.pi - 0.1], [-math.pi + 0.2, 0.3], [math.pi - 0.01, -math.pi + 0.01]])
    grid = arm_grid(WHOLE_ARM, 0.05)
    idx = edge_index(SPACE, qa, qb, grid, 0.02)
    t = np.linspace(0.0, 1.0, 401)
    edge, pts = joint_samples(qa, qb, BASE, 0.02, t, np.linspace(0, 1, 41))
    assert_points_covered(idx, edge, pts)
    # The short way sweeps a thin wedge, not the whole circle: far fewer cells than the long way round
    # (the same ends in a box of limits, where edges do not wrap).
    boxed = JointSpace(dataclasses.replace(WHOLE_ARM, joint_limits_rad=((-math.pi, math.pi), (-math.pi, math.pi))))
    long_way = edge_index(boxed, qa, qb, grid, 0.02)
    assert listed(idx).sum(axis=1).max() * 3 < listed(long_way).sum(axis=1).min()


def test_joint_edges_in_a_box_of_limits_go_the_long_way():
    sc = dataclasses.replace(WHOLE_ARM, joint_limits_rad=((-math.pi, math.pi), (-math.pi, math.pi)))
    space = JointSpace(sc)
    qa, qb = np.array([[math.pi - 0.05, 0.2]]), np.array([[-math.pi + 0.05, 0.4]])
    idx = edge_index(space, qa, qb, arm_grid(sc, 0.05), 0.0)
    edge, pts = joint_samples(qa, qb, BASE, 0.0, np.linspace(0, 1, 2001), np.linspace(0, 1, 41), dq=qb - qa)
    assert_points_covered(idx, edge, pts)


def test_links_on_grid_lines_and_at_rest():
    """The base (-0.05, 0.4) m lies on grid lines of the 0.05 m arm grid: links pointing along the axes lie on
    cell sides. A joint edge that does not move lists only cells within sqrt(2) radius of its links."""
    grid = arm_grid(WHOLE_ARM, 0.05)
    assert (BASE[0] - grid.x0_m) / 0.05 == pytest.approx(13, abs=1e-12)
    qs = np.array([[0.0, 0.0], [math.pi / 2, 0.0], [-math.pi / 2, math.pi / 2], [math.pi, -math.pi / 2]])
    cb, boxes = cell_boxes(grid)
    for radius in (0.0, 0.02):
        idx = edge_index(SPACE, qs, qs, grid, radius)
        edge, pts = joint_samples(qs, qs, BASE, radius, np.array([0.0]), np.linspace(0, 1, 141))
        assert_points_covered(idx, edge, pts)
        m = listed(idx)
        for i, q in enumerate(qs):
            b, e, h = fk(q, BASE)
            arm = shapely.LineString([b[0], e[0], h[0]])
            d = shapely.distance(boxes[m[i]], arm)
            assert d.max() <= math.sqrt(2) * radius + 1e-8, (q, radius)
            exact = shapely.distance(boxes, arm) <= radius
            assert m[i][exact].all()


@st.composite
def joint_edges(draw):
    n = draw(st.integers(1, 5))
    angle = st.one_of(st.floats(-math.pi, math.pi), st.floats(math.pi - 0.3, math.pi), st.floats(-math.pi, -math.pi + 0.3),
                      st.integers(-4, 4).map(lambda k: k * math.pi / 2))
    step = st.one_of(st.floats(-0.6, 0.6), st.just(0.0))
    qa = np.array([[draw(angle), draw(angle)] for _ in range(n)])
    dq = np.array([[draw(step), draw(step)] for _ in range(n)])
    return qa, qa + dq, draw(st.sampled_from([0.0, 0.01, 0.03])), draw(st.sampled_from([0.05, 0.037, 0.08]))


@settings(max_examples=50, deadline=None, derandomize=True)
@given(joint_edges())
def test_random_joint_edges_are_covered(case):
    qa, qb, radius, cell = case
    sc = dataclasses.replace(WHOLE_ARM, link_radius_m=radius)
    idx = edge_index(SPACE, qa, qb, arm_grid(sc, cell), radius)
    check_csr(idx)
    edge, pts = joint_samples(qa, qb, BASE, radius, np.linspace(0.0, 1.0, 121), np.linspace(0, 1, 31))
    assert point_cells(pts, idx.grid)[1].all()
    assert_points_covered(idx, edge, pts)


# ---- lookups ------------------------------------------------------------------------------------------

def random_boxes(rng, grid, count):
    lo = np.array([grid.x0_m - 0.1, grid.y0_m - 0.1])
    hi = lo + np.array([grid.nx, grid.ny]) * grid.cell_m + 0.2
    c = rng.uniform(lo, hi, size=(count, 2))
    w = rng.uniform(0.0, 0.4, size=(count, 2))
    return [(x - u, x + u, y - v, y + v) for (x, y), (u, v) in zip(c, w / 2)]


@pytest.mark.parametrize("which", ["hand", "joint"])
def test_lookups_equal_a_brute_force_scan(which, hand_index, joint_index):
    idx = hand_index if which == "hand" else joint_index
    rng = np.random.default_rng(11)
    for k in range(40):
        boxes = random_boxes(rng, idx.grid, 1 + k % 3)
        np.testing.assert_array_equal(idx.edges_in_boxes(boxes), brute_force(idx, boxes))
    cells = rng.integers(0, idx.grid.n_cells, 30)
    np.testing.assert_array_equal(idx.edges_in_cells(cells), np.flatnonzero(listed(idx)[:, cells].any(axis=1)))
    assert idx.edges_in_boxes([]).size == 0 and idx.edges_in_cells([]).size == 0
    with pytest.raises(ValueError, match="cell ids"):
        idx.edges_in_cells([idx.grid.n_cells])


@pytest.mark.parametrize("which", ["hand", "joint"])
def test_boxes_off_the_grid_give_no_edges_and_one_over_it_all_edges(which, hand_index, joint_index):
    idx = hand_index if which == "hand" else joint_index
    g = idx.grid
    x1, y1 = g.x0_m + g.nx * g.cell_m, g.y0_m + g.ny * g.cell_m
    off = [(g.x0_m - 1.0, g.x0_m - 1e-6, g.y0_m, y1), (x1 + 1e-6, x1 + 1.0, g.y0_m, y1), (g.x0_m, x1, y1 + 0.01, y1 + 3.0)]
    assert idx.edges_in_boxes(off).size == 0
    every = idx.edges_in_boxes([(g.x0_m - 5.0, x1 + 5.0, g.y0_m - 5.0, y1 + 5.0)])
    np.testing.assert_array_equal(every, np.arange(idx.n_edges))  # every edge has geometry in the grid


def test_every_edge_the_moving_circle_hits_is_returned(hand_roadmap, hand_index):
    a, b = hand_roadmap
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    moving = load_scenario("circles_crossing").moving[0]
    returned_total = hit_total = 0
    for t_s in np.linspace(0.0, 4.0, 17):
        ob = moving.at(t_s)
        hit = np.flatnonzero(shapely.intersects(lines, shapely.Point(ob.center).buffer(ob.radius, 64)))
        got = hand_index.edges_in_boxes([ob.bbox])
        assert np.isin(hit, got).all(), t_s
        returned_total += len(got)
        hit_total += len(hit)
    assert hit_total > 0 and returned_total < 3 * hit_total  # a lookup narrows the re-check, not merely "all"


# ---- building -----------------------------------------------------------------------------------------

def test_small_chunks_build_the_same_index(monkeypatch, hand_roadmap, joint_roadmap, joint_index, hand_index):
    space, qa, qb = joint_roadmap
    monkeypatch.setattr(index_module, "PAIRS_PER_CHUNK", 997)
    small_h = hand_edge_index(*hand_roadmap, hand_index.grid)
    small_j = edge_index(space, qa[:800], qb[:800], joint_index.grid, 0.01)
    np.testing.assert_array_equal(small_h.indptr, hand_index.indptr)
    np.testing.assert_array_equal(small_h.edge_ids, hand_index.edge_ids)
    whole = EdgeIndex(joint_index.grid, *_restrict(joint_index, np.arange(800)))
    np.testing.assert_array_equal(small_j.indptr, whole.indptr)
    np.testing.assert_array_equal(small_j.edge_ids, whole.edge_ids)


def test_bad_inputs_are_refused():
    g = GRID
    with pytest.raises(ValueError, match="same shape"):
        hand_edge_index(np.zeros((3, 2)), np.zeros((2, 2)), g)
    with pytest.raises(ValueError, match="non-finite"):
        hand_edge_index([[0.0, math.nan]], [[0.0, 0.0]], g)
    with pytest.raises(ValueError, match="radius_m"):
        edge_index(SPACE, [[0.0, 0.0]], [[0.1, 0.0]], g, -0.01)
    with pytest.raises(ValueError, match="finite"):
        g.cells_in_box(0.0, math.inf, 0.0, 1.0)
    empty = hand_edge_index(np.zeros((0, 2)), np.zeros((0, 2)), g)
    assert empty.n_entries == 0 and empty.n_edges == 0 and empty.edges_in_boxes([(-9, 9, -9, 9)]).size == 0
