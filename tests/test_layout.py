"""The package's layering: the import graph, function-level imports counted, has no cycle and runs downward.

The graph is built by parsing every module of the package (every ``import``
and ``from ... import`` anywhere in a file, functions included, and every
``importlib.import_module`` of a literal name), except the imports under
``if TYPE_CHECKING:``, which name types for annotations and never run. An import of ``a.b.c`` also
runs the packages ``a.b`` on the way, except a module's own packages, which
are being imported already when it runs; the root ``scara/__init__.py`` is
the package's public face, which imports what it exports, and is left out of
the cycle test (every module runs it first, by Python's rules).
"""

import ast
from pathlib import Path

import networkx as nx
import pytest

from tools.notebook_deps import ROOT, imported_names, module_file, module_name

#: The layers, lowest first, as docs/layout.md states the design (its table "Layers" is read here, so the
#: rule is written once): a module may import its own layer and the layers below it, never those above. An entry is
#: a subpackage or a top-level module of ``scara`` (with everything under it).
def documented_layers() -> tuple[tuple[str, ...], ...]:
    text = (ROOT / "docs" / "layout.md").read_text(encoding="utf-8")
    table = text.split("## Layers", 1)[1]
    rows = [line for line in table.splitlines() if line.startswith("| ") and line[2:3].isdigit()]
    return tuple(tuple(name.strip(" `") for name in row.split("|")[2].split(",")) for row in rows)


LAYERS = documented_layers()
#: The front ends: each is a leaf of the import graph for the other (the notebooks' back-ends and the command line
#: do not import each other), and nothing else imports them.
FRONT_ENDS = ("scara.replication", "scara.cli")
LEVEL = {name: i for i, names in enumerate(LAYERS) for name in names}
FILES = sorted((ROOT / "scara").rglob("*.py"))


def layer(name: str) -> int:
    """The layer of a module: that of its longest prefix in :data:`LAYERS`."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        if ".".join(parts[:i]) in LEVEL:
            return LEVEL[".".join(parts[:i])]
    raise KeyError(f"{name} has no layer: add it to LAYERS")


def without_type_checking(source: str) -> str:
    """``source`` with the bodies of its ``if TYPE_CHECKING:`` blocks emptied (annotations only: never run)."""
    tree = ast.parse(source)
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and ast.unparse(node.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
            node.body = [ast.Pass()]
    return ast.unparse(tree)


def imports_of(path: Path) -> set[str]:
    """The package modules that the module at ``path`` imports (anywhere in it), and the packages on the way."""
    me = module_name(path)
    ancestors = {".".join(me.split(".")[:i]) for i in range(1, me.count(".") + 1)}
    found = set()
    source = without_type_checking(path.read_text(encoding="utf-8"))
    for name in imported_names(source, me, path.name == "__init__.py", attribute_paths=False):
        parts = name.split(".")
        for i in range(2, len(parts) + 1):  # "scara" itself: see the module docstring
            target = ".".join(parts[:i])
            # A module's own packages are being imported already when it runs (Python's rule): no edge to them.
            if module_file(target) is not None and target != me and target not in ancestors:
                found.add(target)
    return found


def import_graph() -> nx.DiGraph:
    graph = nx.DiGraph()
    for path in FILES:
        me = module_name(path)
        graph.add_node(me)
        graph.add_edges_from((me, other) for other in imports_of(path))
    return graph


def test_every_module_has_a_layer():
    for f in FILES:
        layer(module_name(f))


def test_the_import_graph_has_no_cycle():
    graph = import_graph()
    graph.remove_node("scara")
    cycles = list(nx.simple_cycles(graph, length_bound=6))
    assert not cycles, f"import cycles (function-level imports counted): {cycles[:5]}"


def test_imports_run_downward():
    upward = [(a, b) for a, b in import_graph().edges if layer(b) > layer(a)]
    assert not upward, f"imports of a higher layer: {upward}"


@pytest.mark.parametrize("front", FRONT_ENDS)
def test_only_a_front_end_imports_itself(front):
    """Nothing outside ``scara.replication`` imports it, nor anything outside ``scara.cli`` (but ``python -m
    scara``) the command line: no library module reaches a CLI private."""
    outside = [(a, b) for a, b in import_graph().edges
               if b.startswith(front) and not a.startswith(front) and a != "scara.__main__"]
    assert not outside, outside


def test_the_layers_are_few_and_the_front_ends_share_the_top_one():
    assert len(LAYERS) <= 7
    assert {layer(f) for f in FRONT_ENDS} == {len(LAYERS) - 2}  # below only the package's own face


def test_the_checks_see_a_violation(tmp_path):
    """The rules are not vacuous: an upward import, and a cycle through a function-level import, are caught."""
    names = imported_names("def f():\n    from ..planning.prm import plan\n", "scara.geometry.segments", False,
                           attribute_paths=False)
    assert any(layer(n) > layer("scara.geometry") for n in names if n.startswith("scara."))
    graph = nx.DiGraph([("scara.motion.a", "scara.motion.b"), ("scara.motion.b", "scara.motion.a")])
    assert list(nx.simple_cycles(graph))
    kept = without_type_checking("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .a import A\n"
                                 "def f():\n    from .b import B\n")
    assert "from .b import B" in kept and "from .a import A" not in kept


@pytest.mark.parametrize("name", ["pandas", "matplotlib", "scipy", "sympy", "toppra", "networkx"])
def test_import_scara_loads_none_of_the_heavy_libraries(name):
    import subprocess
    import sys

    code = f"import sys, scara; print({name!r} in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_the_tests_mirror_the_package():
    """Each folder of tests/ is named for a subpackage of scara (or the benchmark), and the house rules stay at the
    top: a reader finds a module's tests where the module is."""
    folders = sorted(p.name for p in (ROOT / "tests").iterdir() if p.is_dir() and not p.name.startswith((".", "_")))
    packages = {p.name for p in (ROOT / "scara").iterdir() if (p / "__init__.py").is_file()} | {"benchmarks"}
    assert folders and set(folders) <= packages, sorted(set(folders) - packages)
    assert not any((ROOT / "tests" / f / "__init__.py").exists() for f in folders)
