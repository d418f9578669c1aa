"""No code outside the space registry branches on a space's name or type.

A space is one registered class (:mod:`scara.planning.registry`); what
differs between spaces is asked of the space. So in the package's modules,
outside the registry and the factory, no string that is a registered space's
name may be compared with anything (``==``, ``!=``, ``in``, ``not in``), be a
key of a dict literal, or be a ``match`` pattern, and no ``isinstance`` or
``type(...) is`` test may name a space class. The names may still appear as
data: default arguments, case lists, file names.
"""

import ast
from pathlib import Path

import pytest

from scara.planning.registry import SPACES
from scara.planning.spaces import space_names
from tools.notebook_deps import ROOT, module_name

#: Where a space's name may be compared: the registry and the factory.
ALLOWED = {"scara.planning.registry", "scara.planning.spaces", "scara.planning.problem"}
FILES = sorted((ROOT / "scara").rglob("*.py"))


def _names(node) -> set[str]:
    """The string constants of a node that is a string, or a tuple, list or set of them."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return {node.value}
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return set().union(*(_names(e) for e in node.elts)) if node.elts else set()
    return set()


def _refers(node) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return node.attr
    return None


def branches(source: str, names: set[str], classes: set[str]) -> list[str]:
    """Every place in ``source`` that compares a space name or tests a space class, as ``line: text``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        hits: set[str] = set()
        if isinstance(node, ast.Compare):
            for side in [node.left, *node.comparators]:
                hits |= _names(side) & names
            if any(isinstance(op, (ast.Is, ast.IsNot)) for op in node.ops):
                hits |= {_refers(side) for side in [node.left, *node.comparators]} & classes
        elif isinstance(node, ast.Dict):  # a table keyed by space: all its keys, or two or more, are space names
            keys = [_names(key) & names if key is not None else set() for key in node.keys]
            named = set().union(*keys) if keys else set()
            if named and (len(named) >= 2 or all(keys)):
                hits |= named
        elif isinstance(node, ast.match_case):
            hits |= {n.value.value for n in ast.walk(node.pattern)
                     if isinstance(n, ast.MatchValue) and isinstance(n.value, ast.Constant)} & names
        elif isinstance(node, ast.Call) and _refers(node.func) in ("isinstance", "issubclass") and len(node.args) == 2:
            second = node.args[1]
            refs = {_refers(e) for e in second.elts} if isinstance(second, ast.Tuple) else {_refers(second)}
            hits |= refs & classes
        if hits:
            line = getattr(node, "lineno", None) or node.pattern.lineno
            found.append(f"{line}: {ast.unparse(node)[:100]}")
    return found


@pytest.fixture(scope="module")
def registered():
    return set(space_names()), {cls.__name__ for cls in SPACES.values()}


@pytest.mark.parametrize("path", FILES, ids=[str(f.relative_to(ROOT)) for f in FILES])
def test_no_module_branches_on_a_space(path: Path, registered):
    if module_name(path) in ALLOWED:
        return
    names, classes = registered
    assert not branches(path.read_text(encoding="utf-8"), names, classes)


@pytest.mark.parametrize("snippet", [
    'if space == "joint":\n    pass',
    'x = 1 if problem.name != "hand" else 2',
    'ok = kind in ("hand", "other")',
    'LIMITS = {"hand": (1.0, 4.0), "joint": (3.0, 20.0)}',
    'LIMITS = {"joint": (3.0, 20.0)}',
    'match s:\n    case "joint":\n        pass',
    'isinstance(space, JointSpace)',
    'isinstance(space, (CartesianSpace, int))',
    'type(space) is CartesianSpace',
])
def test_the_rule_sees_a_branch(snippet, registered):
    """The check is not vacuous: each way of branching on a space is caught."""
    assert branches(snippet, *registered)


def test_names_as_data_are_allowed(registered):
    assert not branches('def f(space="hand"):\n    return [("circles", "joint")]\nname = "anim_joint.gif"\n'
                        'row = {"map": "circles", "joint": 1}', *registered)
