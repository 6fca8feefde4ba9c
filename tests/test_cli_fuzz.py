"""Hostile inputs, generated: mutated shipped scenarios and mutated command lines.

Every case must end with exit 0, or exit 2 and exactly one ``error: …`` line on
stderr (C-level output included: the fd is captured), never a traceback, in
bounded time and memory, and leave no half-written output: no temporary or
partial files, every JSON parseable, every PNG and CSV whole.

The fast suite runs a fixed set (``derandomize``) of at least 50 cases; the slow
one draws many more.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import re
import resource
import tempfile
import time
import warnings
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sos_mj import cli
from sos_mj.sim import paths
from tests.helpers import quick_scenario

SOURCES = [
    (paths.SCENARIOS / name).read_text()
    for name in (
        "fig10_hazard.xml",
        "fig9_hazard_mud.xml",
        "fork.xml",
        "relief_demo.xml",
        "suite/env05_river_bridge.xml",
        "suite/env12_random_s12.xml",
    )
]
NUMBER = re.compile(r'(?<=["\s])-?\d+(?:\.\d+)?(?:e-?\d+)?(?=["\s])')
HOSTILE_NUMBERS = [
    "nan", "NaN", "inf", "-inf", "+inf", "1e308", "-1e308", "1e999", "1e-320", "0", "-0",
    "-1", "1e9", "1e6", "", "x", "0x10", "1,5", "--1", "٣", "1e", ".", "9" * 400,
]  # fmt: skip
HOSTILE_ELEMENTS = [
    '<geom name="obstacle_z" type="mesh" mesh="nope"/>',
    '<geom name="mud_z" type="sdf" size="1 1 1"/>',
    '<geom name="obstacle_t" type="box" size="0.2 0.2 0.2" pos="1 1 0.2" euler="90 0 0"/>',
    '<geom name="floor" type="plane" size="1 1 0.1"/>',
    '<geom name="floor2" type="plane" size="1e6 1e6 0.1"/>',
    '<site name="start" pos="0 0 0"/>',
    '<include file="/etc/passwd"/>',
    '<include file="../../../etc/passwd"/>',
    '<include file="missing.xml"/>',
    '<include file=""/>',
    "<body>" * 300 + '<geom name="obstacle_deep" size="0.1"/>' + "</body>" * 300,
    '<geom name="water_big" type="box" pos="0 0 0" size="1e5 1e5 0.001"/>',
    '<geom name="mud_ct" type="box" pos="0 0 0.001" size="1 1 0.001"/>',
    '<frame euler="0 90 0"><geom name="obstacle_f" type="box" size=".1 .1 .1"/></frame>',
]
LAUGHS = (
    '<?xml version="1.0"?><!DOCTYPE m [<!ENTITY a "aaaaaaaaaa">'
    + "".join(f'<!ENTITY {chr(ord(p) + 1)} "{("&" + p + ";") * 10}">' for p in "abcdefgh")
    + "]>"
)
TIME_LIMIT_S = 60.0  # one case
MEMORY_LIMIT_KIB = 3 * 2**20  # peak resident size of the test process, 3 GiB


@st.composite
def hostile_scenario(draw) -> bytes:
    text = draw(st.sampled_from(SOURCES))
    kind = draw(
        st.sampled_from(["number", "number", "truncate", "bytes", "line", "element", "prefix"])
    )
    if kind == "number":
        spots = list(NUMBER.finditer(text))
        spot = spots[draw(st.integers(0, len(spots) - 1))]
        value = draw(
            st.one_of(
                st.sampled_from(HOSTILE_NUMBERS),
                st.floats(allow_nan=True, allow_infinity=True).map(repr),
            )
        )
        return (text[: spot.start()] + value + text[spot.end() :]).encode()
    if kind == "truncate":
        return text.encode()[: draw(st.integers(0, len(text.encode())))]
    if kind == "bytes":
        raw = text.encode()
        at = draw(st.integers(0, len(raw)))
        return raw[:at] + draw(st.binary(min_size=1, max_size=64)) + raw[at:]
    if kind == "line":
        lines = text.splitlines(keepends=True)
        i = draw(st.integers(0, len(lines) - 1))
        if draw(st.booleans()):
            return "".join(lines[:i] + lines[i + 1 :]).encode()
        return "".join(lines[: i + 1] + lines[i:]).encode()
    if kind == "element":
        element = draw(st.sampled_from(HOSTILE_ELEMENTS))
        return text.replace("<worldbody>", "<worldbody>" + element, 1).encode()
    prefix = draw(
        st.sampled_from(
            [
                LAUGHS,
                '<?xml version="1.0" encoding="ISO-8859-1"?><!-- caf\xe9 -->',
                '<!DOCTYPE m [<!ENTITY x SYSTEM "file:///etc/passwd">]>',
                "\ufeff",
            ]
        )
    )
    body = text.split("-->", 1)[-1] if text.lstrip().startswith("<!--") else text
    encoding = "latin-1" if "ISO-8859-1" in prefix else "utf-8"
    return (prefix + body).encode(encoding, errors="replace")


def _target(folder: Path, kind: str, name: str) -> str:
    """An output path of the given hostile kind inside ``folder``."""
    if kind == "ok":
        return str(folder / name)
    if kind == "dir":
        (folder / "a_dir").mkdir(exist_ok=True)
        return str(folder / "a_dir")
    if kind == "fifo":
        if not (folder / "a_fifo").exists():
            os.mkfifo(folder / "a_fifo")
        return str(folder / "a_fifo")
    if kind == "missing_dir":
        return str(folder / "no" / "such" / name)
    if kind == "device":
        return "/dev/null"
    if kind == "no_suffix":
        return str(folder / Path(name).stem)
    raise AssertionError(kind)


TARGETS = st.sampled_from(["ok", "dir", "fifo", "missing_dir", "device", "no_suffix"])


COMMANDS = ("run", "run", "generate", "bench", "survey", "validate")


@st.composite
def hostile_argv(draw, folder: Path, commands: tuple[str, ...] = COMMANDS) -> list[str]:
    quick = quick_scenario(folder)
    (folder / "garbage.xml").write_bytes(b"\x00\xffnot xml")
    scenario = draw(st.sampled_from([str(quick), str(folder / "missing.xml"), str(folder), "-"]))
    command = draw(st.sampled_from(commands))
    seed = draw(st.sampled_from(["0", "3", "-1", "1.5", "nan", "", "9" * 40, "0x10", "1e3"]))
    if command == "validate":
        return ["validate", scenario]
    if command == "run":
        argv = ["run", scenario, "--strategy"]
        argv.append(draw(st.sampled_from(["ugv_alone", "ideal", "proposed", "", "teleport"])))
        argv += ["--seed", seed]
        if draw(st.booleans()):
            argv += ["--json", _target(folder, draw(TARGETS), "r.json")]
        if draw(st.booleans()):
            argv += ["--plot", _target(folder, draw(TARGETS), "plots")]
        if draw(st.booleans()):
            argv += ["--video", _target(folder, draw(TARGETS), "v.mp4")]
            fps = ["30", "0", "-1", "inf", "nan", "1e6", "1e-9", "x", "120", "1"]
            size = ["64x48", "0x0", "15x15", "17x16", "1922x1080", "99999x99999", "axb", "-64x-48"]
            argv += ["--fps", draw(st.sampled_from(fps)), "--size", draw(st.sampled_from(size))]
        return argv
    if command == "generate":
        sizes = ["16x10", "4x2.5", "3x3", "2000x2000", "infxinf", "nanx1", "1e308x1e308", "16x"]
        counts = ["0", "2", "-1", "1e9", "1000000000", "x", "40"]
        # --challenge runs UGV Alone and Ideal on each seed it tries: one try keeps a case short
        extra = draw(st.sampled_from([[], [], ["--challenge", "--tries"], ["--tries"]]))
        if extra:
            extra = [*extra, draw(st.sampled_from(["1", "0", "-1", "x", "1e3", "9" * 40]))]
        return [
            "generate",
            "--seed",
            seed,
            "--size",
            draw(st.sampled_from(sizes)),
            "--obstacles",
            draw(st.sampled_from(counts)),
            "--water",
            draw(st.sampled_from(["0", "1", "-3"])),
            "-o",
            _target(folder, draw(TARGETS), "g.xml"),
            *extra,
        ]
    if command == "bench":
        suite = folder / "suite"
        suite.mkdir(exist_ok=True)
        (suite / "quick.xml").write_text(quick.read_text())
        if draw(st.booleans()):
            (suite / "garbage.xml").write_bytes(b"<mujoco><worldbody></mujoco>")
        return [
            "bench",
            draw(st.sampled_from([str(suite), str(folder / "missing"), str(quick)])),
            "--strategies",
            draw(st.sampled_from(["ugv_alone", "", ",,", "teleport", "ugv_alone,ugv_alone"])),
            "--seeds",
            draw(st.sampled_from(["1", "0", "1001", "-1", "x"])),
            "--workers",
            draw(st.sampled_from(["1", "0", "257", "x"])),
            "--out",
            _target(folder, draw(st.sampled_from(["ok", "dir", "missing_dir", "device"])), "out"),
        ]
    return [
        "survey",
        scenario,
        "--backend",
        draw(st.sampled_from(["ray", "gl", ""])),
        "--json",
        _target(folder, draw(TARGETS), "s.json"),
        "--png",
        _target(folder, draw(TARGETS), "s.png"),
    ]


def _assert_clean(argv: list[str], folder: Path, capfd) -> None:
    capfd.readouterr()
    t0 = time.monotonic()
    # stricter than the CLI, which sends library warnings to its log (shown with -v only):
    # no hostile input may raise a warning at all
    with (
        warnings.catch_warnings(record=True) as caught,
        mock.patch.object(logging, "captureWarnings", lambda capture: None),
    ):
        warnings.simplefilter("always")
        try:
            code = cli.main(argv)
        except SystemExit as stop:  # argparse's usage errors
            code = stop.code
    elapsed = time.monotonic() - t0
    assert not [str(w.message) for w in caught], argv
    out, err = capfd.readouterr()
    assert "Traceback" not in err and "Traceback" not in out, (argv, err)
    assert code in (0, 2), (argv, code, err)
    if code == 2:
        lines = [line for line in err.splitlines() if line.strip()]
        # a campaign's progress bar may come first; the error is the one last line
        lines = [line for line in lines if not line.startswith("campaign:")]
        assert len(lines) == 1 and lines[0].startswith("error: "), (argv, err)
    assert elapsed < TIME_LIMIT_S, (argv, elapsed)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss < MEMORY_LIMIT_KIB
    for path in folder.rglob("*"):
        assert not (path.name.startswith(".") or "partial" in path.name), (argv, path)
        if not path.is_file():
            continue
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".png":
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", (argv, path)
        elif path.suffix == ".mp4":
            assert path.stat().st_size > 0, (argv, path)
        elif path.name == "results.csv":
            rows = list(csv.reader(path.open()))
            assert all(len(r) == len(rows[0]) for r in rows), (argv, rows)


FUZZ = settings(
    derandomize=True,  # the fast suite runs the same cases every time
    database=None,  # and writes no .hypothesis folder
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _scenario_case(content: bytes, capfd) -> None:
    with tempfile.TemporaryDirectory(prefix="sos-mj-fuzz-") as tmp:
        folder = Path(tmp)
        path = folder / "mutant.xml"
        path.write_bytes(content)
        _assert_clean(["validate", str(path)], folder, capfd)


def _argv_case(data, capfd, commands: tuple[str, ...] = COMMANDS) -> None:
    with tempfile.TemporaryDirectory(prefix="sos-mj-fuzz-") as tmp:
        folder = Path(tmp)
        argv = data.draw(hostile_argv(folder, commands))
        _assert_clean(argv, folder, capfd)


@settings(FUZZ, max_examples=40)
@given(content=hostile_scenario())
def test_mutated_scenarios_validate_or_fail_in_one_line(content, capfd):
    _scenario_case(content, capfd)


@settings(FUZZ, max_examples=25)
@given(data=st.data())
def test_hostile_command_lines_exit_0_or_2_in_one_line(data, capfd):
    _argv_case(data, capfd)


@settings(FUZZ, max_examples=8)
@given(data=st.data())
def test_hostile_generate_command_lines_exit_0_or_2_in_one_line(data, capfd):
    # the mixed set above, derandomized, happens to draw no `generate` case: this one
    # draws nothing else, so the generator's options and outputs always meet the fuzz
    _argv_case(data, capfd, commands=("generate",))


@pytest.mark.slow
@settings(FUZZ, max_examples=1000, derandomize=False)
@given(content=hostile_scenario())
def test_many_mutated_scenarios(content, capfd):
    _scenario_case(content, capfd)


@pytest.mark.slow
@settings(FUZZ, max_examples=300, derandomize=False)
@given(data=st.data())
def test_many_hostile_command_lines(data, capfd):
    _argv_case(data, capfd)
