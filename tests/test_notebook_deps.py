"""make reproduce's notebook dependencies: every package module a notebook loads is listed."""

import os
import subprocess
import sys

import pytest

from scara.paths import NOTEBOOKS, ROOT
from tools.notebook_deps import dependencies

LOADED = ("import builtins, pathlib, runpy, sys; builtins.display = print; runpy.run_path(sys.argv[1], run_name='__main__'); "
          "pathlib.Path(sys.argv[2]).write_text('\\n'.join(sorted(m.__file__ for n, m in sys.modules.items() "
          "if n.split('.')[0] == 'scara' and getattr(m, '__file__', None))))")


@pytest.mark.parametrize("stem", ["01_scenarios", "03_motion"])
def test_the_modules_a_notebook_loads_are_among_its_parsed_dependencies(stem, tmp_path):
    """Run the notebook's text as a script (its cells in order) and compare what it loaded with what parsing found."""
    env = dict(os.environ, MPLBACKEND="Agg", SCARA_RESULTS_DIR=str(tmp_path))
    source = NOTEBOOKS / f"{stem}.py"
    listing = tmp_path / "loaded.txt"
    out = subprocess.run([sys.executable, "-c", LOADED, str(source), str(listing)], capture_output=True, text=True,
                         env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    loaded = {os.path.realpath(f) for f in listing.read_text().split()}
    parsed = {os.path.realpath(p) for p in dependencies(source)}
    assert loaded and loaded <= parsed, sorted(loaded - parsed)


def test_a_module_only_one_notebook_uses_is_a_dependency_of_that_one_only():
    deps = {p.stem: {str(d.relative_to(ROOT)) for d in dependencies(p)} for p in sorted(NOTEBOOKS.glob("0*.py"))}
    assert {stem for stem, d in deps.items() if "scara/model/symbolic.py" in d} == {"06_discussion"}
    assert {stem for stem, d in deps.items() if "scara/machine.py" in d} == {"05_tables"}
    assert all("scara/planning/prm.py" in d for d in deps.values())
    # No notebook reaches the command line.
    assert {stem for stem, d in deps.items() if any(p.startswith("scara/cli/") for p in d)} == set()

def test_no_notebook_imports_the_benchmark_or_the_tools():
    from tools.notebook_deps import imported_names

    found = {p.stem: sorted(n for n in imported_names(p.read_text(encoding="utf-8"), "notebook", False)
                            if n.split(".")[0] in ("benchmarks", "tools"))
             for p in sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))}
    assert not any(found.values()), found
    assert imported_names("from benchmarks.bench import machine_info\n", "notebook", False) >= {"benchmarks.bench"}
