"""Exact shortest collision-free path of the hand (a point): the PRM's yardstick.

A PRM path is a polyline through random samples; its length can only
approach the true shortest collision-free length from above. A PRM path
*shorter* than the one computed here therefore collides (README, discrepancy
6). This module computes that true shortest path exactly.

Free space
----------
The hand is a point. It may be anywhere in the closed sampling box, in the
arm's reachable annulus ``r_min <= |p - base| <= r_max`` and outside every
obstacle. Obstacles are open sets (see :data:`scara.geometry.contact.CONTACT_TOL_M`):
a path may touch a boundary, pass through a corner or run along an edge.
The inner unreachable disc (radius ``r_min`` about the base) is treated as
one more circular obstacle.

Why a tangent graph is exact
----------------------------
The domain, box ∩ outer reach disc, is convex; every obstacle is a disc or a
polygon. A shortest path in such a domain is *taut*: wherever it is not in
contact with an obstacle it is straight (otherwise a local shortcut would
exist), and it can only bend where an obstacle pushes against it from the
inside of the bend. Against a disc that means it follows the circle's
boundary along an arc, which it joins and leaves tangentially (a kink at the
joint could be cut off). Against a polygon it can only bend at a vertex
(an edge is straight). It never bends along the box or the outer reach
circle, because both are convex: the straight chord between two points in
them stays in them, so pressing against them never helps. Hence a shortest
path is a chain

    start -> (tangent segment | vertex-to-vertex segment) -> (arc on a circle | vertex) -> ... -> goal

whose joints are: start, goal, polygon vertices, tangent points of the lines
from those points to the circles, and tangent points of the common (outer
and inner) tangents of two circles. Taking all of them as nodes, the
straight edges below and every free arc between angularly consecutive nodes
on the same circle give a finite graph that contains a shortest path;
Dijkstra finds it. (A shortest arc between two tangent points is a chain of
consecutive arcs, each free, so splitting arcs at every node on the circle
loses nothing.)

Which straight edges are needed
-------------------------------
Cut a shortest path at its joints. Each end of a maximal straight piece is
the start, the goal, a polygon vertex where the path bends, or a point where
the path joins or leaves an arc. At such a point the piece is tangent to the
circle: the arc is tangent to that line there, and a kink between them could
be cut short on the free side of the tangent line. So every straight piece
is one of three kinds:

1. between two *point nodes* (start, goal, free polygon vertices);
2. from a point node ``p`` to a circle it touches at its other end: a line
   through ``p`` tangent to the circle touches it at one of the two tangent
   points of ``p`` (:func:`_point_tangent_angles`);
3. between two circles, tangent to both at its ends: a line tangent to two
   circles is one of their (at most four) common tangents, and its ends are
   that tangent's two touching points (:func:`_bitangent_angles`; two equal
   circles that coincide need none: running along one is running along the
   other).

A point node that lies on a circle (:data:`ON_CIRCLE_TOL_M`) is itself a
node of that circle and joins its arcs directly. No other straight edge is
needed: not from a point to another point's tangent point, not between two
tangent points of different lines. Every path of the graph is free, so none
is shorter than the optimum; the graph still contains a shortest path; so
Dijkstra returns exactly the length it returned when every pair of nodes was
joined (``tests/planning/test_reference.py`` checks this against that all-pairs
graph on random maps). What changes is the size: ``n`` discs have up to
``4 n^2`` tangent points and all pairs of them up to ``8 n^4`` segments,
while the candidates above number at most ``P^2 / 2 + 2 P n + 2 n^2``
(``P`` point nodes). For 200 circles of 8 mm in the paper's box, with the
paper's arm, that is 0.9 to 1.1 x 10^5 free nodes, 4 to 6 x 10^9 node pairs
(65 to 93 GiB of pair indices alone), against 81 000 candidate segments, of
which about 9 000 are free.

Tangent points are floats. Where one point is the tangent point of several
lines (two point nodes on one tangent line, a tangent through the contact of
two touching circles) it comes out as several nodes a rounding apart, and
the all-pairs graph joined each to every other node. So each candidate
segment is also made from every node within :data:`ON_CIRCLE_TOL_M` of its
ends (:func:`_coincident_nodes`): a segment tangent at one copy is tangent at
the others up to rounding, and whichever rounds shortest is in the graph.

Nodes on circles and arcs
-------------------------
Every free node on a circle stays in the graph, also one that no free
segment reaches, and arcs join angularly consecutive nodes (one arc per
node). Dropping such a node and joining its two neighbours directly would
give the same length (the merged arc is free exactly when both parts are),
but it would add arc lengths in another order, and Dijkstra's choice between
two routes of equal exact length can hang on the last bit (the circles map
is symmetric about x = 0.4 m; its left and right optima differ by one unit
in the last place). Kept, every route of the graph has the floating-point
length it had in the all-pairs graph, and the returned path stays the same
to the bit. The arc tests are vectorised and test an arc only against the
obstacles its circle meets, so the extra arcs cost little.

Overlapping obstacles are handled by the edge tests, not by building their
union: an arc along one circle that passes through another obstacle (the
paper's two circles overlap: centres 0.2 m apart, radius 0.2 m) is simply
not an edge, and nodes inside an obstacle, out of reach or out of the box
are dropped.

Edge tests are exact and closed form:

* straight segments: the predicate of :func:`scara.geometry.segments.segments_free`
  (obstacles and the reach annulus, touching allowed), in blocks of bounded
  size, each obstacle tested only against the segments still free whose
  bounding box meets its own (a segment whose box misses an obstacle's box
  cannot enter it). Both ends lie in the box, which is convex, so the
  segment does too.
* arcs (:func:`arc_is_free`, vectorised in :func:`_arcs_free`; the tests are
  in :mod:`scara.geometry.arcs`): against another circle, the smallest
  distance from its centre to the arc (:func:`arc_min_distance`); against a
  polygon, the arc is cut where its circle meets an edge (a quadratic per
  edge) and each piece, wholly in or wholly out, is decided by its midpoint
  (:func:`arc_enters_polygon`); against the outer reach circle, the largest
  distance from the base (:func:`arc_max_distance`); against the box, the
  arc's exact extent (:func:`arc_extent`). An arc is tested against an
  obstacle only if its circle meets the obstacle (centres nearer than the sum
  of the radii, or overlapping bounding boxes), and against the outer reach
  circle only if its circle leaves it: otherwise the test cannot fail.

Angles are in radians, counter-clockwise from the map's +x axis; lengths in
metres, map frame.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator, Sequence

import numpy as np

from ...geometry.arcs import (
    BOUNDS_TOL_M,
    TWO_PI,
    Arc,
    ArcBatch,
    Piece,
    Segment,
    _pair,
    arc_enters_polygon,
    arc_extent,
    arc_in_bounds,
    arc_max_distance,
    arc_min_distance,
    arcs_in_bounds,
    arcs_max_distance,
    arcs_min_distance,
)
from ...geometry.obstacles import CONTACT_TOL_M
from ...geometry.segments import segments_hit_obstacle, segments_in_reach
from ...model.arm import REACH_TOL_M, is_reachable
from ..._arrays import as_point
from ...world.scenario import Scenario, as_scenario

__all__ = [
    "ON_CIRCLE_TOL_M",
    "BOUNDS_TOL_M",
    "ZERO_LENGTH_M",
    "Segment",
    "Arc",
    "Piece",
    "ReferencePath",
    "shortest_path",
    "arc_is_free",
    "arc_min_distance",
    "arc_max_distance",
    "arc_extent",
    "arc_enters_polygon",
    "arc_in_bounds",
]

#: A node nearer than this [m] to a circle counts as lying on it (it then
#: joins the circle's arcs directly instead of through tangents).
ON_CIRCLE_TOL_M = 1e-9

#: Pieces shorter than this [m] are dropped from a returned path.
ZERO_LENGTH_M = 1e-12

#: Candidate segments tested at once: bounds the working memory of the
#: segment tests (a few arrays of this length per obstacle type).
_SEGMENT_BLOCK = 1 << 15


# ---- the returned path ----------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class ReferencePath:
    """The exact shortest path, as straight segments and circular arcs.

    ``found`` is False (``length_m`` infinite, no pieces) when start and goal
    are not connected in free space or one of them is not free.
    """

    found: bool
    length_m: float  # [m]; math.inf if not found
    pieces: tuple = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "pieces", tuple(self.pieces))

    def _joints(self) -> list[np.ndarray]:
        """Start, the points where consecutive pieces meet, goal. At a joint
        next to a segment the segment's end point (an exact node) is used."""
        if not self.pieces:
            return []
        joints = [self.pieces[0].start]
        for prev, nxt in zip(self.pieces[:-1], self.pieces[1:]):
            if isinstance(nxt, Segment):
                joints.append(nxt.start)
            else:
                joints.append(prev.end)
        joints.append(self.pieces[-1].end)
        return joints

    def waypoints(self) -> np.ndarray:
        """Start, every tangent point or vertex where two pieces join, and goal: shape (P + 1, 2) [m]."""
        joints = self._joints()
        return np.array(joints) if joints else np.empty((0, 2))

    def points(self, step_m: float = 1e-3) -> np.ndarray:
        """A dense polyline (M, 2) [m] along the path, start first and goal last.

        Every piece is sampled at most ``step_m`` apart (along arcs: arc
        length); the joints of :meth:`waypoints` are included exactly.
        """
        if not (math.isfinite(step_m) and step_m > 0):
            raise ValueError(f"step_m must be a positive finite number, got {step_m!r}")
        if not self.pieces:
            return np.empty((0, 2))
        joints = self._joints()
        chunks = []
        for k, piece in enumerate(self.pieces):
            pts = piece.sample(step_m)
            pts[0], pts[-1] = joints[k], joints[k + 1]
            chunks.append(pts if k == 0 else pts[1:])
        return np.concatenate(chunks)


def _not_found() -> ReferencePath:
    return ReferencePath(False, math.inf, ())


# ---- arcs against the scenario --------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class _Disc:
    """A circle of the tangent graph: a circle obstacle, or the arm's inner unreachable disc."""

    center: tuple[float, float]
    radius: float  # [m]
    obstacle_index: int | None  # index in scenario.obstacles (not tested against itself); None if not an obstacle
    is_inner_reach: bool = False  # the arm's inner reach circle (arcs on it are not tested against it)


def _discs(scenario: Scenario) -> list[_Disc]:
    """Every obstacle's discs (:attr:`~scara.geometry.obstacles.Obstacle.discs`), and the inner reach disc if it has a radius."""
    discs = [_Disc(center, radius, i) for i, ob in enumerate(scenario.obstacles) for center, radius in ob.discs]
    if scenario.arm.r_min_m > 0:
        discs.append(_Disc(scenario.arm.base_xy_m, scenario.arm.r_min_m, None, is_inner_reach=True))
    return discs


def _clear_blocked(free: np.ndarray, arcs: ArcBatch, candidates: np.ndarray, blocked) -> None:
    """Set ``free`` to False for the arcs among ``candidates`` (a mask) that
    ``blocked(sub_batch)`` rejects; arcs already rejected are not tested again."""
    index = np.flatnonzero(candidates & free)
    if index.size:
        free[index[blocked(arcs.take(index))]] = False


def _arcs_free(scenario: Scenario, discs: Sequence[_Disc], disc_of_arc: np.ndarray, arcs: ArcBatch) -> np.ndarray:
    """(N,) mask: the arc (on the circle ``discs[disc_of_arc]``) enters no
    obstacle, stays in the arm's reach and in the box; touching is allowed."""
    arm, base = scenario.arm, np.asarray(scenario.arm.base_xy_m)
    centers = np.array([d.center for d in discs], dtype=float).reshape(-1, 2)
    radii = np.array([d.radius for d in discs], dtype=float)
    own = np.array([-1 if d.obstacle_index is None else d.obstacle_index for d in discs])
    from_base = np.hypot(*(centers - base).T)

    free = arcs_in_bounds(arcs, scenario.bounds)
    leaves_reach = (from_base + radii > arm.r_max_m)[disc_of_arc]  # the farthest point of the circle is beyond r_max
    _clear_blocked(free, arcs, leaves_reach, lambda sub: arcs_max_distance(sub, base) > arm.r_max_m + REACH_TOL_M)
    if arm.r_min_m > 0:
        meets_inner = ((from_base < radii + arm.r_min_m) & ~np.array([d.is_inner_reach for d in discs], dtype=bool))[disc_of_arc]
        _clear_blocked(free, arcs, meets_inner, lambda sub: arcs_min_distance(sub, base) < arm.r_min_m - REACH_TOL_M)
    for j, ob in enumerate(scenario.obstacles):
        # Only the arcs whose circle can reach into the obstacle need its arc test.
        near = (ob.circles_may_enter(centers, radii) & (own != j))[disc_of_arc]
        _clear_blocked(free, arcs, near, ob.arcs_enter)
    return free


def arc_is_free(arc: Arc, scenario: Scenario, own_obstacle: int | None = None, on_inner_disc: bool = False) -> bool:
    """True if the arc enters no obstacle, stays in the arm's reach and in the box.

    ``own_obstacle`` is the index of the circle obstacle the arc runs along
    (not tested against itself); ``on_inner_disc`` says the arc runs along
    the arm's inner reach circle. Touching is allowed, as for segments.
    """
    disc = _Disc(arc.center, arc.radius, own_obstacle, on_inner_disc)
    return bool(_arcs_free(scenario, [disc], np.zeros(1, dtype=int), ArcBatch.of([arc]))[0])


# ---- the tangent graph's nodes --------------------------------------------------------


def _points_free(scenario: Scenario, xy: np.ndarray) -> np.ndarray:
    """(N,) mask: in the box, in reach, in no obstacle (touching is free)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return scenario.bounds.contains(xy) & is_reachable(xy, scenario.arm) & ~scenario.in_collision(xy)


def _nodes_free(scenario: Scenario, xy: np.ndarray) -> np.ndarray:
    """(N,) mask, the same as :func:`_points_free`, for many points.

    Each obstacle's own ``contains`` decides, as in
    :meth:`Scenario.in_collision`, but only for the points that a KD-tree
    finds in the disc around the obstacle's bounding box (grown by the
    contact tolerance): a point outside it is outside the obstacle.
    """
    import scipy.spatial  # scipy's submodules load with the first solve, not with `import scara`
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    free = scenario.bounds.contains(xy) & is_reachable(xy, scenario.arm)
    if not scenario.obstacles or not len(xy):
        return free
    tree = scipy.spatial.cKDTree(xy)
    for ob in scenario.obstacles:
        xmin, xmax, ymin, ymax = ob.bbox
        center = (0.5 * (xmin + xmax), 0.5 * (ymin + ymax))
        reach_m = 0.5 * math.hypot(xmax - xmin, ymax - ymin) * (1 + 1e-12) + CONTACT_TOL_M
        near = np.array(tree.query_ball_point(center, reach_m), dtype=np.int64)
        if near.size:
            free[near[ob.contains(xy[near])]] = False
    return free


class _Nodes:
    """Graph nodes: positions [m]; which nodes lie on which disc, at which
    angle [rad]; and the candidate tangent segments (kinds 2 and 3 of the
    module docstring) between them. The first ``n_points`` nodes are the
    point nodes (start, goal, free polygon vertices)."""

    def __init__(self, discs: Sequence[_Disc]):
        self.discs = discs
        self.xy: list[tuple[float, float]] = []
        self.n_points = 0
        self.member_disc: list[int] = []
        self.member_node: list[int] = []
        self.member_theta_rad: list[float] = []
        self.tangent_u: list[int] = []
        self.tangent_v: list[int] = []

    def add(self, xy) -> int:
        self.xy.append(_pair(xy))
        return len(self.xy) - 1

    def put_on_disc(self, disc_index: int, node: int, theta_rad: float) -> None:
        """Record that ``node`` lies on the circle ``disc_index`` at angle ``theta_rad``."""
        self.member_disc.append(disc_index)
        self.member_node.append(node)
        self.member_theta_rad.append(theta_rad)

    def add_on_disc(self, disc_index: int, theta_rad: float) -> int:
        """A node on a circle, placed exactly at angle ``theta_rad``."""
        (cx, cy), r = self.discs[disc_index].center, self.discs[disc_index].radius
        self.xy.append((cx + r * math.cos(theta_rad), cy + r * math.sin(theta_rad)))  # finite floats already
        node = len(self.xy) - 1
        self.put_on_disc(disc_index, node, theta_rad)
        return node

    def add_tangent(self, u: int, v: int) -> None:
        self.tangent_u.append(u)
        self.tangent_v.append(v)


def _point_tangent_angles(p, disc: _Disc) -> list[float]:
    """Angles [rad] of the tangent points on ``disc`` of the lines through ``p``.

    With ``d = |p - c|`` and ``phi`` the direction of ``p`` from the centre,
    they are ``phi +- arccos(r / d)`` (right angle at the tangent point).
    Empty if ``p`` is inside or on the circle.
    """
    dx, dy = p[0] - disc.center[0], p[1] - disc.center[1]
    d = math.hypot(dx, dy)
    if d <= disc.radius + ON_CIRCLE_TOL_M:
        return []
    phi, alpha = math.atan2(dy, dx), math.acos(disc.radius / d)
    return [phi - alpha, phi + alpha]


def _bitangent_angles(d1: _Disc, d2: _Disc) -> list[tuple[float, float]]:
    """Angle pairs [rad] ``(on d1, on d2)`` of the common tangents' touching points.

    A tangent line has unit normal ``n`` with tangent points ``c1 + r1 n`` and
    ``c2 +- r2 n``. Outer tangents (both discs on the same side): ``c2 + r2 n``
    and ``n . (c2 - c1) = r1 - r2``, which needs ``D > |r1 - r2|``. Inner
    tangents (the line passes between them): ``c2 - r2 n`` and
    ``n . (c2 - c1) = r1 + r2``, which needs ``D >= r1 + r2``. With ``beta``
    the direction of ``c2 - c1``, ``n`` is at ``beta +- arccos(...)``.
    """
    dx, dy = d2.center[0] - d1.center[0], d2.center[1] - d1.center[1]
    dist = math.hypot(dx, dy)
    beta = math.atan2(dy, dx)
    out = []
    if dist > abs(d1.radius - d2.radius):
        a = math.acos((d1.radius - d2.radius) / dist)
        out += [(beta + a, beta + a), (beta - a, beta - a)]
    if dist >= d1.radius + d2.radius:
        a = math.acos(min(1.0, (d1.radius + d2.radius) / dist))
        out += [(beta + a, beta + a + math.pi), (beta - a, beta - a + math.pi)]
    return out


def _build_nodes(scenario: Scenario, start, goal, discs: list[_Disc]) -> _Nodes:
    """Start (node 0), goal (node 1), free polygon vertices, and every tangent
    point with the tangent segment it ends.

    Angles and positions are computed one by one with :mod:`math`, in a
    fixed order, so that every node is the same float on every run.
    """
    nodes = _Nodes(discs)
    point_xy = [start, goal]
    for ob in scenario.obstacles:
        verts = ob.corners
        if len(verts):
            point_xy += [tuple(v) for v in verts[_points_free(scenario, verts)]]
    points = [nodes.add(p) for p in point_xy]  # start and goal first: nodes 0 and 1
    nodes.n_points = len(points)
    for node, p in zip(points, point_xy):
        for k, disc in enumerate(discs):
            dx, dy = p[0] - disc.center[0], p[1] - disc.center[1]
            if abs(math.hypot(dx, dy) - disc.radius) <= ON_CIRCLE_TOL_M:
                nodes.put_on_disc(k, node, math.atan2(dy, dx))  # the point itself lies on the circle
            for theta in _point_tangent_angles(p, disc):
                nodes.add_tangent(node, nodes.add_on_disc(k, theta))
    for i in range(len(discs)):
        for j in range(i + 1, len(discs)):
            for th_i, th_j in _bitangent_angles(discs[i], discs[j]):
                nodes.add_tangent(nodes.add_on_disc(i, th_i), nodes.add_on_disc(j, th_j))
    return nodes


# ---- the tangent graph's edges --------------------------------------------------------


def _point_pairs(n_points: int) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """All pairs ``u < v`` of point nodes (kind 1), in row order, in blocks of about :data:`_SEGMENT_BLOCK`."""
    rows: list[int] = []
    count = 0
    for u in range(n_points - 1):
        rows.append(u)
        count += n_points - 1 - u
        if count >= _SEGMENT_BLOCK or u == n_points - 2:
            us = np.concatenate([np.full(n_points - 1 - r, r) for r in rows])
            vs = np.concatenate([np.arange(r + 1, n_points) for r in rows])
            yield us, vs
            rows, count = [], 0


def _candidate_blocks(nodes: _Nodes) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Every candidate straight edge ``(u, v)``, ``u < v``, in blocks: point
    pairs, then the tangent segments in the order they were made."""
    yield from _point_pairs(nodes.n_points)
    u, v = np.array(nodes.tangent_u, dtype=np.int64), np.array(nodes.tangent_v, dtype=np.int64)
    for s in range(0, len(u), _SEGMENT_BLOCK):
        yield u[s : s + _SEGMENT_BLOCK], v[s : s + _SEGMENT_BLOCK]


def _segments_free(scenario: Scenario, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,) mask: segment ``ab`` enters no obstacle and stays in reach.

    The predicate of :func:`scara.geometry.segments.segments_free`, with the
    same closed-form tests, but each obstacle only tests the segments still
    free whose bounding box meets the obstacle's (grown by the contact
    tolerance): a segment outside an obstacle's box cannot enter it.
    """
    free = segments_in_reach(a, b, scenario.arm)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    alive = np.flatnonzero(free)
    for ob in scenario.obstacles:
        xmin, xmax, ymin, ymax = ob.bbox
        near = (
            (hi[alive, 0] >= xmin - CONTACT_TOL_M)
            & (lo[alive, 0] <= xmax + CONTACT_TOL_M)
            & (hi[alive, 1] >= ymin - CONTACT_TOL_M)
            & (lo[alive, 1] <= ymax + CONTACT_TOL_M)
        )
        index = alive[near]
        if index.size:
            hit = segments_hit_obstacle(a[index], b[index], ob)
            if hit.any():
                free[index[hit]] = False
                alive = alive[free[alive]]
    return free


def _coincident_nodes(xy: np.ndarray, keep: np.ndarray) -> dict[int, np.ndarray]:
    """Kept nodes nearer than :data:`ON_CIRCLE_TOL_M` to another kept node, each
    mapped to all the nodes of its group (itself included).

    Such nodes are one point up to rounding: the tangent points of two point
    nodes on one tangent line (the squares map's corners (0.366255, 0.45) and
    (0.666255, 0.45) both touch the inner reach disc of a base at (0.4, 0.4)
    at its top), or a tangent point on the contact point of two touching
    circles. A segment tangent at one of them is tangent at the others up to
    rounding, so each candidate segment is also made from every node of its
    ends' groups: the graph then holds every such segment the all-pairs graph
    held, whichever of the copies rounds shortest.
    """
    import scipy.sparse, scipy.sparse.csgraph, scipy.spatial  # scipy's submodules load with the first solve, not with `import scara`
    index = np.flatnonzero(keep)
    pairs = scipy.spatial.cKDTree(xy[index]).query_pairs(ON_CIRCLE_TOL_M, output_type="ndarray")
    if len(pairs) == 0:
        return {}
    link = scipy.sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(index),) * 2)
    _, label = scipy.sparse.csgraph.connected_components(link, directed=False)
    grouped = np.unique(pairs)
    groups: dict[int, list[int]] = {}
    for i in grouped.tolist():
        groups.setdefault(int(label[i]), []).append(int(index[i]))
    return {node: np.array(members) for members in groups.values() for node in members}


def _with_coincident(u: np.ndarray, v: np.ndarray, groups: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The candidate edges ``(u, v)`` and, for each end with coincident nodes, the same edge from each of them."""
    if not groups:
        return u, v
    shared = np.fromiter(groups, dtype=np.int64, count=len(groups))
    touched = np.isin(u, shared) | np.isin(v, shared)
    extra_u, extra_v = [], []
    for a, b in zip(u[touched].tolist(), v[touched].tolist()):
        for a2 in groups.get(a, (a,)):
            for b2 in groups.get(b, (b,)):
                if a2 != b2 and (a2, b2) != (a, b):
                    extra_u.append(int(a2))
                    extra_v.append(int(b2))
    return np.r_[u, np.array(extra_u, dtype=np.int64)], np.r_[v, np.array(extra_v, dtype=np.int64)]


def _free_segments(scenario: Scenario, nodes: _Nodes, xy: np.ndarray, keep: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The candidate straight edges ``(u, v)`` (with their coincident copies) whose two nodes are kept and whose segment is free."""
    groups = _coincident_nodes(xy, keep)
    us, vs = [], []
    for u, v in _candidate_blocks(nodes):
        both = keep[u] & keep[v]
        u, v = _with_coincident(u[both], v[both], groups)
        free = _segments_free(scenario, xy[u], xy[v])
        us.append(u[free])
        vs.append(v[free])
    return np.concatenate(us).astype(np.int64), np.concatenate(vs).astype(np.int64)


def _segment_lengths(xy: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Lengths [m] of the segments ``u -> v``, with :func:`math.hypot` exactly as :attr:`Segment.length_m`."""
    p, q = xy[u].tolist(), xy[v].tolist()
    return np.array([math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(p, q)], dtype=float)


@dataclasses.dataclass(frozen=True)
class _CircleArcs:
    """The arcs between angularly consecutive kept nodes on each circle,
    counter-clockwise from node ``tail`` to node ``head``."""

    tail: np.ndarray  # (A,) node at the arc's start
    head: np.ndarray  # (A,) node at the arc's end
    disc: np.ndarray  # (A,) index of the circle in the discs list
    arcs: ArcBatch  # theta0_rad and sweep_rad in [0, 2 pi] (np.mod may round up to 2 pi)


def _consecutive_arcs(nodes: _Nodes, keep: np.ndarray) -> _CircleArcs:
    """Sort the kept nodes of each circle by angle (ties by node number) and
    join each to the next, the last to the first; circles with fewer than two
    kept nodes have no arcs."""
    disc = np.array(nodes.member_disc, dtype=np.int64)
    node = np.array(nodes.member_node, dtype=np.int64)
    theta = np.mod(np.array(nodes.member_theta_rad, dtype=float), TWO_PI)
    kept = keep[node] if len(node) else np.zeros(0, dtype=bool)
    disc, node, theta = disc[kept], node[kept], theta[kept]
    order = np.lexsort((node, theta, disc))
    disc, node, theta = disc[order], node[order], theta[order]
    first = np.flatnonzero(np.r_[True, disc[1:] != disc[:-1]]) if len(disc) else np.zeros(0, dtype=np.int64)
    size = np.diff(np.r_[first, len(disc)])
    nxt = np.arange(len(disc)) + 1
    nxt[first + size - 1] = first  # the last node of each circle joins its first
    tail = np.flatnonzero(np.repeat(size, size) >= 2)
    head = nxt[tail]
    discs = nodes.discs
    centers = np.array([discs[k].center for k in disc[tail]], dtype=float).reshape(-1, 2)
    radii = np.array([discs[k].radius for k in disc[tail]], dtype=float)
    batch = ArcBatch(centers, radii, theta[tail], np.mod(theta[head] - theta[tail], TWO_PI))
    return _CircleArcs(node[tail], node[head], disc[tail], batch)


# ---- search and the returned path -----------------------------------------------------


@dataclasses.dataclass(frozen=True)
class _Edges:
    """The graph's edges, at most one per node pair (the shortest; among
    equally short ones the first made: segments before arcs). Edge ``e``
    joins ``lo[e] < hi[e]``; ``arc[e]`` is its index in the circle arcs, or
    -1 for a straight segment."""

    lo: np.ndarray
    hi: np.ndarray
    weight_m: np.ndarray
    arc: np.ndarray

    @classmethod
    def build(cls, u, v, weight_m, arc) -> "_Edges":
        lo, hi = np.minimum(u, v), np.maximum(u, v)
        made = np.arange(len(lo))
        order = np.lexsort((made, weight_m, hi, lo))
        lo, hi = lo[order], hi[order]
        first = np.r_[True, (lo[1:] != lo[:-1]) | (hi[1:] != hi[:-1])] if len(lo) else np.zeros(0, dtype=bool)
        keep = order[first]
        return cls(lo[first], hi[first], weight_m[keep], arc[keep])

    def find(self, a: int, b: int) -> int:
        """Index of the edge joining nodes ``a`` and ``b``."""
        lo, hi = min(a, b), max(a, b)
        start = int(np.searchsorted(self.lo, lo, side="left"))
        stop = int(np.searchsorted(self.lo, lo, side="right"))
        return start + int(np.searchsorted(self.hi[start:stop], hi))


def _route(n_nodes: int, edges: _Edges) -> list[int] | None:
    """Node route of a shortest path from node 0 to node 1, or None.

    Dijkstra (:func:`scipy.sparse.csgraph.dijkstra`, undirected); explicit
    zero weights in a sparse matrix are edges there, so coincident nodes stay
    joined. Each node's distance is the minimum over routes of the lengths
    added in route order, as in any Dijkstra.
    """
    import scipy.sparse, scipy.sparse.csgraph  # scipy's submodules load with the first solve, not with `import scara`
    graph = scipy.sparse.csr_matrix((edges.weight_m, (edges.lo, edges.hi)), shape=(n_nodes, n_nodes))
    dist, pred = scipy.sparse.csgraph.dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not math.isfinite(dist[1]):
        return None
    route = [1]
    while route[-1] != 0:
        route.append(int(pred[route[-1]]))
    return route[::-1]


def _path_pieces(route: Sequence[int], edges: _Edges, xy: np.ndarray, circle_arcs: _CircleArcs) -> list[Piece]:
    """The pieces along a node route, each oriented in the direction of travel."""
    pieces: list[Piece] = []
    for a, b in zip(route[:-1], route[1:]):
        k = int(edges.arc[edges.find(a, b)])
        if k < 0:
            pieces.append(Segment(xy[a], xy[b]))
            continue
        arcs = circle_arcs.arcs
        arc = Arc(tuple(arcs.center[k]), arcs.radius[k], arcs.theta0_rad[k], arcs.sweep_rad[k])
        pieces.append(arc if int(circle_arcs.tail[k]) == a else arc.reversed())
    return pieces


def _simplify(pieces: list[Piece]) -> list[Piece]:
    """Drop zero-length pieces and merge consecutive arcs on the same circle turning the same way."""
    kept = [p for p in pieces if p.length_m > ZERO_LENGTH_M] or pieces[:1]
    out: list[Piece] = []
    for piece in kept:
        prev = out[-1] if out else None
        if (
            isinstance(piece, Arc)
            and isinstance(prev, Arc)
            and (prev.center, prev.radius) == (piece.center, piece.radius)
            and (prev.sweep_rad > 0) == (piece.sweep_rad > 0)
        ):
            out[-1] = Arc(prev.center, prev.radius, prev.theta0_rad, prev.sweep_rad + piece.sweep_rad)
        else:
            out.append(piece)
    return out


def shortest_path(scenario: Scenario, start=None, goal=None) -> ReferencePath:
    """The exact shortest collision-free, reachable path of the hand from
    ``start`` to ``goal`` (default: the scenario's) [m]; see the module docstring. ``scenario`` may be a
    bundled scenario's name or a scenario file's path (:func:`scara.world.scenario.as_scenario`)."""
    scenario = as_scenario(scenario)
    start = as_point(scenario.start if start is None else start, "start")
    goal = as_point(scenario.goal if goal is None else goal, "goal")
    if not np.all(_points_free(scenario, np.array([start, goal]))):
        return _not_found()

    discs = _discs(scenario)
    nodes = _build_nodes(scenario, start, goal, discs)
    xy = np.array(nodes.xy, dtype=float)
    keep = _nodes_free(scenario, xy)
    keep[:2] = True

    seg_u, seg_v = _free_segments(scenario, nodes, xy, keep)
    circle_arcs = _consecutive_arcs(nodes, keep)
    arc_free = _arcs_free(scenario, discs, circle_arcs.disc, circle_arcs.arcs)
    arc_index = np.flatnonzero(arc_free)
    arc_length_m = circle_arcs.arcs.radius[arc_index] * np.abs(circle_arcs.arcs.sweep_rad[arc_index])
    edges = _Edges.build(
        np.r_[seg_u, circle_arcs.tail[arc_index]],
        np.r_[seg_v, circle_arcs.head[arc_index]],
        np.r_[_segment_lengths(xy, seg_u, seg_v), arc_length_m],
        np.r_[np.full(len(seg_u), -1, dtype=np.int64), arc_index],
    )
    route = _route(len(xy), edges)
    if route is None:
        return _not_found()
    pieces = _simplify(_path_pieces(route, edges, xy, circle_arcs))
    return ReferencePath(True, float(math.fsum(p.length_m for p in pieces)), tuple(pieces))
