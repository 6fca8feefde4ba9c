"""The UAV's pure decisions: the utility S_X and the improvement Δ_X of eq. 13."""

import numpy as np
import pytest

from sos_mj.agents.uav_decisions import (
    delta_x,
    first_unknown,
    keeps_clearance,
    last_safe_mean,
    parting_point,
    polyline_cost,
    route_ahead,
    water_near_route,
)
from sos_mj.planning.grid import GridSpec

SPEC = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(20, 40))


def test_polyline_cost_is_length_on_floor_and_length_over_ct_on_mud():
    ct = np.ones(SPEC.shape)
    ct[:, 20:] = 0.5  # mud for x >= 2 m
    line = np.column_stack([np.linspace(0.05, 3.95, 391), np.full(391, 1.0)])
    # 1.95 m of floor and 1.95 m of mud at C_t = 0.5 (midpoints decide the cell)
    assert np.isclose(polyline_cost(line, ct, SPEC), 1.95 + 1.95 / 0.5, atol=0.02)
    assert polyline_cost(line[:1], ct, SPEC) == 0.0


def test_delta_x_is_zero_for_the_same_route_and_the_saved_seconds_otherwise():
    ct = np.ones(SPEC.shape)
    straight = np.column_stack([np.linspace(0.5, 3.5, 61), np.full(61, 1.0)])
    detour = np.vstack([straight[:1], [[2.0, 1.9]], straight[-1:]])
    dense = np.vstack([np.linspace(a, b, 30) for a, b in zip(detour[:-1], detour[1:], strict=True)])
    cost_straight = polyline_cost(straight, ct, SPEC)
    assert delta_x(cost_straight, 3.0, 0.5) == np.float64(cost_straight - 3.0) / 0.5
    assert abs(delta_x(cost_straight, 3.0, 0.5)) < 1e-9
    gain = delta_x(polyline_cost(dense, ct, SPEC), 3.0, 0.5)
    assert np.isclose(gain, (2 * np.hypot(1.5, 0.9) - 3.0) / 0.5, atol=1e-6)


def test_first_unknown_searches_only_within_the_given_length():
    known = np.ones(SPEC.shape, bool)
    known[:, 30:] = False  # unmapped from x = 3 m
    line = np.array([[0.5, 1.0], [3.95, 1.0]])
    gap = first_unknown(line, known, SPEC)
    assert gap is not None and 3.0 <= gap[0] < 3.05
    assert first_unknown(line, known, SPEC, within=2.0) is None
    assert first_unknown(line, known, SPEC, within=2.6) is not None


def test_a_refinement_may_not_run_closer_to_an_obstacle_than_needed_or_than_x_star():
    rock = np.array([[2.0, 1.0]])
    route = np.array([[0.0, 0.5], [4.0, 0.5]])  # 0.5 m from the rock
    assert keeps_clearance(rock, np.array([[0.0, 0.5], [2.0, 0.7], [4.0, 0.5]]), route, 0.25)
    assert not keeps_clearance(rock, np.array([[0.0, 0.5], [2.0, 0.8], [4.0, 0.5]]), route, 0.25)
    tight = np.array([[0.0, 0.9], [4.0, 0.9]])  # X* itself only 0.1 m off
    assert keeps_clearance(rock, tight, tight, 0.25)
    assert keeps_clearance(np.zeros((0, 2)), tight, route, 0.25)


def test_the_checkpoint_is_the_last_safe_mean_before_the_first_trouble():
    """Particles that drove through unmapped water come out dry: x_c stays before the pool."""
    x = np.arange(8.0)  # the particles' mean x, one period apart
    history = [np.array([[xi, 0.0], [xi, 0.2]]) for xi in x]
    wet = {3, 4}  # periods 3 and 4 in the pool, then dry again

    def unsafe(positions):
        return int(positions[0, 0]) in wet

    np.testing.assert_allclose(last_safe_mean(history, unsafe), [2.0, 0.1])
    # a fork found later does not move x_c past the pool either
    np.testing.assert_allclose(
        last_safe_mean(history, lambda p: unsafe(p) or p[0, 0] >= 6), [2.0, 0.1]
    )
    np.testing.assert_allclose(last_safe_mean(history, lambda p: False), [7.0, 0.1])
    np.testing.assert_allclose(last_safe_mean(history, lambda p: True), [0.0, 0.1])


def test_the_papers_checkpoint_is_the_last_safe_mean_before_the_latest_trouble():
    """Sec. V-D's "last known safe position": before the latest unsafe period, so past a pool."""
    history = [np.array([[xi, 0.0], [xi, 0.2]]) for xi in np.arange(8.0)]

    def unsafe(positions):
        return int(positions[0, 0]) in {3, 4, 6}  # the pool, then a fork at period 6

    np.testing.assert_allclose(last_safe_mean(history, unsafe, "latest"), [5.0, 0.1])
    np.testing.assert_allclose(last_safe_mean(history, unsafe, "first"), [2.0, 0.1])
    np.testing.assert_allclose(last_safe_mean(history, lambda p: False, "latest"), [7.0, 0.1])
    with pytest.raises(ValueError, match="before must be one of"):
        last_safe_mean(history, unsafe, "earliest")


def test_parting_point_is_the_first_point_of_the_route_off_the_path():
    path = np.array([[0.0, 0.0], [4.0, 0.0]])
    route = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 1.0]])  # leaves at x = 1, rising 0.5 m/m
    point = parting_point(route, path, 0.25, 0.01)
    assert point[1] > 0.25 and point[0] == pytest.approx(1.5, abs=0.02)
    assert parting_point(path, path, 0.25, 0.01) is None  # the same path never parts


def test_parting_point_of_a_route_off_from_its_start_is_its_start():
    point = parting_point(np.array([[0.0, 1.0], [1.0, 1.0]]), np.array([[0.0, 0.0], [1.0, 0.0]]),
                          0.5, 0.1)  # fmt: skip
    assert np.array_equal(point, [0.0, 1.0])


def test_the_route_ahead_starts_at_the_foot_of_the_robot_on_its_nearest_leg():
    route = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    np.testing.assert_allclose(route_ahead(route, [1.0, 0.3]), [[1.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    np.testing.assert_allclose(route_ahead(route, [2.3, 1.0]), [[2.0, 1.0], [2.0, 2.0]])
    np.testing.assert_allclose(route_ahead(route, [-1.0, 0.0]), route)  # not yet at its start


def test_water_near_a_route_is_the_cells_within_reach_of_any_leg():
    route = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    water = np.array([[1.0, 0.25], [2.35, 1.0], [1.0, -0.31], [3.0, 3.0]])
    np.testing.assert_allclose(water_near_route(water, route, 0.3), water[:1])
    np.testing.assert_allclose(water_near_route(water, route, 0.4), water[:3])
    assert water_near_route(np.zeros((0, 2)), route, 0.3).shape == (0, 2)
