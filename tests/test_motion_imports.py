"""The modules of scara.motion import each other only downward, and ``import scara`` stays light.

The import graph is read from the source with :mod:`ast`: every import of a
``scara`` module counts, at any depth (inside functions and ``if
TYPE_CHECKING:`` blocks too), so an import moved into a function to break a
cycle is still seen. :class:`graphlib.TopologicalSorter` finds a cycle if
there is one.
"""

import ast
import graphlib
import pathlib
import subprocess
import sys

import pytest

import scara

SCARA_DIR = pathlib.Path(scara.__file__).parent


def module_names(package_dir: pathlib.Path) -> dict[str, pathlib.Path]:
    """Dotted module name -> file, for every ``.py`` file under ``package_dir`` (a package's ``__init__`` is the
    package itself)."""
    root = package_dir
    while (root.parent / "__init__.py").exists():
        root = root.parent
    out = {}
    for path in sorted(package_dir.rglob("*.py")):
        parts = path.relative_to(root.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def imported_modules(name: str, path: pathlib.Path, known) -> set[str]:
    """The modules of ``known`` that the module ``name`` (file ``path``) imports anywhere in its body.

    ``from .x import y`` names the submodule ``x.y`` if that is a module, else
    the module ``x``; relative imports are resolved against the module's own
    package.
    """
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = parts[: len(parts) - (node.level - 1)] + ([node.module] if node.module else [])
                source = ".".join(base)
            else:
                source = node.module
            for alias in node.names:
                out.add(f"{source}.{alias.name}" if f"{source}.{alias.name}" in known else source)
    return {m for m in out if m in known and m != name}


def import_graph(package_dir: pathlib.Path) -> dict[str, set[str]]:
    """Module -> the modules of the same package (``package_dir``, subpackages included) that it imports."""
    modules = module_names(package_dir)
    return {name: imported_modules(name, path, modules) for name, path in modules.items()}


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` (a list of modules, the first repeated at the end), or None."""
    try:
        tuple(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as exc:
        return list(exc.args[1])
    return None


def test_the_motion_modules_import_each_other_only_downward():
    graph = import_graph(SCARA_DIR / "motion")
    assert len(graph) >= 10 and "scara.motion.trajectory" in graph  # the files were found
    assert graph["scara.motion.report"] >= {"scara.motion.link_intrusion", "scara.motion.trajectory"}
    found = cycle(graph)
    assert found is None, f"import cycle in scara.motion: {' -> '.join(found)}"


def test_no_cycle_runs_through_the_motion_modules_and_what_they_import():
    """Nor back into scara.motion through another package: the motion modules with every scara module they import,
    directly or not, form no cycle."""
    graph = import_graph(SCARA_DIR)
    reached, todo = set(), [m for m in graph if m.startswith("scara.motion")]
    while todo:
        m = todo.pop()
        if m not in reached:
            reached.add(m)
            todo.extend(graph[m])
    assert "scara.model.arm" in reached and "scara.geometry.segments" in reached
    found = cycle({m: graph[m] & reached for m in reached})
    assert found is None, f"import cycle through scara.motion: {' -> '.join(found)}"


def _package(tmp_path, files: dict[str, str]) -> pathlib.Path:
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    for name, text in {"__init__.py": "", **files}.items():
        (pkg / name).write_text(text)
    return pkg


@pytest.mark.parametrize("b_source", [
    "from .a import f\n",  # at the top
    "def g():\n    from . import a\n    return a\n",  # inside a function: still a cycle
    "import typing\nif typing.TYPE_CHECKING:\n    from pkg.a import f\n",  # absolute, in a block
])
def test_a_cycle_is_found_wherever_the_import_is(tmp_path, b_source):
    pkg = _package(tmp_path, {"a.py": "from .b import g\n\ndef f():\n    return 1\n", "b.py": b_source})
    graph = import_graph(pkg)
    assert graph["pkg.a"] == {"pkg.b"} and graph["pkg.b"] == {"pkg.a"}
    found = cycle(graph)
    assert found is not None and set(found) == {"pkg.a", "pkg.b"}


def test_imports_of_names_and_of_other_packages_are_no_edges(tmp_path):
    pkg = _package(tmp_path, {"a.py": "import numpy as np\nfrom .b import CONSTANT\n",
                              "b.py": "import os\nCONSTANT = 1\n"})
    graph = import_graph(pkg)
    assert graph == {"pkg": set(), "pkg.a": {"pkg.b"}, "pkg.b": set()} and cycle(graph) is None


def test_import_scara_and_the_motion_api_load_no_heavy_library():
    code = ("import sys, scara, scara.motion, scara.trajectory; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'pandas', 'matplotlib', 'toppra', 'scipy'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
