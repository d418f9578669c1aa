"""Probabilistic roadmap planners (paper section 3.1) as objects on a problem: PRM, PRM*, lazy PRM, lazy PRM*.

Kavraki, Svestka, Latombe and Overmars, "Probabilistic roadmaps for path
planning in high-dimensional configuration spaces", IEEE Trans. Robotics and
Automation 12(4), 1996, doi:10.1109/70.508439; Karaman and Frazzoli,
"Sampling-based algorithms for optimal motion planning", IJRR 30(7), 2011
(PRM*); Bohlin and Kavraki, "Path planning using lazy PRM", ICRA 2000.

As in OMPL (``ompl::geometric::PRM``), a planner is built on a problem and
its roadmap lasts:

* :meth:`PRM.grow` adds samples to the roadmap (OMPL's ``growRoadmap``, by
  sample count rather than time, so that a seed gives the same roadmap on
  any machine); a roadmap grown to ``n`` is the roadmap built at ``n`` from
  the same samples (:mod:`scara.planning.roadmap`);
* :meth:`PRM.solve` answers a start-goal query (:mod:`scara.planning.query`),
  any number of times, and the roadmap may grow between queries;
* :meth:`PRM.save` and :func:`load_planner` write and read the roadmap
  (:mod:`scara.planning.storage`): a loaded roadmap answers with the same
  bits, and can grow on.

The four planners differ in two rules only: how many neighbours a node
tries (:class:`~scara.planning.neighbours.FixedK` for PRM, PRM*'s
:class:`~scara.planning.neighbours.KStar`) and when edges are checked (all
while building; or only those of a shortest path, by the query:
:mod:`scara.planning.lazy`). :data:`PLANNERS` maps their names to the
classes; :func:`plan` is the whole paper's run in one call.
"""

from __future__ import annotations

import time

import numpy as np

from .._arrays import check_positive_int, check_seed
from .lazy import lazy_search
from .neighbours import neighbour_rule
from .problem import EndError, Problem, check_problem, make_problem  # noqa: F401  (EndError: public here too)
from .query import PlanResult, link_search, query  # noqa: F401  (PlanResult: public here too)
from .roadmap import Candidates, Roadmap, build  # noqa: F401  (Candidates: public here too)
from .samplers import make_sampler
from .search import load_compiled
from .settings import DEFAULT_K, PRMSettings, SettingsError  # noqa: F401  (public here too)
from .storage import read_roadmap, seed_state, sampler_generator, write_roadmap


class PRM:
    """The paper's PRM: each node tries its ``k`` nearest, every candidate edge is checked while building.

    ``problem``: a :class:`~scara.planning.problem.Problem`; ``k``,
    ``sampler`` and ``try_direct`` as in
    :class:`~scara.planning.settings.PRMSettings`; ``seed``: an integer >= 0
    or a :class:`numpy.random.Generator`, the root of the sample stream.
    :attr:`roadmap` is None until the first :meth:`grow`.
    """

    name = "prm"
    #: Whether every candidate edge is checked while building (False: the query checks what it uses).
    eager = True

    def __init__(self, problem: Problem, *, k: int = DEFAULT_K, sampler: str = "uniform", try_direct: bool = True,
                 seed: int | np.random.Generator = 0):
        PRMSettings(1, k, sampler, try_direct, self.name)  # the checks, before any work
        try:
            check_seed(seed)
        except ValueError as exc:
            raise SettingsError("seed", str(exc)) from None
        load_compiled()  # the searches' compiled code, before any phase is timed
        self.problem = problem
        self.k, self.sampler, self.try_direct = k, sampler, try_direct
        self.seed = int(seed) if isinstance(seed, (int, np.integer)) else None
        self._seed_state = seed_state(seed)  # where the stream starts, for a roadmap file
        self._generator = seed if isinstance(seed, np.random.Generator) else None  # a caller's: drawn from, as numpy does
        self._stream = None  # the sampler, made at the first grow (or again, for a loaded roadmap)
        self._grown: list[int] = []  # the sample counts of every grow, in order
        self._samples = np.empty((0, problem.space.dim))
        self.roadmap: Roadmap | None = None

    # ---- the rules ---------------------------------------------------------------------------

    def neighbour_rule(self):
        """The planner's neighbour rule (:func:`~scara.planning.neighbours.neighbour_rule`): each node tries its
        ``k`` nearest (:class:`~scara.planning.neighbours.FixedK`), or ``k(n)`` for the starred planners."""
        return neighbour_rule(self.name, self.k, self.problem.space.dim)

    search = staticmethod(link_search)
    #: Whether the planner's neighbour count is ``k`` as given (the starred planners set ``k(n)`` themselves).
    fixed_k = True

    # ---- building ----------------------------------------------------------------------------

    def settings(self, n: int) -> PRMSettings:
        """This planner's settings at ``n`` samples, checked against the machine's limits."""
        settings = PRMSettings(n, self.k, self.sampler, self.try_direct, self.name)
        settings.check_size(self.problem.space.dim)
        return settings

    def grow(self, n: int) -> Roadmap:
        """Add ``n`` samples to the roadmap (the first call builds it) and return it.

        The roadmap is then the one built at the new size from the same
        samples (module docstring). Raises :class:`SettingsError` naming ``n``
        (or ``k``) for a size beyond the machine's limits, before any work,
        and :class:`~scara.planning.samplers.NoFreeSpaceError` if no valid
        sample can be drawn.
        """
        try:
            n = check_positive_int(n, "n")
        except ValueError as exc:
            raise SettingsError("n", str(exc)) from None
        settings = self.settings(len(self._samples) + n)
        t0 = time.perf_counter()
        stream = self._sampler()
        states, index = stream.sample(n)
        samples = np.concatenate([self._samples, states]) if len(self._samples) else states
        t1 = time.perf_counter()
        self.roadmap = build(self.problem, settings, self.neighbour_rule(), samples, check=self.eager,
                             previous=self.roadmap, seed=self.seed, n_drawn=int(index[-1]) + 1,
                             validity_checks=stream.validity_checks, sample_s=t1 - t0)
        self._samples = samples
        self._grown.append(n)
        return self.roadmap

    def _sampler(self):
        """The sample stream, made on first use; for a loaded roadmap, made again and run up to where it was."""
        if self._stream is None:
            problem = self.problem
            fresh = self._generator is not None and not self._grown
            self._stream = make_sampler(self.sampler, problem.space, problem.validity,
                                        self._generator if fresh else sampler_generator(self._seed_state))
            if self._grown:
                replayed = np.concatenate([self._stream.sample(g)[0] for g in self._grown])
                if not np.array_equal(replayed, self._samples):
                    raise ValueError("the roadmap's samples are not those its seed and sampler give: it cannot grow")
        return self._stream

    # ---- querying ----------------------------------------------------------------------------

    def solve(self, start=None, goal=None) -> PlanResult:
        """The shortest roadmap path from ``start`` to ``goal`` (hand positions [m]; default: the scenario's).

        Raises :class:`~scara.planning.problem.EndError` for an end with no
        valid configuration, and ``RuntimeError`` before the first :meth:`grow`.
        """
        if self.roadmap is None:
            raise RuntimeError(f"the {self.name} planner has no roadmap yet: grow it first")
        sc = self.problem.scenario
        return query(self.roadmap, sc.start if start is None else start, sc.goal if goal is None else goal,
                     self.search)

    # ---- files ---------------------------------------------------------------------------------

    def save(self, path) -> None:
        """Write the roadmap and what it was built from to ``path`` (``.npz``, :mod:`scara.planning.storage`)."""
        if self.roadmap is None:
            raise RuntimeError(f"the {self.name} planner has no roadmap yet: grow it first")
        write_roadmap(path, self, self._samples, self._grown, self._seed_state)


class PRMStar(PRM):
    """PRM* (Karaman and Frazzoli 2011): ``k(n) = ceil(e (1 + 1/d) ln n)`` (:class:`~scara.planning.neighbours.KStar`);
    ``k`` is not used."""

    name = "prm*"
    fixed_k = False


class LazyPRM(PRM):
    """Lazy PRM (Bohlin and Kavraki 2000): PRM's roadmap, its edges checked only when a shortest path uses them
    (:func:`scara.planning.lazy.lazy_search`). A query records what it learns, so queries must run one at a time."""

    name = "lazy-prm"
    eager = False
    search = staticmethod(lazy_search)


class LazyPRMStar(LazyPRM):
    """Lazy PRM*: PRM*'s roadmap, checked lazily."""

    name = "lazy-prm*"
    fixed_k = False


#: The planners by name (:data:`scara.planning.settings.PLANNER_NAMES`).
PLANNERS = {cls.name: cls for cls in (PRM, PRMStar, LazyPRM, LazyPRMStar)}


def make_planner(problem: Problem, settings: PRMSettings, seed: int | np.random.Generator = 0) -> PRM:
    """The planner ``settings.planner`` on ``problem``, grown to ``settings.n`` samples."""
    check_problem(problem)
    if not isinstance(settings, PRMSettings):
        raise TypeError(f"settings must be a scara.PRMSettings, got {type(settings).__name__} {settings!r}")
    planner = PLANNERS[settings.planner](problem, k=settings.k, sampler=settings.sampler,
                                         try_direct=settings.try_direct, seed=seed)
    planner.settings(settings.n)  # the machine's limits, before any work
    planner.grow(settings.n)
    return planner


def load_planner(path, problem: Problem) -> PRM:
    """The planner saved in ``path`` (:meth:`PRM.save`), on ``problem``; a ``ValueError`` saying what differs if the
    file was saved on another problem (another map, arm, space, metric or edge check)."""
    check_problem(problem)
    return read_roadmap(path, problem, PLANNERS)


def plan(scenario, n: int, k: int = DEFAULT_K, *, seed: int | np.random.Generator = 0, metric: str = "euclidean",
         sampler: str = "uniform", edge_check: str | None = None, step: float | None = None, elbow: str = "down",
         start=None, goal=None, try_direct: bool = True, space: str = "hand", planner: str = "prm") -> PlanResult:
    """Build a roadmap on ``scenario`` and query it: the paper's whole timed run.

    ``space`` (a registered name, :mod:`scara.planning.spaces`), ``metric``,
    ``edge_check`` (default: the space's certified check), ``step`` (the
    discrete check's, in the space's unit) and ``elbow`` make the problem
    (:func:`~scara.planning.problem.make_problem`); ``n``, ``k``,
    ``sampler``, ``try_direct`` and ``planner`` (:data:`PLANNERS`) the
    settings (:class:`~scara.planning.settings.PRMSettings`). ``start`` and
    ``goal`` (hand positions [m]) default to the scenario's. Every argument
    and both ends are checked before any work.
    """
    problem = make_problem(scenario, space, metric=metric, edge_check=edge_check, step=step, elbow=elbow)
    settings = PRMSettings(n, k, sampler, try_direct, planner)
    planner_cls = PLANNERS[settings.planner]
    prm = planner_cls(problem, k=settings.k, sampler=settings.sampler, try_direct=settings.try_direct, seed=seed)
    prm.settings(settings.n)
    problem.check_ends(start, goal)  # bad ends are errors before any work
    prm.grow(settings.n)
    return prm.solve(start, goal)
