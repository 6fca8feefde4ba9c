"""The cost-to-go field holds A*'s optimal cost everywhere; descending it follows a route."""

import numpy as np
import pytest

from sos_mj.planning import astar
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.navfield import Field, cost_to_go, descend, descent_paths


def random_cost(rng, shape=(30, 40)):
    cost = np.ones(shape)
    cost[rng.random(shape) < 0.2] = np.inf
    mud = rng.random(shape) < 0.15
    cost[mud & np.isfinite(cost)] = 2.0
    return cost


@pytest.mark.parametrize("seed", range(4))
def test_field_equals_astar_cost_from_every_sampled_cell(seed):
    rng = np.random.default_rng(seed)
    cost = random_cost(rng)
    free = np.argwhere(np.isfinite(cost))
    target = tuple(free[rng.integers(len(free))])
    field = cost_to_go(cost, target, res=0.1)
    for start in free[rng.choice(len(free), 15, replace=False)]:
        _, expected = astar.astar(cost, tuple(start), target, res=0.1)
        assert field[tuple(start)] == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert np.all(np.isinf(field[~np.isfinite(cost)]))


def test_descent_lowers_the_field_and_ends_at_the_target():
    cost = np.ones((20, 20))
    cost[5:15, 10] = np.inf  # a wall to go round
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(20, 20))
    target = (10, 18)
    field = cost_to_go(cost, target, spec.res)
    starts = spec.cell_to_world(np.array([[10, 2], [3, 3], [17, 5]]))
    before = field[tuple(spec.world_to_cell(starts).T)]
    after_xy = descend(field, cost, spec, starts, steps=4)
    after = field[tuple(spec.world_to_cell(after_xy).T)]
    assert np.all(after < before)
    end = descend(field, cost, spec, starts, steps=200)
    assert np.all(spec.world_to_cell(end) == target)


def test_points_on_either_side_of_a_ridge_go_different_ways():
    """A block square on the straight line: points left and right of centre split."""
    cost = np.ones((21, 30))
    cost[6:15, 12:16] = np.inf
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(21, 30))
    field = cost_to_go(cost, (10, 28), spec.res)
    starts = spec.cell_to_world(np.array([[9, 2], [11, 2]]))
    ahead = descend(field, cost, spec, starts, steps=12)
    assert ahead[0, 1] < 0.95 and ahead[1, 1] > 1.15  # one goes south, one north


def test_descent_follows_an_optimal_route_not_the_steepest_drop():
    """In open floor towards a target 12° off the x axis, the route keeps near that line."""
    cost = np.ones((30, 80))
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(30, 80))
    field = cost_to_go(cost, (25, 75), spec.res)
    path = descent_paths(field, cost, spec, spec.cell_to_world(np.array([[10, 5]])), 70)[0]
    walked = np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))
    assert walked == pytest.approx(field[10, 5], rel=1e-9)  # it walks the optimal cost
    assert np.all(path[:, 1] <= spec.cell_to_world(np.array([25, 75]))[1] + 1e-9)


def test_unreachable_target_gives_an_infinite_field():
    cost = np.ones((5, 5))
    cost[2, 2] = np.inf
    assert np.all(np.isinf(cost_to_go(cost, (2, 2), 0.1)))


def test_ties_go_to_the_cells_nearest_the_straight_line_to_the_target():
    cost = np.ones((30, 80))
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(30, 80))
    goal_cell = (25, 75)
    field = cost_to_go(cost, goal_cell, spec.res)
    start = spec.cell_to_world(np.array([[10, 5]]))
    goal = spec.cell_to_world(np.array(goal_cell))
    path = descent_paths(field, cost, spec, start, 70, toward=goal)[0]
    line = (goal - start[0]) / np.linalg.norm(goal - start[0])
    rel = path - start[0]
    off = np.abs(rel[:, 0] * line[1] - rel[:, 1] * line[0])
    assert off.max() < spec.res  # within a cell of the line all the way
    walked = np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))
    assert walked == pytest.approx(field[10, 5], rel=1e-9)  # and still optimal


@pytest.mark.parametrize("seed", range(4))
def test_compiled_descent_is_the_numpy_reference_move_for_move(seed):
    """With and without the tie-break line, from points on, off and beside the grid."""
    from sos_mj.planning.navfield import descent_paths_reference

    rng = np.random.default_rng(seed)
    cost = random_cost(rng)
    spec = GridSpec(origin=(-2.0, -1.5), res=0.1, shape=cost.shape)
    target = (int(rng.integers(cost.shape[0])), int(rng.integers(cost.shape[1])))
    cost[target] = 1.0
    field = cost_to_go(cost, target, spec.res)
    xy = rng.uniform(-2.5, 2.5, size=(50, 2))
    toward = spec.cell_to_world(np.array(target))
    for line in (None, toward):
        reference = descent_paths_reference(field, cost, spec, xy, 25, line)
        np.testing.assert_array_equal(descent_paths(field, cost, spec, xy, 25, line), reference)


@pytest.mark.parametrize("seed", range(6))
def test_compiled_field_is_scipys_dijkstra_cell_for_cell(seed):
    from sos_mj.planning.navfield import cost_to_go_reference

    rng = np.random.default_rng(seed)
    cost = random_cost(rng, shape=(int(rng.integers(2, 50)), int(rng.integers(2, 70))))
    target = (int(rng.integers(cost.shape[0])), int(rng.integers(cost.shape[1])))
    expected = cost_to_go_reference(cost, target, 0.1)  # inf everywhere if target is blocked
    np.testing.assert_array_equal(cost_to_go(cost, target, 0.1), expected)


@pytest.mark.parametrize("seed", range(6))
def test_a_field_repaired_as_obstacles_appear_is_the_fresh_sweep_float_for_float(seed):
    """Obstacles added a few cells at a time, as the particles' LiDAR finds them (inflated
    discs, mud kept): after each update every value equals a fresh sweep's, exactly,
    cut-off cells included."""
    rng = np.random.default_rng(seed)
    ny, nx = rng.integers(20, 70, size=2)
    res = 0.1
    cost = rng.choice([1.0, 1.0, 1.0, 2.0, 1 / 0.3], size=(ny, nx))
    target = (int(rng.integers(ny)), int(rng.integers(nx)))
    field = Field(cost.copy(), astar.edge_costs(cost, res), target)
    iy, ix = np.indices((ny, nx))
    for _ in range(15):
        for cy, cx in rng.integers([0, 0], [ny, nx], size=(int(rng.integers(1, 4)), 2)):
            if (cy, cx) == target:
                continue
            disc = (iy - cy) ** 2 + (ix - cx) ** 2 <= int(rng.integers(0, 10))
            disc[target] = False
            cost[disc] = np.inf
        field.update(cost.copy(), astar.edge_costs(cost, res))
        np.testing.assert_array_equal(field.values, cost_to_go(cost, target, res))


@pytest.mark.parametrize("seed", range(6))
def test_a_sweep_until_its_cells_are_settled_is_the_whole_sweep_up_to_its_bound(seed):
    from sos_mj.planning.navfield import cost_to_go_until, unsettled_around

    rng = np.random.default_rng(seed)
    cost = random_cost(rng, shape=(40, 60))
    free = np.argwhere(np.isfinite(cost))
    target = tuple(free[rng.integers(len(free))])
    edges = astar.edge_costs(cost, 0.1)
    whole = cost_to_go(cost, target, 0.1, edges)
    starts = free[rng.choice(len(free), 3, replace=False)]
    field, bound = cost_to_go_until(edges, target, starts)
    settled = field <= bound
    np.testing.assert_array_equal(field[settled], whole[settled])  # the very floats
    assert settled[starts[:, 0], starts[:, 1]].all() or not np.isfinite(bound)
    assert (field[~settled] > bound).all() and (whole[~settled] > bound).all()
    if np.isfinite(whole[starts[:, 0], starts[:, 1]]).all():  # all reachable: stops early
        assert np.isfinite(bound) and bound == whole[starts[:, 0], starts[:, 1]].max()
    # what is left unsettled round the cells: a value above the bound on a passable cell
    missing = unsettled_around(field, cost, bound, starts)
    around = {(y + dy, x + dx) for y, x in starts for dy in (-1, 0, 1) for dx in (-1, 0, 1)}
    inside = {(y, x) for y, x in around if 0 <= y < 40 and 0 <= x < 60}
    expected = {c for c in inside if field[c] > bound and np.isfinite(cost[c])}
    assert {tuple(c) for c in missing} == expected
