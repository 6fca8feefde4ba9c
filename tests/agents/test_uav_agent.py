"""The UAV agent's state bookkeeping, with stand-ins for its body and its particles."""

import numpy as np

from sos_mj.agents.messages import StateReport
from sos_mj.agents.uav import Fork, MissionBrief, Phase, UavAgent, UavParams
from sos_mj.agents.ugv import UgvParams
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.semantics import ScenarioInfo

SPEC = GridSpec(origin=(-2.0, -1.0), res=0.1, shape=(20, 40))


class Particles:
    """Four particles standing still at the start; counts the replays asked of it."""

    waypoints = None

    def __init__(self):
        self.history, self.times, self.replays = [np.zeros((4, 2))], [0.0], 0

    def set_belief(self, occupied, ct):
        return np.zeros(occupied.shape, dtype=bool)

    def reseed(self, *args, **kwargs):
        pass

    def replay(self, until):
        self.replays += 1


def agent() -> UavAgent:
    info = ScenarioInfo(name="a", bounds=(-2.0, 2.0, -1.0, 1.0), start=(-1.5, 0, 0), goal=(1.5, 0))
    brief = MissionBrief(info, SPEC, UgvParams(), 10.0, 0.2, 1.0)
    report = StateReport("ugv", 0.0, np.zeros(11), np.zeros(10), np.zeros(2), np.zeros((0, 2)),
                         np.zeros(SPEC.shape, dtype=bool))  # fmt: skip
    return UavAgent(brief, UavParams(), None, Particles(), None, None, lambda *a: None, {}, report)


def test_a_replay_forgets_the_hazard_and_the_fork_of_the_prediction_it_replaced():
    """Their x_c belonged to the old prediction: the new one is checked afresh."""
    uav = agent()
    uav.phase, uav.fork, uav.checkpoint = Phase.CHECK_ROUTE, Fork.SPLIT, np.array([0.5, 0.5])
    uav._forget_trouble()
    assert uav.phase is Phase.FOLLOW and uav.fork is Fork.NONE


def test_a_replay_leaves_a_meeting_under_way_alone():
    uav = agent()
    uav.phase = Phase.RENDEZVOUS
    uav._forget_trouble()
    assert uav.phase is Phase.RENDEZVOUS
