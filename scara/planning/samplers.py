"""Sampling valid configurations (PRM pseudo-code lines 4-8), with a registry of named samplers.

``while |V| < n: repeat q <- a random configuration until q is collision free``.
Candidates are drawn in batches from the space's sampling box and filtered by
the validity checker; the first ``n`` valid ones, in draw order, are
returned (:func:`scara.planning.roadmap.build_roadmap` then numbers them for
memory locality). Batching changes nothing but speed: the accepted points
are those a one-at-a-time loop over the same stream would accept, and a
batch never exceeds :data:`MAX_BATCH` draws, so memory stays bounded however
small the free space is.

:data:`SAMPLERS` maps a name to a sampler class; :func:`register_sampler`
adds one. Each takes ``(space, validity, rng)`` and has ``sample(n)``:

* ``"uniform"`` (default): i.i.d. uniform states from a seeded
  :class:`numpy.random.Generator`.
* ``"halton"``: a scrambled Halton sequence (:class:`scipy.stats.qmc.Halton`),
  its scrambling seeded from the same generator.
"""

from __future__ import annotations

import math

import numpy as np

#: Safety stop: give up if this many candidates give no valid state at all [-].
MAX_BARREN_DRAWS = 1_000_000
#: Largest batch of candidates drawn at once [-] (32 MB of states in two dimensions).
MAX_BATCH = 1_000_000

#: Name -> sampler class; see :func:`register_sampler`.
SAMPLERS: dict[str, type] = {}


class NoFreeSpaceError(RuntimeError):
    """No valid state was found: the free space seems empty (or far too small to sample)."""


def register_sampler(name: str):
    """Class decorator: make a sampler class available under ``name`` (``PRMSettings(sampler=name)``)."""

    def add(cls):
        cls.name = name
        SAMPLERS[name] = cls
        return cls

    return add


def check_sampler(sampler: str) -> None:
    if sampler not in SAMPLERS:
        raise ValueError(f"unknown sampler {sampler!r}; choose one of: {', '.join(SAMPLERS)}")


class RejectionSampler:
    """Draw candidates in batches (:meth:`draw`), keep the valid ones in draw order."""

    name = "rejection"

    def __init__(self, space, validity, rng: np.random.Generator):
        self.space, self.validity, self.rng = space, validity, rng
        #: Validity checks spent so far [-]: every candidate judged, including those of a last batch beyond the n-th valid one.
        self.validity_checks = 0

    def draw(self, count: int) -> np.ndarray:
        """The next ``count`` candidates of the sequence, shape (count, d)."""
        raise NotImplementedError

    def sample(self, n: int) -> tuple[np.ndarray, int]:
        """``n`` valid states (n, d) and the number of candidates drawn up to the n-th valid one.

        Raises :class:`NoFreeSpaceError` if :data:`MAX_BARREN_DRAWS` candidates
        give no valid state.
        """
        kept: list[np.ndarray] = []
        have = drawn = 0
        rate = 0.5  # first guess of the acceptance rate
        while have < n:
            batch = min(int(math.ceil((n - have) / rate * 1.1)) + 16, MAX_BATCH)
            cand = self.draw(batch)
            self.validity_checks += len(cand)
            valid = np.flatnonzero(self.validity.valid(cand))[: n - have]
            # Count the candidates up to the n-th accepted one only.
            drawn += batch if have + len(valid) < n else int(valid[-1]) + 1
            kept.append(cand[valid])
            have += len(valid)
            if have == 0 and drawn >= MAX_BARREN_DRAWS:
                raise NoFreeSpaceError(f"no valid configuration in {drawn} draws: the free space seems empty")
            rate = max(have / drawn, 1e-3)
        return np.concatenate(kept)[:n], drawn


@register_sampler("uniform")
class UniformSampler(RejectionSampler):
    """I.i.d. uniform states in the space's sampling box."""

    def draw(self, count: int) -> np.ndarray:
        return self.space.sample_uniform(self.rng, count)


@register_sampler("halton")
class HaltonSampler(RejectionSampler):
    """A scrambled Halton sequence (Owen scrambling seeded from ``rng``), scaled to the sampling box."""

    def __init__(self, space, validity, rng: np.random.Generator):
        super().__init__(space, validity, rng)
        from scipy.stats import qmc  # scipy.stats takes 0.4 s to import: only when asked for

        self._halton = qmc.Halton(d=space.dim, scramble=True, seed=rng)

    def draw(self, count: int) -> np.ndarray:
        return self.space.from_unit(self._halton.random(count))


def make_sampler(name: str, space, validity, rng: np.random.Generator):
    """The registered sampler ``name`` on ``space``."""
    check_sampler(name)
    return SAMPLERS[name](space, validity, rng)


def sample_free(space, n: int, rng: np.random.Generator, sampler: str = "uniform", validity=None) -> tuple[np.ndarray, int]:
    """``n`` valid states (n, d) and the candidates drawn: the named sampler with the space's validity checker."""
    return make_sampler(sampler, space, space.validity() if validity is None else validity, rng).sample(n)
