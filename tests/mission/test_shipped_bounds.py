"""The paper's liveness and safety claims on every shipped scenario (slow: about 15 min).

T*_f ≤ T_f ≤ T̂_f (eq. 2; 3 % tolerance for noise, a failed UGV Alone counts as ∞),
T_f < UAV Explore, and zero hazard entries for Proposed.
"""

import math

import pytest

from sos_mj.experiments.run import run_mission
from sos_mj.sim import paths

SHIPPED = sorted(paths.SCENARIOS.glob("*.xml")) + sorted(paths.SCENARIOS.glob("suite/*.xml"))


def time_of(result) -> float:
    return result.mission_time_s if result.outcome == "reached" else math.inf


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_ideal_le_proposed_le_ugv_alone_and_proposed_beats_uav_explore(path):
    runs = {
        s: run_mission(path, s, seed=0) for s in ("proposed", "ugv_alone", "ideal", "uav_explore")
    }
    proposed = runs["proposed"]
    assert proposed.hazard_entries == 0 and proposed.outcome == "reached"
    t_f, t_alone, t_ideal = time_of(proposed), time_of(runs["ugv_alone"]), time_of(runs["ideal"])
    assert t_ideal <= t_f * 1.03
    assert t_f <= t_alone * 1.03
    assert t_f < time_of(runs["uav_explore"])
