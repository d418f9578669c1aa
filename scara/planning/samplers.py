"""Sampling valid configurations (PRM pseudo-code lines 4-8), with a registry of named samplers.

``while |V| < n: repeat q <- a random configuration until q is collision free``.
Candidates are drawn in batches from the space's sampling box and filtered by
the validity checker; the first ``n`` valid ones, in draw order, are
returned (:func:`scara.planning.roadmap.build` then numbers them for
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
* ``"gaussian"``: Boor, Overmars and van der Stappen's Gaussian sampling
  (:class:`GaussianSampler`): states near the boundary of the free space.
* ``"bridge"``: Hsu, Jiang, Reif and Sun's bridge test
  (:class:`BridgeSampler`): states in narrow passages.

The two pair samplers draw from two child generators spawned from ``rng``
(one uniform stream, one normal stream), so their states are exactly those
of a one-pair-at-a-time loop over those streams, whatever the batch size.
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


class Stream:
    """A stream of draws that keeps some of them: the first ``n`` kept states, then the next ``n``, and so on.

    Subclasses make ``count`` draws at a time (:meth:`batch`), returning the
    states they keep and, for each, its draw's index in the batch. The
    states a batch keeps beyond those asked for wait for the next call, so
    that ``sample(n1)`` followed by ``sample(n2)`` gives exactly the states of
    one ``sample(n1 + n2)``: the states a one-draw-at-a-time loop keeps, in
    draw order, whatever the batch sizes. Batches are sized from the yield
    seen so far, never beyond :data:`MAX_BATCH`.
    """

    name = "stream"
    #: What :class:`NoFreeSpaceError` says when nothing is kept (``{drawn}``: the draws made).
    barren = "no valid configuration in {drawn} draws: the free space seems empty"

    def _start_stream(self) -> None:
        #: Validity checks spent so far [-]: every state judged, including those kept for a later call.
        self.validity_checks = 0
        #: Draws made so far [-].
        self.drawn = 0
        self._kept = None  # states kept beyond the last call's, and their draws' indices in the stream
        self._kept_index = np.empty(0, dtype=np.int64)
        self._handed = 0

    def batch(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Make the next ``count`` draws: the kept states (m, d) and the index (m,) of the draw that gave each, ascending."""
        raise NotImplementedError

    def sample(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The next ``n`` kept states (n, d) and their draws' indices in the stream (n,).

        The number of draws up to the n-th state, the figure a roadmap
        reports, is the last index plus one. Raises :class:`NoFreeSpaceError`
        if the stream has kept nothing after :data:`MAX_BARREN_DRAWS` draws.
        """
        states: list[np.ndarray] = []
        index: list[np.ndarray] = []
        have = 0
        if self._kept is not None and len(self._kept):
            take = min(n, len(self._kept))
            states.append(self._kept[:take])
            index.append(self._kept_index[:take])
            self._kept, self._kept_index = self._kept[take:], self._kept_index[take:]
            have = take
        drawn = 0  # this call's draws: they size the batches, as if the stream started here
        rate = 0.5  # first guess of the yield per draw; then the yield seen so far
        while have < n:
            count = min(int(math.ceil((n - have) / rate * 1.1)) + 16, MAX_BATCH)
            got, at = self.batch(count)
            at = np.asarray(at, dtype=np.int64) + self.drawn
            self.drawn += count
            drawn += count
            use = n - have
            states.append(got[:use])
            index.append(at[:use])
            self._kept, self._kept_index = got[use:], at[use:]
            have += min(use, len(at))
            if self._handed + have == 0 and self.drawn >= MAX_BARREN_DRAWS:
                raise NoFreeSpaceError(self.barren.format(drawn=self.drawn))
            rate = max(have / drawn, 1e-3)
        self._handed += n
        return np.concatenate(states)[:n], np.concatenate(index)[:n]


class RejectionSampler(Stream):
    """Draw candidates in batches (:meth:`draw`), keep the valid ones in draw order."""

    name = "rejection"

    def __init__(self, space, validity, rng: np.random.Generator):
        self.space, self.validity, self.rng = space, validity, rng
        self._start_stream()

    def draw(self, count: int) -> np.ndarray:
        """The next ``count`` candidates of the sequence, shape (count, d)."""
        raise NotImplementedError

    def batch(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        cand = self.draw(count)
        self.validity_checks += len(cand)
        valid = np.flatnonzero(self.validity.valid(cand))
        return cand[valid], valid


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


#: Standard deviation of the Gaussian and bridge samplers' second state, as a fraction of the space's extent [-]
#: (OMPL's ``magic::STD_DEV_AS_SPACE_EXTENT_FRACTION``).
GAUSSIAN_SIGMA_FRACTION = 0.1


def space_extent(space) -> float:
    """The space's extent, in its own units ([m] or [rad]): the diagonal of its sampling box, ``|upper - lower|``.

    OMPL's ``getMaximumExtent`` is that diagonal for a real vector space; for a
    torus of two SO(2) joints OMPL would take ``2 pi`` (the sum of the
    components' extents); here the sampling box's diagonal ``2 sqrt(2) pi``
    serves for both the torus and a box of joint limits.
    """
    return math.dist(np.asarray(space.lower, dtype=float).tolist(), np.asarray(space.upper, dtype=float).tolist())


def _periodic_box(space, q: np.ndarray) -> np.ndarray:
    """``q`` wrapped into the sampling box ``[lower, upper)`` on a periodic space (the joint torus), else unchanged.

    On the torus ``[-pi, pi)^2`` this is :func:`scara.planning.joint.space.wrap`
    to the bit (``(q + pi) % 2 pi - pi``). A box (the hand's bounds, joint
    limits) is not wrapped: a state beyond it is left for the validity checker
    to refuse.
    """
    if not space.periodic:
        return q
    lower, upper = np.asarray(space.lower, dtype=float), np.asarray(space.upper, dtype=float)
    return (q - lower) % (upper - lower) + lower


class PairSampler(Stream):
    """Shared machinery of the Gaussian and bridge samplers: two seeded streams, batches, exact counts.

    ``rng`` spawns two child generators (:meth:`numpy.random.Generator.spawn`):
    :attr:`uniform_rng` gives the first state of each pair (uniform in the
    sampling box, as :meth:`~scara.planning.interfaces.StateSpace.sample_uniform`), :attr:`normal_rng`
    the Gaussian offsets ``N(0, sigma^2 I)`` of the second, with ``sigma`` =
    :data:`GAUSSIAN_SIGMA_FRACTION` times :func:`space_extent`. A batch of
    ``count`` pairs reads the same numbers, in the same order, as ``count``
    single pairs would (numpy fills an array draw by draw), so the kept states
    do not depend on the batch size. A batch never exceeds :data:`MAX_BATCH`
    pairs.
    """

    name = "pair"

    def __init__(self, space, validity, rng: np.random.Generator):
        self.space, self.validity = space, validity
        self.uniform_rng, self.normal_rng = rng.spawn(2)
        #: Standard deviation of the second state's offset, in the space's units ([m] or [rad]).
        self.sigma = GAUSSIAN_SIGMA_FRACTION * space_extent(space)
        self._start_stream()
        self.barren = f"no {self.name} sample in {{drawn}} draws: {self.barren_reason}"

    def _valid(self, states: np.ndarray) -> np.ndarray:
        """The validity checker on ``states``, counted; no call for an empty array."""
        if len(states) == 0:
            return np.zeros(0, dtype=bool)
        self.validity_checks += len(states)
        return np.asarray(self.validity.valid(states), dtype=bool)

    def _near(self, q1: np.ndarray) -> np.ndarray:
        """Second states ``q1 + N(0, sigma^2 I)``, one normal row per row of ``q1``, wrapped on the torus."""
        return _periodic_box(self.space, q1 + self.sigma * self.normal_rng.standard_normal(q1.shape))


@register_sampler("gaussian")
class GaussianSampler(PairSampler):
    """Gaussian sampling (Boor, Overmars and van der Stappen, "The Gaussian sampling strategy for probabilistic
    roadmap planners", IEEE ICRA 1999), as OMPL's ``GaussianValidStateSampler``.

    Each pair: ``q1`` uniform in the sampling box, ``q2 = q1 + N(0, sigma^2 I)``
    (wrapped on the torus; beyond a box it is invalid). If exactly one of the
    two is valid, that one is kept. The kept states lie within about ``sigma``
    of the free space's boundary. Two validity checks per pair. Unlike OMPL,
    which clamps ``q2`` into the bounds, a ``q2`` beyond the box is judged as it
    is (invalid), as in the paper, where leaving the workspace is a collision.
    """

    barren_reason = "no pair has exactly one valid state (the free space seems empty, or the whole box is free)"

    def batch(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        q1 = self.space.sample_uniform(self.uniform_rng, count)
        q2 = self._near(q1)
        v1, v2 = self._valid(q1), self._valid(q2)
        index = np.flatnonzero(v1 != v2)
        return np.where(v1[index, None], q1[index], q2[index]), index


@register_sampler("bridge")
class BridgeSampler(PairSampler):
    """The bridge test (Hsu, Jiang, Reif and Sun, "The bridge test for sampling narrow passages with probabilistic
    roadmap planners", IEEE ICRA 2003), pure, as OMPL's ``BridgeTestValidStateSampler``.

    Each draw: ``q1`` uniform in the sampling box; if it is invalid,
    ``q2 = q1 + N(0, sigma^2 I)`` (wrapped on the torus; beyond a box it is
    invalid); if ``q2`` is invalid too, the bridge's midpoint
    ``interpolate(q1, q2, 1/2)`` (the short way on the torus) is kept if it is
    valid. Validity checks: 1 per draw, +1 when ``q1`` is invalid, +1 more for
    the midpoint when ``q2`` is invalid too. A normal offset is drawn only for an
    invalid ``q1``, in draw order. The kept states concentrate where free space
    is narrow between obstacles (a short bridge across it).
    """

    barren_reason = "no bridge has a valid midpoint (the free space seems empty, or has no narrow part at this sigma)"

    def batch(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        q1 = self.space.sample_uniform(self.uniform_rng, count)
        first_bad = np.flatnonzero(~self._valid(q1))
        q2 = self._near(q1[first_bad])
        both_bad = ~self._valid(q2)
        a, b = q1[first_bad[both_bad]], q2[both_bad]
        mid = self.space.interpolate(a, b, np.full(len(a), 0.5)) if len(a) else a
        ok = self._valid(mid)
        return mid[ok], first_bad[both_bad][ok]


def make_sampler(name: str, space, validity, rng: np.random.Generator):
    """The registered sampler ``name`` on ``space``."""
    check_sampler(name)
    return SAMPLERS[name](space, validity, rng)


def sample_free(space, n: int, rng: np.random.Generator, sampler: str = "uniform", validity=None) -> tuple[np.ndarray, int]:
    """``n`` valid states (n, d) and the candidates drawn up to the n-th: the named sampler with the space's validity
    checker."""
    states, index = make_sampler(sampler, space, space.validity() if validity is None else validity, rng).sample(n)
    return states, int(index[-1]) + 1 if len(index) else 0
