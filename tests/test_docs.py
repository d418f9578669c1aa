"""The README and docs/ against the repository: what they quote must be what is there.

* The README's generated blocks (the notebook table, the paper-against-ours table) are what
  ``tools/readme.py`` writes from the committed notebooks and results, and the notebook table lists
  exactly the notebooks in ``notebooks/``.
* Every decimal number inside a ``<!-- numbers from: FILES -->`` ... ``<!-- /numbers -->`` block is a
  value of one of those committed results files, rounded to the digits written (or that value in
  percent).
* Every page the README maps exists, every repository path quoted exists, every ``make`` target
  quoted is in the Makefile, and every ``python -m scara ...`` command quoted names a subcommand and
  only options and choices its ``--help`` lists.
* The ``python`` examples of docs/ run, page by page, in a scratch folder.
* No issue number or commit hash in the package, the tests, the tools, the benchmark, the data or
  the notebooks' sources.
"""

from __future__ import annotations

import math
import re
import shlex
import subprocess
import sys
from functools import cache
from pathlib import Path

import pandas as pd
import pytest

from tools import readme

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
PAGES = sorted((ROOT / "docs").glob("*.md"))
TEXTS = [README, *PAGES]
ids = [p.relative_to(ROOT).as_posix() for p in TEXTS]


def text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


# ---- generated blocks -------------------------------------------------------------------------------

def test_readme_generated_blocks_match_the_committed_notebooks_and_results():
    assert readme.render(text(README)) == text(README), "README.md is out of date: run python -m tools.readme"
    assert sorted(m["name"] for m in readme.BLOCK.finditer(text(README))) == sorted(readme.GENERATORS)


def test_notebook_table_lists_exactly_the_notebooks():
    linked = re.findall(r"\(notebooks/(\d\d_\w+)\.ipynb\)", readme.notebooks_table())
    on_disk = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
    assert linked == on_disk
    assert all((ROOT / "notebooks" / f"{stem}.ipynb").is_file() for stem in on_disk)


def test_paper_table_quotes_tables_1_and_2():
    """An independent reading of the committed tables: every mean time, length and count appears in the row."""
    rows = [line for line in readme.paper_table().splitlines() if line.startswith("| circles") or
            line.startswith("| squares")]
    expected = []
    for name, file in readme.TABLES.items():
        for r in pd.read_csv(ROOT / "results" / file).itertuples():
            expected.append((name, r.n, f"{r.mean_ms:.2f} ms", f"{r.length_mean_m:.4f} m", f"{r.found} of {r.runs}"))
    assert len(rows) == len(expected) == 4
    for row, (name, n, *cells) in zip(rows, expected):
        assert row.startswith(f"| {name} | {n} |") and all(c in row for c in cells), row


# ---- numbers quoted from results/ ---------------------------------------------------------------------

NUMBERS_BLOCK = re.compile(r"<!-- numbers from: (?P<files>[^>]+?) -->\n(?P<body>.*?)<!-- /numbers -->", re.S)
DECIMAL = re.compile(r"(?<![\w.])-?\d+\.\d+(?![\w.])")
ANY_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


@cache
def values_of(file: str) -> tuple[float, ...]:
    """Every number in a committed results CSV: numeric cells and numbers written inside text cells."""
    table = pd.read_csv(ROOT / file)
    found = []
    for column in table.columns:
        for cell in table[column].tolist() + [column]:
            if isinstance(cell, (int, float)) and not isinstance(cell, bool):
                found.append(float(cell))
            elif isinstance(cell, str):
                found += [float(x) for x in ANY_NUMBER.findall(cell)]
    return tuple(v for v in found if math.isfinite(v))


def quoted(token: str, values) -> bool:
    digits = len(token.split(".")[1])
    x = abs(float(token))
    return any(abs(round(abs(v) * scale, digits) - x) < 0.5 * 10 ** -(digits + 3) for v in values for scale in (1, 100))


BLOCKS = [(p, m) for p in TEXTS for m in NUMBERS_BLOCK.finditer(text(p))]


@pytest.mark.parametrize("path, block", BLOCKS, ids=[f"{p.name}:{m.start()}" for p, m in BLOCKS])
def test_numbers_quoted_from_results_are_the_committed_ones(path, block):
    files = block["files"].split()
    assert all((ROOT / f).is_file() and f.startswith("results/") for f in files), files
    values = [v for f in files for v in values_of(f)]
    missing = [t for t in DECIMAL.findall(block["body"]) if not quoted(t, values)]
    assert not missing, f"{path.name}: not in {files}: {missing}"


def test_there_are_numbers_blocks():
    assert len(BLOCKS) >= 5


# ---- pages, paths, commands -----------------------------------------------------------------------------

def test_every_page_the_readme_maps_exists_and_every_page_is_mapped():
    mapped = set(re.findall(r"\]\((docs/[\w.-]+\.md)\)", text(README)))
    assert mapped and all((ROOT / p).is_file() for p in mapped), mapped
    assert {p.relative_to(ROOT).as_posix() for p in PAGES} <= mapped


TOP = ("scara", "data", "results", "notebooks", "tests", "tools", "benchmarks", "docs", ".ci")
PATH = re.compile(r"(?<![\w/.-])(?:\.\./)?((?:" + "|".join(re.escape(t) for t in TOP) + r")/[\w./*-]*[\w*])")
#: Options whose value is a file a command writes, which need not exist.
WRITES = re.compile(r"--(?:out|save-roadmap|csv|gif|plot)\s+$")


def quoted_paths(path: Path) -> list[str]:
    found = []
    for m in PATH.finditer(text(path)):
        end = text(path)[m.end():m.end() + 1]
        if end in "<{" or WRITES.search(text(path)[:m.start()]):  # a pattern (anim_<map>.gif) or an output
            continue
        found.append(m.group(1))
    return found


@pytest.mark.parametrize("path", TEXTS, ids=ids)
def test_every_quoted_path_exists(path):
    missing = [p for p in quoted_paths(path) if not (list(ROOT.glob(p)) if "*" in p else (ROOT / p).exists())]
    assert not missing, missing


@pytest.mark.parametrize("path", TEXTS, ids=ids)
def test_every_quoted_make_target_exists(path):
    targets = set(re.findall(r"^([a-z][\w-]*):", text(ROOT / "Makefile"), re.M))
    quoted_targets = re.findall(r"`make(?: -j\d+)? ([a-z][\w-]*)`", text(path))
    quoted_targets += re.findall(r"^make(?: -j\d+)? ([a-z][\w-]*)", text(path), re.M)
    assert set(quoted_targets) <= targets, set(quoted_targets) - targets


@cache
def help_of(argv: tuple[str, ...]) -> str:
    done = subprocess.run([sys.executable, "-m", "scara", *argv, "--help"], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, (argv, done.stderr)
    return done.stdout


def scara_commands(path: Path) -> list[list[str]]:
    commands = []
    for line in text(path).splitlines():
        m = re.search(r"python -m scara\b([^`#\n]*)", line)
        if m:
            commands.append(shlex.split(m.group(1)))
    return commands


SUBCOMMAND = re.compile(r"\{([a-z,]+)\}")


@pytest.mark.parametrize("path", TEXTS, ids=ids)
def test_every_quoted_scara_command_parses(path):
    """Each quoted command: a known subcommand, options its --help lists, choices among those listed."""
    subcommands = SUBCOMMAND.search(help_of(())).group(1).split(",")
    for argv in scara_commands(path):
        if not argv or argv[0].startswith("-"):
            continue
        assert argv[0] in subcommands, argv
        usage = help_of((argv[0],))
        options = set(re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", usage))
        choices = dict(re.findall(r"(--[a-z][\w-]*) \{([^}]+)\}", usage))
        for i, arg in enumerate(argv[1:], 1):
            if arg.startswith("-") and not re.fullmatch(r"-?\d+(\.\d+)?(e\d+)?", arg):
                assert arg in options, (argv, arg)
                if arg in choices and i + 1 < len(argv):
                    assert argv[i + 1] in choices[arg].split(","), (argv, arg)


def test_cli_page_lists_every_subcommand():
    page = text(ROOT / "docs" / "cli.md")
    for sub in SUBCOMMAND.search(help_of(())).group(1).split(","):
        assert f"`{sub}`" in page, sub


# ---- the examples run ---------------------------------------------------------------------------------

EXAMPLE = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
RUNNABLE = [p for p in PAGES if EXAMPLE.search(text(p))]


@pytest.mark.parametrize("path", RUNNABLE, ids=[p.name for p in RUNNABLE])
def test_python_examples_run(path, tmp_path, monkeypatch):
    """A page's python blocks, in order, in one namespace, from a scratch folder."""
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "__docs__"}
    for i, block in enumerate(EXAMPLE.findall(text(path))):
        exec(compile(block, f"{path.name}[block {i}]", "exec"), namespace)


# ---- words ---------------------------------------------------------------------------------------------

SOURCES = [p for top in ("scara", "tests", "tools", "benchmarks", "data") for p in (ROOT / top).rglob("*")
           if p.suffix in {".py", ".toml", ".md", ".cfg"} and "__pycache__" not in p.parts]
SOURCES += sorted((ROOT / "notebooks").glob("*.py"))
SOURCES += [ROOT / "Makefile", ROOT / ".ci" / "run", *TEXTS]
HISTORY = re.compile(r"\b(?:issues?|PR|pull request)\s*#?\d+|#\d{2,}\b|\bcommit\s+[0-9a-f]{7,40}\b"
                     r"|\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}\b", re.I)


def test_no_issue_numbers_or_commit_hashes():
    hits = []
    for path in SOURCES:
        if path == Path(__file__):
            continue
        for n, line in enumerate(text(path).splitlines(), 1):
            for m in HISTORY.finditer(line):
                hits.append(f"{path.relative_to(ROOT)}:{n}: {m.group(0)}")
    assert not hits, hits
