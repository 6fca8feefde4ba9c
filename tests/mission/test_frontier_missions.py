"""Whole missions with the UGV navigating as the paper's does (UgvParams.navigation "frontier")."""

import pytest

from sos_mj.agents.ugv import UgvParams
from sos_mj.mission.runner import MissionConfig, run
from sos_mj.mission.strategies import STRATEGIES, UgvAlone
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths, rosbot

FRONTIER = MissionConfig(ugv=UgvParams(radius=rosbot.RADIUS, navigation="frontier"))


def test_the_frontier_ugv_alone_reaches_the_goal_behind_the_dead_end():
    result = run(load_scenario(paths.SCENARIOS / "fig1_blocked.xml"), UgvAlone(), 0, FRONTIER)
    assert result.outcome == "reached" and result.hazard_entries == 0
    assert result.config["mission"]["ugv"]["navigation"] == "frontier"


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["fig1_blocked", "fig10_hazard"])
def test_proposed_with_a_frontier_ugv_reaches_the_goal_dry(scenario):
    result = run(
        load_scenario(paths.SCENARIOS / f"{scenario}.xml"), STRATEGIES["proposed"](), 0, FRONTIER
    )
    assert result.outcome == "reached" and result.hazard_entries == 0
