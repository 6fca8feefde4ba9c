import math

import numpy as np
import pytest

from sos_mj.planning.rendezvous import rendezvous_point


def random_trajectory(rng: np.random.Generator, n: int, t0: float):
    steps = rng.normal(0.0, 0.3, size=(n, 2)) + [0.2, 0.0]
    xy = rng.uniform(-2.0, 2.0, 2) + np.cumsum(steps, axis=0)
    t = t0 + np.cumsum(rng.uniform(0.05, 0.2, n))
    return xy, t


def brute_force(uav, speed, xy, t, t_now):
    for k in range(len(xy)):
        flight = math.dist(uav, xy[k]) / speed
        if t_now + flight <= t[k]:
            return k, True
    return len(xy) - 1, False


@pytest.mark.parametrize("seed", range(20))
def test_matches_brute_force_search_on_random_trajectories(seed):
    rng = np.random.default_rng(seed)
    t_now = rng.uniform(0.0, 50.0)
    # Start the trajectory a little in the past so early points cannot qualify.
    xy, t = random_trajectory(rng, int(rng.integers(1, 80)), t_now - 0.5)
    uav = rng.uniform(-6.0, 12.0, 2)
    speed = rng.uniform(0.3, 3.0)
    result = rendezvous_point(uav, speed, xy, t, t_now)
    k, reachable = brute_force(uav.tolist(), speed, xy.tolist(), t.tolist(), t_now)
    assert (result.index, result.reachable) == (k, reachable)
    np.testing.assert_array_equal(result.point, xy[k])
    assert result.time == t[k]


def test_seeds_cover_both_outcomes():
    outcomes = set()
    for seed in range(20):
        rng = np.random.default_rng(seed)
        t_now = rng.uniform(0.0, 50.0)
        xy, t = random_trajectory(rng, int(rng.integers(1, 80)), t_now - 0.5)
        uav = rng.uniform(-6.0, 12.0, 2)
        outcomes.add(rendezvous_point(uav, rng.uniform(0.3, 3.0), xy, t, t_now).reachable)
    assert outcomes == {True, False}


def test_uav_already_at_the_ugv_meets_it_at_the_first_point():
    xy = np.array([[1.0, 2.0], [1.5, 2.0], [2.0, 2.0]])
    t = np.array([10.0, 11.0, 12.0])
    result = rendezvous_point(xy[0], 2.0, xy, t, t_now=10.0)
    assert result.index == 0 and result.reachable
    assert result.uav_arrival == 10.0


def test_unreachable_trajectory_falls_back_to_its_last_point():
    xy = np.array([[0.0, 0.0], [1.0, 0.0]])
    t = np.array([1.0, 2.0])
    result = rendezvous_point(np.array([100.0, 0.0]), 1.0, xy, t, t_now=0.0)
    assert result.index == 1 and not result.reachable
    assert result.uav_arrival == pytest.approx(99.0)


def test_meeting_on_a_straight_road():
    # UGV at 1 m/s along x from the origin, UAV at 3 m/s from (10, 0): they close at
    # 4 m/s, so they meet near x = 2.5 at t = 2.5 s; the first sample at or after it.
    t = np.arange(0.0, 10.0, 0.1)
    xy = np.stack([t, np.zeros_like(t)], axis=1)
    result = rendezvous_point(np.array([10.0, 0.0]), 3.0, xy, t, t_now=0.0)
    assert result.time == pytest.approx(2.5, abs=0.1 + 1e-9)
    assert result.uav_arrival <= result.time


def test_rejects_bad_inputs():
    with pytest.raises(ValueError):
        rendezvous_point(np.zeros(2), 1.0, np.empty((0, 2)), np.empty(0), 0.0)
    with pytest.raises(ValueError):
        rendezvous_point(np.zeros(2), 0.0, np.zeros((1, 2)), np.zeros(1), 0.0)
