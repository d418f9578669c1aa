"""The modules of scara.motion import each other only downward, and ``import scara`` stays light.

The import graph is read from the source (:func:`scara.replication.notebook_deps.imported_names`,
as ``tests/test_layout.py`` reads it): every import of a package module
counts, at any depth (inside functions and ``if TYPE_CHECKING:`` blocks
too), so an import moved into a function to break a cycle is still seen.
:class:`graphlib.TopologicalSorter` finds a cycle if there is one.
"""

import graphlib
import subprocess
import sys
from pathlib import Path

import pytest

from scara.replication.notebook_deps import ROOT, imported_names, module_name


def modules_under(folder: Path) -> dict[str, Path]:
    """Module name -> file for every ``.py`` file under ``folder`` of the repository (a package is its ``__init__``)."""
    return {module_name(f): f for f in sorted(folder.rglob("*.py"))}


def import_graph(files: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the modules among ``files`` (name -> file) that it imports anywhere in its body."""
    return {name: (imported_names(path.read_text(encoding="utf-8"), name, path.name == "__init__.py",
                                  attribute_paths=False) & files.keys()) - {name}
            for name, path in files.items()}


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` (its modules, the first repeated at the end), or None."""
    try:
        tuple(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as exc:
        return list(exc.args[1])
    return None


def test_the_motion_modules_import_each_other_only_downward():
    graph = import_graph(modules_under(ROOT / "scara" / "motion"))
    assert len(graph) >= 10 and "scara.motion.trajectory" in graph  # the files were found
    assert graph["scara.motion.report"] >= {"scara.motion.link_intrusion", "scara.motion.trajectory"}
    found = cycle(graph)
    assert found is None, f"import cycle in scara.motion: {' -> '.join(found)}"


def test_no_cycle_runs_through_the_motion_modules_and_what_they_import():
    """Nor back into scara.motion through another package: the motion modules with every package module they
    import, directly or not, form no cycle."""
    graph = import_graph(modules_under(ROOT / "scara"))
    reached, todo = set(), [m for m in graph if m.startswith("scara.motion")]
    while todo:
        m = todo.pop()
        if m not in reached:
            reached.add(m)
            todo.extend(graph[m])
    assert {"scara.model.arm", "scara.geometry.segments"} <= reached
    found = cycle({m: graph[m] & reached for m in reached})
    assert found is None, f"import cycle through scara.motion: {' -> '.join(found)}"


def _package(tmp_path: Path, files: dict[str, str]) -> dict[str, Path]:
    """A package ``pkg`` of the given modules (name -> source) under ``tmp_path``, as module name -> file."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    out = {}
    for name, text in {"__init__": "", **files}.items():
        (pkg / f"{name}.py").write_text(text)
        out["pkg" if name == "__init__" else f"pkg.{name}"] = pkg / f"{name}.py"
    return out


@pytest.mark.parametrize("b_source", [
    "from .a import f\n",  # at the top
    "def g():\n    from . import a\n    return a\n",  # inside a function: still a cycle
    "import typing\nif typing.TYPE_CHECKING:\n    from pkg.a import f\n",  # absolute, in a block
])
def test_a_cycle_is_found_wherever_the_import_is(tmp_path, b_source):
    graph = import_graph(_package(tmp_path, {"a": "def f():\n    from .b import g\n    return g\n", "b": b_source}))
    assert "pkg.b" in graph["pkg.a"] and "pkg.a" in graph["pkg.b"]
    found = cycle(graph)
    assert found is not None and {"pkg.a", "pkg.b"} <= set(found)


def test_imports_of_names_and_of_other_packages_are_no_edges(tmp_path):
    graph = import_graph(_package(tmp_path, {"a": "import numpy as np\nfrom .b import CONSTANT\n",
                                             "b": "import os\nCONSTANT = 1\n"}))
    assert graph == {"pkg": set(), "pkg.a": {"pkg.b"}, "pkg.b": set()} and cycle(graph) is None


def test_import_scara_and_the_motion_api_load_no_heavy_library():
    code = ("import sys, scara, scara.motion, scara.trajectory; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'pandas', 'matplotlib', 'toppra', 'scipy'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
