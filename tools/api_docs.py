"""Build the API reference of the ``scara`` package from its docstrings with pdoc, and fail on any warning.

``python -m tools.api_docs [OUT]`` (run by ``make docs``) writes HTML pages into ``OUT`` (default
``build/docs``): one per public module (every module of the package whose dotted name has no part that
starts with an underscore, but ``scara.__main__``, which would run the command line on import). pdoc's
warnings (an annotation it cannot resolve, a module listed twice) are collected, printed one a line, and
make the command exit with code 1, so that a docstring or annotation pdoc cannot render fails the build.
The docstrings are reStructuredText-flavoured (``:func:`name```, ``:class:`~scara.x.Y```); pdoc renders
the roles as code and links them when the name resolves, silently leaving a dangling name as plain code,
so every role's target is resolved here as well (against the class, then the module, then as an absolute
dotted name) and one that resolves nowhere is a warning too.
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "scara"
DEFAULT_OUT = ROOT / "build" / "docs"


def public_modules(package: str = PACKAGE) -> list[str]:
    """The dotted names of the package's public modules, sorted."""
    names = []
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        if parts[-1] == "__main__" or any(p.startswith("_") for p in parts):
            continue
        names.append(".".join(parts))
    return names


def module_specs(names: list[str]) -> list[str]:
    """The names to hand pdoc: a package brings its submodules along, so each module is listed once."""
    import pdoc.extract

    specs: list[str] = []
    covered: set[str] = set()
    for name in names:
        if name in covered:
            continue
        specs.append(name)
        covered.update(pdoc.extract.walk_specs([name]))
    return specs


ROLE = re.compile(r"(?::py)?:(?:mod|func|data|const|class|meth|attr|exc|obj):`~?([^`<>]+?)(?:\(\))?`")


def _lookup(dotted: str):
    """The object an absolute dotted name names (importing the longest module prefix), or raise LookupError."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for attr in parts[cut:]:
            obj = _member(obj, attr)
        return obj
    raise LookupError(dotted)


def _member(obj, attr: str):
    """``obj.attr``, also for a class's annotated (dataclass, NamedTuple, instance) attributes."""
    if hasattr(obj, attr):
        return getattr(obj, attr)
    if inspect.isclass(obj):
        for klass in obj.__mro__:
            if attr in getattr(klass, "__annotations__", {}) or attr in getattr(klass, "__slots__", ()):
                return None
        try:
            source = inspect.getsource(obj)
        except (OSError, TypeError):
            source = ""
        if re.search(rf"\bself\.{re.escape(attr)}(\s*,\s*self\.\w+)*\s*[:=]", source):
            return None
    raise LookupError(attr)


def _resolves(name: str, module, scope) -> bool:
    """Whether a role's target names something: in ``scope`` (a class or None), the module, or absolutely."""
    head, _, rest = name.partition(".")
    for owner in ([scope] if scope is not None else []) + [module]:
        try:
            obj = _member(owner, head)
            for attr in rest.split(".") if rest else []:
                obj = _member(obj, attr)
            return True
        except LookupError:
            pass
    try:
        _lookup(name)
        return True
    except LookupError:
        return False


def dangling_references(names: list[str]) -> list[str]:
    """Every docstring role of the named modules whose target resolves nowhere, as ``place: role target``."""
    found = []
    for name in names:
        module = importlib.import_module(name)
        stack = [(module, None, name)]
        while stack:
            obj, scope, where = stack.pop()
            doc = (module.__doc__ if obj is module else inspect.getdoc(obj)) or ""
            for target in ROLE.findall(doc):
                if not _resolves(target, module, obj if inspect.isclass(obj) else scope):
                    found.append(f"{where}: {target}")
            if obj is module or inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    member = getattr(member, "__func__", member)
                    if isinstance(member, property):
                        member = member.fget
                    if (inspect.isfunction(member) or inspect.isclass(member)) and member.__module__ == name:
                        stack.append((member, obj if inspect.isclass(obj) else scope, f"{where}.{attr}"))
    return found


def build(out: Path = DEFAULT_OUT) -> list[str]:
    """Write the reference into ``out``; return pdoc's warnings, one string each."""
    import pdoc
    import pdoc.render

    pdoc.render.configure(docformat="restructuredtext", show_source=False, search=True)
    names = public_modules()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc(*module_specs(names), output_directory=out)
    problems = [f"{w.category.__name__}: {w.message}" for w in caught]
    return problems + [f"dangling reference: {ref}" for ref in dangling_references(names)]


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else DEFAULT_OUT
    problems = build(out)
    for line in problems:
        print(line, file=sys.stderr)
    if problems:
        print(f"pdoc: {len(problems)} warning(s); the reference in {out} is incomplete", file=sys.stderr)
        return 1
    print(f"API reference written to {out}/index.html")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
