"""``python -m scara trajectory ... --timing optimal`` and its limit flags."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from scara.cli import main
from scara.cli.trajectory import LIMIT_FLAGS
from scara.motion import DEFAULT_LIMITS, Limits, check_limits


def cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("space", ["hand", "joint"])
def test_json_gives_the_duration_the_active_limit_at_each_sample_and_the_solve_time(capsys, space):
    code, out, err = cli(capsys, "trajectory", "squares", "--n", "300", "--seed", "2", "--space", space,
                         "--timing", "optimal", "--tau-max", "58", "18", "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["timing"] == "optimal" and s["solve_time_s"] > 0
    assert s["limits"] == {"qd_max_radps": [3.0, 3.0], "qdd_max_radps2": [20.0, 20.0], "tau_max_nm": [58.0, 18.0]}
    table = pd.DataFrame(s["columns"])
    assert len(s["active_limit"]) == len(table)
    assert s["duration_s"] == pytest.approx(table["t"].iloc[-1], abs=1e-12)
    # The active labels are right: recomputed from the table's own columns.
    ratios = {f"{q}{j}": table[f"q{j}{'d' if q == 'qd' else 'dd'}"].abs() / lim
              for q, lim in (("qd", 3.0), ("qdd", 20.0)) for j in (1, 2)}
    ratios.update({f"tau{j}": table[f"tau{j}"].abs() / lim for j, lim in ((1, 58.0), (2, 18.0))})
    frame = pd.DataFrame(ratios)
    expected = np.where(frame.max(axis=1) >= 0.98, frame.idxmax(axis=1), "")
    np.testing.assert_array_equal(s["active_limit"], expected)
    assert s["share_none_active"] < 0.03
    assert math.isclose(sum(s["active_share"].values()) + np.mean(expected == ""), 1.0)
    assert check_limits(table, 3.03, 20.2, (58 * 1.01, 18 * 1.01)) == []


def test_quintic_is_the_default_and_reports_no_limits(capsys):
    code, out, err = cli(capsys, "trajectory", "circles", "--n", "200", "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["timing"] == "quintic" and s["limits"] is None and s["active_limit"] is None


def test_text_output_names_the_timing_and_the_active_limits(capsys):
    code, out, err = cli(capsys, "trajectory", "circles", "--n", "200", "--timing", "optimal", "--gravity",
                         "horizontal")
    assert code == 0, err
    assert "timing optimal" in out and "time-optimal (TOPP-RA" in out and "none within 2 %" in out


def test_the_optimal_motion_is_faster_than_the_quintic_one(capsys):
    durations = {}
    for timing in ("quintic", "optimal", "jerk"):
        code, out, err = cli(capsys, "trajectory", "circles", "--n", "300", "--timing", timing, "--json")
        assert code == 0, err
        durations[timing] = json.loads(out)["duration_s"]
    assert durations["optimal"] < durations["quintic"]
    assert durations["optimal"] < durations["jerk"]  # the jerk limit costs time


@pytest.mark.parametrize("args, match", [
    (["--timing", "optimal", "--qd-max", "0", "3"], r"--qd-max: speed limits \[rad/s\] must be positive finite"),
    (["--timing", "optimal", "--qdd-max", "-2", "3"], r"--qdd-max: .*must be positive finite numbers, got -2 3"),
    (["--timing", "optimal", "--tau-max", "nan", "20"], r"--tau-max: .*got nan 20"),
    (["--timing", "optimal", "--tau-max", "inf", "20"], r"--tau-max: .*got inf 20"),
    (["--timing", "optimal", "--tau-max", "60"], r"--tau-max: expected 2 arguments"),
    (["--timing", "optimal", "--qd-max", "3", "3", "3"], r"unrecognized arguments: 3"),
    (["--timing", "optimal", "--qd-max", "fast", "3"], r"--qd-max: invalid float value: 'fast'"),
    (["--tau-max", "60", "20"], r"--tau-max: applies to --timing optimal or --timing jerk only"),
    (["--timing", "optimal", "--jerk-max", "400", "400"], r"--jerk-max: applies to --timing jerk only"),
    (["--timing", "jerk", "--jerk-max", "0", "400"], r"--jerk-max: jerk limits \[rad/s\^3\] must be positive finite"),
    (["--timing", "jerk", "--jerk-max", "-400", "400"], r"--jerk-max: .*got -400 400"),
    (["--timing", "jerk", "--jerk-max", "nan", "400"], r"--jerk-max: .*got nan 400"),
    (["--timing", "jerk", "--jerk-max", "400", "inf"], r"--jerk-max: .*got 400 inf"),
    (["--timing", "jerk", "--duration", "4"], r"--duration: applies to --timing quintic only"),
    (["--timing", "jerk", "--jerk-max", "1e-300", "1e-300"], r"cannot time the path: no time scale can be set"),
    (["--timing", "jerk", "--jerk-max", "1e-12", "1e-12"], r"cannot time the path: .*too slow to check"),
    (["--timing", "optimal", "--duration", "4"], r"--duration: applies to --timing quintic only"),
    (["--timing", "fastest"], r"--timing: invalid choice: 'fastest'"),
])
def test_bad_limits_give_exit_2_and_one_line(capsys, args, match):
    code, out, err = cli(capsys, "trajectory", "circles", "--n", "100", *args)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("python -m scara: error: ")
    import re

    assert re.search(match, err), err


def test_gravity_beyond_the_torque_limit_gives_exit_2_naming_the_limit_and_the_place(capsys):
    code, out, err = cli(capsys, "trajectory", "circles", "--n", "200", "--timing", "optimal", "--tau-max", "30", "20")
    assert code == 2 and out == ""
    assert err.count("\n") == 1
    assert "tau_max for joint 1 is 30 N m" in err and "hand at (" in err and "against gravity" in err
    # The same limits without gravity in the plane of motion: a motion exists.
    code, out, err = cli(capsys, "trajectory", "circles", "--n", "200", "--timing", "optimal", "--tau-max", "30", "20",
                         "--gravity", "horizontal", "--json")
    assert code == 0, err
    table = pd.DataFrame(json.loads(out)["columns"])
    assert Limits(tau_max=(30.3, 20.2)).violations(table) == []


def test_the_jerk_timing_keeps_its_jerk_limit_in_the_table_it_prints(capsys):
    """``--timing jerk --jerk-max``: the JSON names the limits, and the table's accelerations change no faster
    than the jerk limit (their difference quotients at 1 kHz)."""
    import numpy as np

    code, out, err = cli(capsys, "trajectory", "squares", "--n", "300", "--timing", "jerk", "--jerk-max", "150",
                         "250", "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["timing"] == "jerk" and s["limits"]["qddd_max_radps3"] == [150.0, 250.0]
    t = np.array(s["columns"]["t"])
    for j, limit in ((1, 150.0), (2, 250.0)):
        qdd = np.array(s["columns"][f"q{j}dd"])
        assert np.max(np.abs(np.diff(qdd) / np.diff(t))) <= 1.01 * limit
