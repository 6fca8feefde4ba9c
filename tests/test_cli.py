"""`sos-mj validate`: one summary line, or one `error:` line and exit 2."""

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from sos_mj import cli, provenance
from sos_mj.sim import paths
from tests.helpers import quick_scenario, subcommands

BAD = Path(__file__).parent / "data" / "bad"

EXPECTED = {
    "malformed.xml": r"malformed XML at line 5, column 4: mismatched tag",
    "bad_mjcf.xml": r"invalid MJCF: .*'boxx'.*line 5",
    "missing_start.xml": r"missing site 'start'",
    "missing_goal.xml": r"missing site 'goal'",
    "missing_floor.xml": r"missing geom 'floor'",
    "start_outside.xml": r"start \(-9, 0\) is outside the arena",
    "goal_outside.xml": r"goal \(6, 7\) is outside the arena",
    "start_in_obstacle.xml": r"start \(-6, 0\) is inside obstacle 'obstacle_block'",
    "goal_in_water.xml": r"goal \(6, 0\) is inside water 'water_pond'",
    "ct_zero.xml": r"C_t = 0 is outside \(0, 1\]",
    "ct_above_one.xml": r"C_t = 1.5 is outside \(0, 1\]",
    "ct_negative.xml": r"C_t = -0.2 is outside \(0, 1\]",
    "ct_nan.xml": r"numeric 'ct_mud_a': data holds a non-finite number \(nan\)",
    "nan_position.xml": r"geom 'obstacle_a': pos holds a non-finite number \(nan\)",
    "inf_site.xml": r"site 'start': pos holds a non-finite number \(-inf\)",
    "inf_floor.xml": r"geom 'floor': size holds a non-finite number \(inf\)",
    "overflow_position.xml": r"geom 'obstacle_far': world position is not finite",
    "huge_floor.xml": r"arena 2000 x 2000 m needs 4e\+08 map cells of 0.1 m, more than the "
    r"limit of 1,000,000 cells",
    "absurd_floor.xml": r"arena 2e\+300 x 2e\+300 m needs inf map cells .* limit of 1,000,000",
    "far_geom.xml": r"geom 'water_far': position beyond 10000 m",
    "mesh_obstacle.xml": r"geom 'obstacle_rock': type mesh is not supported in scenarios \(use box",
    "latin1.xml": r"not UTF-8 text \(byte 0xe9 at offset 52\)",
    "binary.xml": r"not UTF-8 text",
    "include_absolute.xml": r"include file '/etc/hostname': must be a path relative to the "
    r"scenario's folder",
    "include_outside.xml": r"include file '../include/parts/crates.xml': leaves the scenario's",
    "asset_outside.xml": r"hfield file '../include/parts/flat.bin': leaves the scenario's folder",
}


def test_every_bad_file_is_covered():
    assert {p.name for p in BAD.glob("*.xml")} == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_validate_rejects_bad_files_with_one_error_line(name, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no file may resolve against the working directory
    path = BAD / name
    assert cli.main(["validate", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"error: {path}: ")
    assert __import__("re").search(EXPECTED[name], lines[0])


def test_missing_file(capsys, tmp_path):
    missing = tmp_path / "nope.xml"
    assert cli.main(["validate", str(missing)]) == 2
    assert capsys.readouterr().err.strip() == f"error: {missing}: no such file"


def test_validate_accepts_a_shipped_scenario(capsys):
    assert cli.main(["validate", str(paths.SCENARIOS / "fig1_blocked.xml")]) == 0
    out = capsys.readouterr().out.strip()
    assert out == "fig1_blocked: arena 16 x 10 m, 5 obstacles, 0 mud, 0 water"


def test_validate_warns_of_a_wall_thinner_than_a_map_cell(capsys, make_scenario, tmp_path):
    make_scenario(
        '<geom name="floor" type="plane" size="4 3 0.1"/>'
        '<geom name="obstacle_sheet" type="box" pos="0.1 0 0.3" size="0.025 1 0.3"/>'
        '<site name="start" pos="-3 0 0"/><site name="goal" pos="3 0 0"/>',
        name="sheet",
    )
    assert cli.main(["validate", str(tmp_path / "sheet.xml")]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[1:] == [
        "warning: obstacle_sheet holds no centre of the 0.1 m map cells: "
        "the ground truth leaves it out"
    ]


def test_console_script_exits_2_without_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "sos_mj", "validate", str(BAD / "malformed.xml")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and proc.stderr.startswith("error: ")


def test_generate_writes_a_valid_scenario_and_the_same_seed_the_same_bytes(tmp_path, capsys):
    first, second = tmp_path / "a.xml", tmp_path / "b.xml"
    assert cli.main(["generate", "--seed", "11", "-o", str(first)]) == 0
    assert cli.main(["generate", "--seed", "11", "-o", str(second)]) == 0
    assert first.read_bytes() == second.read_bytes()
    assert cli.main(["validate", str(first)]) == 0
    assert "8 obstacles, 2 mud, 2 water" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["generate", "--seed", "-1", "-o", "x.xml"],
        ["generate", "--seed", "one", "-o", "x.xml"],
        ["generate", "--seed", "1", "--size", "16by10", "-o", "x.xml"],
        ["generate", "--seed", "1", "--size", "2x1", "-o", "x.xml"],
        ["generate", "--seed", "1", "--size", "2000x2000", "-o", "x.xml"],
        ["generate", "--seed", "1", "--size", "infxinf", "-o", "x.xml"],
        ["generate", "--seed", "1", "--size", "nanx10", "-o", "x.xml"],
        ["generate", "--seed", "1", "-o", "/no/such/dir/x.xml"],
        ["frobnicate"],
    ],
)
def test_bad_arguments_give_one_error_line_and_exit_2(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as stop:
        code = cli.main(argv)
        raise SystemExit(code)
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    assert not (tmp_path / "x.xml").exists()


def test_run_writes_the_mission_json(tmp_path, capsys):
    import json

    out = tmp_path / "ideal.json"
    path = paths.SCENARIOS / "fig10_hazard.xml"
    assert cli.main(["run", str(path), "--strategy", "ideal", "--json", str(out)]) == 0
    record = json.loads(out.read_text())
    assert record["outcome"] == "reached" and record["hazard_entries"] == 0
    assert "ideal on fig10_hazard" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--strategy", "teleport"], "unknown strategy 'teleport'"),
        (["--strategy", "ideal", "--seed", "-4"], "seed must be a non-negative integer"),
        (["--strategy", "ideal", "--seed", "1.5"], "seed must be a non-negative integer"),
        (["--strategy", "ideal", "--profile", "nope"], "unknown profile 'nope'"),
        (["--strategy", "ideal", "--uav-param", "nope=1"], "unknown UAV parameter 'nope'"),
        (["--strategy", "ideal", "--uav-param", "speed=-1"], "speed must be positive"),
        (
            ["--strategy", "ideal", "--uav-param", "trigger.delta_t=-1"],
            "'trigger.delta_t': delta_m and delta_t must be non-negative",
        ),
    ],
)
def test_run_rejects_bad_requests_with_one_error_line(argv, message, capsys, tmp_path):
    out = tmp_path / "r.json"
    path = str(paths.SCENARIOS / "fig1_blocked.xml")
    assert cli.main(["run", path, *argv, "--json", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
    assert not out.exists()


@pytest.mark.parametrize("command", ["bench", "demo"])
def test_bench_and_demo_reject_an_unknown_profile_with_one_error_line(command, capsys, tmp_path):
    assert cli.main([command, "--profile", "nope", "--out", str(tmp_path / "o.mp4")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown profile 'nope'" in err[0]
    assert not (tmp_path / "o.mp4").exists()


@pytest.mark.parametrize("setting", ["speed", "=1", "speed="])
def test_a_uav_setting_must_name_its_parameter_and_value(setting, capsys, tmp_path):
    out = tmp_path / "r.json"
    path = str(paths.SCENARIOS / "fig1_blocked.xml")
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", path, "--strategy", "ideal", "--uav-param", setting, "--json", str(out)])
    assert stop.value.code == 2
    _one_error_line(capsys, f"--uav-param: must be NAME=VALUE: '{setting}'")
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--uav-param", "unknown_wall=sideways"], "unknown_wall must be one of continues, floor"),
        (
            ["--uav-param", "particle_waypoints=end"],
            "particle_waypoints must be one of near, route_end",
        ),
        (
            ["--uav-param", "unknown_wall_scope=sideways"],
            "unknown_wall_scope must be one of all, handover, fork",
        ),
        (
            ["--uav-param", "unknown_wall_faces=both"],
            "unknown_wall_faces must be one of any, seen, junctions",
        ),
        (["--uav-param", "handover_way=shortest"], "handover_way must be one of best, predicted"),
        (["--ablate", "--uav-param", "replay=false"], "drop --uav-param"),
    ],
)
def test_bench_rejects_bad_uav_settings_with_one_error_line(argv, message, capsys, tmp_path):
    out = tmp_path / "bench"
    assert cli.main(["bench", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and message in err[0]
    assert not (out / "results.csv").exists()


def test_run_under_the_paper_profile_records_it(tmp_path):
    import json

    out = tmp_path / "ideal.json"
    path = paths.SCENARIOS / "fig10_hazard.xml"
    argv = ["run", str(path), "--strategy", "ideal", "--profile", "paper", "--json", str(out)]
    assert cli.main(argv) == 0
    config = json.loads(out.read_text())["config"]
    assert config["profile"] == "paper" and config["mission"]["ugv"]["navigation"] == "frontier"
    assert set(config["switches"].values()) == {"paper"}


def test_survey_writes_json_and_png(tmp_path, capsys):
    import json

    out, png = tmp_path / "s.json", tmp_path / "s.png"
    path = str(paths.SCENARIOS / "fig10_hazard.xml")
    assert (
        cli.main(["survey", path, "--backend", "ray", "--json", str(out), "--png", str(png)]) == 0
    )
    report = json.loads(out.read_text())
    assert report["scenario"] == "fig10_hazard" and report["coverage"] >= 0.9
    assert report["code_version"] == provenance.code_version()
    assert report["classes"]["water"]["recall"] >= 0.95
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------------------------------------
# Outputs: checked before the work, never over a non-regular file, whole or absent


def _one_error_line(capsys, pattern: str) -> None:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    assert __import__("re").search(pattern, err[0]), err[0]


@pytest.mark.parametrize(
    ("option", "make", "pattern"),
    [
        ("--json", lambda p: p.mkdir(), "is a directory; only a regular file may be replaced"),
        ("--json", lambda p: __import__("os").mkfifo(p), "is a FIFO"),
        ("--video", lambda p: None, "must end in .mp4"),
        ("--plot", lambda p: p.write_text("x"), "is not a directory"),
    ],
)
def test_run_checks_its_outputs_before_the_mission(option, make, pattern, tmp_path, capsys):
    target = tmp_path / "target"
    make(target)
    before = sorted(p.name for p in tmp_path.iterdir())
    scen = paths.SCENARIOS / "fig1_blocked.xml"  # a mission far longer than the wait
    assert cli.main(["run", str(scen), "--strategy", "proposed", option, str(target)]) == 2
    _one_error_line(capsys, pattern)
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_run_refuses_a_character_device_and_leaves_it(tmp_path, capsys):
    scen = quick_scenario(tmp_path)
    assert cli.main(["run", str(scen), "--strategy", "ugv_alone", "--json", "/dev/null"]) == 2
    _one_error_line(capsys, "/dev/null: is a character device")
    assert __import__("stat").S_ISCHR(__import__("os").stat("/dev/null").st_mode)


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["survey", "{scen}", "--png", "{tmp}/map"], "map: the file name must end in .png"),
        (["survey", "{scen}", "--json", "{tmp}"], "is a directory"),
        (["bench", "{tmp}", "--out", "{tmp}/quick.xml"], "quick.xml: is not a directory"),
        (["generate", "--seed", "1", "-o", "{tmp}"], "is a directory"),
        (["demo", "--out", "{tmp}/demo.avi"], "must end in .mp4"),
    ],
)
def test_other_commands_check_their_outputs_first(argv, pattern, tmp_path, capsys):
    scen = quick_scenario(tmp_path)
    argv = [a.format(scen=scen, tmp=tmp_path) for a in argv]
    assert cli.main(argv) == 2
    _one_error_line(capsys, pattern)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["quick.xml"]


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["--fps", "1e6"], "--fps: must lie between 1 and 120"),
        (["--fps", "1e-9"], "--fps: must lie between 1 and 120"),
        (["--fps", "inf"], "--fps: must be positive and finite"),
        (["--fps", "nan"], "--fps: must be positive and finite"),
        (["--size", "4000x3000"], "--size: at most 1920x1080 px"),
        (["--size", "0x0"], "--size: need even sizes"),
    ],
)
def test_video_rates_and_sizes_are_bounded(argv, pattern, tmp_path, capsys):
    scen = quick_scenario(tmp_path)
    video = tmp_path / "v.mp4"
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", str(scen), "--strategy", "ugv_alone", "--video", str(video), *argv])
    assert stop.value.code == 2
    _one_error_line(capsys, pattern)
    assert not video.exists()


def _limited_file_size(limit: int):
    """A child with writes capped at ``limit`` bytes: a disk that fills up mid-write."""
    import resource

    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # the write fails (EFBIG) instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


def _cli(argv, extra_env=None, **kwargs):
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]), **(extra_env or {}))
    return subprocess.run(
        [sys.executable, "-m", "sos_mj", *argv],
        capture_output=True,
        text=True,
        check=False,
        env=env,
        timeout=120,
        **kwargs,
    )


_LOG_LINES = """
import logging, warnings
from sos_mj import cli
cli._configure_logging({verbose})
logging.getLogger("sos_mj.mission").info("our info")
logging.getLogger("sos_mj.mission").warning("our warning")
logging.getLogger("numba.core").info("a library's info")
logging.getLogger("mcap").warning("a library's warning")
warnings.warn("a library's warnings.warn")
logging.getLogger("scipy").error("a library's error")
"""


@pytest.mark.parametrize(
    ("verbose", "shown"),
    [
        (False, ["our warning", "a library's error"]),
        (
            True,
            [
                "our info",
                "our warning",
                "a library's info",
                "a library's warning",
                "UserWarning: a library's warnings.warn",  # after the file and line
                "a library's error",
            ],
        ),
    ],
    ids=["quiet", "verbose"],
)
def test_without_v_stderr_shows_our_warnings_and_any_librarys_errors_alone(verbose, shown):
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    proc = subprocess.run(
        [sys.executable, "-c", _LOG_LINES.format(verbose=verbose)],
        capture_output=True,
        text=True,
        check=True,
        env=env,
        timeout=60,
    )
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == len(shown), proc.stderr
    assert all(line.endswith(text) for line, text in zip(lines, shown, strict=True)), proc.stderr


def test_a_full_disk_is_one_error_line_and_leaves_nothing(tmp_path):
    scen = quick_scenario(tmp_path)
    out = tmp_path / "r.json"
    proc = _cli(
        ["run", str(scen), "--strategy", "ugv_alone", "--json", str(out)],
        preexec_fn=_limited_file_size(100),
    )
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0] == f"error: {out}: cannot write: File too large"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["quick.xml"]


@pytest.mark.parametrize("font_cache", ["made", "missing"])
def test_survey_png_on_a_full_disk_is_one_error_line_and_leaves_no_empty_file(
    font_cache, tmp_path, tmp_path_factory
):
    # "made": the disk fills after matplotlib's font cache was made (the sandbox's, which the
    # child shares), as on any machine that has drawn a figure before. "missing": a config
    # folder of its own, so the child makes the cache under the cap too, and matplotlib's
    # warning that it cannot save it is a log line, shown with -v only
    extra_env = None
    if font_cache == "made":
        from matplotlib import font_manager

        font_manager.findfont("DejaVu Sans")
    else:
        extra_env = {"MPLCONFIGDIR": str(tmp_path_factory.mktemp("matplotlib"))}
    out, png = tmp_path / "s.json", tmp_path / "s.png"
    scen = paths.SCENARIOS / "fig1_blocked.xml"  # a mission far longer than the wait
    proc = _cli(
        ["survey", str(scen), "--backend", "ray", "--json", str(out), "--png", str(png)],
        preexec_fn=_limited_file_size(20_000),
        extra_env=extra_env,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip() == f"error: {png}: cannot write: File too large"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.json"]  # the JSON fitted


def _interrupt(argv, ready, cwd, how=None, on_start=None):
    """Start the CLI in its own process group, press Ctrl-C once ``ready()`` holds.

    how(proc): another way to stop it (default: SIGINT to the whole group, as a terminal);
    on_start(proc): called once the process is started.
    """

    # a crash (SIGSEGV) on the way out prints every thread's Python stack to the error
    env = dict(
        os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]), PYTHONFAULTHANDLER="1"
    )
    proc = subprocess.Popen(
        [sys.executable, "-m", "sos_mj", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=cwd,
        start_new_session=True,
        # a terminal's Ctrl-C: a test runner's worker may ignore SIGINT, and its children
        # would inherit that (pytest-xdist's workers do)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    if on_start is not None:
        on_start(proc)
    deadline = time.monotonic() + 90
    while not ready() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert proc.poll() is None, "the command ended before it could be interrupted"
    if how is None:
        os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal sends: the whole group
    else:
        how(proc)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of a live process (Linux /proc), s."""

    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_ctrl_c_during_a_mission_is_one_line_and_exit_130(tmp_path):
    out = tmp_path / "r.json"
    scen = paths.SCENARIOS / "fig1_blocked.xml"  # a mission far longer than the wait
    started = []
    # Ctrl-C once the CLI has computed 3 s, well into the mission (its imports take about
    # one; a wall-clock wait on a loaded machine could land inside them)
    code, err = _interrupt(
        ["run", str(scen), "--strategy", "proposed", "--json", str(out)],
        lambda: bool(started) and _cpu_seconds(started[0]) > 3.0,
        tmp_path,
        on_start=lambda proc: started.append(proc.pid),
    )
    assert code == 130, err
    assert err.strip().splitlines() == ["interrupted: nothing was written"]
    assert list(tmp_path.iterdir()) == []


# A module that, like an interrupted C extension, turns the Ctrl-C pressed while it loads
# into an ImportError.
_SWALLOWS_CTRL_C = """
import os, signal, time
os.kill(os.getpid(), signal.SIGINT)
try:
    time.sleep(0.3)
except KeyboardInterrupt:
    raise ImportError("initialization failed") from None
"""


def test_a_ctrl_c_during_an_import_is_pressed_again_after_it(tmp_path, monkeypatch):
    (tmp_path / "interrupted_extension.py").write_text(_SWALLOWS_CTRL_C)
    monkeypatch.syspath_prepend(str(tmp_path))
    previous = signal.signal(signal.SIGINT, cli._on_sigint)
    imported = False
    try:
        with pytest.raises(KeyboardInterrupt):
            # an optional part skipped on ImportError, as mujoco does for its renderer
            with contextlib.suppress(ImportError):
                import interrupted_extension  # noqa: F401
            imported = True
            time.sleep(2.0)  # the Ctrl-C held back lands here
    finally:
        signal.signal(signal.SIGINT, previous)
        sys.modules.pop("interrupted_extension", None)
    assert imported, "the Ctrl-C broke the import instead of waiting for its end"


class _DropsCtrlC:
    """Ctrl-C pressed inside a finaliser: Python reports the KeyboardInterrupt raised
    there as "Exception ignored" and drops it."""

    def __del__(self):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.3)


@contextlib.contextmanager
def _a_command_runs(monkeypatch):
    """The CLI's Ctrl-C handler installed as main() has it, until main() catches the stop."""
    monkeypatch.setattr(cli, "_stopped", threading.Event())
    previous = signal.signal(signal.SIGINT, cli._on_sigint)
    try:
        yield
    finally:
        cli._stopped.set()
        cli._cancel_timers()
        signal.signal(signal.SIGINT, previous)


def test_a_ctrl_c_dropped_in_a_finaliser_is_pressed_again(monkeypatch):
    dropped = []
    monkeypatch.setattr(sys, "unraisablehook", dropped.append)
    ran_on = []
    with _a_command_runs(monkeypatch), pytest.raises(KeyboardInterrupt):
        _DropsCtrlC()  # collected at once
        ran_on.append(True)
        time.sleep(10 * cli.STOP_CHECK_S)  # the Ctrl-C pressed again lands here
    assert ran_on, "the Ctrl-C was not dropped: this test shows nothing"
    assert [type(d.exc_value) for d in dropped] == [KeyboardInterrupt]


def test_a_ctrl_c_on_its_way_up_is_not_pressed_again(monkeypatch):
    with _a_command_runs(monkeypatch), pytest.raises(KeyboardInterrupt) as caught:
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        finally:
            time.sleep(3 * cli.STOP_CHECK_S)  # a slow cleanup, which a second stop would cut
    assert caught.value.__context__ is None, "a second Ctrl-C was raised during the cleanup"


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_an_ignored_signal_stays_ignored(signum):
    # a background job's Ctrl-C, or a caller that chose to ignore SIGTERM
    previous = signal.signal(signum, signal.SIG_IGN)
    try:
        assert cli._install(signum, cli._on_sigint) is None
        assert signal.getsignal(signum) is signal.SIG_IGN
    finally:
        signal.signal(signum, previous)


@pytest.mark.parametrize(("module", "held"), [("numba.core.compiler", True), ("numbat", False)])
def test_a_ctrl_c_is_held_back_inside_the_jit_compiler_only(module, held):
    # numba's compiler calls back into Python through ctypes, which drops an exception
    assert not cli._held_back(sys._getframe())
    code_in = {"__name__": module, "cli": cli, "sys": sys}
    assert eval("cli._held_back(sys._getframe())", code_in) is held


def test_ctrl_c_during_a_campaign_keeps_the_finished_rows(tmp_path):
    suite = tmp_path / "suite"
    suite.mkdir()
    for name in ("env01_open_field.xml", "env02_dead_end.xml"):
        (suite / name).write_text((paths.SCENARIOS / "suite" / name).read_text())
    results = tmp_path / "out" / "results.csv"

    def one_row():
        return results.exists() and len(results.read_text().splitlines()) >= 2

    argv = ["bench", "suite", "--out", "out", "--workers", "2", "--seeds", "4"]
    code, err = _interrupt([*argv, "--strategies", "ugv_alone"], one_row, tmp_path)
    assert code == 130 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1] == (
        "interrupted: out/results.csv keeps the finished runs; run again to resume"
    )
    rows = results.read_text().splitlines()
    from sos_mj.experiments.bench import COLUMNS

    assert 2 <= len(rows) < 9 and all(r.count(",") == len(COLUMNS) - 1 for r in rows)
    assert not (tmp_path / "out" / "summary.md").exists()


def test_sigterm_to_a_campaign_stops_its_workers_and_keeps_the_finished_rows(tmp_path):
    """A scheduler's SIGTERM reaches the parent only: it must stop the workers itself."""

    suite = tmp_path / "suite"
    suite.mkdir()
    env01 = paths.SCENARIOS / "suite" / "env01_open_field.xml"
    (suite / "env01.xml").write_text(env01.read_text())
    results = tmp_path / "out" / "results.csv"

    def one_row():
        return results.exists() and len(results.read_text().splitlines()) >= 2

    def terminate(proc):
        group.append(proc.pid)  # its own session: the group's id is its pid
        os.kill(proc.pid, signal.SIGTERM)

    group = []
    argv = ["bench", "suite", "--out", "out", "--workers", "2", "--seeds", "6"]
    code, err = _interrupt([*argv, "--strategies", "ugv_alone"], one_row, tmp_path, terminate)
    assert code == 143 and "Traceback" not in err, err
    assert err.strip().splitlines()[-1] == (
        "terminated: out/results.csv keeps the finished runs; run again to resume"
    )
    assert 2 <= len(results.read_text().splitlines()) < 7
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:  # the group empties once the workers have exited
        try:
            os.killpg(group[0], 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    else:
        os.killpg(group[0], signal.SIGKILL)  # leave no stray workers behind a failure
        pytest.fail(f"workers of process group {group[0]} outlived the campaign")


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["--radio-loss", "1.01"], r"--radio-loss: must lie in \[0, 1\]"),
        (["--radio-loss", "nan"], r"--radio-loss: must lie in \[0, 1\]"),
        (["--radio-loss", "-0.1"], r"--radio-loss: must lie in \[0, 1\]"),
        (["--uav-fail-at", "-1"], "--uav-fail-at: must be a finite time"),
        (["--uav-fail-at", "inf"], "--uav-fail-at: must be a finite time"),
        (["--uav-fail-at", "soon"], "--uav-fail-at: not a number"),
    ],
)
def test_fault_options_are_checked(argv, pattern, tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", str(quick_scenario(tmp_path)), "--strategy", "proposed", *argv])
    assert stop.value.code == 2
    _one_error_line(capsys, pattern)


def test_the_mission_json_records_the_faults(tmp_path, capsys):
    import json

    out = tmp_path / "r.json"
    argv = ["--radio-loss", "0.3", "--uav-fail-at", "4.5", "--json", str(out)]
    assert cli.main(["run", str(quick_scenario(tmp_path)), "--strategy", "proposed", *argv]) == 0
    record = json.loads(out.read_text())
    assert (record["radio_loss"], record["uav_fail_at"]) == (0.3, 4.5)


def test_generate_challenge_gives_up_on_an_easy_arena_and_writes_nothing(tmp_path, capsys):
    """An empty 4 x 2.5 m arena: UGV Alone drives straight to the goal as fast as Ideal, so
    one try finds nothing informative (two real missions of a few seconds)."""
    out = tmp_path / "x.xml"
    argv = ["generate", "--seed", "0", "--size", "4x2.5", "--obstacles", "0", "--mud", "0"]
    argv += ["--water", "0", "--challenge", "--tries", "1", "-o", str(out)]
    assert cli.main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: no informative layout in seeds 0..0")
    assert "ratio 1.0" in lines[0]
    assert captured.out == ""
    assert list(tmp_path.iterdir()) == []


def test_generate_tries_needs_challenge(tmp_path, capsys):
    out = tmp_path / "x.xml"
    assert cli.main(["generate", "--seed", "1", "--tries", "3", "-o", str(out)]) == 2
    assert capsys.readouterr().err.strip() == "error: --tries needs --challenge"
    assert not out.exists()


def test_each_commands_help_opens_with_the_summary_the_command_list_shows(capsys):
    sub = subcommands(cli.build_parser())
    summaries = {a.dest: a.help for a in sub._choices_actions}
    assert set(summaries) == set(sub.choices)
    for name, command in sub.choices.items():
        with pytest.raises(SystemExit):
            command.parse_args(["-h"])
        text = capsys.readouterr().out
        summary = summaries[name]
        assert f"{summary[0].upper()}{summary[1:]}." in " ".join(text.split()), name


def test_the_top_level_help_says_what_the_tool_is_and_where_to_start(capsys):
    with pytest.raises(SystemExit):
        cli.build_parser().parse_args(["-h"])
    text = capsys.readouterr().out
    assert "UAV-assisted UGV" in text
    assert "Start with `sos-mj demo`" in text
