"""The planner's settings and the limits of the machine, checked before any work.

What a roadmap is built from splits in two. The *problem*
(:func:`scara.planning.problem.make_problem`) holds everything that depends
on the space: the metric, the edge check and its step in the space's own
unit, the elbow branch. :class:`PRMSettings` holds the rest, which means the
same in every space: the sample count, the neighbour count, the sampler,
whether the direct start-goal edge is tried, and the planner.
"""

from __future__ import annotations

import dataclasses

from .._arrays import check_positive_int
from .neighbours import neighbour_rule
from .samplers import check_sampler

#: Default neighbour count k [-]; the benchmark and the notebooks use it too.
DEFAULT_K = 10
#: The roadmap's sample count where none is given (the command line's ``--n``, online replanning).
DEFAULT_N = 1000
#: Largest roadmap accepted [nodes]: a plan takes about 1 kB per node at its peak (93-107 MB at n = 100 000 in
#: ``make bench``), so this is about 2 GB.
MAX_NODES = 2_000_000
#: Largest n k accepted [-]: the candidate pairs and their work arrays take about 50 bytes each, so this is
#: about 1 GB.
MAX_NEIGHBOUR_PAIRS = 20_000_000
#: The planners' names (:data:`scara.planning.prm.PLANNERS` maps them to the classes).
PLANNER_NAMES = ("prm", "prm*", "lazy-prm", "lazy-prm*")


class SettingsError(ValueError):
    """A planner setting is out of range; ``field`` names it (``"n"``, ``"k"``, ``"step"``, ``"space"``, ...)."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


@dataclasses.dataclass(frozen=True)
class PRMSettings:
    """Everything that determines a roadmap and its queries, besides the problem.

    ``n``: the roadmap's sample count. ``k``: each node's neighbour count
    (``"prm"``, ``"lazy-prm"``; the starred planners set ``k(n)`` themselves
    and ignore it). ``sampler``: a registered sampler
    (:mod:`scara.planning.samplers`). ``try_direct``: try the straight edge
    from start to goal first (the replication's runs with unchecked or
    coarsely checked edges turn it off, the paper's setting, in which start
    and goal join the roadmap only). ``planner`` (:data:`PLANNER_NAMES`):
    ``"prm"``, the paper's, each node tries its ``k`` nearest; ``"prm*"``,
    ``k(n) = ceil(e (1 + 1/d) ln n)`` instead
    (:class:`~scara.planning.neighbours.KStar`); ``"lazy-prm"`` and
    ``"lazy-prm*"``, the same roadmaps with edges checked only when a
    shortest path uses them (:mod:`scara.planning.lazy`).
    """

    n: int = DEFAULT_N
    k: int = DEFAULT_K
    sampler: str = "uniform"
    try_direct: bool = True
    planner: str = "prm"

    def __post_init__(self) -> None:
        for name in ("n", "k"):
            _setting(name, check_positive_int, getattr(self, name), name)
        _setting("planner", check_planner, self.planner)
        if self.n > MAX_NODES:
            raise SettingsError("n", f"n must be at most {MAX_NODES} (a plan takes about 1 kB per node, so "
                                     f"{MAX_NODES} nodes take about 2 GB), got {self.n}")
        _setting("sampler", check_sampler, self.sampler)
        if not isinstance(self.try_direct, bool):
            raise SettingsError("try_direct", f"try_direct must be True or False, got {self.try_direct!r}")

    def rule(self, dim: int):
        """The neighbour rule in a space of dimension ``dim`` (:func:`~scara.planning.neighbours.neighbour_rule`)."""
        return neighbour_rule(self.planner, self.k, dim)

    def k_for(self, n_nodes: int, dim: int) -> int:
        """The neighbour count in effect for a roadmap of ``n_nodes`` nodes in a space of dimension ``dim``."""
        return self.rule(dim).k_for(n_nodes)

    def check_size(self, dim: int) -> None:
        """A :class:`SettingsError` if ``n k(n)`` exceeds :data:`MAX_NEIGHBOUR_PAIRS` in a space of dimension ``dim``."""
        k = self.k_for(self.n, dim)
        if self.n * min(k, self.n) > MAX_NEIGHBOUR_PAIRS:
            field, said = ("n", f"{self.planner}'s k(n) = {k}") if self.planner.endswith("*") else ("k", f"k = {k}")
            raise SettingsError(field, f"n k must be at most {MAX_NEIGHBOUR_PAIRS} (about 1 GB of candidate edges), "
                                       f"got n = {self.n}, {said}")


def check_planner(planner: str) -> None:
    if planner not in PLANNER_NAMES:
        raise ValueError(f"unknown planner {planner!r}; choose one of: {', '.join(PLANNER_NAMES)}")


def _setting(field: str, check, *args) -> None:
    """Run a check of one setting; its ``ValueError`` becomes a :class:`SettingsError` naming ``field``."""
    try:
        check(*args)
    except ValueError as exc:
        raise SettingsError(field, str(exc)) from None
