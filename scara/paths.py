"""Absolute paths of the project, so that notebooks and scripts run from any directory."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
SCENARIOS = DATA / "scenarios"
RESULTS = ROOT / "results"
NOTEBOOKS = ROOT / "notebooks"
