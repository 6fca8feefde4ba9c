"""The UGV's closed loop as the particles run it: the waypoint-dropping rule of the UGV."""

import numpy as np

from sos_mj.agents.particle_policy import ParticlePolicy
from sos_mj.planning.grid import GridSpec

SPEC = GridSpec(origin=(-5.0, -5.0), res=0.1, shape=(100, 100))
GOAL = np.array([4.0, 0.0])


def policy_with_waypoints():
    policy = ParticlePolicy(
        SPEC, np.zeros(SPEC.shape, bool), GOAL, np.array([[0.0, 2.0], [2.0, 2.0], GOAL])
    )
    xy = np.array([[-2.0, 0.0], [-2.0, 0.5], [0.1, 2.0]])  # two head for (0, 2), one for (2, 2)
    policy(np.column_stack([xy, np.zeros(3)]))
    return policy, xy


def test_an_obstacle_across_the_waypoint_path_sends_the_particles_to_the_goal():
    policy, xy = policy_with_waypoints()
    assert policy._targets(xy).tolist() == [0, 0, 1]
    policy.sense(np.array([[1.5, 2.02]]), xy)  # on the leg (0, 2) -> (2, 2)
    assert policy._targets(xy).tolist() == [-1, -1, -1]


def test_an_obstacle_off_the_path_or_on_the_leg_into_the_goal_changes_nothing():
    policy, xy = policy_with_waypoints()
    policy.sense(np.array([[0.0, -3.0], [3.0, 1.0]]), xy)  # far; on the leg (2, 2) -> x_d
    assert policy._targets(xy).tolist() == [0, 0, 1]
    policy.sense(np.array([[-1.8, 0.65]]), xy)  # on the second particle's own leg only
    assert policy._targets(xy).tolist() == [0, -1, 1]
