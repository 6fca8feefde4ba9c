"""The Proposed strategy and the UAV Explore baseline on the paper's scenarios."""

import numpy as np
import pytest

from sos_mj.mission import runner
from sos_mj.mission.uav import Proposed, Radio, UavExplore
from sos_mj.sim import paths, scenario


def mission(name, strategy, seed=0):
    scen = scenario.load_scenario(paths.SCENARIOS / f"{name}.xml")
    return runner.run(scen, strategy, seed), strategy


@pytest.fixture(scope="module")
def fig1():
    from sos_mj.mission.strategies import Ideal, UgvAlone

    proposed, strat = mission("fig1_blocked", Proposed())
    return {
        "proposed": proposed,
        "strategy": strat,
        "ugv_alone": mission("fig1_blocked", UgvAlone())[0],
        "ideal": mission("fig1_blocked", Ideal())[0],
        "uav_explore": mission("fig1_blocked", UavExplore())[0],
    }


def test_fig1_proposed_is_at_most_75_percent_of_ugv_alone_and_no_faster_than_ideal(fig1):
    p, alone, ideal = fig1["proposed"], fig1["ugv_alone"], fig1["ideal"]
    assert p.outcome == "reached" and p.hazard_entries == 0
    assert p.mission_time_s <= 0.75 * alone.mission_time_s
    assert p.mission_time_s >= ideal.mission_time_s


def test_fig1_self_trigger_fires_after_the_peak_of_delta_x(fig1):
    p = fig1["proposed"]
    kinds = [e.kind for e in p.events]
    assert "self_trigger" in kinds and p.reroutes >= 1
    series = p.series["delta_x"]
    fired = next(e.t for e in p.events if e.kind == "self_trigger")
    before = series[series[:, 0] <= fired + 1e-9]
    assert before[:, 1].max() > 2.0  # δ_X
    assert before[-1, 1] < before[:, 1].max()  # it fired on the way down (eq. 15)
    assert "delta_x" in p.to_json_dict() and "uav_trajectory" in p.to_json_dict()


def test_fig1_proposed_beats_uav_explore(fig1):
    explore = fig1["uav_explore"]
    assert explore.outcome == "reached"
    assert fig1["proposed"].mission_time_s < explore.mission_time_s
    delivered = next(e.t for e in explore.events if e.kind == "delivery")
    moved = explore.trajectory[
        np.linalg.norm(explore.trajectory[:, 1:3] - explore.trajectory[0, 1:3], axis=1) > 0.05
    ]
    assert moved[0, 0] >= delivered  # the UGV waited for the route


def test_no_message_crosses_farther_than_r_c(fig1):
    uav = fig1["strategy"].uav
    assert uav.radio.log, "something was delivered"
    assert all(distance <= uav.p.uav.comm_radius for _, _, distance in uav.radio.log)


def test_radio_refuses_beyond_r_c():
    radio = Radio(1.0)
    assert not radio.send(0.0, "waypoints", np.zeros(2), np.array([1.01, 0.0]))
    assert radio.send(0.0, "waypoints", np.zeros(2), np.array([0.99, 0.0]))
    assert len(radio.log) == 1


@pytest.mark.parametrize("seed", [0])
def test_fig10_hazard_is_predicted_and_the_ugv_is_rerouted_dry(seed):
    result, _ = mission("fig10_hazard", Proposed(), seed)
    kinds = [e.kind for e in result.events]
    assert "hazard_predicted" in kinds and result.reroutes >= 1
    assert result.outcome == "reached" and result.hazard_entries == 0
    first_hazard = next(e.t for e in result.events if e.kind == "hazard_predicted")
    first_reroute = next(e.t for e in result.events if e.kind == "waypoints")
    assert first_hazard < first_reroute


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(1, 10))
def test_fig10_never_enters_water_over_seeds(seed):
    result, _ = mission("fig10_hazard", Proposed(), seed)
    assert result.hazard_entries == 0 and result.outcome == "reached"


@pytest.mark.slow
def test_fork_split_is_detected_before_the_ugv_reaches_the_fork():
    result, _ = mission("fork", Proposed())
    split = next(e.t for e in result.events if e.kind == "particle_split")
    traj = result.trajectory
    at_fork = traj[np.argmax(traj[:, 1] >= -1.0 - 0.3), 0]  # block's west face less a margin
    assert split < at_fork
    assert result.outcome == "reached" and result.hazard_entries == 0


def test_proposed_same_seed_same_json_apart_from_wall_time():
    """Particles, MPPI, triggers and replays draw only on the mission's seed."""
    runs = [mission("fig10_hazard", Proposed(), seed=4)[0].to_json_dict() for _ in range(2)]
    for d in runs:
        del d["wall_time_s"], d["realtime_factor"]
    assert runs[0] == runs[1]
