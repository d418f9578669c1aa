"""The README's generated parts: the table of notebooks and the paper's numbers beside ours.

``python -m tools.readme`` rewrites, in ``README.md``, each block between ``<!-- generated: NAME -->`` and
``<!-- /generated -->`` from what the block is about: ``notebooks`` from the notebooks' titles (the first
``# # N. Title`` line of every ``notebooks/NN_*.py``), ``paper`` from the committed Tables 1-2
(``results/table1_circles.csv``, ``results/table2_squares.csv``) and the exact optima
(``results/discussion_paper_lengths.csv``). ``make reproduce`` runs it after the notebooks, so the
README quotes the results it ships with; ``--check`` only reports (exit 1) a block that differs, which
``tests/test_docs.py`` asserts never happens.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
BLOCK = re.compile(r"(<!-- generated: (?P<name>[a-z]+) -->\n)(?P<body>.*?)(<!-- /generated -->)", re.S)
TITLE = re.compile(r"^# # \d+\. (?P<title>.+)$", re.M)
TABLES = {"circles": "table1_circles.csv", "squares": "table2_squares.csv"}


def notebook_titles(root: Path = ROOT) -> dict[str, str]:
    """Every numbered notebook's stem and title, in order."""
    titles = {}
    for source in sorted((root / "notebooks").glob("[0-9][0-9]_*.py")):
        found = TITLE.search(source.read_text(encoding="utf-8"))
        if found is None:
            raise ValueError(f"{source}: no title line '# # N. Title'")
        titles[source.stem] = found["title"].strip()
    return titles


def notebooks_table(root: Path = ROOT) -> str:
    rows = ["| notebook | what it shows |", "|---|---|"]
    rows += [f"| [`{stem}`](notebooks/{stem}.ipynb) | {title} |" for stem, title in notebook_titles(root).items()]
    return "\n".join(rows) + "\n"


def paper_table(root: Path = ROOT) -> str:
    import pandas as pd

    results = root / "results"
    optimum = pd.read_csv(results / "discussion_paper_lengths.csv").set_index(["map", "n"])["exact optimum [m]"]
    rows = ["| map | points | paper: mean time | ours: mean time (fastest) | paper: length | ours: mean length "
            "(found of 20) | exact shortest path | ours colliding |", "|---|---|---|---|---|---|---|---|"]
    for name, table in TABLES.items():
        for r in pd.read_csv(results / table).itertuples():
            rows.append(f"| {name} | {r.n} | {r.paper_mean_s:.3f} s | {r.mean_ms:.2f} ms ({r.min_ms:.2f}) | "
                        f"{r.paper_length_m:.5f} m | {r.length_mean_m:.4f} m ({r.found} of {r.runs}) | "
                        f"{optimum[(name, r.n)]:.5f} m | {r.colliding_runs} of {r.found} |")
    return "\n".join(rows) + "\n"


GENERATORS = {"notebooks": notebooks_table, "paper": paper_table}


def render(text: str, root: Path = ROOT) -> str:
    """``text`` with every generated block written afresh."""
    def fill(m: re.Match) -> str:
        if m["name"] not in GENERATORS:
            raise ValueError(f"unknown generated block {m['name']!r} (known: {', '.join(GENERATORS)})")
        return m.group(1) + GENERATORS[m["name"]](root) + m.group(4)

    return BLOCK.sub(fill, text)


def main(argv: list[str]) -> int:
    text = README.read_text(encoding="utf-8")
    fresh = render(text)
    if "--check" in argv:
        if fresh != text:
            print("README.md: a generated block is out of date; run python -m tools.readme", file=sys.stderr)
            return 1
        return 0
    if fresh != text:
        README.write_text(fresh, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
