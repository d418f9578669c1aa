"""Exact shortest collision-free path of the hand (a point): the PRM's yardstick.

A PRM path is a polyline through random samples; its length can only
approach the true shortest collision-free length from above. A PRM path
*shorter* than the one computed here therefore collides (REPLICATION_NOTES
point 6). This module computes that true shortest path exactly.

Free space
----------
The hand is a point. It may be anywhere in the closed sampling box, in the
arm's reachable annulus ``r_min <= |p - base| <= r_max`` and outside every
obstacle. Obstacles are open sets (see :data:`scara.obstacles.CONTACT_TOL_M`):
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
and inner) tangents of two circles. Taking all of them as nodes, and as
edges every free straight segment between two nodes plus every free arc
between angularly consecutive nodes on the same circle, gives a finite graph
that contains a shortest path; Dijkstra finds it. (A shortest arc between two
tangent points is a chain of consecutive arcs, each free, so splitting arcs
at every node on the circle loses nothing.)

Overlapping obstacles are handled by the edge tests, not by building their
union: an arc along one circle that passes through another obstacle (the
paper's two circles overlap: centres 0.2 m apart, radius 0.2 m) is simply
not an edge, and nodes inside an obstacle, out of reach or out of the box
are dropped.

Edge tests are exact and closed form:

* straight segments: :func:`scara.collision.segments_free` (obstacles and the
  reach annulus, touching allowed). Both ends lie in the box, which is
  convex, so the segment does too.
* arcs (:func:`arc_is_free`): against another circle, the smallest distance
  from its centre to the arc (:func:`arc_min_distance`); against a polygon,
  the arc is cut where its circle meets an edge (a quadratic per edge) and
  each piece, wholly in or wholly out, is decided by its midpoint
  (:func:`arc_enters_polygon`); against the outer reach circle, the largest
  distance from the base (:func:`arc_max_distance`); against the box, the
  arc's exact extent (:func:`arc_extent`).

Angles are in radians, counter-clockwise from the map's +x axis; lengths in
metres, map frame.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import networkx as nx
import numpy as np

from ..model.arm import REACH_TOL_M, is_reachable
from ..geometry.segments import segments_free
from ..geometry.obstacles import CONTACT_TOL_M, Circle, Polygon
from ..world.scenario import Bounds, Scenario

TWO_PI = 2.0 * math.pi

#: A node nearer than this [m] to a circle counts as lying on it (it then
#: joins the circle's arcs directly instead of through tangents).
ON_CIRCLE_TOL_M = 1e-9

#: Slack [m] on the box when testing an arc's extent (absorbs rounding of
#: arcs that touch the box from inside).
BOUNDS_TOL_M = 1e-12

#: Pieces shorter than this [m] are dropped from a returned path.
ZERO_LENGTH_M = 1e-12


# ---- path pieces ----------------------------------------------------------------------


def _pair(value) -> tuple[float, float]:
    a = np.asarray(value, dtype=float)
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise ValueError(f"expected a point of two finite numbers, got {value!r}")
    return float(a[0]), float(a[1])


def _steps(length_m: float, step_m: float) -> int:
    """Number of sub-intervals so that none is longer than ``step_m``."""
    return max(1, math.ceil(length_m / step_m))


@dataclasses.dataclass(frozen=True)
class Segment:
    """The straight segment from ``p`` to ``q`` [m]."""

    p: tuple[float, float]
    q: tuple[float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "p", _pair(self.p))
        object.__setattr__(self, "q", _pair(self.q))

    @property
    def length_m(self) -> float:
        return math.hypot(self.q[0] - self.p[0], self.q[1] - self.p[1])

    @property
    def start(self) -> np.ndarray:
        return np.array(self.p)

    @property
    def end(self) -> np.ndarray:
        return np.array(self.q)

    def reversed(self) -> "Segment":
        return Segment(self.q, self.p)

    def sample(self, step_m: float) -> np.ndarray:
        """Points (K, 2) from ``p`` to ``q``, both included, at most ``step_m`` apart."""
        t = np.linspace(0.0, 1.0, _steps(self.length_m, step_m) + 1)[:, None]
        pts = self.start + t * (self.end - self.start)
        pts[0], pts[-1] = self.p, self.q
        return pts


@dataclasses.dataclass(frozen=True)
class Arc:
    """The arc of the circle ``center``, ``radius`` [m] from angle ``theta0_rad``
    through the signed angle ``sweep_rad`` [rad] (counter-clockwise positive)."""

    center: tuple[float, float]
    radius: float
    theta0_rad: float
    sweep_rad: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _pair(self.center))
        for name in ("radius", "theta0_rad", "sweep_rad"):
            object.__setattr__(self, name, float(getattr(self, name)))

    @property
    def length_m(self) -> float:
        return self.radius * abs(self.sweep_rad)

    @property
    def theta1_rad(self) -> float:
        """Angle [rad] of the arc's end."""
        return self.theta0_rad + self.sweep_rad

    @property
    def ccw_range(self) -> tuple[float, float]:
        """``(lo, span)`` [rad]: the arc is the angles ``lo + [0, span]``, whatever its direction."""
        lo = self.theta0_rad if self.sweep_rad >= 0 else self.theta1_rad
        return lo, abs(self.sweep_rad)

    def point_at(self, theta_rad) -> np.ndarray:
        """Points (..., 2) of the circle at angles ``theta_rad`` [rad]."""
        th = np.asarray(theta_rad, dtype=float)
        return np.stack([self.center[0] + self.radius * np.cos(th), self.center[1] + self.radius * np.sin(th)], axis=-1)

    @property
    def start(self) -> np.ndarray:
        return self.point_at(self.theta0_rad)

    @property
    def end(self) -> np.ndarray:
        return self.point_at(self.theta1_rad)

    def reversed(self) -> "Arc":
        return Arc(self.center, self.radius, self.theta1_rad, -self.sweep_rad)

    def contains_angle(self, theta_rad) -> np.ndarray:
        """True where the direction ``theta_rad`` [rad] (any multiple of 2 pi) lies on the arc."""
        lo, span = self.ccw_range
        return np.mod(np.asarray(theta_rad, dtype=float) - lo, TWO_PI) <= span

    def sample(self, step_m: float) -> np.ndarray:
        """Points (K, 2) from start to end, both included, at most ``step_m`` apart along the arc."""
        n = _steps(self.length_m, step_m)
        return self.point_at(self.theta0_rad + self.sweep_rad * np.linspace(0.0, 1.0, n + 1))


Piece = Segment | Arc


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


# ---- exact arc tests ------------------------------------------------------------------


def arc_min_distance(arc: Arc, point) -> float:
    """Smallest distance [m] from ``point`` to the points of ``arc``.

    On the full circle the nearest point lies in the direction of ``point``
    seen from the centre, and the distance grows with the angle away from
    that direction; so on an arc it is that point if its direction is on the
    arc, else the nearer end.
    """
    q = np.asarray(point, dtype=float)
    rel = q - np.asarray(arc.center)
    d = math.hypot(rel[0], rel[1])
    if d == 0.0:
        return arc.radius
    if arc.contains_angle(math.atan2(rel[1], rel[0])):
        return abs(d - arc.radius)
    return float(min(np.linalg.norm(arc.start - q), np.linalg.norm(arc.end - q)))


def arc_max_distance(arc: Arc, point) -> float:
    """Largest distance [m] from ``point`` to the points of ``arc`` (the
    direction away from ``point`` if it is on the arc, else the farther end)."""
    q = np.asarray(point, dtype=float)
    rel = q - np.asarray(arc.center)
    d = math.hypot(rel[0], rel[1])
    if d == 0.0:
        return arc.radius
    if arc.contains_angle(math.atan2(rel[1], rel[0]) + math.pi):
        return d + arc.radius
    return float(max(np.linalg.norm(arc.start - q), np.linalg.norm(arc.end - q)))


def arc_extent(arc: Arc) -> tuple[float, float, float, float]:
    """``(xmin, xmax, ymin, ymax)`` [m] of the arc: each is reached at the
    circle's extreme point in that direction if it is on the arc, else at an end."""
    ends = np.array([arc.start, arc.end])
    (cx, cy), r = arc.center, arc.radius
    xmax = cx + r if arc.contains_angle(0.0) else ends[:, 0].max()
    ymax = cy + r if arc.contains_angle(0.5 * math.pi) else ends[:, 1].max()
    xmin = cx - r if arc.contains_angle(math.pi) else ends[:, 0].min()
    ymin = cy - r if arc.contains_angle(1.5 * math.pi) else ends[:, 1].min()
    return float(xmin), float(xmax), float(ymin), float(ymax)


def _circle_edge_angles(arc: Arc, polygon: Polygon) -> np.ndarray:
    """Angles [rad] where the arc's full circle meets the polygon's edges.

    Edge ``v + u e``, ``u in [0, 1]``, meets the circle where
    ``|e|^2 u^2 + 2 e.(v - c) u + |v - c|^2 - r^2 = 0``.
    """
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    f = v - np.asarray(arc.center)
    a = np.einsum("ij,ij->i", e, e)
    b = 2.0 * np.einsum("ij,ij->i", e, f)
    c = np.einsum("ij,ij->i", f, f) - arc.radius**2
    disc = b * b - 4.0 * a * c
    real = disc >= 0
    root = np.sqrt(np.where(real, disc, 0.0))
    u = np.concatenate([(-b - root) / (2 * a), (-b + root) / (2 * a)])
    on_edge = np.concatenate([real, real]) & (u >= -1e-12) & (u <= 1 + 1e-12)
    pts = np.concatenate([v, v])[on_edge] + u[on_edge, None] * np.concatenate([e, e])[on_edge]
    rel = pts - np.asarray(arc.center)
    return np.arctan2(rel[:, 1], rel[:, 0])


def arc_enters_polygon(arc: Arc, polygon: Polygon, tol: float = CONTACT_TOL_M) -> bool:
    """True where the arc enters the polygon (convex or not) deeper than ``tol``.

    The arc is cut at every angle where its circle meets an edge; between two
    cuts it does not cross the boundary, so each piece is wholly inside or
    wholly outside, and its midpoint decides. The cut points themselves, and
    the arc's points nearest each vertex and deepest behind each edge, are
    tested too (harmless extra points that make grazing contacts robust).
    """
    lo, span = arc.ccw_range
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    to_vertex = v - np.asarray(arc.center)
    inward = np.stack([-e[:, 1], e[:, 0]], axis=1)  # left normal of a CCW edge points inside
    angles = np.concatenate(
        [
            _circle_edge_angles(arc, polygon),
            np.arctan2(to_vertex[:, 1], to_vertex[:, 0]),
            np.arctan2(inward[:, 1], inward[:, 0]),
        ]
    )
    offsets = np.mod(angles - lo, TWO_PI)
    cuts = np.sort(np.concatenate([[0.0, span], offsets[offsets <= span]]))
    test = np.concatenate([cuts, 0.5 * (cuts[1:] + cuts[:-1])])
    return bool(np.any(polygon.signed_distance(arc.point_at(lo + test)) < -tol))


def arc_in_bounds(arc: Arc, bounds: Bounds, tol: float = BOUNDS_TOL_M) -> bool:
    """True if the whole arc lies in the (closed) box, up to ``tol`` [m]."""
    xmin, xmax, ymin, ymax = arc_extent(arc)
    return xmin >= bounds.xmin - tol and xmax <= bounds.xmax + tol and ymin >= bounds.ymin - tol and ymax <= bounds.ymax + tol


@dataclasses.dataclass(frozen=True)
class _Disc:
    """A circle of the tangent graph: an obstacle, or the arm's inner unreachable disc."""

    center: tuple[float, float]
    radius: float  # [m]
    obstacle_index: int | None  # index in scenario.obstacles; None for the inner reach disc


def arc_is_free(arc: Arc, scenario: Scenario, own_obstacle: int | None = None, on_inner_disc: bool = False) -> bool:
    """True if the arc enters no obstacle, stays in the arm's reach and in the box.

    ``own_obstacle`` is the index of the circle obstacle the arc runs along
    (not tested against itself); ``on_inner_disc`` says the arc runs along
    the arm's inner reach circle. Touching is allowed, as for segments.
    """
    for i, ob in enumerate(scenario.obstacles):
        if i == own_obstacle:
            continue
        if isinstance(ob, Circle):
            if arc_min_distance(arc, ob.center) < ob.radius - CONTACT_TOL_M:
                return False
        elif arc_enters_polygon(arc, ob.as_polygon()):
            return False
    arm = scenario.arm
    if not on_inner_disc and arm.r_min_m > 0 and arc_min_distance(arc, arm.base_xy_m) < arm.r_min_m - REACH_TOL_M:
        return False
    if arc_max_distance(arc, arm.base_xy_m) > arm.r_max_m + REACH_TOL_M:
        return False
    return arc_in_bounds(arc, scenario.bounds)


# ---- the tangent graph ----------------------------------------------------------------


def _discs(scenario: Scenario) -> list[_Disc]:
    """Every circle obstacle, and the inner reach disc if it has a radius."""
    discs = [_Disc(ob.center, ob.radius, i) for i, ob in enumerate(scenario.obstacles) if isinstance(ob, Circle)]
    if scenario.arm.r_min_m > 0:
        discs.append(_Disc(scenario.arm.base_xy_m, scenario.arm.r_min_m, None))
    return discs


def _points_free(scenario: Scenario, xy: np.ndarray) -> np.ndarray:
    """(N,) mask: in the box, in reach, in no obstacle (touching is free)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return scenario.bounds.contains(xy) & is_reachable(xy, scenario.arm) & ~scenario.in_collision(xy)


class _Nodes:
    """Graph nodes: positions [m] and, per disc, the nodes on its circle with their angles [rad]."""

    def __init__(self, n_discs: int):
        self.xy: list[tuple[float, float]] = []
        self.on_disc: list[list[tuple[int, float]]] = [[] for _ in range(n_discs)]

    def add(self, xy) -> int:
        self.xy.append(_pair(xy))
        return len(self.xy) - 1

    def add_on_disc(self, disc_index: int, disc: _Disc, theta_rad: float) -> int:
        """A node on a circle, placed exactly at angle ``theta_rad``."""
        (cx, cy), r = disc.center, disc.radius
        node = self.add((cx + r * math.cos(theta_rad), cy + r * math.sin(theta_rad)))
        self.on_disc[disc_index].append((node, theta_rad))
        return node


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
    """Start (node 0), goal (node 1), free polygon vertices and every tangent point."""
    nodes = _Nodes(len(discs))
    base_points = [start, goal]
    for ob in scenario.obstacles:
        if not isinstance(ob, Circle):
            verts = ob.as_polygon().array
            base_points += [tuple(v) for v in verts[_points_free(scenario, verts)]]
    base_nodes = [nodes.add(p) for p in base_points]  # start and goal first: nodes 0 and 1
    for node, p in zip(base_nodes, base_points):
        for k, disc in enumerate(discs):
            dx, dy = p[0] - disc.center[0], p[1] - disc.center[1]
            if abs(math.hypot(dx, dy) - disc.radius) <= ON_CIRCLE_TOL_M:
                nodes.on_disc[k].append((node, math.atan2(dy, dx)))  # the point itself lies on the circle
            for theta in _point_tangent_angles(p, disc):
                nodes.add_on_disc(k, disc, theta)
    for i in range(len(discs)):
        for j in range(i + 1, len(discs)):
            for th_i, th_j in _bitangent_angles(discs[i], discs[j]):
                nodes.add_on_disc(i, discs[i], th_i)
                nodes.add_on_disc(j, discs[j], th_j)
    return nodes


def _add_edge(graph: nx.Graph, u: int, v: int, piece: Piece) -> None:
    """Add ``piece`` (oriented from node ``u`` to node ``v``) unless a shorter edge already joins them."""
    w = piece.length_m
    if graph.has_edge(u, v) and graph[u][v]["weight"] <= w:
        return
    graph.add_edge(u, v, weight=w, piece=piece, tail=u)


def _add_segments(graph: nx.Graph, scenario: Scenario, xy: np.ndarray) -> None:
    """Every free straight segment between two nodes."""
    i, j = np.triu_indices(len(xy), 1)
    free = segments_free(xy[i], xy[j], scenario.obstacles, scenario.arm)
    for u, v in zip(i[free].tolist(), j[free].tolist()):
        _add_edge(graph, u, v, Segment(xy[u], xy[v]))


def _add_arcs(
    graph: nx.Graph, scenario: Scenario, nodes: _Nodes, discs: list[_Disc], keep: np.ndarray, new_index: np.ndarray
) -> None:
    """Every free arc between angularly consecutive kept nodes on each circle
    (``keep``: which nodes survived; ``new_index``: their index in the graph)."""
    for k, disc in enumerate(discs):
        members = sorted(((float(np.mod(th, TWO_PI)), int(new_index[n])) for n, th in nodes.on_disc[k] if keep[n]))
        if len(members) < 2:
            continue
        for (th_a, a), (th_b, b) in zip(members, members[1:] + members[:1]):
            if a == b:
                continue
            arc = Arc(disc.center, disc.radius, th_a, np.mod(th_b - th_a, TWO_PI))
            if arc_is_free(arc, scenario, own_obstacle=disc.obstacle_index, on_inner_disc=disc.obstacle_index is None):
                _add_edge(graph, a, b, arc)


def _path_pieces(graph: nx.Graph, route: Sequence[int]) -> list[Piece]:
    """The pieces along a node route, each oriented in the direction of travel."""
    pieces = []
    for u, v in zip(route[:-1], route[1:]):
        data = graph[u][v]
        pieces.append(data["piece"] if data["tail"] == u else data["piece"].reversed())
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
    ``start`` to ``goal`` (default: the scenario's) [m]; see the module docstring."""
    start = _pair(scenario.start if start is None else start)
    goal = _pair(scenario.goal if goal is None else goal)
    if not np.all(_points_free(scenario, np.array([start, goal]))):
        return _not_found()

    discs = _discs(scenario)
    nodes = _build_nodes(scenario, start, goal, discs)
    xy_all = np.array(nodes.xy)
    keep = _points_free(scenario, xy_all)
    keep[:2] = True
    new_index = np.cumsum(keep) - 1  # old node -> kept node
    xy = xy_all[keep]

    graph = nx.Graph()
    graph.add_nodes_from(range(len(xy)))
    _add_segments(graph, scenario, xy)
    _add_arcs(graph, scenario, nodes, discs, keep, new_index)
    try:
        _, route = nx.single_source_dijkstra(graph, 0, 1, weight="weight")
    except nx.NetworkXNoPath:
        return _not_found()
    pieces = _simplify(_path_pieces(graph, route))
    return ReferencePath(True, float(math.fsum(p.length_m for p in pieces)), tuple(pieces))
