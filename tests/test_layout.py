"""The package's layering: every import runs downward (README, "Layout")."""

from pathlib import Path

import pytest

from scara.replication.notebook_deps import ROOT, imported_names, module_name

#: Lower layers may be imported by higher ones, never the reverse; a layer may import itself.
LAYERS = {
    "scara._arrays": 0, "scara.paths": 0,
    "scara.model": 1,
    "scara.geometry": 2,
    "scara.world": 3,
    "scara.planning": 4, "scara.motion": 4,
    "scara.replication": 5, "scara.online": 5, "scara.plotting": 5, "scara.arm_plots": 5, "scara.animation": 5,
    "scara.convergence_plots": 5, "scara.timing_plots": 5, "scara.online_plots": 5,
    "scara.cli": 6, "scara.bench": 6, "scara.study": 6, "scara": 6, "scara.__main__": 6, "scara.trajectory": 6, "scara.collision": 6,
}
#: Pairs on one layer that must not import each other either.
APART = {("scara.motion", "scara.planning"), ("scara.planning", "scara.motion")}

FILES = sorted((ROOT / "scara").rglob("*.py"))


def group(name: str) -> str:
    """The layer a module belongs to: its longest prefix in LAYERS."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        if ".".join(parts[:i]) in LAYERS:
            return ".".join(parts[:i])
    raise KeyError(name)


def test_every_module_has_a_layer():
    for f in FILES:
        group(module_name(f))


@pytest.mark.parametrize("path", FILES, ids=[str(f.relative_to(ROOT)) for f in FILES])
def test_imports_run_downward(path: Path):
    me = module_name(path)
    mine = group(me)
    for name in imported_names(path.read_text(encoding="utf-8"), me, path.name == "__init__.py", attribute_paths=False):
        if not name.startswith("scara"):
            continue
        theirs = group(name)
        assert LAYERS[theirs] <= LAYERS[mine], f"{me} imports {name}, a higher layer"
        assert (mine, theirs) not in APART, f"{me} imports {name}"


def test_the_check_sees_a_violation():
    """The rule is not vacuous: an upward import in a lower layer is caught."""
    names = imported_names("from ..planning.prm import plan\n", "scara.geometry.segments", False, attribute_paths=False)
    assert any(LAYERS[group(n)] > LAYERS["scara.geometry"] for n in names if n.startswith("scara."))
