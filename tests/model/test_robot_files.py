"""Robot files (scara.model.robot.load_robot): every bundled robot loads and is what it says; every malformed file
is refused with one message naming the file and the field."""

import dataclasses
import math
import re
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from scara.model.robot import PAPER_ROBOT, Robot, RobotError
from scara.model.robot_files import as_robot, bundled_robots, load_robot
from scara.paths import ROBOTS

PAPER_TEXT = (ROBOTS / "paper.toml").read_text(encoding="utf-8")


def write(tmp_path: Path, text: str, name: str = "robot.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def edited(old: str, new: str) -> str:
    """The paper's file with one line (or fragment) replaced: each case changes one thing only."""
    assert PAPER_TEXT.count(old) >= 1, old
    return PAPER_TEXT.replace(old, new, 1)


def test_bundled_robots_are_the_files():
    assert bundled_robots() == sorted(p.stem for p in ROBOTS.glob("*.toml"))
    assert "paper" in bundled_robots()


@pytest.mark.parametrize("name", bundled_robots())
def test_every_bundled_robot_loads_and_is_consistent(name):
    robot = load_robot(name)
    assert robot.name == name
    assert load_robot(ROBOTS / f"{name}.toml") == robot  # by name and by path, the same robot
    lo, hi = robot.tip_range_m
    assert 0 <= lo < hi <= robot.flange_z_m
    assert robot.limits[2] == (0.0, robot.stroke_m)
    assert len(robot.estimates) == len(robot.estimate_notes) and all(n.strip() for n in robot.estimate_notes)
    assert robot.payload_rated_kg <= robot.payload_max_kg
    assert all(v > 0 for v in robot.speed_max + robot.accel_max)


def test_paper_file_is_the_paper_robot():
    assert load_robot("paper") == PAPER_ROBOT
    # and its J1/J2 are the paper's arm, independently stated: l1 0.35 m, l2 0.30 m, 7.872 kg and 4.277 kg
    arm = load_robot("paper").arm
    assert (arm.l1_m, arm.l2_m, arm.m1_kg) == (0.35, 0.30, 7.872)
    assert math.isclose(arm.m2_kg, 4.277)


def test_degrees_in_the_file_radians_in_the_robot(tmp_path):
    text = edited("q1_deg = [-180, 180]", "q1_deg = [-90, 45]")
    text = text.replace("q1_dps = 171.88733853924697", "q1_dps = 360", 1)
    robot = load_robot(write(tmp_path, text))
    assert robot.limits[0] == (-math.pi / 2, math.pi / 4)
    assert robot.speed_max[0] == pytest.approx(2 * math.pi)
    assert robot.speed_max[2] == 1.0  # m/s stays m/s


def test_as_robot():
    assert as_robot(PAPER_ROBOT) is PAPER_ROBOT
    assert as_robot("paper") == PAPER_ROBOT
    with pytest.raises(TypeError, match="robot must be"):
        as_robot(3)


# ---- malformed files: (what the file says, the field the message must name) -----------------------------------

CASES = {
    "missing field": (edited("stroke_m = 0.20\n", ""), "stroke_m", "missing required field"),
    "missing table": (PAPER_TEXT.split("[tool]")[0] + "[limits]" + PAPER_TEXT.split("[limits]")[1],
                      "tool", "missing required field"),
    "missing table key": (edited("mass_kg = 0.2\n", ""), "tool.mass_kg", "missing required field"),
    "unknown field": (edited("stroke_m = 0.20", "stroke_m = 0.20\nstrok_m = 1"), "strok_m", "unknown field"),
    "unknown table field": (edited("length_m = 0.10", "length_m = 0.10\nlength_mm = 100"), "tool.length_mm",
                            "unknown field"),
    "top-level key after a header": (edited("[tool]\nradius_m = 0.02", "[tool]\nstroke_m = 0.2\nradius_m = 0.02"),
                                     "tool.stroke_m", "before the first [table] header"),
    "string for a number": (edited("stroke_m = 0.20", 'stroke_m = "0.20"'), "stroke_m", "must be a number"),
    "bool for a number": (edited("shaft_mass_kg = 0.8", "shaft_mass_kg = true"), "shaft_mass_kg",
                          "must be a number"),
    "nan": (edited("flange_z_m = 0.32", "flange_z_m = nan"), "flange_z_m", "must be finite"),
    "inf": (edited("d3_mps = 1.0", "d3_mps = inf"), "speed_max.d3_mps", "must be finite"),
    "zero length": (edited("[link1]\nlength_m = 0.35", "[link1]\nlength_m = 0.0"), "link1.length_m",
                    "must be positive"),
    "negative mass": (edited("mass_kg = 3.277", "mass_kg = -3.277"), "link2.mass_kg", "must be positive"),
    "negative inertia": (edited("inertia_kgm2 = 0.0", "inertia_kgm2 = -1e-3"), "link1.inertia_kgm2",
                         "at least 0"),
    "slab upside down": (edited("z_top_m = 0.46", "z_top_m = 0.40"), "link1.z_top_m", "above its bottom"),
    "centre of mass off the link": (edited("com_m = 0.30", "com_m = 0.31"), "link2.com_m", "beyond"),
    "column above link 1": (edited("column_top_m = 0.40", "column_top_m = 0.41"), "column_top_m", "above"),
    "flange in link 2": (edited("flange_z_m = 0.32", "flange_z_m = 0.34"), "flange_z_m", "below link2"),
    "tool too long": (edited("length_m = 0.10", "length_m = 0.13"), "tool.length_m", "too long"),
    "zero stroke": (edited("stroke_m = 0.20", "stroke_m = 0"), "stroke_m", "must be positive"),
    "limit lo >= hi": (edited("q2_deg = [-180, 180]", "q2_deg = [10, 10]"), "limits.q2_deg", "below upper"),
    "limit beyond a turn": (edited("q1_deg = [-180, 180]", "q1_deg = [-400, 180]"), "limits.q1_deg",
                            "must lie in"),
    "limit not a pair": (edited("q4_deg = [-360, 360]", "q4_deg = [-360]"), "limits.q4_deg", "two numbers"),
    "limit element a string": (edited("q4_deg = [-360, 360]", 'q4_deg = [-360, "a"]'), "limits.q4_deg[1]",
                               "must be a number"),
    "zero speed": (edited("q4_dps = 343.77467707849394", "q4_dps = 0"), "speed_max.q4_dps", "must be positive"),
    "zero torque": (edited("d3_n = 120.0", "d3_n = 0"), "torque_max.d3_n", "must be positive"),
    "missing torque table": (edited("[torque_max]", "[torque_limits]"), "torque_limits", "unknown"),
    "negative acceleration": (edited("d3_mps2 = 10.0", "d3_mps2 = -10.0"), "accel_max.d3_mps2", "must be positive"),
    "rated above max": (edited("payload_rated_kg = 1.0", "payload_rated_kg = 4.0"), "payload_rated_kg",
                        "above payload_max_kg"),
    "cycle payload without cycle": (edited("payload_max_kg = 3.0", "payload_max_kg = 3.0\ncycle_payload_kg = 1.0"),
                                    "cycle_payload_kg", "without cycle_time_s"),
    "cycle payload above max": (edited("payload_max_kg = 3.0",
                                       "payload_max_kg = 3.0\ncycle_time_s = 0.5\ncycle_payload_kg = 5.0"),
                                "cycle_payload_kg", "above payload_max_kg"),
    "negative cycle": (edited("payload_max_kg = 3.0", "payload_max_kg = 3.0\ncycle_time_s = -0.5"),
                       "cycle_time_s", "must be positive"),
    "estimate of no field": (edited("stroke_m = \"200 mm", "strok_m = \"200 mm"), "estimates.strok_m",
                             "names no field"),
    "estimate without a note": (edited("stroke_m = \"200 mm, our choice\"", "stroke_m = \"  \""),
                                "estimates.stroke_m", "must say how"),
    "estimate key unquoted": (edited('"link1.radius_m" = "a capsule', 'link1.radius_m = "a capsule'),
                              "estimates.link1", "in quotes"),
    "a table for a number": (edited("stroke_m = 0.20", "stroke_m = {a = 1}"), "stroke_m", "must be a number"),
    "a number for a table": (edited("[tool]\nradius_m = 0.02\nlength_m = 0.10\nmass_kg = 0.2\n", "")
                             .replace('name = "paper"', 'name = "paper"\ntool = 3', 1), "tool", "must be a table"),
    "empty name": (edited('name = "paper"', 'name = " "'), "name", "must not be empty"),
    "name a number": (edited('name = "paper"', "name = 3"), "name", "must be a string"),
}


@pytest.mark.parametrize("case", CASES)
def test_malformed_file_names_the_file_and_the_field(tmp_path, case):
    text, field, fragment = CASES[case]
    path = write(tmp_path, text)
    with pytest.raises(RobotError) as info:
        load_robot(path)
    message = str(info.value)
    assert message.startswith(f"{path}: {field}: "), message
    assert fragment in message, message
    assert "\n" not in message


@pytest.mark.parametrize("content, fragment", [
    (b"", "the file is empty"),
    (b"  \n\n", "the file is empty"),
    (b"name = \"x\"\n\xff\xfe", "not UTF-8 text"),
    (b"name = [", "malformed TOML"),
])
def test_unreadable_files_name_the_file(tmp_path, content, fragment):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    with pytest.raises(RobotError, match=re.escape(f"{path}: ") + ".*" + re.escape(fragment)):
        load_robot(path)


def test_missing_directory_and_unknown_name(tmp_path):
    with pytest.raises(RobotError, match="no such robot file"):
        load_robot(tmp_path / "absent.toml")
    with pytest.raises(RobotError, match="is a directory"):
        load_robot(tmp_path)
    with pytest.raises(RobotError, match="unknown robot 'absent'; bundled robots: .*paper"):
        load_robot("absent")
    with pytest.raises(TypeError, match="name_or_path"):
        load_robot(3)


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + PAPER_TEXT.encode())
    assert load_robot(path) == PAPER_ROBOT


def test_every_field_of_the_robot_is_a_field_of_the_file():
    """The file and the dataclass list the same figures: dropping any required key is refused by its name."""
    optional = {"cycle_time_s", "cycle_payload_kg", "cycle_conditions", "repeatability_m", "robot_mass_kg",
                "estimates", "estimate_notes", "limits", "speed_max", "accel_max", "torque_max", "link1", "link2",
                "tool"}
    for field in dataclasses.fields(Robot):
        if field.name in optional:
            continue
        assert re.search(rf"^{field.name} = ", PAPER_TEXT, re.M), field.name


LINES = PAPER_TEXT.splitlines(keepends=True)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(LINES) - 1), st.text(max_size=12)), min_size=1, max_size=3))
def test_random_junk_is_a_robot_error_or_a_robot(tmp_path_factory, edits):
    """Any file, however mangled, gives a Robot or one RobotError naming the file: never another exception."""
    lines = list(LINES)
    for i, junk in edits:
        lines[i] = junk + lines[i][len(junk):]
    path = tmp_path_factory.mktemp("junk") / "r.toml"
    path.write_text("".join(lines), encoding="utf-8")
    try:
        robot = load_robot(path)
    except RobotError as exc:
        assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
    else:
        assert isinstance(robot, Robot)
