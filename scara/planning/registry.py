"""The registry of state spaces: each space is one class in its own subpackage, registered under its name.

A space (a :class:`~scara.planning.interfaces.StateSpace`) owns everything
in which planning problems of different spaces differ: where it stands in
the scenario, the sampling box and topology, the metrics, the validity test,
the edge checks and which one is the default, the discrete step's unit, the
query's end states, the optimum oracle and the geometric path a time scaling
takes. Nothing outside the space compares its name with a string: the
factory (:func:`scara.planning.problem.make_problem`) looks the class up
here, and the command line takes its ``--space`` choices from here. The
bundled spaces register themselves when :mod:`scara.planning.spaces` is
imported.
"""

from __future__ import annotations

#: Name -> state-space class, in registration order.
SPACES: dict[str, type] = {}


def register_space(name: str):
    """Class decorator: make a state-space class available under ``name`` (``make_problem(scenario, name)``)."""

    def add(cls):
        if name in SPACES and SPACES[name] is not cls:
            raise ValueError(f"a space named {name!r} is registered already ({SPACES[name].__qualname__})")
        cls.name = name
        SPACES[name] = cls
        return cls

    return add
