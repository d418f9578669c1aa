"""Fixtures shared by the test modules."""

import pytest

from scara.paths import SCENARIOS


@pytest.fixture(scope="session")
def circles_toml() -> str:
    """The bundled circles map's file text: the base of the scenario variants the tests write."""
    return (SCENARIOS / "circles.toml").read_text(encoding="utf-8")


@pytest.fixture
def scenario_file(tmp_path):
    """``scenario_file(text, name="map.toml")``: ``text`` written (UTF-8) as a scenario file in the test's own
    folder; returns its path as a string, which both :func:`scara.load_scenario` and the command line take."""

    def write(text: str, name: str = "map.toml") -> str:
        path = tmp_path / name
        path.write_text(text, encoding="utf-8")
        return str(path)

    return write


@pytest.fixture
def walled_file(scenario_file) -> str:
    """A scenario file whose goal is enclosed by four walls: no path exists (the planner and the command line
    must say so, exit 1)."""
    walls = [(0.5, 0.62, 0.26, 0.02), (0.5, 0.38, 0.26, 0.02), (0.38, 0.5, 0.02, 0.26), (0.62, 0.5, 0.02, 0.26)]
    return scenario_file(
        'name = "walled"\ndescription = "goal enclosed"\nstart = [0.2, 0.5]\ngoal = [0.5, 0.5]\n'
        '[bounds]\nx = [0.0, 1.0]\ny = [0.0, 1.0]\n[base]\nposition = [0.5, 0.0]\nreason = "test"\n'
        + "".join(f'[[obstacles]]\ntype = "rectangle"\ncenter = [{cx}, {cy}]\nsize = [{w}, {h}]\n'
                  for cx, cy, w, h in walls), "walled.toml")
