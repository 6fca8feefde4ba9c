"""The console script's entry: Ctrl-C and SIGTERM while the CLI loads are one line too."""

import signal
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# a signal that lands while the entry's handlers are in force, before the CLI has loaded
_SIGNAL_WHILE_LOADING = """
import os, signal, sys, time
from sos_mj.__main__ import _set, _while_loading
_set(_while_loading)
os.kill(os.getpid(), getattr(signal, sys.argv[1]))
time.sleep(30)
"""


@pytest.mark.parametrize(
    ("name", "code", "line"),
    [
        ("SIGINT", 130, "interrupted: nothing was written"),
        ("SIGTERM", 128 + signal.SIGTERM, "terminated: nothing was written"),
    ],
)
def test_a_signal_before_the_cli_has_loaded_is_its_one_line(name, code, line):
    proc = subprocess.run(
        [sys.executable, "-c", _SIGNAL_WHILE_LOADING, name],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
        # a test runner's worker may ignore SIGINT, and its children would inherit that
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.returncode == code, proc.stderr
    assert proc.stderr.splitlines() == [line]


def test_the_console_script_and_python_m_run_the_cli_through_the_entry():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"sos-mj": "sos_mj.__main__:main"}
    scenario = ROOT / "scenarios" / "fig1_blocked.xml"
    proc = subprocess.run(
        [sys.executable, "-m", "sos_mj", "validate", str(scenario)],
        capture_output=True, text=True, timeout=120, cwd=ROOT,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    missing = subprocess.run(
        [sys.executable, "-m", "sos_mj", "validate", str(ROOT / "no_such.xml")],
        capture_output=True, text=True, timeout=120, cwd=ROOT,
    )  # fmt: skip
    assert missing.returncode == 2 and missing.stderr.startswith("error: ")
