"""On 30 × 20 m arenas Proposed stays dry and no slower than UGV Alone (slow: a few minutes)."""

import math

import pytest

from sos_mj.experiments.run import run_mission
from sos_mj.sim import paths

LARGE = sorted((paths.SCENARIOS / "large").glob("*.xml"))


def time_of(result) -> float:
    return result.mission_time_s if result.outcome == "reached" else math.inf


def test_there_are_large_arenas():
    assert len(LARGE) >= 3


@pytest.mark.slow
@pytest.mark.parametrize("path", LARGE, ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [0, 1])
def test_proposed_is_dry_and_within_3_percent_of_ugv_alone_or_better(path, seed):
    proposed = run_mission(path, "proposed", seed=seed)
    alone = run_mission(path, "ugv_alone", seed=seed)
    assert proposed.hazard_entries == 0 and proposed.outcome == "reached", proposed.summary()
    assert time_of(proposed) <= time_of(alone) * 1.03, (proposed.summary(), alone.summary())
