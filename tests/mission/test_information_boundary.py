"""Ground truth reaches the runner and the robots' own sensors only, never a strategy."""

import sys

import numpy as np
import pytest

from sos_mj.mission import runner
from sos_mj.mission.proposed import Proposed
from sos_mj.mission.uav_explore import UavExplore
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths
from sos_mj.sim.world import World

# who may read the world: the runner, the UAV's body (its sensors and flight command),
# and the world itself
ALLOWED = {"sos_mj.mission.runner", "sos_mj.mission.bodies", "sos_mj.sim.world"}


class WatchedWorld(World):
    """A World that fails on any read of its state made outside ALLOWED."""

    reads_from: set = set()

    def __getattribute__(self, name):
        caller = sys._getframe(1).f_globals.get("__name__", "")
        if not name.startswith("__"):
            WatchedWorld.reads_from.add(caller)
            if caller not in ALLOWED:
                raise AssertionError(f"{caller} read World.{name}")
        return super().__getattribute__(name)


@pytest.mark.parametrize("strategy", [Proposed, UavExplore], ids=lambda s: s.name)
def test_strategies_never_read_the_world(monkeypatch, strategy):
    monkeypatch.setattr(runner, "World", WatchedWorld)
    WatchedWorld.reads_from = set()
    scen = load_scenario(paths.SCENARIOS / "fig1_blocked.xml")
    result = runner.run(scen, strategy(), 0, runner.MissionConfig(timeout_s=12.0))
    assert result.outcome == "timeout"  # ran on, the UAV flying, mapping and talking
    assert "sos_mj.mission.bodies" in WatchedWorld.reads_from  # the proxy was the world
    assert result.to_json_dict()["radio"]["delivered"] > 0


def test_the_watch_catches_a_strategy_that_reads_the_world(monkeypatch):
    """The proxy is no formality: a strategy that peeks at the world fails."""
    monkeypatch.setattr(runner, "World", WatchedWorld)
    peeked = {}

    class Peeking(Proposed):
        def cycle(self, ctx):
            world = ctx.uav._world  # reaching round the body
            peeked["pose"] = world.ugv_pose()

    scen = load_scenario(paths.SCENARIOS / "fig1_blocked.xml")
    with pytest.raises(AssertionError, match="read World.ugv_pose"):
        runner.run(scen, Peeking(), 0, runner.MissionConfig(timeout_s=1.0))
    assert not peeked


def test_the_uav_plans_from_the_pose_the_ugv_reported():
    """Messages carry copies: what the UAV gets is the decoded report, equal to the UGV's
    own estimate at the time it was sent."""
    from sos_mj.agents.messages import StateReport, decode, encode

    report = StateReport(
        "ugv",
        1.5,
        np.arange(11.0),
        np.arange(10.0) / 7,
        np.array([0.5, -0.25]),
        np.array([[1.0, 2.0], [3.0, 4.0]]),
        np.random.default_rng(0).random((37, 53)) < 0.1,
    )
    got = decode(encode(report))
    assert isinstance(got, StateReport) and got is not report
    for field in ("qpos", "qvel", "command", "waypoints", "obstacles"):
        assert np.array_equal(getattr(got, field), getattr(report, field)), field
    assert (got.sender, got.time) == ("ugv", 1.5)
    assert len(encode(report)) < 8 * (11 + 10 + 2 + 4) + 37 * 53 // 8 + 64


def test_a_waypoint_message_carries_at_most_k():
    from sos_mj.agents.messages import MAX_WAYPOINTS, Waypoints

    with pytest.raises(ValueError, match=f"at most {MAX_WAYPOINTS} waypoints"):
        Waypoints("uav", 0.0, np.zeros((MAX_WAYPOINTS + 1, 2)))
