"""The campaign: outputs, backends that agree, resuming, strategy names, the summary numbers."""

import csv
import shutil

import pytest

from sos_mj import cli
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
    options = bench.CampaignOptions(strategies=STRATS, seeds=1, workers=2, ray=True, progress=False)
    report = bench.run_campaign(suite, tmp_path, options)
    assert report.ran == 4
    assert deterministic(report.results) == deterministic(pool_campaign.results)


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


def test_suite_with_a_bad_file_fails_before_running(suite, tmp_path):
    shutil.copytree(suite, tmp_path / "s")
    (tmp_path / "s" / "c_bad.xml").write_text("<mujoco>")
    with pytest.raises(bench.BenchError, match="c_bad.xml: malformed XML"):
        bench.run_campaign(tmp_path / "s", tmp_path / "o", bench.CampaignOptions(strategies=STRATS))
