"""bench --ablate: one campaign per switch, the default's baselines reused, one table row each."""

import csv

import pytest

from sos_mj import cli
from sos_mj.experiments import ablation, bench
from sos_mj.mission import profiles

from .test_bench import SUITE

# two switches keep this quick: one that changes Proposed only, one that changes Ideal only
KEPT = ("replay", "ideal_plan")


@pytest.fixture(scope="module")
def two_switch_ablation(tmp_path_factory):
    folder = tmp_path_factory.mktemp("suite")
    for name, xml in SUITE.items():
        (folder / f"{name}.xml").write_text(xml)
    out = tmp_path_factory.mktemp("ablation")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ablation, "SWITCHES", tuple(s for s in profiles.SWITCHES if s.name in KEPT))
        options = bench.CampaignOptions(seeds=2, workers=1, progress=False)
        return folder, out, ablation.run_ablation(folder, out, options)


def test_each_switch_runs_proposed_and_only_the_baselines_it_changes(two_switch_ablation):
    _, out, report = two_switch_ablation
    ran = {
        variant: sorted({r["strategy"] for r in csv.DictReader((out / "ablation" / variant /
                                                               "results.csv").open())})
        for variant in ("default", *KEPT)
    }  # fmt: skip
    assert ran == {
        "default": ["ideal", "proposed", "ugv_alone"],
        "replay": ["proposed"],
        "ideal_plan": ["ideal", "proposed"],
    }
    assert report.ran == len(SUITE) * 2 * (3 + 1 + 2)


def test_every_variant_row_is_labelled_and_carries_its_statistics(two_switch_ablation):
    _, out, report = two_switch_ablation
    with (out / "ablation.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == ablation.ABLATION_COLUMNS
    assert [r["variant"] for r in rows] == ["default", *KEPT]
    for row in rows:
        assert int(row["environments"]) == len(SUITE) and int(row["runs"]) == 2 * len(SUITE)
        assert float(row["t_f_low_s"]) <= float(row["mean_t_f_s"]) <= float(row["t_f_high_s"])
    default = rows[0]
    assert float(default["delta_to_default_s"]) == 0.0  # paired with itself
    labels = {r["profile"] for r in csv.DictReader(
        (out / "ablation" / "replay" / "results.csv").open())}  # fmt: skip
    assert labels == {"default+paper:replay"}
    md = (out / "ablation.md").read_text()
    for variant in ("default", *KEPT):
        assert f"| {variant} |" in md


def test_a_resumed_ablation_makes_no_run_twice(two_switch_ablation, monkeypatch):
    folder, out, _ = two_switch_ablation
    monkeypatch.setattr(ablation, "SWITCHES", tuple(s for s in profiles.SWITCHES if s.name in KEPT))
    again = ablation.run_ablation(folder, out, bench.CampaignOptions(seeds=2, progress=False))
    assert again.ran == 0 and again.skipped == len(SUITE) * 2 * 6


def test_ablate_needs_the_default_profile(tmp_path, capsys):
    code = cli.main(["bench", str(tmp_path), "--ablate", "--profile", "paper", "--out",
                     str(tmp_path / "o")])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--profile default" in err and err.count("\n") == 1
