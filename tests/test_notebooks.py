"""The notebooks: paired with their jupytext text files, committed executed, no logic inside.

A notebook is calls, asserts and displays; everything that computes lives in
``scara/``. :func:`logic_in` enforces that on every code cell of the ``.py``
sources, parsed with :mod:`ast`. A cell may hold only

* imports;
* assignments to plain names (or tuples of names) and expression statements
  (a call, or a name to display);
* ``assert`` statements;
* ``for`` loops and ``with`` blocks whose body is only calls and assignments
  of a call's result to plain names (save, plot, print, show): no ``else``,
  no loop inside;

and nowhere ``def``, ``class``, ``lambda``, ``while``, ``try``, ``if``
(statement or conditional expression), ``match``, ``global``, ``del``,
augmented assignment (``+=``: accumulation), assignment to an item or an
attribute (mutating a table or a dict), a call of a method that fills or
empties a container (``append``, ``extend``, ``insert``, ``update``, ``add``,
``setdefault``, ``pop``, ``remove``, ``clear``: collecting rows by hand), or
a comprehension with more than one ``for`` or with an ``if`` clause. Outside ``assert`` statements and the
replacement fields of f-strings (formatting a number for display),
arithmetic, comparison and boolean operators are logic too (a negative
literal such as ``-0.15`` is a constant, not arithmetic), and so is a
comprehension whose element is more than a call, a name, a constant or a
tuple of those. Selecting rows of a table for display or an assertion goes
through ``DataFrame.query`` (a call) or moves into an assert.
"""

import ast
import json
from pathlib import Path

import jupytext
import pytest

from scara.paths import NOTEBOOKS

SOURCES = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))

FORBIDDEN = {
    ast.FunctionDef: "function definition", ast.AsyncFunctionDef: "function definition", ast.ClassDef: "class",
    ast.Lambda: "lambda", ast.While: "while loop", ast.Try: "try", ast.If: "if statement",
    ast.IfExp: "conditional expression", ast.Match: "match", ast.Global: "global", ast.Nonlocal: "nonlocal",
    ast.Delete: "del", ast.AugAssign: "augmented assignment", ast.AsyncFor: "async for", ast.AsyncWith: "async with",
}
if hasattr(ast, "TryStar"):  # Python 3.11+
    FORBIDDEN[ast.TryStar] = "try"
OPERATORS = (ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare)
COMPREHENSIONS = (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp)
LOOPS = (ast.For, ast.While, ast.AsyncFor) + COMPREHENSIONS
MUTATORS = {"append", "extend", "insert", "update", "add", "setdefault", "pop", "remove", "clear"}


def _is_plain_target(node: ast.AST) -> bool:
    """A name, or a (nested) tuple or list of names."""
    if isinstance(node, ast.Name):
        return True
    return isinstance(node, (ast.Tuple, ast.List)) and all(_is_plain_target(e) for e in node.elts)


def _is_simple_element(node: ast.AST) -> bool:
    """What a comprehension outside an assert may collect: a call, a name, a constant, or a tuple of those."""
    if isinstance(node, (ast.Call, ast.Name, ast.Constant)):
        return True
    return isinstance(node, ast.Tuple) and all(_is_simple_element(e) for e in node.elts)


def _is_negative_literal(node: ast.AST) -> bool:
    return isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant)


def _loop_body_problems(stmt: ast.For | ast.With) -> list[str]:
    """The body of a loop or ``with`` block may only call, and assign a call's result to plain names."""
    kind = "for loop" if isinstance(stmt, ast.For) else "with block"
    problems = []
    if isinstance(stmt, ast.For) and stmt.orelse:
        problems.append(f"line {stmt.lineno}: for ... else")
    if isinstance(stmt, ast.For) and not _is_plain_target(stmt.target):
        problems.append(f"line {stmt.lineno}: for loop target is not a plain name")
    for s in stmt.body:
        if isinstance(s, ast.Expr) and isinstance(s.value, ast.Call):
            continue
        if isinstance(s, ast.Assign) and isinstance(s.value, ast.Call) and all(map(_is_plain_target, s.targets)):
            continue
        problems.append(f"line {s.lineno}: {kind} body does more than call or assign a call's result "
                        f"({type(s).__name__})")
    return problems


def _walk(node: ast.AST, problems: list[str], in_assert: bool, in_fstring: bool, in_loop: bool) -> None:
    """Visit ``node`` and its children, collecting what :func:`logic_in` forbids."""
    line = getattr(node, "lineno", "?")
    if type(node) in FORBIDDEN:
        problems.append(f"line {line}: {FORBIDDEN[type(node)]}")
    if isinstance(node, LOOPS):
        if in_loop:
            problems.append(f"line {line}: a loop inside a loop")
        if isinstance(node, COMPREHENSIONS):
            if len(node.generators) > 1:
                problems.append(f"line {line}: comprehension with more than one for")
            if any(g.ifs for g in node.generators):
                problems.append(f"line {line}: comprehension with an if clause")
            elements = [node.key, node.value] if isinstance(node, ast.DictComp) else [node.elt]
            if not in_assert and not all(map(_is_simple_element, elements)):
                problems.append(f"line {line}: comprehension computes more than a call")
    if isinstance(node, (ast.For, ast.With)):
        problems.extend(_loop_body_problems(node))
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in MUTATORS:
        problems.append(f"line {line}: .{node.func.attr}() fills a container by hand")
    if isinstance(node, (ast.Assign, ast.AnnAssign)):
        targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        if not all(map(_is_plain_target, targets)):
            problems.append(f"line {line}: assignment to an item or attribute")
    if isinstance(node, OPERATORS) and not (in_assert or in_fstring or _is_negative_literal(node)):
        problems.append(f"line {line}: {type(node.op if hasattr(node, 'op') else node).__name__} outside an assert")
    in_assert = in_assert or isinstance(node, ast.Assert)
    in_fstring = in_fstring or isinstance(node, ast.FormattedValue)
    for child in ast.iter_child_nodes(node):
        # the iterable of a loop or comprehension is evaluated once, outside the loop
        child_in_loop = in_loop or (isinstance(node, LOOPS) and not _is_iterable_of(node, child))
        _walk(child, problems, in_assert, in_fstring, child_in_loop)


def _is_iterable_of(loop: ast.AST, child: ast.AST) -> bool:
    """True if ``child`` is what ``loop`` iterates over (or the first generator of a comprehension, which holds it)."""
    if isinstance(loop, (ast.For, ast.AsyncFor)):
        return child is loop.iter or child is loop.target
    return isinstance(child, ast.comprehension) and child is loop.generators[0]


def logic_in(code: str) -> list[str]:
    """What in ``code`` (one notebook cell) is logic by the rule of this module's docstring: one line per finding."""
    problems: list[str] = []
    _walk(ast.parse(code), problems, in_assert=False, in_fstring=False, in_loop=False)
    return problems


def code_cells(text: str, fmt: str = "py:percent") -> list[str]:
    """The code cells of a notebook's jupytext text."""
    return [c.source for c in jupytext.reads(text, fmt=fmt).cells if c.cell_type == "code"]


def test_there_are_notebooks():
    assert SOURCES, "no notebooks found"


@pytest.mark.parametrize("source", SOURCES, ids=[p.stem for p in SOURCES])
def test_pair_is_in_sync(source: Path):
    """The .ipynb holds exactly the cells of its .py (what a review reads)."""
    ipynb = source.with_suffix(".ipynb")
    assert ipynb.is_file(), f"{ipynb.name} is missing: run make reproduce"
    text, nb = jupytext.read(source), jupytext.read(ipynb)
    cells = lambda n: [(c.cell_type, c.source.strip()) for c in n.cells]  # noqa: E731
    assert cells(text) == cells(nb), f"{source.name} and {ipynb.name} differ: run make reproduce"


@pytest.mark.parametrize("source", SOURCES, ids=[p.stem for p in SOURCES])
def test_committed_executed_without_errors(source: Path):
    nb = json.loads(source.with_suffix(".ipynb").read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert code and all(c.get("execution_count") for c in code), "not executed top to bottom"
    counts = [c["execution_count"] for c in code]
    assert counts == list(range(1, len(code) + 1)), "not executed in order in one fresh kernel"
    for c in code:
        assert not any(o.get("output_type") == "error" for o in c.get("outputs", []))


@pytest.mark.parametrize("source", SOURCES, ids=[p.stem for p in SOURCES])
def test_free_of_logic(source: Path):
    """Every code cell of the .py source passes :func:`logic_in` (the rule of the module docstring)."""
    found = {i: logic_in(cell) for i, cell in enumerate(code_cells(source.read_text()))}
    found = {i: p for i, p in found.items() if p}
    assert not found, f"{source.name}: logic belongs in scara/: " + "; ".join(
        f"code cell {i + 1}, {', '.join(p)}" for i, p in found.items())


# ---- the rule itself: what it rejects and what it lets through ------------------------------------------

LOGIC = {
    "def": "def f(x):\n    return x\n",
    "class": "class A:\n    pass\n",
    "lambda": "f = sorted(xs, key=lambda x: -x)\n",
    "while": "while x:\n    print(x)\n",
    "try": "try:\n    f()\nexcept ValueError:\n    g()\n",
    "if": "if x:\n    f()\n",
    "conditional expression": "y = f(a) if x else g(a)\n",
    "nested loop": "for a in xs:\n    for b in ys:\n        f(a, b)\n",
    "comprehension in a loop": "for a in xs:\n    f([g(b) for b in ys])\n",
    "two fors": "pairs = [f(a, b) for a in xs for b in ys]\n",
    "comprehension filter": "ys = [f(x) for x in xs if x]\n",
    "comprehension arithmetic": "ys = [x * 2 for x in xs]\n",
    "loop appends rows": "for x in xs:\n    y = f(x)\n    rows.append({'x': x, 'y': y})\n",
    "loop computes": "for x in xs:\n    y = x ** 2\n",
    "loop asserts": "for x in xs:\n    assert f(x)\n",
    "augmented assignment": "total += f(x)\n",
    "item assignment": "table['c'] = table['a'] / table['b']\n",
    "arithmetic": "ratio = fast / slow\n",
    "comparison": "exact = rates[rates['edge_check'] == 'exact']\n",
    "boolean": "ok = a and b\n",
    "for else": "for x in xs:\n    f(x)\nelse:\n    g()\n",
    "rows by hand": "rows = []\nrows.append(f(x))\n",
}
NOT_LOGIC = {
    "import": "import numpy as np\nfrom scara import plan\n",
    "call and display": "table = scara.replication.discussion.reach_table(MAPS)\nsave_table(table, 'x')\ntable\n",
    "assert with anything": "assert all(abs(a[k] - b[k]) < 1e-12 for k in a) and (t['x'] > 0).all()\n",
    "print with f-string arithmetic": "print(f\"{100 * share:.1f} % of {len(xs)}\")\n",
    "negative literal": "ax.set_xlim(-0.15, 0.95)\n",
    "plot loop": "for name, fig in figs.items():\n    print('wrote', save_figure(fig, name))\n    plt.show()\n",
    "call comprehension": "optimum = {name: scara.shortest_path(sc) for name, sc in MAPS.items()}\n",
    "with block": "with pd.option_context('display.max_colwidth', None):\n    display(summary)\n",
    "query": "exact = rates.query(\"edge_check == 'exact'\")\n",
    "unpacking": "c1, c2 = circles.obstacles\n",
}


@pytest.mark.parametrize("name", LOGIC)
def test_rule_rejects_logic(name):
    assert logic_in(LOGIC[name]), f"{name!r} should count as logic"


@pytest.mark.parametrize("name", NOT_LOGIC)
def test_rule_lets_calls_asserts_and_displays_through(name):
    assert logic_in(NOT_LOGIC[name]) == [], f"{name!r} should not count as logic"


#: Three code cells that compute a discussion table inside the notebook (abridged): logic the rule must reject.
LOGIC_CELLS = [
    """rows = []
for name, sc in MAPS.items():
    for label, p in (("start", sc.start), ("goal", sc.goal)):
        px, py = p
        arg = (px**2 + py**2 - ARM.l1_m**2 - ARM.l2_m**2) / (2 * ARM.l1_m * ARM.l2_m)
        rows.append({"map": name, "point": label, "x [m]": px, "y [m]": py,
                     "reachable from origin": bool(scara.is_reachable(p, ARM))})
reach = pd.DataFrame(rows)
print("wrote", save_table(reach, "discussion_reach"))
reach
""",
    """RATE_SEEDS_HERE = range(30)
rates = collision_rates(list(MAPS.values()), n_values=(100, 1000), seeds=RATE_SEEDS_HERE, progress=False)
rates["colliding_%"] = rates["colliding_%"].round(2)
rates["median_depth_mm"] = rates["median_depth_mm"].round(3)
print("wrote", save_table(rates, "discussion_collision_rates"))
rates
""",
    """gap_rows = []
exact_sq = found[(found["map"] == "squares") & (found["edge_check"] == "exact")]
for n in (100, 1000):
    case = exact_sq[exact_sq["n"] == n]
    uses = []
    for p in case["path"]:
        a, b = p[:-1], p[1:]
        crosses = ((a[:, 1] - 0.55) * (b[:, 1] - 0.55) <= 0) & (a[:, 1] != b[:, 1])
        uses.append(bool(np.any(crosses)))
gap_usage = pd.DataFrame(gap_rows)
""",
]


@pytest.mark.parametrize("index", range(len(LOGIC_CELLS)))
def test_rule_rejects_cells_that_compute_a_table(index):
    """Cells that build a table in the notebook (a loop filling rows, a hand-made mask) fail the rule."""
    assert logic_in(LOGIC_CELLS[index])
