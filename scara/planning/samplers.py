"""Sampling free configurations (PRM pseudo-code lines 4-8).

``while |V| < n: repeat q <- a random configuration until q is collision free``.
Candidates are drawn in batches from the space's sampling box and filtered by
``space.valid_points``; the first ``n`` valid ones, in draw order, are
returned (:func:`scara.prm.build_roadmap` then numbers them for memory
locality). Batching changes nothing but speed: the accepted points are those
a one-at-a-time loop over the same stream would accept.

* ``"uniform"`` (default): i.i.d. uniform points from a seeded
  :class:`numpy.random.Generator`.
* ``"halton"``: a scrambled Halton sequence (:class:`scipy.stats.qmc.Halton`),
  its scrambling seeded from the same generator.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import qmc

SAMPLERS = ("uniform", "halton")

#: Safety stop: give up if this many candidates give no valid point at all [-].
MAX_BARREN_DRAWS = 1_000_000


def check_sampler(sampler: str) -> None:
    if sampler not in SAMPLERS:
        raise ValueError(f"unknown sampler {sampler!r}; choose one of: {', '.join(SAMPLERS)}")


def sample_free(space, n: int, rng: np.random.Generator, sampler: str = "uniform") -> tuple[np.ndarray, int]:
    """``n`` valid configurations, shape (n, d), and the number of candidates drawn.

    Raises ``RuntimeError`` if the free space seems empty (no valid point in
    :data:`MAX_BARREN_DRAWS` candidates).
    """
    check_sampler(sampler)
    lower, upper = np.asarray(space.lower, dtype=float), np.asarray(space.upper, dtype=float)
    dim = lower.size
    halton = qmc.Halton(d=dim, scramble=True, seed=rng) if sampler == "halton" else None
    kept: list[np.ndarray] = []
    have = drawn = 0
    rate = 0.5  # first guess of the acceptance rate
    while have < n:
        batch = int(math.ceil((n - have) / rate * 1.1)) + 16
        if halton is None:
            cand = lower + (upper - lower) * rng.random((batch, dim))
        else:
            cand = qmc.scale(halton.random(batch), lower, upper)
        valid = np.flatnonzero(space.valid_points(cand))[: n - have]
        # Count the candidates up to the n-th accepted one only.
        drawn += batch if have + len(valid) < n else int(valid[-1]) + 1
        kept.append(cand[valid])
        have += len(valid)
        if have == 0 and drawn >= MAX_BARREN_DRAWS:
            raise RuntimeError(f"no valid configuration in {drawn} draws: is the free space empty?")
        rate = max(have / drawn, 1e-3)
    return np.concatenate(kept)[:n], drawn
