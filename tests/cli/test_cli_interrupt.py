"""Ctrl-C and ``--help``: one line and exit 130, never a traceback; every bundled scenario named in the help."""

import signal
import subprocess
import sys
import time

import pytest

import scara
from scara.cli import main


def interrupted(args, after_s: float):
    """Run ``python -m scara ARGS``, send SIGINT (what Ctrl-C sends) after ``after_s``: exit code and stderr."""
    p = subprocess.Popen([sys.executable, "-m", "scara", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    time.sleep(after_s)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    return p.returncode, out, err


@pytest.mark.parametrize("args", [
    ["plan", "circles", "--n", "1000000"],
    ["trajectory", "circles", "--n", "1000000"],
    ["animate", "circles", "--n", "1000000", "--gif", "{tmp}/a.gif"],
    ["simulate", "circles_crossing", "--n", "1000000"],
])
def test_ctrl_c_is_one_line_and_exit_130(args, tmp_path):
    code, out, err = interrupted([a.format(tmp=tmp_path) for a in args], 2.0)
    assert code == 130, err
    assert err == "python -m scara: error: interrupted\n"
    assert out == ""


@pytest.mark.parametrize("command", ["plan", "trajectory", "animate", "simulate"])
def test_help_lists_every_bundled_scenario(capsys, command):
    assert main([command, "--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    for name in scara.bundled_scenarios():
        assert name in out, name
