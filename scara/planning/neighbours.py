"""Neighbour rules and candidate edges (PRM pseudo-code lines 9-10: "N_q <- the k closest neighbours of q").

A :class:`~scara.planning.interfaces.NeighbourRule` says how many nearest
neighbours each node tries; :func:`candidate_pairs` turns the k-nearest
relation into undirected candidate edges, each once. :class:`FixedK` is the
paper's rule; :class:`KStar` is PRM*'s ``k(n) = ceil(e (1 + 1/d) ln n)``
(Karaman and Frazzoli, "Sampling-based algorithms for optimal motion
planning", IJRR 30(7), 2011, doi:10.1177/0278364911406761; OMPL's
``KStarStrategy``).
"""

from __future__ import annotations

import math

import numpy as np

from .._arrays import check_positive_int


class FixedK:
    """Each node tries its ``k`` nearest neighbours, whatever the roadmap's size (the paper's rule)."""

    name = "fixed-k"

    def __init__(self, k: int):
        self.k = check_positive_int(k, "k")

    def k_for(self, n_nodes: int) -> int:
        return self.k

    def __repr__(self) -> str:
        return f"FixedK({self.k})"


class KStar:
    """PRM*'s rule: ``k(n) = ceil(k_PRM ln n)`` with ``k_PRM = e (1 + 1/d)``, ``d`` the space's dimension.

    Above this ``k`` the roadmap's shortest path converges to the optimum as
    ``n`` grows (Karaman and Frazzoli 2011, Theorem 38: ``k_PRM > e (1 +
    1/d)``; OMPL takes the bound itself). In ``d = 2``: 19, 29 and 38 at
    ``n`` = 100, 1000 and 10 000.
    """

    name = "k-star"

    def __init__(self, dim: int):
        self.dim = check_positive_int(dim, "dim")
        self.k_prm = math.e * (1.0 + 1.0 / self.dim)

    def k_for(self, n_nodes: int) -> int:
        return max(1, math.ceil(self.k_prm * math.log(max(n_nodes, 1))))

    def __repr__(self) -> str:
        return f"KStar(dim={self.dim})"


def neighbour_rule(planner: str, k: int, dim: int):
    """The neighbour rule of a planner: :class:`KStar` for the starred ones (``"prm*"``, ``"lazy-prm*"``), else ``FixedK(k)``."""
    return KStar(dim) if planner.endswith("*") else FixedK(k)


def candidate_pairs(metric, tree, emb: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Undirected candidate edges ``(a < b)`` from each node to its ``k`` nearest, each once, sorted by ``(a, b)``."""
    _, idx = metric.knn(tree, emb, k + 1)  # +1: each point is its own nearest
    return unique_pairs(idx, len(emb))


def unique_pairs(idx: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Undirected edges ``(a < b)`` of the k-nearest relation ``idx`` (n, k), each once, sorted by ``(a, b)``."""
    i = np.repeat(np.arange(n, dtype=np.int64), idx.shape[1])
    j = idx.ravel().astype(np.int64)
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    key = ((lo << 32) | hi)[(lo != hi) & (hi < n)]  # no self matches, no "missing" index n
    key.sort()
    key = key[np.concatenate(([True], key[1:] != key[:-1]))] if key.size else key
    return key >> 32, key & 0xFFFFFFFF
