"""Informative layouts (``sos-mj generate --challenge``): the verdict, the search, the header.

The search tests give :func:`generate_challenge` a runner that answers from a table
instead of MuJoCo, so they are fast; the slow test measures real missions.
"""

from __future__ import annotations

import math

import pytest

from sos_mj.experiments import challenge
from sos_mj.experiments.challenge import MIN_RATIO, Verdict, generate_challenge, judge
from sos_mj.experiments.generate import generate_scenario
from sos_mj.scenario.generate import GenerationError
from sos_mj.scenario.load import load_scenario_text
from sos_mj.sim import paths


def _row(outcome: str, time_s: float) -> dict:
    return {"outcome": outcome, "mission_time_s": time_s}


class _Table:
    """A runner: the row for (model name, strategy), and a log of the tasks it was given."""

    def __init__(self, rows: dict[tuple[str, str], dict]):
        self.rows, self.tasks = rows, []

    def __call__(self, task) -> dict:
        self.tasks.append(task)
        return self.rows[task.scenario, task.strategy]


@pytest.mark.parametrize(
    ("alone", "ideal", "informative"),
    [
        (_row("reached", MIN_RATIO * 40.0), _row("reached", 40.0), True),  # at the threshold
        (_row("reached", 0.99 * MIN_RATIO * 40.0), _row("reached", 40.0), False),
        (_row("reached", 41.0), _row("reached", 40.0), False),
        (_row("hazard", 12.0), _row("reached", 40.0), True),  # drove into water
        (_row("timeout", 300.0), _row("reached", 40.0), True),
        (_row("unreachable", 80.0), _row("reached", 40.0), True),
        # no bound to compare with, or a run that says nothing: not informative
        (_row("hazard", 12.0), _row("timeout", 300.0), False),
        (_row("error", math.nan), _row("reached", 40.0), False),
    ],
)
def test_verdict_is_informative_when_ugv_alone_fails_or_is_slow_enough(alone, ideal, informative):
    verdict = Verdict(
        alone["outcome"], alone["mission_time_s"], ideal["outcome"], ideal["mission_time_s"]
    )
    assert verdict.informative is informative


def test_judge_runs_ugv_alone_and_ideal_on_the_text_with_mission_seed_0():
    text = (paths.SCENARIOS / "suite" / "env02_dead_end.xml").read_text()
    runner = _Table(
        {
            ("env02_dead_end", "ugv_alone"): _row("reached", 58.2),
            ("env02_dead_end", "ideal"): _row("reached", 31.2),
        }
    )
    verdict = judge(text, runner=runner)
    assert [(t.strategy, t.seed, t.xml) for t in runner.tasks] == [
        ("ugv_alone", 0, text),
        ("ideal", 0, text),
    ]
    assert verdict.ratio == pytest.approx(58.2 / 31.2)
    assert verdict.informative
    assert verdict.describe() == "T_alone = 58.2 s, T_ideal = 31.2 s, ratio 1.87"


def _runner_for(seeds_and_rows: dict[int, tuple[dict, dict]]) -> _Table:
    rows = {}
    for seed, (alone, ideal) in seeds_and_rows.items():
        rows[f"random_{seed}", "ugv_alone"], rows[f"random_{seed}", "ideal"] = alone, ideal
    return _Table(rows)


def test_challenge_keeps_the_first_informative_draw_and_records_it_in_the_header():
    easy = (_row("reached", 30.0), _row("reached", 29.0))
    runner = _runner_for({5: easy, 6: easy, 7: (_row("hazard", 11.5), _row("reached", 29.4))})
    found = generate_challenge(5, tries=4, runner=runner)
    assert found.seed == 7
    assert [t.scenario for t in runner.tasks] == ["random_5"] * 2 + ["random_6"] * 2 + [
        "random_7"
    ] * 2
    # the layout is the plain generator's for seed 7, byte for byte, but for two header lines
    plain = generate_scenario(7)
    added = [line for line in found.text.splitlines() if line not in plain.splitlines()]
    assert len(added) == 2
    assert found.text.replace("\n".join([""] + added), "") == plain
    assert "seed=5, tries=4): seed 7 is the first informative draw" in added[0]
    assert "UGV Alone hazard at 11.5 s, T_ideal = 29.4 s" in added[1]
    assert load_scenario_text(found.text, "x.xml").info.name == "random_7"


def test_challenge_gives_up_with_one_line_when_no_draw_is_informative():
    easy = (_row("reached", 30.0), _row("reached", 29.0))
    runner = _runner_for({1: easy, 2: easy})
    with pytest.raises(GenerationError, match=r"^no informative layout in seeds 1\.\.2 ") as err:
        generate_challenge(1, tries=2, runner=runner)
    assert "\n" not in str(err.value)
    assert len(runner.tasks) == 4


@pytest.mark.parametrize("tries", [0, -1, True, 1.5, challenge.MAX_TRIES + 1])
def test_challenge_rejects_bad_tries(tries):
    with pytest.raises(ValueError, match="tries must lie between"):
        generate_challenge(1, tries=tries, runner=_Table({}))


@pytest.mark.slow
def test_judge_measures_real_missions():
    """The suite's dead end (UGV Alone 58.7 s, Ideal 31.2 s in the README's campaign) is
    informative; its open field (27.0 s against 26.8 s) is not."""
    suite = paths.SCENARIOS / "suite"
    dead_end = judge((suite / "env02_dead_end.xml").read_text())
    assert dead_end.informative and dead_end.ratio > 1.5
    open_field = judge((suite / "env01_open_field.xml").read_text())
    assert open_field.alone_outcome == "reached" and not open_field.informative


def test_the_command_line_help_quotes_the_thresholds():
    from sos_mj import cli
    from tests.helpers import subcommands

    sub = subcommands(cli.build_parser())
    text = " ".join(sub.choices["generate"].format_help().split())
    assert f"{MIN_RATIO:g} x the Ideal" in text
    assert f"(default {challenge.DEFAULT_TRIES})" in text
