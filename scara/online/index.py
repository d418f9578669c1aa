"""An index from workspace cells to roadmap edges: which edges an obstacle that moved can touch.

This is the workspace-to-roadmap map of dynamic roadmaps (Leven and
Hutchinson, "A framework for real-time path planning in changing
environments", Int. J. Robotics Research 21(12), 2002; Kallmann and Mataric,
"Motion planning using dynamic roadmaps", IEEE ICRA 2004). A grid of square
cells covers the workspace; once, with the roadmap, every edge is listed in
every cell its geometry may occupy. When an obstacle moves, the cells under
its footprint (:meth:`EdgeIndex.edges_in_boxes` of its bounding box) give the
only edges that need re-checking: every other edge keeps its verdict.

**Cells.** A :class:`CellGrid` of ``nx`` by ``ny`` closed squares of side
``cell_m`` [m], cell ``(ix, iy)`` being ``[x0 + ix c, x0 + (ix + 1) c] x
[y0 + iy c, y0 + (iy + 1) c]`` with the flat id ``ix * ny + iy``. Neighbours
share their sides, so a point on a side lies in both cells.

**What is listed.** Every edge is covered by segments ``S`` with radii ``r``,
which the edge's state space gives (its ``swept_capsules``; :func:`edge_index`
rasterises them, whatever the space):

* hand edges (:meth:`scara.planning.hand.space.CartesianSpace.swept_capsules`,
  the point robot): the edge's own straight segment, ``r = 0``;
* joint edges (:meth:`scara.planning.joint.space.JointSpace.swept_capsules`,
  the whole arm): edge ``i`` is ``q(t) = qa_i + t dq_i``, ``t in [0, 1]``,
  ``dq`` the short way round on the torus
  (:meth:`~scara.planning.joint.space.JointSpace.displacement`). For each
  link ``j`` the edge is cut into ``n_j = ceil(B_j / cell_m)`` equal pieces of
  length ``h = 1 / n_j``, where ``B_j`` is the certified motion bound of
  :func:`scara.planning.joint.edges.motion_bounds` (no point of link ``j``
  moves faster than ``B_j`` per unit of ``t``); each piece gives link ``j``'s
  segment at the piece's middle ``t_k`` and ``r = B_j h / 2 + radius_m``
  (at most ``cell_m / 2 + radius_m``).

A cell is listed for the edge iff, for one of its segments, the Chebyshev
(L-infinity) distance from the segment to the cell's closed square is at most
``r + GUARD_M`` (:data:`GUARD_M`, 1 nm, absorbs rounding). For ``r = 0`` this
is the exact test "the closed segment meets the closed square" (up to the
guard); for ``r > 0`` it lists a superset of the cells within Euclidean
distance ``r`` (the Chebyshev distance never exceeds the Euclidean one), and
no cell farther than ``sqrt(2) (r + GUARD_M)`` from the segment. It is
computed column by column: a segment's columns are those its x range, grown
by ``r``, overlaps; within a column, the rows are those overlapping the
y range of the part of the segment inside the column's slab grown by ``r``,
itself grown by ``r``. That is exactly the Chebyshev test: a segment point
``s`` within Chebyshev distance ``r`` of the square has ``s.x`` in the grown
slab, and its ``s.y`` within ``r`` of the row; conversely the part of the
segment inside the grown slab is connected, so its y range is attained.

**The guarantee.** *Every point that an edge's geometry occupies, and that
lies in the grid, lies in a cell the index lists for that edge.* The
geometry is the hand segment for a hand edge, and for a joint edge the
union over ``t in [0, 1]`` of both links' capsules of radius ``radius_m``
(the segments base-elbow and elbow-hand of
:func:`scara.geometry.links.link_points`, grown by ``radius_m``).

*Proof.* Let ``p`` be such a point, and ``C`` a cell whose closed square
holds it (the squares tile the grid). Hand edge: ``p`` is on the segment, so
the segment meets ``C`` and its Chebyshev distance to ``C`` is 0: ``C`` is
listed. Joint edge: ``p = x + u`` with ``|u| <= radius_m`` and ``x`` the point
at distance ``s`` along link ``j`` at some ``t``. The piece ``[t_k - h/2,
t_k + h/2]`` holding ``t`` has the point ``x'`` at distance ``s`` along link
``j`` at ``t_k``, on that piece's segment ``S``; the point moves at most
``B_j`` per unit of ``t`` (:mod:`scara.planning.joint.edges`), so
``|x - x'| <= B_j |t - t_k| <= B_j h / 2``, and ``dist(p, S) <= B_j h / 2 +
radius_m = r``. The Chebyshev distance from ``S`` to ``C`` is at most the one
from ``S`` to ``p``, at most the Euclidean one, at most ``r``: ``C`` is
listed. [] (In exact arithmetic; the computed positions and cell bounds are off
by rounding errors of order 1e-16 m, which :data:`GUARD_M` covers many times over.)

Hence the lookup is sound: if an obstacle meets an edge's geometry at a point
``p`` in the grid, ``p`` lies in a listed cell ``C`` and in the obstacle's
bounding box, so ``C`` overlaps the box, :meth:`CellGrid.cells_in_box` returns
it, and the edge is among :meth:`EdgeIndex.edges_in_boxes`. Extra cells (and
so extra edges to re-check) are allowed; a missing one never. Points outside
the grid are not indexed: :func:`workspace_grid` covers the space's
workspace box, the sampling bounds in the hand space (so every hand edge,
the box being convex), the whole reach of the arm grown by the scenario's
link radius in the joint space (so every joint edge built with ``radius_m <=
scenario.link_radius_m``).

Everything is numpy and vectorised over segments (no Python loop per edge);
the builds go in chunks of bounded size (:data:`PAIRS_PER_CHUNK`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._arrays import as_pairs, expand_counts

#: The grid's cell side [m]: about the longest edge of a 1000-node hand roadmap. Measured on circles
#: (n = 1000, seed 0: 5799 edges, mean 2.2 cm, longest 5.2 cm) over 100 random boxes: at 0.05 m the hand
#: index holds 1.5 cells per edge (8.7k entries, built in 3 ms), a lookup takes about 45 us, and a
#: 0.3 m box returns 1.27 times as many edges as truly meet it (0.1 m boxes: 1.99); the joint index
#: (n = 1000, links of radius 0) holds 36 cells per edge, built in 0.14 s. Halving the cell leaves the
#: lookup time as it is, holds 1.4 times the entries (the joint index 2.5 times: 90 per edge, 0.4 s)
#: and trims the false candidates to 1.13 (1.47); doubling it raises them to 1.56 (3.07).
#: The false candidates are edges re-checked for nothing, cheap for the hand; smaller obstacles or
#: costlier re-checks argue for a finer grid, which every function here takes as an argument.
DEFAULT_CELL_M = 0.05
#: Rounding guard [m]: cells within this (Chebyshev) distance of the geometry or a box are listed too.
GUARD_M = 1e-9
#: Most (segment, cell) pairs held at once while building [-]; about 10 int64/float arrays of this length.
PAIRS_PER_CHUNK = 1 << 20


@dataclasses.dataclass(frozen=True)
class CellGrid:
    """``nx`` by ``ny`` closed square cells of side ``cell_m`` [m], the lower left corner at ``(x0_m, y0_m)`` [m].

    Cell ``(ix, iy)`` is ``[x0 + ix c, x0 + (ix + 1) c] x [y0 + iy c, y0 + (iy + 1) c]``; its flat id is
    ``ix * ny + iy``.
    """

    x0_m: float
    y0_m: float
    cell_m: float
    nx: int
    ny: int

    def __post_init__(self) -> None:
        for name in ("x0_m", "y0_m", "cell_m"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"CellGrid.{name} must be finite, got {getattr(self, name)!r}")
        if not self.cell_m > 0:
            raise ValueError(f"CellGrid.cell_m must be positive [m], got {self.cell_m!r}")
        for name in ("nx", "ny"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"CellGrid.{name} must be a positive integer, got {v!r}")

    @property
    def n_cells(self) -> int:
        return int(self.nx) * int(self.ny)

    @property
    def x1_m(self) -> float:
        """The grid's right edge [m]."""
        return self.x0_m + self.nx * self.cell_m

    @property
    def y1_m(self) -> float:
        """The grid's top edge [m]."""
        return self.y0_m + self.ny * self.cell_m

    def cells_in_box(self, xmin: float, xmax: float, ymin: float, ymax: float) -> np.ndarray:
        """Sorted flat ids (int64) of the cells whose closed squares overlap the closed box [m], clipped to the grid.

        Cells within :data:`GUARD_M` of the box count as overlapping. Empty if the box misses the grid or
        is empty (``xmin > xmax`` or ``ymin > ymax``).
        """
        box = (float(xmin), float(xmax), float(ymin), float(ymax))
        if not all(map(math.isfinite, box)):
            raise ValueError(f"the box must be four finite numbers (xmin, xmax, ymin, ymax) [m], got {box}")
        xmin, xmax, ymin, ymax = box
        if xmin > xmax or ymin > ymax:
            return np.empty(0, dtype=np.int64)
        c = self.cell_m
        # Scalar twins of _range (a lookup is one box: numpy's per-call overhead would dominate).
        ix0 = max(0, math.ceil((xmin - GUARD_M - self.x0_m) / c - 1.0))
        ix1 = min(self.nx - 1, math.floor((xmax + GUARD_M - self.x0_m) / c))
        iy0 = max(0, math.ceil((ymin - GUARD_M - self.y0_m) / c - 1.0))
        iy1 = min(self.ny - 1, math.floor((ymax + GUARD_M - self.y0_m) / c))
        if ix0 > ix1 or iy0 > iy1:
            return np.empty(0, dtype=np.int64)
        ix = np.arange(ix0, ix1 + 1, dtype=np.int64)
        iy = np.arange(iy0, iy1 + 1, dtype=np.int64)
        return (ix[:, None] * self.ny + iy[None, :]).ravel()

    def _range(self, lo: np.ndarray, hi: np.ndarray, origin: float, count: int, grow: np.ndarray | float):
        """First and last index (int64, clipped to ``[0, count - 1]``) of the cells along one axis whose closed
        intervals overlap ``[lo - grow, hi + grow]``; first > last where there are none."""
        c = self.cell_m
        first = np.ceil((lo - grow - origin) / c - 1.0)
        last = np.floor((hi + grow - origin) / c)
        first = np.clip(first, 0, count).astype(np.int64)  # first = count: the range lies past the grid
        last = np.clip(last, -1, count - 1).astype(np.int64)
        return first, last


def _grid_over(x0: float, x1: float, y0: float, y1: float, cell_m: float) -> CellGrid:
    """The grid with its corner at ``(x0, y0)`` and just enough cells to reach ``x1`` and ``y1`` [m]."""
    cell_m = float(cell_m)
    if not (math.isfinite(cell_m) and cell_m > 0):
        raise ValueError(f"cell_m must be a positive number [m], got {cell_m!r}")

    def count(lo: float, hi: float) -> int:
        n = max(1, math.ceil((hi - lo) / cell_m - 1e-9))
        while lo + n * cell_m < hi:  # the last cell must reach hi in floating point
            n += 1
        return n

    return CellGrid(float(x0), float(y0), cell_m, count(x0, x1), count(y0, y1))


def workspace_grid(space, cell_m: float = DEFAULT_CELL_M) -> CellGrid:
    """A grid over the ``space``'s workspace box [m] (:meth:`~scara.planning.hand.space.CartesianSpace.workspace_box`):
    the hand space's sampling bounds, the joint space's square ``base +- (l1 + l2 + link_radius)``."""
    xmin, xmax, ymin, ymax = space.workspace_box()
    return _grid_over(xmin, xmax, ymin, ymax, cell_m)


@dataclasses.dataclass(frozen=True)
class EdgeIndex:
    """The cells' edge lists in CSR form: cell ``c`` lists ``edge_ids[indptr[c]:indptr[c + 1]]`` (sorted, each once).

    ``indptr`` (n_cells + 1,) int64; ``edge_ids`` (n_entries,) int64 in ``[0, n_edges)``. Edge ids are the
    rows of the arrays the index was built from.
    """

    grid: CellGrid
    indptr: np.ndarray
    edge_ids: np.ndarray
    n_edges: int

    def __post_init__(self) -> None:
        if self.indptr.shape != (self.grid.n_cells + 1,) or self.indptr[-1] != len(self.edge_ids):
            raise ValueError("EdgeIndex: indptr must have n_cells + 1 entries ending at len(edge_ids)")

    @property
    def n_entries(self) -> int:
        """(cell, edge) pairs listed [-]."""
        return int(len(self.edge_ids))

    def edges_in_cells(self, cells) -> np.ndarray:
        """Sorted unique edge ids (int64) listed in any of the flat cell ids ``cells``."""
        cells = np.asarray(cells, dtype=np.int64).ravel()  # repeats are harmless: the ids are deduplicated below
        if len(cells) and (cells.min() < 0 or cells.max() >= self.grid.n_cells):
            raise ValueError(f"cell ids must lie in [0, {self.grid.n_cells}), got {cells.min()} .. {cells.max()}")
        start, stop = self.indptr[cells], self.indptr[cells + 1]
        lens = stop - start
        total = int(lens.sum())
        if total == 0:
            return np.empty(0, dtype=np.int64)
        # Entry positions: each cell's run start .. stop, laid end to end.
        pos = np.arange(total, dtype=np.int64) + np.repeat(start - (np.cumsum(lens) - lens), lens)
        ids = self.edge_ids[pos]
        if total * 32 < self.n_edges:  # few: sort them (np.unique is slower than both ways here)
            ids = np.sort(ids)
            return ids[np.concatenate(([True], ids[1:] != ids[:-1]))]
        seen = np.zeros(self.n_edges, dtype=bool)
        seen[ids] = True
        return np.flatnonzero(seen).astype(np.int64)

    def edges_in_boxes(self, boxes) -> np.ndarray:
        """Sorted unique edge ids (int64) listed in any cell overlapping any box ``(xmin, xmax, ymin, ymax)`` [m].

        An obstacle's ``bbox`` is such a box: by the module's guarantee, every edge whose geometry (in the
        grid) meets the obstacle is returned.
        """
        cells = [self.grid.cells_in_box(*map(float, box)) for box in boxes]
        if not cells:
            return np.empty(0, dtype=np.int64)
        return self.edges_in_cells(np.concatenate(cells))


# ---- building -------------------------------------------------------------------------------------------

def _spans(counts: np.ndarray, budget: int) -> list[tuple[int, int]]:
    """Consecutive ``[start, stop)`` runs of ``counts`` each summing to at most ``budget`` (or one item over it)."""
    total = np.cumsum(counts, dtype=np.int64)
    spans, start, done = [], 0, 0
    while start < len(counts):
        stop = int(np.searchsorted(total, done + budget, side="right"))
        stop = max(stop, start + 1)
        spans.append((start, stop))
        done = int(total[stop - 1])
        start = stop
    return spans


def _swept_keys(a: np.ndarray, b: np.ndarray, r: np.ndarray, owner: np.ndarray, grid: CellGrid) -> np.ndarray:
    """Sorted unique keys ``owner * n_cells + cell`` (int64) of the cells within Chebyshev distance ``r + GUARD_M``
    of the segments ``a[i] b[i]`` ((M, 2) [m], ``r`` (M,) [m]); the column-by-column rule of the module docstring."""
    c, n_cells = grid.cell_m, grid.n_cells
    g = r + GUARD_M
    ax, ay, bx, by = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
    col0, col1 = grid._range(np.minimum(ax, bx), np.maximum(ax, bx), grid.x0_m, grid.nx, g)
    ncols = np.maximum(col1 - col0 + 1, 0)
    keys = []
    for s0, s1 in _spans(ncols, PAIRS_PER_CHUNK):
        seg, k = expand_counts(ncols[s0:s1])
        seg += s0
        col = col0[seg] + k
        gs = g[seg]
        # The part of the segment inside the column's slab grown by g: t in [t_lo, t_hi].
        dx = (bx - ax)[seg]
        flat = dx == 0.0
        safe = np.where(flat, 1.0, dx)
        t_a = (grid.x0_m + col * c - gs - ax[seg]) / safe
        t_b = (grid.x0_m + (col + 1) * c + gs - ax[seg]) / safe
        t_lo = np.where(flat, 0.0, np.clip(np.minimum(t_a, t_b), 0.0, 1.0))
        t_hi = np.where(flat, 1.0, np.clip(np.maximum(t_a, t_b), 0.0, 1.0))
        dy = (by - ay)[seg]
        y_lo, y_hi = ay[seg] + t_lo * dy, ay[seg] + t_hi * dy
        row0, row1 = grid._range(np.minimum(y_lo, y_hi), np.maximum(y_lo, y_hi), grid.y0_m, grid.ny, gs)
        nrows = np.maximum(row1 - row0 + 1, 0)
        del t_a, t_b, t_lo, t_hi, y_lo, y_hi, dx, dy, safe, flat, gs
        for p0, p1 in _spans(nrows, PAIRS_PER_CHUNK):
            pair, j = expand_counts(nrows[p0:p1])
            pair += p0
            cell = col[pair] * grid.ny + row0[pair] + j
            keys.append(np.unique(owner[seg[pair]] * n_cells + cell))
    if not keys:
        return np.empty(0, dtype=np.int64)
    return np.unique(np.concatenate(keys))


def _from_keys(keys: np.ndarray, grid: CellGrid, n_edges: int) -> EdgeIndex:
    """The CSR index of the unique ``edge * n_cells + cell`` keys."""
    cell, edge = keys % grid.n_cells, keys // grid.n_cells
    order = np.lexsort((edge, cell))
    counts = np.bincount(cell, minlength=grid.n_cells)
    indptr = np.zeros(grid.n_cells + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    return EdgeIndex(grid, indptr, edge[order].astype(np.int64), int(n_edges))


def _check_keys_fit(grid: CellGrid, n_edges: int) -> None:
    if n_edges and grid.n_cells > np.iinfo(np.int64).max // max(n_edges, 1):
        raise ValueError(f"{n_edges} edges on {grid.n_cells} cells overflow the int64 keys")


def edge_index(space, qa, qb, grid: CellGrid, radius_m: float | None = None) -> EdgeIndex:
    """The index of the straight edges ``qa[i] -> qb[i]`` ((E, 2) each) of ``space``.

    The space gives each edge's swept geometry as segments with radii
    (:meth:`~scara.planning.hand.space.CartesianSpace.swept_capsules`, pieces
    at most ``grid.cell_m`` long): the hand space the edge's own segment
    (radius 0: the exact test, up to :data:`GUARD_M`); the joint space both
    links, as capsules of radius ``radius_m`` [m] (default: the scenario's
    link radius), in pieces whose conservative test (Chebyshev distance at most
    ``B_j h / 2 + radius_m``) lists every cell the swept capsules occupy. The
    cells are found by the column-by-column rule of the module docstring, in
    chunks of about :data:`PAIRS_PER_CHUNK` (segment, cell) pairs at most.
    """
    qa, qb = as_pairs(qa, "qa").reshape(-1, 2), as_pairs(qb, "qb").reshape(-1, 2)
    if qa.shape != qb.shape:
        raise ValueError(f"qa and qb must have the same shape, got {qa.shape} and {qb.shape}")
    if radius_m is not None:
        radius_m = float(radius_m)
        if not (math.isfinite(radius_m) and radius_m >= 0):
            raise ValueError(f"radius_m must be a number >= 0 [m], got {radius_m!r}")
    n = len(qa)
    _check_keys_fit(grid, n)
    owner, a, b, r = space.swept_capsules(qa, qb, grid.cell_m, radius_m)
    return _from_keys(_swept_keys(a, b, r, owner, grid), grid, n)
