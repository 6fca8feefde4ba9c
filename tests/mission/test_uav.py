"""The Proposed strategy and the UAV Explore baseline on the paper's scenarios."""

import numpy as np
import pytest

from sos_mj.agents.messages import Waypoints
from sos_mj.agents.uav import UavParams
from sos_mj.mission import runner
from sos_mj.mission.proposed import Proposed, ProposedParams
from sos_mj.mission.radio import Radio, RadioParams
from sos_mj.mission.uav_explore import UavExplore
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths


def _msg(t=0.0):
    return Waypoints("uav", float(t), np.zeros((1, 2)))


def mission(name, strategy, seed=0):
    scen = load_scenario(paths.SCENARIOS / f"{name}.xml")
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


def test_fig1_self_trigger_fires_after_the_peak_of_delta_x():
    """With the self trigger alone (the default's turn-off trigger fires first on fig1)."""
    p = mission("fig1_blocked", Proposed(ProposedParams(uav=UavParams(reroute_trigger="none"))))[0]
    kinds = [e.kind for e in p.events]
    assert "self_trigger" in kinds and p.reroutes >= 1
    series = p.series["delta_x"]
    fired = next(e.t for e in p.events if e.kind == "self_trigger")
    before = series[series[:, 0] <= fired + 1e-9]
    assert before[:, 1].max() > 2.0  # δ_X
    assert before[-1, 1] < before[:, 1].max()  # it fired on the way down (eq. 15)
    assert "delta_x" in p.to_json_dict() and "uav_trajectory" in p.to_json_dict()


def test_fig1_turn_off_trigger_meets_the_ugv_before_the_pocket(fig1):
    """The default asks for the route when x_r nears where X* leaves the predicted path into
    the pocket: the first meeting comes sooner than the self trigger's at Δ_X's peak."""
    p = fig1["proposed"]
    first = next(e for e in p.events if e.kind in ("self_trigger", "event_trigger"))
    assert first.kind == "event_trigger" and "parts from X̂" in first.detail
    delivered = next(e.t for e in p.events if e.kind == "delivery")
    ugv_x = np.interp(delivered, p.trajectory[:, 0], p.trajectory[:, 1])
    assert ugv_x < -2.6  # the pocket's side walls begin at x = -2.6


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
    sent = fig1["proposed"].transmissions
    delivered = [m for m in sent if m.fate == "delivered"]
    assert {m.type for m in delivered} == {"state_report", "waypoints"}
    assert all(m.distance <= runner.MissionConfig().comm_radius for m in delivered)
    assert all(m.distance > 1.0 for m in sent if m.fate == "out_of_range")
    radio = fig1["proposed"].to_json_dict()["radio"]
    assert radio["sent"] == len(sent) == radio["delivered"] + radio["lost"] + radio["out_of_range"]
    assert radio["bytes"] == sum(m.size for m in delivered) > 0


def test_radio_refuses_beyond_r_c():
    radio = Radio(RadioParams(1.0))
    assert not radio.send(_msg(), "ugv", np.zeros(2), np.array([1.01, 0.0]))
    assert radio.send(_msg(), "ugv", np.zeros(2), np.array([0.99, 0.0]))
    assert [m.fate for m in radio.log] == ["out_of_range", "delivered"]
    (got,) = radio.receive("ugv", 0.0)
    assert isinstance(got, Waypoints) and got.sender == "uav"
    assert radio.receive("ugv", 0.0) == []


def test_a_late_radio_holds_messages_for_its_latency():
    radio = Radio(RadioParams(1.0, latency=0.5))
    assert radio.send(_msg(1.0), "ugv", np.zeros(2), np.zeros(2))
    assert radio.receive("ugv", 1.4) == []
    assert len(radio.receive("ugv", 1.5)) == 1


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


# ---------------------------------------------------------------------------------------------
# Faults: a lossy radio, a lost UAV


def test_a_lossy_radio_loses_that_share_of_messages_from_its_own_generator():
    sends = []
    for _ in range(2):
        radio = Radio(RadioParams(1.0, 0.3), np.random.default_rng(7))
        sends.append(
            [radio.send(_msg(t), "ugv", np.zeros(2), np.array([0.5, 0.0])) for t in range(5000)]
        )
        assert radio.stats()["lost"] + radio.stats()["delivered"] == 5000
    assert sends[0] == sends[1]  # the same generator, the same losses
    assert 0.28 < 1 - np.mean(sends[0]) < 0.32
    # out of range is no draw and no loss: nothing arrives
    rng = np.random.default_rng(7)
    state = rng.bit_generator.state
    radio = Radio(RadioParams(1.0, 0.3), rng)
    assert not radio.send(_msg(), "ugv", np.zeros(2), np.array([2.0, 0.0]))
    assert radio.stats()["lost"] == 0 and rng.bit_generator.state == state


def test_a_perfect_radio_draws_nothing():
    rng = np.random.default_rng(3)
    state = rng.bit_generator.state
    radio = Radio(RadioParams(1.0, 0.0), rng)
    assert all(radio.send(_msg(), "ugv", np.zeros(2), np.zeros(2)) for _ in range(10))
    assert rng.bit_generator.state == state


@pytest.mark.parametrize("loss", [1.01, -0.1, float("nan")])
def test_radio_loss_outside_0_1_is_refused(loss):
    with pytest.raises(ValueError, match="radio_loss must lie in"):
        RadioParams(1.0, loss)
    with pytest.raises(ValueError, match="radio_loss must lie in"):
        runner.MissionConfig(radio_loss=loss)


def test_a_radio_that_loses_everything_leaves_the_ugv_as_ugv_alone_leaves_it():
    from sos_mj.mission.strategies import UgvAlone

    scen = load_scenario(paths.SCENARIOS / "fig10_hazard.xml")
    alone = runner.run(scen, UgvAlone(), 0)
    deaf = runner.run(scen, Proposed(), 0, runner.MissionConfig(radio_loss=1.0))
    assert (deaf.outcome, deaf.mission_time_s) == (alone.outcome, alone.mission_time_s)
    assert deaf.hazard_entries == alone.hazard_entries and deaf.reroutes == 0
    radio = deaf.to_json_dict()["radio"]
    assert radio["delivered"] == 0 and radio["lost"] > 0
    # the lossless run on the same seed is rerouted: the UAV's help is what the radio carries
    assert alone.outcome == "hazard"


def test_proposed_stays_dry_when_most_messages_are_lost():
    # fig10: the pool lies across the straight line; the rendezvous that saves the UGV has to
    # get through a radio that loses 80 % of the messages
    config = runner.MissionConfig(radio_loss=0.8)
    scen = load_scenario(paths.SCENARIOS / "fig10_hazard.xml")
    strategy = Proposed()
    result = runner.run(scen, strategy, 0, config)
    assert result.outcome == "reached" and result.hazard_entries == 0, result.summary()
    lost = [m for m in result.transmissions if m.fate == "lost"]
    assert lost, "some messages should have been lost"
    assert result.to_json_dict()["radio_loss"] == 0.8
    assert result.to_json_dict()["radio"]["lost"] == len(lost)
    deliveries = [e for e in result.events if e.kind == "delivery"]
    assert deliveries


def test_a_uav_lost_early_leaves_the_ugv_to_finish_on_its_own():
    # the open field: UGV Alone reaches the goal, so the UGV must reach it too (the slow
    # sweep below does every shipped scenario, fig1's dead end included)
    config = runner.MissionConfig(uav_fail_at=2.0)
    for strategy in (Proposed(), UavExplore()):  # UAV Explore's UGV must stop waiting
        scen = load_scenario(paths.SCENARIOS / "suite" / "env01_open_field.xml")
        result = runner.run(scen, strategy, 0, config)
        assert result.outcome == "reached" and result.hazard_entries == 0, result.summary()
        lost = [e for e in result.events if e.kind == "uav_lost"]
        assert len(lost) == 1 and lost[0].t == pytest.approx(2.0)
        assert not [e for e in result.events if e.kind == "delivery"]
        assert result.to_json_dict()["uav_fail_at"] == 2.0
        # after the loss the UAV holds where it was and sends nothing (the UGV, which cannot
        # know, goes on reporting its state)
        assert all(m.sender == "ugv" for m in result.transmissions)


SHIPPED = sorted(paths.SCENARIOS.glob("*.xml")) + sorted(paths.SCENARIOS.glob("suite/*.xml"))


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_proposed_never_enters_water_with_radio_loss_over_10_seeds(path):
    scen = load_scenario(path)
    config = runner.MissionConfig(radio_loss=0.3)
    for seed in range(10):
        result = runner.run(scen, Proposed(), seed, config)
        assert result.hazard_entries == 0, result.summary()


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
@pytest.mark.parametrize("fail_at", [0.0, 5.0, 15.0])
def test_with_a_lost_uav_the_ugv_reaches_wherever_ugv_alone_does(path, fail_at):
    from sos_mj.mission.strategies import UgvAlone

    scen = load_scenario(path)
    if runner.run(scen, UgvAlone(), 0).outcome != "reached":
        pytest.skip("UGV Alone does not reach the goal here")
    result = runner.run(scen, Proposed(), 0, runner.MissionConfig(uav_fail_at=fail_at))
    assert result.outcome == "reached", result.summary()


@pytest.mark.parametrize("choice, passes", [("near", False), ("route_end", True)])
def test_the_uav_param_particle_waypoints_reaches_the_particle_policy(choice, passes):
    strategy = Proposed(ProposedParams(uav=UavParams(particle_waypoints=choice)))
    config = runner.MissionConfig(timeout_s=1.0)
    runner.run(load_scenario(paths.SCENARIOS / "fork.xml"), strategy, 0, config)
    assert strategy.predictor.pass_at_route_end is passes
    assert strategy.predictor.policy.pass_at_route_end is passes
