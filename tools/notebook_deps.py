"""Which package modules each notebook depends on, as make rules (``make reproduce`` includes them).

Run as a plain script (standard library only, so that make needs no
virtual environment to read it)::

    python3 tools/notebook_deps.py STAMP_DIR notebooks/01_scenarios.py ...

For each notebook it prints ``STAMP_DIR/<stem>.done: <every scara module it
imports, transitively>``. Imports are found by parsing, not by running: every
``import`` and ``from ... import`` anywhere in a file (functions included,
since the package imports some modules lazily), every
``importlib.import_module("...")`` with a literal name, and every ``scara.X``
attribute path written in the notebook itself (in a module such paths are
only names in docstrings). The result may list a module that
is not used at run time, never the reverse, so make reruns a notebook at
least whenever something it uses changes.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "scara"


def module_file(name: str) -> Path | None:
    """The file of a module of the package (``scara.planning.prm`` -> ``scara/planning/prm.py``), or None."""
    if name != PACKAGE and not name.startswith(PACKAGE + "."):
        return None
    path = ROOT.joinpath(*name.split("."))
    if (path / "__init__.py").is_file():
        return path / "__init__.py"
    if path.with_suffix(".py").is_file():
        return path.with_suffix(".py")
    return None


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _resolve(base: str, level: int, name: str | None, is_package: bool) -> str:
    """The absolute name of a relative import ``from .name`` seen in module ``base``."""
    if level == 0:
        return name or ""
    parts = base.split(".")
    keep = len(parts) - level + (1 if is_package else 0)
    prefix = ".".join(parts[:keep])
    return f"{prefix}.{name}" if name else prefix


def imported_names(source: str, module: str, is_package: bool, attribute_paths: bool = True) -> set[str]:
    """Absolute names of the modules (and candidate submodules) a source imports.

    ``attribute_paths``: also every ``scara.X.Y`` written anywhere in the text
    (a notebook reaches modules that way); off, only the import statements.
    """
    names: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(module, node.level, node.module, is_package)
            names.add(target)
            names.update(f"{target}.{alias.name}" for alias in node.names)  # `from pkg import submodule`
        elif (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module"
              and node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
            literal = node.args[0].value
            names.add(_resolve(module, len(literal) - len(literal.lstrip(".")), literal.lstrip(".") or None, is_package))
    if attribute_paths:  # attribute paths such as scara.motion.time_path
        names.update(re.findall(r"\bscara(?:\.\w+)+", source))
    return names


def dependencies(source_path: Path) -> list[Path]:
    """Every package file that the script or module at ``source_path`` imports, transitively, sorted."""
    seen: set[Path] = set()
    todo = [(source_path, "__main__", False)]
    while todo:
        path, module, is_package = todo.pop()
        # A notebook reaches modules through attribute paths too; a module's docstrings only name them.
        text = path.read_text(encoding="utf-8")
        for name in imported_names(text, module, is_package, attribute_paths=path == source_path):
            parts = name.split(".")
            for i in range(1, len(parts) + 1):  # importing a.b.c runs a, a.b and a.b.c
                f = module_file(".".join(parts[:i]))
                if f is not None and f not in seen:
                    seen.add(f)
                    todo.append((f, module_name(f), f.name == "__init__.py"))
    return sorted(seen)


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    stamp_dir, notebooks = argv[0], argv[1:]
    for nb in notebooks:
        deps = " ".join(str(p.relative_to(ROOT)) for p in dependencies(ROOT / nb))
        print(f"{stamp_dir}/{Path(nb).stem}.done: {deps}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
