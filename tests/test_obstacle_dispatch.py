"""Obstacle kinds are told apart only in ``scara/geometry/``: everywhere else an obstacle answers for itself.

Outside ``scara/geometry/`` no package code tests an obstacle's kind: no
``isinstance`` or ``issubclass`` against ``Circle``, ``Rectangle`` or
``Polygon`` (under any name they are imported as), no ``type(x)`` or
``x.__class__`` compared with one, no kind's name compared with
``type(x).__name__``, no ``match`` on a kind's class pattern, no
``singledispatch`` registration on a kind, no dispatch table indexed by
``type(x)``, no probing for a kind's own attributes with ``hasattr``. Naming
the kind in a message (``type(ob).__name__.lower()`` in an f-string) is not a
test and is allowed. The rule is read off the syntax tree of every module, so
line breaks and aliases do not hide a test.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "scara"
GEOMETRY = PACKAGE / "geometry"
OUTSIDE = sorted(p for p in PACKAGE.rglob("*.py") if GEOMETRY not in p.parents)

KINDS = {"Circle", "Rectangle", "Polygon"}
#: Attributes that only some kinds have: asking for them is asking for the kind.
KIND_ATTRIBUTES = {"radius", "vertices", "rotation_deg", "polygon", "halfplanes", "is_convex", "as_polygon"}
_EQUALITY = (ast.Is, ast.IsNot, ast.Eq, ast.NotEq, ast.In, ast.NotIn)


def kind_tests(source: str) -> list[tuple[int, str]]:
    """``(line, what)`` for every test of an obstacle's kind in the module ``source``."""
    tree = ast.parse(source)
    kinds = set(KINDS)  # the names the kinds go by in this module
    foreign = set()  # names bound to matplotlib, whose Circle and Polygon are patches, not obstacles
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            foreign |= {a.asname or a.name.split(".")[0] for a in node.names if a.name.startswith("matplotlib")}
        elif isinstance(node, ast.ImportFrom):
            for a in node.names:
                if (node.module or "").startswith("matplotlib"):
                    foreign.add(a.asname or a.name)
                elif a.name in KINDS:
                    kinds.add(a.asname or a.name)
    kinds -= foreign

    def names_kind(node) -> bool:
        if isinstance(node, ast.Name):
            return node.id in kinds
        if isinstance(node, ast.Attribute):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            return node.attr in KINDS and not (isinstance(base, ast.Name) and base.id in foreign)
        if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
            return any(names_kind(e) for e in node.elts)
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.BitOr):  # Circle | Polygon
            return names_kind(node.left) or names_kind(node.right)
        return False

    def is_type_of(node) -> bool:  # type(x) or x.__class__
        return (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "type"
                and len(node.args) == 1) or (isinstance(node, ast.Attribute) and node.attr == "__class__")

    def mentions_type_name(node) -> bool:  # type(x).__name__, x.__class__.__qualname__.lower(), ...
        return any(isinstance(n, ast.Attribute) and n.attr in ("__name__", "__qualname__") for n in ast.walk(node))

    def names_kind_by_string(node) -> bool:
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            return node.value.lower() in {k.lower() for k in KINDS}
        if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
            return any(names_kind_by_string(e) for e in node.elts)
        return False

    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            name, args = node.func.id, node.args
            if name in ("isinstance", "issubclass") and len(args) == 2 and names_kind(args[1]):
                found.append((node.lineno, f"{name} against a kind"))
            if name in ("hasattr", "getattr") and len(args) >= 2 and isinstance(args[1], ast.Constant) \
                    and args[1].value in KIND_ATTRIBUTES and (name == "hasattr" or len(args) == 3):
                found.append((node.lineno, f"{name} probing {args[1].value!r}"))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "register" \
                and node.args and names_kind(node.args[0]):
            found.append((node.lineno, "dispatch registered on a kind"))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.args.args \
                and any(isinstance(d, ast.Attribute) and d.attr == "register" for d in node.decorator_list) \
                and names_kind(node.args.args[0].annotation):
            found.append((node.lineno, "dispatch registered on a kind (annotation)"))
        if isinstance(node, ast.Compare) and any(isinstance(op, _EQUALITY) for op in node.ops):
            operands = [node.left, *node.comparators]
            if any(is_type_of(o) for o in operands) and any(names_kind(o) for o in operands):
                found.append((node.lineno, "type compared with a kind"))
            if any(mentions_type_name(o) for o in operands) and any(names_kind_by_string(o) for o in operands):
                found.append((node.lineno, "type name compared with a kind's name"))
        if isinstance(node, ast.MatchClass) and names_kind(node.cls):
            found.append((node.lineno, "match on a kind"))
        if isinstance(node, ast.Subscript) and is_type_of(node.slice):
            found.append((node.lineno, "table indexed by type"))
    return sorted(set(found))


def test_there_are_modules_to_check():
    names = {p.relative_to(PACKAGE).as_posix() for p in OUTSIDE}
    assert {"plots/maps.py", "plots/online.py", "world/moving.py", "motion/link_intrusion.py",
            "planning/hand/reference.py"} <= names
    assert not any(n.startswith("geometry/") for n in names)


@pytest.mark.parametrize("path", OUTSIDE, ids=[str(p.relative_to(PACKAGE)) for p in OUTSIDE])
def test_no_kind_tests_outside_geometry(path: Path):
    found = kind_tests(path.read_text(encoding="utf-8"))
    assert not found, f"{path.relative_to(ROOT)} tests an obstacle's kind: " + "; ".join(
        f"line {line}: {what}" for line, what in found)


@pytest.mark.parametrize("source", [
    "isinstance(ob, Circle)",
    "if not isinstance(\n    ob,\n    Circle,\n):\n    pass",
    "isinstance(ob, (Rectangle, Polygon))",
    "isinstance(ob, obstacles.Circle)",
    "isinstance(ob, scara.geometry.obstacles.Polygon)",
    "isinstance(ob, Circle | Polygon)",
    "from ..geometry.obstacles import Circle as Disc\nisinstance(ob, Disc)",
    "issubclass(type(ob), Rectangle)",
    "type(ob) is Circle",
    "type(ob) == Polygon",
    "type(ob) in (Circle, Rectangle)",
    "ob.__class__ is not Rectangle",
    "type(ob).__name__ == 'Circle'",
    "type(ob).__name__.lower() != 'polygon'",
    "ob.__class__.__name__ in ('Circle', 'Rectangle')",
    "match ob:\n    case Circle(center=c):\n        pass",
    "@draw.register(Circle)\ndef _(ob):\n    pass",
    "@draw.register\ndef _(ob: Polygon):\n    pass",
    "DRAW = {Circle: 1}\nDRAW[type(ob)]",
    "hasattr(ob, 'radius')",
    "getattr(ob, 'vertices', None)",
], ids=lambda s: s.replace("\n", " ")[:40])
def test_the_check_catches_a_kind_test(source):
    assert kind_tests(source), source


@pytest.mark.parametrize("source", [
    "f'{type(ob).__name__.lower()}'",
    "raise TypeError(f'cannot draw {type(ob).__name__}')",
    "Circle((0.0, 0.0), 1.0)",
    "kind == 'circle'",
    "import matplotlib.patches as mpatches\nisinstance(p, mpatches.Circle)",
    "from matplotlib.patches import Polygon\nisinstance(p, Polygon)",
    "isinstance(x, float)",
    "ob.discs",
    "getattr(scenario, 'link_radius_m', 0.0)",
], ids=lambda s: s.replace("\n", " ")[:40])
def test_the_check_allows_what_is_not_a_kind_test(source):
    assert not kind_tests(source), source
