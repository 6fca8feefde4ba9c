import itertools

import numpy as np
import pytest

from sos_mj.planning.mppi import (
    MPPIParams,
    WaypointCost,
    horizon_mask,
    importance_weights,
    mppi_step,
    refine_waypoints,
)

HAZARD_CENTRE, HAZARD_RADIUS = np.array([5.0, 0.9]), 0.8


def make_line_rollout(seed: int, steps: int = 40, noise: float = 0.05):
    """Toy UGV: piecewise-linear run through the waypoints plus Gaussian jitter."""
    jitter = np.random.default_rng(seed)

    def rollout(perturbed: np.ndarray) -> np.ndarray:
        m = perturbed.shape[1]
        s = np.linspace(0.0, m - 1, steps + 1)[1:]
        i0 = np.minimum(np.floor(s).astype(int), m - 2)
        frac = (s - i0)[None, :, None]
        line = perturbed[:, i0] * (1.0 - frac) + perturbed[:, i0 + 1] * frac
        return line + jitter.normal(0.0, noise, line.shape)

    return rollout


def in_hazard(xy: np.ndarray) -> np.ndarray:
    return np.linalg.norm(xy - HAZARD_CENTRE, axis=-1) < HAZARD_RADIUS


def nowhere(xy: np.ndarray) -> np.ndarray:
    return np.zeros(np.shape(xy)[:-1], dtype=bool)


def free_floor(xy: np.ndarray) -> np.ndarray:
    return np.ones(np.shape(xy)[:-1])


def hazard_cost() -> WaypointCost:
    return WaypointCost(occupied=nowhere, hazard=in_hazard, ct=free_floor)


def fraction_entering_hazard(waypoints, movable, sigma, seed) -> float:
    rng = np.random.default_rng(seed)
    noise = rng.normal(0.0, sigma, (4000, *waypoints.shape)) * movable[None, :, None]
    trajectories = make_line_rollout(seed + 1)(waypoints[None] + noise)
    return float(in_hazard(trajectories).any(axis=1).mean())


def test_refinement_moves_waypoints_away_from_a_hazard():
    # The straight path passes 0.1 m from a pool: perturbed runs often enter it.
    waypoints = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]])
    movable = np.array([False, True, False])
    params = MPPIParams(n_samples=128, sigma=0.3, n_iter=10)
    refined = refine_waypoints(
        waypoints,
        make_line_rollout(0),
        hazard_cost(),
        params,
        np.random.default_rng(0),
        movable=movable,
    )
    before = fraction_entering_hazard(waypoints, movable, params.sigma, seed=5)
    after = fraction_entering_hazard(refined, movable, params.sigma, seed=5)
    assert before > 0.2
    assert after < 0.25 * before
    assert refined[1, 1] < waypoints[1, 1]  # pushed to the side away from the pool
    np.testing.assert_array_equal(refined[[0, 2]], waypoints[[0, 2]])


def test_expected_cost_does_not_increase_on_a_convex_toy():
    target = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 4.0]])
    start = target + np.array([[0.0, 0.0], [2.0, -2.0], [-2.0, 2.0], [1.5, 1.5]])

    def rollout(perturbed):  # the trajectory is the waypoints themselves
        return perturbed

    def quadratic(trajectories, perturbed):
        return ((trajectories - target) ** 2).sum(axis=(1, 2))

    params = MPPIParams(n_samples=64, lam=1.0, sigma=0.3)
    movable = np.arange(4) > 0
    cost_of_mean, mean_sample_cost = [], []
    for seed in range(16):
        rng = np.random.default_rng(seed)
        x, own, sampled = start.copy(), [quadratic(start[None], None)[0]], []
        for _ in range(12):
            step = mppi_step(x, movable, rollout, quadratic, params, rng)
            x = step.waypoints
            own.append(quadratic(x[None], None)[0])
            sampled.append(step.costs.mean())
        cost_of_mean.append(own)
        mean_sample_cost.append(sampled)
    # Averaged over seeds, J(X_k) and the sampled estimate of E[J(X_k + E)] both fall.
    assert (np.diff(np.mean(cost_of_mean, axis=0)) < 0.0).all()
    assert (np.diff(np.mean(mean_sample_cost, axis=0)) < 0.0).all()
    assert np.mean(cost_of_mean, axis=0)[-1] < 0.1 * cost_of_mean[0][0]


def test_same_seed_gives_identical_result():
    waypoints = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]])
    params = MPPIParams(n_samples=32, n_iter=3)

    def run(seed):
        return refine_waypoints(
            waypoints, make_line_rollout(99), hazard_cost(), params, np.random.default_rng(seed)
        )

    np.testing.assert_array_equal(run(1), run(1))
    assert not np.array_equal(run(1), run(2))


def test_default_mask_keeps_the_first_waypoint():
    waypoints = np.array([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]])
    params = MPPIParams(n_samples=32, n_iter=3)
    refined = refine_waypoints(
        waypoints, make_line_rollout(0), hazard_cost(), params, np.random.default_rng(0)
    )
    np.testing.assert_array_equal(refined[0], waypoints[0])
    assert not np.array_equal(refined[1:], waypoints[1:])


def test_time_budget_stops_iterating():
    ticks = itertools.count()
    calls = []

    def rollout(perturbed):
        calls.append(1)
        return perturbed

    def zero_cost(trajectories, perturbed):
        return np.zeros(len(perturbed))

    waypoints = np.zeros((3, 2))
    params = MPPIParams(n_samples=4, n_iter=50)
    # The fake clock advances one "second" per reading: 0 at the start, then one
    # reading before each iteration. Iterations start at elapsed 1 and 2; at 3 the
    # budget is spent.
    refine_waypoints(
        waypoints,
        rollout,
        zero_cost,
        params,
        np.random.default_rng(0),
        time_budget_s=3.0,
        clock=lambda: float(next(ticks)),
    )
    assert len(calls) == 2
    calls.clear()
    unchanged = refine_waypoints(
        waypoints, rollout, zero_cost, params, np.random.default_rng(0), time_budget_s=0.0
    )
    assert calls == [] and np.array_equal(unchanged, waypoints)


def test_waypoint_cost_follows_eq_17_to_21():
    def occupied(xy):
        return xy[..., 0] > 9.0

    def ct(xy):
        return np.where(xy[..., 1] < -1.0, 0.5, 1.0)

    cost = WaypointCost(
        occupied=occupied,
        hazard=in_hazard,
        ct=ct,
        alpha_f=2.0,
        alpha_o=100.0,
        alpha_r=3.0,
        delta_h=50.0,
    )
    trajectories = np.array(
        [
            [[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]],  # free floor, ends 1 m short
            [[5.0, 0.9], [1.0, -2.0], [9.5, 0.0]],  # hazard, mud, then an obstacle
        ]
    )
    waypoints = np.array([[[0.0, 0.0], [4.0, 0.0]], [[0.0, 0.0], [9.5, 0.0]]])
    expected = [
        2.0 * 1.0,
        2.0 * 0.0 + 100.0 * 1 + 3.0 * (50.0 + 1.0 / 0.5 + 0.0),
    ]
    np.testing.assert_allclose(cost(trajectories, waypoints), expected)


def test_a_rollout_that_is_not_finite_costs_inf_and_the_others_what_they_did():
    cost = WaypointCost(occupied=nowhere, hazard=in_hazard, ct=free_floor)
    trajectories = np.array(
        [[[1.0, 0.0], [2.0, 0.0]], [[1.0, 0.0], [np.nan, np.nan]], [[0.5, 0.2], [1.5, 0.1]]]
    )
    waypoints = np.repeat(np.array([[[0.0, 0.0], [3.0, 0.0]]]), 3, axis=0)
    costs = cost(trajectories, waypoints)
    assert costs[1] == np.inf
    sound = cost(trajectories[[0, 2]], waypoints[[0, 2]])
    assert costs[[0, 2]].tolist() == sound.tolist() and np.isfinite(sound).all()


def test_from_params_copies_the_weights():
    params = MPPIParams(alpha_f=2.0, alpha_o=3.0, alpha_r=4.0, delta_h=5.0)
    cost = WaypointCost.from_params(nowhere, in_hazard, free_floor, params)
    assert (cost.alpha_f, cost.alpha_o, cost.alpha_r, cost.delta_h) == (2.0, 3.0, 4.0, 5.0)


def test_importance_weights():
    w = importance_weights(np.array([1.0, 2.0, np.inf, np.nan]), lam=1.0)
    np.testing.assert_allclose(w, [1.0, np.exp(-1.0), 0.0, 0.0] / (1.0 + np.exp(-1.0)))
    # Huge costs must not underflow to all-zero weights.
    assert importance_weights(np.array([1e6, 1e6 + 1.0]), lam=0.01).sum() == pytest.approx(1.0)
    assert not importance_weights(np.array([np.inf, np.nan]), lam=1.0).any()


def test_no_finite_cost_leaves_waypoints_unchanged():
    waypoints = np.array([[0.0, 0.0], [1.0, 1.0]])
    step = mppi_step(
        waypoints,
        np.array([False, True]),
        lambda p: p,
        lambda t, p: np.full(len(p), np.inf),
        MPPIParams(n_samples=8),
        np.random.default_rng(0),
    )
    np.testing.assert_array_equal(step.waypoints, waypoints)


def test_horizon_mask_includes_the_first_waypoint_beyond_reach():
    waypoints = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [6.0, 0.0], [10.0, 0.0]])
    # Distances to waypoints 0..3: 0, 1, 3, 6. With reach 2.5 the UGV heads for
    # waypoint 2 (leg from 1 m) within the horizon, not for waypoint 3 (leg from 3 m).
    np.testing.assert_array_equal(horizon_mask(waypoints, 2.5), [False, True, True, False, False])


def test_params_validation():
    with pytest.raises(ValueError):
        MPPIParams(lam=0.0)
    with pytest.raises(ValueError):
        MPPIParams(n_samples=0)
