"""Path geometry: where the motion goes, not when.

A path is a chain of pieces that meet at corners (its vertices). Piece ``i``
is a smooth curve ``p(u)`` for its fraction ``u in [0, 1]``; the path
coordinate ``s`` is the arc length from the start, ``s = s_i + u L_i`` with
``L_i`` the piece's length and ``s_i`` the arc length at its first vertex.
:class:`PathGeometry` is the small protocol the trajectory needs; a time
scaling (:mod:`scara.motion.scaling`) says how ``u`` moves with time.

Two implementations:

* :class:`HandPath`: the hand on a checked polyline [m], the one the paper's
  planner produces. Straight pieces, so ``dx/ds`` is the unit direction of
  each piece and ``d2x/ds2 = 0``; the joints follow by inverse kinematics.
* :class:`JointPath`: the arm moving straight in joint space between
  configurations [rad], ``(q1, q2)`` linear per piece, on a box (angles as
  given) or a torus (each joint the short way round). The hand then follows
  forward kinematics and leaves the straight chords between its waypoints:
  this is what the hand path avoids (module :mod:`scara.motion.trajectory`).

The trajectory evaluates a piece through ``(i, u)`` rather than through
``s``: the chain rule ``p' = (dp/du) u'`` then multiplies the same two
numbers as the original one-class implementation did, so the figures'
numbers stay identical to the bit. :meth:`HandPath.at` gives the
arc-length form ``x(s), dx/ds, d2x/ds2`` for everything else.
"""

from __future__ import annotations

import dataclasses
from typing import Literal, Protocol, runtime_checkable

import numpy as np

from ..geometry.polyline import polyline_length
from ..geometry.segments import segments_free
from ..model.arm import Arm, UnreachableError, inverse_kinematics, is_reachable
from ._checks import points

#: What a path prescribes: hand positions [m] (the joints follow from inverse
#: kinematics) or joint angles [rad] (the hand follows from forward kinematics).
Space = Literal["hand", "joints"]
Topology = Literal["box", "torus"]


@runtime_checkable
class PathGeometry(Protocol):
    """A path made of pieces that meet at corners (see the module docstring).

    ``vertices`` (m, 2): the ends of the pieces, in the path's space (m >= 1;
    a single vertex is a path of zero length, a point). ``lengths`` (m - 1,):
    each piece's length in the path's unit (m for the hand, rad for the
    joints), all > 0.
    """

    @property
    def space(self) -> Space: ...

    @property
    def vertices(self) -> np.ndarray: ...

    @property
    def lengths(self) -> np.ndarray: ...

    def piece(self, i: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``p``, ``dp/du`` and ``d2p/du2`` on pieces ``i`` at fractions ``u`` (equal shapes ``S``), shape ``S + (2,)``."""
        ...


def knots(path: PathGeometry) -> np.ndarray:
    """Arc length at each vertex, ``(0, L_0, L_0 + L_1, ...)``, shape (m,), in the path's unit."""
    return np.concatenate([[0.0], np.cumsum(path.lengths)])


def locate(path: PathGeometry, s) -> tuple[np.ndarray, np.ndarray]:
    """Piece index and fraction ``u`` for arc lengths ``s`` (clipped to the path); a corner belongs to the piece it starts."""
    k = knots(path)
    s = np.clip(np.asarray(s, dtype=float), 0.0, k[-1])
    if len(k) < 2:
        return np.zeros(s.shape, dtype=int), np.zeros(s.shape)
    i = np.clip(np.searchsorted(k, s, side="right") - 1, 0, len(k) - 2)
    return i, (s - k[i]) / path.lengths[i]


def at_arc_length(path: PathGeometry, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``p(s)``, ``dp/ds`` and ``d2p/ds2`` at arc lengths ``s``: ``dp/ds = (dp/du) / L_i``, ``d2p/ds2 = (d2p/du2) / L_i^2``.

    At a corner, the derivatives are those of the piece that starts there
    (the path has a kink: the two one-sided ``dp/ds`` differ).
    """
    i, u = locate(path, s)
    p, p_u, p_uu = path.piece(i, u)
    if len(path.lengths) == 0:
        return p, p_u, p_uu
    length = path.lengths[i][..., None]
    return p, p_u / length, p_uu / length**2


def _straight_pieces(vertices: np.ndarray, i, u):
    """A polyline's piece ``i`` at fraction ``u``: ``p0 + u (p1 - p0)``, its constant derivative, and zero."""
    i = np.asarray(i)
    u = np.asarray(u, dtype=float)
    if len(vertices) == 1:  # a point: no piece, nothing moves
        p = np.broadcast_to(vertices[0], u.shape + (2,)).copy()
        return p, np.zeros_like(p), np.zeros_like(p)
    p0 = vertices[i]
    delta = vertices[i + 1] - p0
    return p0 + u[..., None] * delta, delta, np.zeros_like(delta)


def _drop_repeats(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The points without consecutive repeats (nothing to time there), and the piece lengths."""
    lengths = np.hypot(*np.diff(pts, axis=0).T)
    keep = np.concatenate([[True], lengths > 0])
    return pts[keep], lengths[lengths > 0]


@dataclasses.dataclass(frozen=True)
class HandPath:
    """The hand on a polyline [m] (map frame), parameterized by arc length [m].

    Build it with :meth:`through`, which drops repeated points. ``vertices``
    (m, 2) [m]: the corners and both ends; ``lengths`` (m - 1,) [m].
    """

    vertices: np.ndarray
    lengths: np.ndarray
    space: Space = dataclasses.field(default="hand", init=False)

    @classmethod
    def through(cls, path) -> "HandPath":
        """The polyline through ``path`` (m, 2) [m], m >= 1; consecutive repeats are dropped, so
        a path whose points all coincide is a single vertex (zero length)."""
        pts, lengths = _drop_repeats(points("path", path, min_points=1))
        return cls(pts, lengths)

    @property
    def length_m(self) -> float:
        """Total arc length [m]."""
        return polyline_length(self.vertices)

    @property
    def knots_s(self) -> np.ndarray:
        """Arc length [m] at each vertex; the interior ones are the corners."""
        return knots(self)

    def piece(self, i, u):
        """Hand position [m], ``dx/du`` [m] and ``d2x/du2`` (= 0) on pieces ``i`` at fractions ``u``."""
        return _straight_pieces(self.vertices, i, u)

    def at(self, s):
        """Hand position ``x(s)`` [m], ``dx/ds`` (unit direction) and ``d2x/ds2`` [1/m] (0) at arc lengths ``s`` [m]."""
        return at_arc_length(self, s)


def wrap_angle(a) -> np.ndarray:
    """Angles [rad] mapped to ``[-pi, pi)``."""
    return (np.asarray(a, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


@dataclasses.dataclass(frozen=True)
class JointPath:
    """The arm straight in joint space: ``q`` linear in each piece [rad], arc length in rad.

    Build it with :meth:`through`. On ``"torus"`` each joint turns the short
    way round (by at most pi per piece) and ``vertices`` are the configurations
    lifted to a continuous chain (they may leave ``(-pi, pi]``); on ``"box"``
    the angles are taken as given.
    """

    vertices: np.ndarray
    lengths: np.ndarray
    topology: Topology = "box"
    space: Space = dataclasses.field(default="joints", init=False)

    @classmethod
    def through(cls, configurations, topology: Topology = "box") -> "JointPath":
        """The joint-space polyline through ``configurations`` (m, 2) [rad]; consecutive repeats dropped."""
        if topology not in ("box", "torus"):
            raise ValueError(f"topology must be 'box' or 'torus', got {topology!r}")
        q = points("configurations", configurations, min_points=1, unit="rad")
        if topology == "torus" and len(q) > 1:
            q = q[0] + np.concatenate([np.zeros((1, 2)), np.cumsum(wrap_angle(np.diff(q, axis=0)), axis=0)])
        q, lengths = _drop_repeats(q)
        return cls(q, lengths, topology)

    def piece(self, i, u):
        """Joint angles [rad], ``dq/du`` [rad] and ``d2q/du2`` (= 0) on pieces ``i`` at fractions ``u``."""
        return _straight_pieces(self.vertices, i, u)


def check_in_reach(pts: np.ndarray, arm: Arm) -> None:
    """Every point of every edge of the polyline ``pts`` must be reachable, not only the vertices.

    Raises :class:`scara.UnreachableError` with the first point out of reach
    (from :func:`scara.inverse_kinematics`) or the first edge that crosses
    the unreachable disc around the base.
    """
    if not np.all(is_reachable(pts, arm)):
        inverse_kinematics(pts, arm)  # raises with the point, its distance and the interval
    if len(pts) < 2:
        return
    ok = segments_free(pts[:-1], pts[1:], (), arm)
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        raise UnreachableError(
            f"the edge from {tuple(pts[i])} to {tuple(pts[i + 1])} m passes within {arm.r_min_m:.6g} m of the "
            f"base at {arm.base_xy_m}: the arm cannot reach that part of it"
        )
