"""The campaign: outputs, backends that agree, resuming, strategy names, the summary numbers."""

import csv
import re
import shutil
from pathlib import Path

import pytest

from sos_mj import cli, provenance
from sos_mj.experiments import bench
from sos_mj.mission.strategies import STRATEGIES

# two small, quick environments (a mission takes well under a second of wall time)
SUITE = {
    "a_open": """<mujoco model="a_open"><worldbody>
  <geom name="floor" type="plane" size="2 1 0.1"/>
  <site name="start" pos="-1.5 0 0"/><site name="goal" pos="1.5 0 0"/>
</worldbody></mujoco>""",
    "b_wall": """<mujoco model="b_wall"><worldbody>
  <geom name="floor" type="plane" size="2 1.2 0.1"/>
  <site name="start" pos="-1.5 0 0"/><site name="goal" pos="1.5 0 0"/>
  <geom name="obstacle_wall" type="box" pos="0 -0.2 0.3" size="0.1 0.7 0.3"/>
</worldbody></mujoco>""",
}
STRATS = ("ugv_alone", "ideal")


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    folder = tmp_path_factory.mktemp("suite")
    for name, xml in SUITE.items():
        (folder / f"{name}.xml").write_text(xml)
    return folder


@pytest.fixture(scope="module")
def pool_campaign(suite, tmp_path_factory):
    out = tmp_path_factory.mktemp("pool")
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=2, progress=False)
    return bench.run_campaign(suite, out, options)


def deterministic(path):
    """results.csv without the wall-clock columns, row by row."""
    with path.open() as f:
        return [
            {k: v for k, v in row.items() if k not in bench.WALL_COLUMNS}
            for row in csv.DictReader(f)
        ]


def test_mini_campaign_writes_all_three_outputs(pool_campaign):
    report = pool_campaign
    assert (report.ran, report.skipped) == (4, 0)
    rows = deterministic(report.results)
    assert len(rows) == len(SUITE) * len(STRATS)
    assert [(r["scenario"], r["strategy"]) for r in rows] == sorted(
        (s, t) for s in SUITE for t in STRATS
    )
    assert all(r["outcome"] == "reached" for r in rows)
    header = report.results.read_text().splitlines()[0].split(",")
    assert tuple(header) == bench.COLUMNS and "events" not in header
    summary = report.summary.read_text()
    for env in SUITE:
        assert f"| {env} |" in summary
    assert report.figure.stat().st_size > 5000
    assert report.figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ray_backend_gives_the_same_results(suite, pool_campaign, tmp_path):
    try:
        import ray  # noqa: F401
    except ImportError as err:
        pytest.skip(f"ray is not importable here: {err}")
    import os
    import tempfile
    from pathlib import Path

    home_ray = Path.home() / ".ray"
    before = sorted((p.name, p.stat().st_mtime_ns) for p in home_ray.glob("*"))
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=2, ray=True, progress=False)
    report = bench.run_campaign(suite, tmp_path, options)
    assert report.ran == 4
    assert deterministic(report.results) == deterministic(pool_campaign.results)
    # Ray kept its session in the tests' sandbox in the system temp folder, not in ~ or /tmp/ray
    sandbox = Path(os.environ["RAY_TMPDIR"])
    assert sandbox.parent == Path(tempfile.gettempdir())
    assert list(sandbox.glob("ray/session_*"))
    assert sorted((p.name, p.stat().st_mtime_ns) for p in home_ray.glob("*")) == before


def test_an_interrupted_campaign_runs_only_the_missing_rows(suite, pool_campaign, tmp_path):
    lines = pool_campaign.results.read_text().splitlines()
    # the header, two finished rows, and a row torn in the middle of its write
    (tmp_path / "results.csv").write_text("\n".join(lines[:3]) + "\n" + lines[3][:12])
    made = []
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    report = bench.run_campaign(suite, tmp_path, options, on_row=made.append)
    assert (report.ran, report.skipped) == (2, 2)
    done_before = {tuple(line.split(",")[:3]) for line in lines[1:3]}
    assert {(r["scenario"], r["strategy"], str(r["seed"])) for r in made}.isdisjoint(done_before)
    assert deterministic(report.results) == deterministic(pool_campaign.results)
    # a second call finds everything done
    again = bench.run_campaign(suite, tmp_path, options)
    assert (again.ran, again.skipped) == (0, 4)


def test_unknown_strategy_is_one_error_line(suite, tmp_path, capsys):
    argv = ["bench", str(suite), "--strategies", "ugv_alone,nope", "--out", str(tmp_path / "o")]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: unknown strategy 'nope'")
    assert not (tmp_path / "o").exists()


def test_bad_suite_is_one_error_line(tmp_path, capsys):
    assert cli.main(["bench", str(tmp_path / "missing"), "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.strip() == f"error: {tmp_path / 'missing'}: no such directory"


def test_one_scenario_file_is_a_suite_of_its_own(suite, tmp_path, capsys):
    """A campaign over one file runs that file alone; its version hashes that file only, so
    its rows never mix with its folder's."""
    first = sorted(suite.glob("*.xml"))[0]
    files = bench.suite_files(first)
    assert files == [first]
    tasks, _ = bench.plan_tasks(files, STRATS, 1)
    folder_tasks, _ = bench.plan_tasks(bench.suite_files(suite), STRATS, 1)
    version = bench.suite_version(files, tasks)
    assert version != bench.suite_version(bench.suite_files(suite), folder_tasks)
    assert {t.file_name for t in tasks} == {first.name}
    text = tmp_path / "notes.txt"
    text.write_text("not a scenario")
    for path, why in ((text, "not a scenario file (*.xml)"), (tmp_path / "no.xml", "no such file")):
        assert cli.main(["bench", str(path), "--out", str(tmp_path / "o")]) == 2
        assert capsys.readouterr().err.strip() == f"error: {path}: {why}"
    assert not (tmp_path / "o").exists()


def test_default_strategies_are_the_papers_that_exist():
    expected = tuple(s for s in bench.PAPER_STRATEGIES if s in STRATEGIES)
    assert bench.resolve_strategies(None) == expected


def test_results_with_other_columns_are_refused(suite, tmp_path):
    (tmp_path / "results.csv").write_text("a,b\n1,2\n")
    with pytest.raises(bench.BenchError, match="columns differ"):
        bench.run_campaign(suite, tmp_path, bench.CampaignOptions(strategies=STRATS))


def test_bound_and_gap_closure():
    ideal, alone = bench.Cell(20.0, ()), bench.Cell(40.0, ())
    assert bench.bound_and_gap(ideal, bench.Cell(25.0, ()), alone) == ("yes", 0.75)
    assert bench.bound_and_gap(ideal, bench.Cell(45.0, ()), alone) == ("no", -0.25)
    # UGV alone drove into water: the upper bound holds, G is undefined
    assert bench.bound_and_gap(ideal, bench.Cell(25.0, ()), bench.Cell(9.0, ("hazard",))) == (
        "yes",
        None,
    )
    assert bench.bound_and_gap(ideal, bench.Cell(9.0, ("hazard",)), alone) == ("no", None)
    assert bench.bound_and_gap(ideal, None, alone) == ("n/a", None)


def test_summary_lists_failures(tmp_path):
    rows = [
        {"scenario": "e1", "strategy": "ideal", "seed": 0, "outcome": "reached",
         "mission_time_s": 20.0},
        {"scenario": "e1", "strategy": "proposed", "seed": 0, "outcome": "reached",
         "mission_time_s": 25.0},
        {"scenario": "e1", "strategy": "ugv_alone", "seed": 0, "outcome": "hazard",
         "mission_time_s": 12.0},
    ]  # fmt: skip
    text = bench.summary_markdown(rows, ("proposed", "ugv_alone", "ideal"))
    assert "| e1 | 25.0 | 12.0 H | 20.0 | yes | – |" in text
    assert "ugv_alone 1" in text


def test_a_bad_file_and_a_failing_run_become_error_rows_and_the_rest_runs(
    suite, tmp_path, capsys, monkeypatch
):
    s = tmp_path / "s"
    shutil.copytree(suite, s)
    # sorted first, a file whose floor is infinite; and one whose obstacle sits at NaN
    (s / "0_infinite.xml").write_text(
        SUITE["a_open"].replace('size="2 1 0.1"', 'size="inf 1 0.1"').replace("a_open", "inf")
    )
    (s / "c_nan.xml").write_text(
        SUITE["b_wall"].replace('pos="0 -0.2 0.3"', 'pos="nan -0.2 0.3"').replace("b_wall", "c")
    )
    argv = ["bench", str(s), "--strategies", "ugv_alone,ideal", "--out", str(tmp_path / "o")]
    assert cli.main([*argv, "--workers", "1"]) == 2
    out, err = capsys.readouterr()
    assert out.startswith("8 runs made, 0 already done")
    err_lines = err.strip().splitlines()
    assert len(err_lines) == 1 and err_lines[0].startswith("error: 4 of 8 runs failed")
    rows = list(csv.DictReader((tmp_path / "o" / "results.csv").open()))
    assert [(r["scenario"], r["outcome"]) for r in rows] == [
        ("0_infinite", "error"), ("0_infinite", "error"), ("a_open", "reached"),
        ("a_open", "reached"), ("b_wall", "reached"), ("b_wall", "reached"),
        ("c_nan", "error"), ("c_nan", "error"),
    ]  # fmt: skip
    assert "geom 'floor': size holds a non-finite number (inf)" in rows[0]["reason"]
    assert "geom 'obstacle_wall': pos holds a non-finite number (nan)" in rows[-1]["reason"]
    summary = (tmp_path / "o" / "summary.md").read_text()
    assert "## Errors (4 runs)" in summary and "| c_nan | ideal | 0 | " in summary
    assert "| 0_infinite | – E | – E | n/a | – |" in summary
    assert (tmp_path / "o" / "fig8.png").exists()

    # fixed files make another suite version: its runs go elsewhere, never into these
    (s / "0_infinite.xml").unlink()
    (s / "c_nan.xml").write_text(SUITE["b_wall"].replace("b_wall", "c_nan"))
    options = bench.CampaignOptions(strategies=STRATS, workers=1, progress=False)
    with pytest.raises(bench.BenchError, match="holds results of suite version"):
        bench.run_campaign(s, tmp_path / "o", options)

    # a run that fails inside the mission is an error row too; the rerun makes the error
    # rows again (the failure may pass) and keeps the others
    real = bench._run_task

    def flaky(task):
        if task.key == ("c_nan", "ideal", 0):
            raise RuntimeError("simulation diverged at t = 1.2 s")
        return real(task)

    monkeypatch.setattr(bench, "_run_task", flaky)
    report = bench.run_campaign(s, tmp_path / "o2", options)
    assert [(r["scenario"], r["strategy"], r["reason"]) for r in report.errors] == [
        ("c_nan", "ideal", "RuntimeError: simulation diverged at t = 1.2 s")
    ]
    monkeypatch.setattr(bench, "_run_task", real)
    made = []
    report = bench.run_campaign(s, tmp_path / "o2", options, on_row=made.append)
    assert [(r["scenario"], r["strategy"]) for r in made] == [("c_nan", "ideal")]
    assert report.errors == () and "0_infinite" not in (tmp_path / "o2" / "results.csv").read_text()


@pytest.mark.parametrize("cut", [1, 2, 4, 5])
def test_a_last_field_torn_mid_write_is_detected_and_that_run_made_again(
    suite, pool_campaign, tmp_path, cut
):
    text = pool_campaign.results.read_bytes().decode()
    lines = text.splitlines()
    # cut 1, 2: only the line end is lost, every field still reads; 4, 5: the last field
    # (the suite version) loses characters and still reads as text
    (tmp_path / "results.csv").write_text(text[:-cut], newline="")
    made = []
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    report = bench.run_campaign(suite, tmp_path, options, on_row=made.append)
    assert (report.ran, report.skipped) == (1, 3)
    assert [(r["scenario"], r["strategy"]) for r in made] == [tuple(lines[-1].split(",")[:2])]
    assert deterministic(report.results) == deterministic(pool_campaign.results)


@pytest.mark.parametrize(
    "cut", [6, 5, 3], ids=["before the reason column", "before the counts", "before versions"]
)
def test_results_of_earlier_versions_are_refused_not_mixed(pool_campaign, suite, tmp_path, cut):
    """They do not say which suite made them."""
    lines = pool_campaign.results.read_text().splitlines()
    (tmp_path / "results.csv").write_text("\n".join(line.rsplit(",", cut)[0] for line in lines))
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    with pytest.raises(bench.BenchError, match="holds results of suite version none"):
        bench.run_campaign(suite, tmp_path, options)


@pytest.mark.parametrize(
    "cut, missing",
    [(2, "profile, code_version"), (1, "code_version")],
    ids=["before profiles", "before code versions"],
)
def test_results_that_predate_profiles_or_code_versions_are_refused_not_mixed(
    pool_campaign, suite, tmp_path, cut, missing
):
    lines = pool_campaign.results.read_text().splitlines()
    (tmp_path / "results.csv").write_text("\n".join(line.rsplit(",", cut)[0] for line in lines))
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    with pytest.raises(bench.BenchError, match=f"predates the columns {missing}:"):
        bench.run_campaign(suite, tmp_path, options)


def test_every_row_carries_its_profile_and_another_profile_is_refused(pool_campaign, suite):
    rows = list(csv.DictReader(pool_campaign.results.open()))
    assert {r["profile"] for r in rows} == {"default"}
    options = bench.CampaignOptions(
        strategies=STRATS, seeds=1, workers=1, progress=False, profile="paper"
    )
    copy = pool_campaign.results.parent.parent / "paper_into_default"
    shutil.copytree(pool_campaign.results.parent, copy)
    with pytest.raises(bench.BenchError, match="holds results of profile default, not paper"):
        bench.run_campaign(suite, copy, options)


def test_every_row_carries_the_suite_version_and_another_suite_is_refused(
    suite, pool_campaign, tmp_path
):
    rows = list(csv.DictReader(pool_campaign.results.open()))
    files = bench.suite_files(suite)
    tasks, _ = bench.plan_tasks(files, STRATS, 1)
    version = bench.suite_version(files, tasks)
    assert len(version) == 12 and {r["suite_version"] for r in rows} == {version}
    code = provenance.code_version()
    assert f"Suite version {version}, profile default, code version {code}." in (
        pool_campaign.summary.read_text()
    )
    # the same suite with one scenario edited is another version, and its runs do not mix
    edited = tmp_path / "suite"
    shutil.copytree(suite, edited)
    first = sorted(edited.glob("*.xml"))[0]
    first.write_text(first.read_text().replace("</mujoco>", "<!-- edited --></mujoco>"))
    tasks, _ = bench.plan_tasks(bench.suite_files(edited), STRATS, 1)
    assert bench.suite_version(bench.suite_files(edited), tasks) != version
    out = tmp_path / "out"
    shutil.copytree(pool_campaign.results.parent, out)
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    with pytest.raises(bench.BenchError, match=f"holds results of suite version {version}"):
        bench.run_campaign(edited, out, options)


def test_every_row_carries_its_code_version_and_rows_of_other_code_are_refused(
    suite, pool_campaign, tmp_path
):
    rows = list(csv.DictReader(pool_campaign.results.open()))
    assert {r["code_version"] for r in rows} == {provenance.code_version()}
    # the same folder as if an earlier version of the code had made it
    out = tmp_path / "out"
    shutil.copytree(pool_campaign.results.parent, out)
    results = out / "results.csv"
    results.write_text(results.read_text().replace(provenance.code_version(), "0123456789ab"))
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=1, progress=False)
    with pytest.raises(bench.BenchError, match="holds results of code version 0123456789ab, not"):
        bench.run_campaign(suite, out, options)


def test_a_row_made_by_other_code_while_the_campaign_ran_is_kept_with_a_warning(caplog):
    row = {"scenario": "a", "strategy": "ideal", "seed": 0, "code_version": "0123456789ab"}
    bench._warn_of_other_code(row, provenance.code_version())
    assert "made by code version 0123456789ab, not this campaign's" in caplog.text
    caplog.clear()
    same = {**row, "code_version": provenance.code_version()}
    bench._warn_of_other_code(same, provenance.code_version())
    assert caplog.text == ""


def test_a_suite_of_garbage_is_a_summary_of_errors_and_one_error_line(tmp_path, capfd):
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "a.xml").write_bytes(b"\x00\xff garbage")
    (tmp_path / "s" / "b.xml").write_text("<mujoco>")
    argv = ["bench", str(tmp_path / "s"), "--strategies", "ugv_alone", "--out", str(tmp_path / "o")]
    assert cli.main(argv) == 2
    out, err = capfd.readouterr()
    assert out.startswith("2 runs made")
    assert err.strip().splitlines() == [
        f"error: 2 of 2 runs failed with an error, listed in {tmp_path / 'o' / 'summary.md'} "
        f"(first: a ugv_alone seed 0: {tmp_path / 's' / 'a.xml'}: file is not UTF-8 text "
        "(byte 0xff at offset 1): save it as UTF-8)"
    ]
    assert "## Errors (2 runs)" in (tmp_path / "o" / "summary.md").read_text()


def test_summary_counts_dropped_deliveries_and_replays():
    rows = [
        {"scenario": "e1", "strategy": "proposed", "seed": k, "outcome": "reached",
         "mission_time_s": 25.0, "dropped_deliveries": k, "replays": 2 * k}
        for k in range(3)
    ] + [
        {"scenario": "e1", "strategy": "ugv_alone", "seed": 0, "outcome": "reached",
         "mission_time_s": 40.0, "dropped_deliveries": 0, "replays": 0},
    ]  # fmt: skip
    text = bench.summary_markdown(rows, ("proposed", "ugv_alone"))
    assert "Deliveries dropped by the UGV: proposed 3." in text
    assert "Replays: proposed 6." in text
    quiet = bench.summary_markdown(rows[-1:], ("ugv_alone",))
    assert "Deliveries dropped" not in quiet and "Replays" not in quiet


def test_a_task_loads_its_scenario_and_files_from_memory(tmp_path, monkeypatch):
    """A worker needs no files: the scenario text, its include and its heightfield travel in
    the task, and nothing is written to load them."""
    include = Path(__file__).resolve().parents[1] / "data" / "include"
    shutil.copytree(include, tmp_path / "src")
    tasks, failed = bench.plan_tasks([tmp_path / "src" / "crates_on_hfield.xml"], ["ugv_alone"], 1)
    assert not failed and tasks[0].include and tasks[0].assets
    shutil.rmtree(tmp_path / "src")
    monkeypatch.chdir(tmp_path)

    def no_files(*args, **kwargs):
        raise AssertionError("a task wrote a file to load its scenario")

    monkeypatch.setattr("tempfile.TemporaryDirectory", no_files)
    monkeypatch.setattr("pathlib.Path.write_bytes", no_files)
    monkeypatch.setattr("pathlib.Path.write_text", no_files)
    row = bench._run_task(tasks[0])
    assert row["outcome"] != bench.ERROR and row["scenario"] == tasks[0].scenario


def test_a_pool_takes_the_longest_runs_first_larger_arenas_and_proposed_before_baselines(suite):
    tasks, _ = bench.plan_tasks(sorted(suite.glob("*.xml")), ["ugv_alone", "proposed"], 2)
    assert [t.arena_area for t in tasks[:1]] == [4.0 * 2.0]  # a_open: 4 × 2 m, file order
    order = [(t.scenario, t.strategy) for t in bench.longest_first(tasks)]
    # b_wall's arena (4 × 2.4 m) is the larger: its Proposed runs, then a_open's, then
    # the UGV Alone runs the same way; seeds in order within each
    assert order == [
        ("b_wall", "proposed"),
        ("b_wall", "proposed"),
        ("a_open", "proposed"),
        ("a_open", "proposed"),
        ("b_wall", "ugv_alone"),
        ("b_wall", "ugv_alone"),
        ("a_open", "ugv_alone"),
        ("a_open", "ugv_alone"),
    ]
    assert [t.seed for t in bench.longest_first(tasks)][:2] == [0, 1]


def test_a_stopped_worker_ends_at_once_instead_of_taking_the_next_queued_run(tmp_path):
    """The parent stops workers with SIGTERM; a worker must not go on to a queued run."""
    import time
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    ready = tmp_path / "ready"
    pool = ProcessPoolExecutor(1, mp_context=get_context("spawn"), initializer=bench._ignore_sigint)
    pool.submit(ready.touch)
    for _ in range(3):
        pool.submit(time.sleep, 60)  # long runs, one running and more queued
    deadline = time.monotonic() + 60
    while not ready.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)  # into the first long run
    for process in list(pool._processes.values()):
        process.terminate()
    start = time.monotonic()
    pool.shutdown(wait=True, cancel_futures=True)
    assert time.monotonic() - start < 20


def test_uav_settings_travel_with_each_task_and_label_its_rows(pool_campaign, suite, monkeypatch):
    settings = (("unknown_wall", "continues"), ("unknown_wall_reach", "0.5"))
    tasks, _ = bench.plan_tasks(bench.suite_files(suite), ("proposed",), 1, uav_settings=settings)
    flown = []

    def fake_run(scen, strategy, seed, config, **kwargs):
        flown.append(strategy.params.uav)
        raise RuntimeError("stop here")  # the task's error row; the settings are what count

    monkeypatch.setattr(bench, "run", fake_run)
    rows = [bench.run_task(t) for t in tasks]
    assert {r["outcome"] for r in rows} == {bench.ERROR}
    assert {(u.unknown_wall, u.unknown_wall_reach) for u in flown} == {("continues", 0.5)}
    options = bench.CampaignOptions(
        strategies=STRATS, seeds=1, workers=1, progress=False, uav_settings=settings
    )
    copy = pool_campaign.results.parent.parent / "uav_into_default"
    shutil.copytree(pool_campaign.results.parent, copy)
    label = "default+uav:unknown_wall=continues,unknown_wall_reach=0.5"
    with pytest.raises(bench.BenchError, match=re.escape(f"profile default, not {label}:")):
        bench.run_campaign(suite, copy, options)
