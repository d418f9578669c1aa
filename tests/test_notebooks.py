"""The notebooks: paired with their jupytext text files, committed executed, no logic inside."""

import json
from pathlib import Path

import jupytext
import pytest

from scara.paths import NOTEBOOKS

SOURCES = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))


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
def test_committed_executed_and_free_of_logic(source: Path):
    nb = json.loads(source.with_suffix(".ipynb").read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert code and all(c.get("execution_count") for c in code), "not executed top to bottom"
    counts = [c["execution_count"] for c in code]
    assert counts == list(range(1, len(code) + 1)), "not executed in order in one fresh kernel"
    for c in code:
        src = "".join(c["source"])
        assert "\ndef " not in f"\n{src}" and "\nclass " not in f"\n{src}", "functions belong in scara/"
        assert not any(o.get("output_type") == "error" for o in c.get("outputs", []))
