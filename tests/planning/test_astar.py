import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from sos_mj.planning.astar import astar, plan, snap_to_passable
from sos_mj.planning.grid import GridSpec


def random_cost_map(rng: np.random.Generator, ny: int, nx: int) -> np.ndarray:
    """Free floor with mud of two C_t values and about 25 % impassable cells."""
    cost = np.ones((ny, nx))
    u = rng.random((ny, nx))
    cost[u < 0.15] = 1.0 / 0.5
    cost[(u >= 0.15) & (u < 0.25)] = 1.0 / 0.3
    cost[u > 0.75] = np.inf
    return cost


def dijkstra_reference(cost: np.ndarray, res: float, start, goal) -> float:
    """Same 8-connected, no-corner-cutting graph, built edge by edge."""
    ny, nx = cost.shape
    rows, cols, weights = [], [], []
    for iy in range(ny):
        for ix in range(nx):
            if not np.isfinite(cost[iy, ix]):
                continue
            for diy in (-1, 0, 1):
                for dix in (-1, 0, 1):
                    jy, jx = iy + diy, ix + dix
                    if (diy, dix) == (0, 0) or not (0 <= jy < ny and 0 <= jx < nx):
                        continue
                    if not np.isfinite(cost[jy, jx]):
                        continue
                    if (
                        diy
                        and dix
                        and not (np.isfinite(cost[iy, jx]) and np.isfinite(cost[jy, ix]))
                    ):
                        continue
                    length = res * np.hypot(diy, dix)
                    rows.append(iy * nx + ix)
                    cols.append(jy * nx + jx)
                    weights.append(length * 0.5 * (cost[iy, ix] + cost[jy, jx]))
    graph = coo_matrix((weights, (rows, cols)), shape=(ny * nx, ny * nx)).tocsr()
    dist = dijkstra(graph, indices=start[0] * nx + start[1])
    return float(dist[goal[0] * nx + goal[1]])


def path_edge_sum(cost: np.ndarray, res: float, cells: np.ndarray) -> float:
    total = 0.0
    for a, b in zip(cells[:-1], cells[1:], strict=True):
        d = b - a
        assert np.abs(d).max() == 1, "consecutive cells must be 8-neighbours"
        if d[0] and d[1]:
            assert np.isfinite(cost[a[0], b[1]]) and np.isfinite(cost[b[0], a[1]]), "corner cut"
        total += res * np.hypot(*d) * 0.5 * (cost[tuple(a)] + cost[tuple(b)])
    return total


@pytest.mark.parametrize("seed", range(6))
def test_astar_cost_equals_dijkstra_on_random_grids(seed):
    rng = np.random.default_rng(seed)
    cost = random_cost_map(rng, 24, 31)
    res = 0.2
    free = np.argwhere(np.isfinite(cost))
    start, goal = (tuple(c) for c in free[rng.choice(len(free), 2, replace=False)])
    cells, total = astar(cost, start, goal, res)
    reference = dijkstra_reference(cost, res, start, goal)
    if np.isinf(reference):
        assert cells is None and np.isinf(total)
        return
    assert total == pytest.approx(reference, rel=1e-12)
    assert tuple(cells[0]) == start and tuple(cells[-1]) == goal
    assert np.isfinite(cost[cells[:, 0], cells[:, 1]]).all()
    assert path_edge_sum(cost, res, cells) == pytest.approx(total, rel=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_astar_stays_optimal_when_some_cells_are_cheaper_than_free_floor(seed):
    # A heuristic of 1 x distance would overestimate here; c_min x distance must not.
    rng = np.random.default_rng(100 + seed)
    cost = rng.uniform(0.05, 3.0, size=(20, 26))
    cost[rng.random(cost.shape) < 0.15] = np.inf
    cost[0, 0] = cost[-1, -1] = 1.0
    _, total = astar(cost, (0, 0), (19, 25), res=0.5)
    assert total == pytest.approx(dijkstra_reference(cost, 0.5, (0, 0), (19, 25)), rel=1e-12)


def test_several_seeds_include_reachable_pairs():
    # Guards the parametrised test above against comparing only "unreachable" cases.
    reachable = 0
    for seed in range(6):
        rng = np.random.default_rng(seed)
        cost = random_cost_map(rng, 24, 31)
        free = np.argwhere(np.isfinite(cost))
        start, goal = (tuple(c) for c in free[rng.choice(len(free), 2, replace=False)])
        reachable += np.isfinite(dijkstra_reference(cost, 0.2, start, goal))
    assert reachable >= 3


def test_diagonal_does_not_cut_an_impassable_corner():
    cost = np.ones((2, 2))
    cost[0, 1] = np.inf
    cells, total = astar(cost, (0, 0), (1, 1), res=1.0)
    # The only legal route goes through [1, 0]: two orthogonal unit steps.
    assert total == pytest.approx(2.0)
    assert [tuple(c) for c in cells] == [(0, 0), (1, 0), (1, 1)]


def test_unreachable_goal_returns_none():
    cost = np.ones((10, 10))
    cost[:, 5] = np.inf  # a wall splitting the map
    cells, total = astar(cost, (2, 1), (7, 8))
    assert cells is None and total == np.inf


def test_impassable_start_or_goal_returns_none():
    cost = np.ones((5, 5))
    cost[0, 0] = np.inf
    assert astar(cost, (0, 0), (4, 4))[0] is None
    assert astar(cost, (4, 4), (0, 0))[0] is None


def test_start_equals_goal_costs_nothing():
    cells, total = astar(np.ones((3, 3)), (1, 1), (1, 1))
    assert total == 0.0 and cells.tolist() == [[1, 1]]


def test_mud_is_avoided_when_a_detour_is_cheaper():
    cost = np.ones((5, 9))
    cost[0:4, 4] = 1.0 / 0.1  # a mud stripe, open only along the top row
    cells, total = astar(cost, (0, 0), (0, 8), res=1.0)
    assert (cost[cells[:, 0], cells[:, 1]] == 1.0).all()
    assert total < 8 * 10.0


def test_nan_cost_rejected():
    cost = np.ones((3, 3))
    cost[1, 1] = np.nan
    with pytest.raises(ValueError):
        astar(cost, (0, 0), (2, 2))


def test_runs_on_a_160_by_100_grid():
    rng = np.random.default_rng(7)
    cost = np.ones((100, 160))
    cost[rng.random(cost.shape) < 0.05] = np.inf
    cost[10:90, 80] = np.inf
    cost[0, 0] = cost[99, 159] = 1.0
    cells, total = astar(cost, (0, 0), (99, 159), res=0.1)
    assert cells is not None
    assert total >= 0.1 * np.hypot(99, 159)


def test_plan_in_world_coordinates_snaps_start_off_an_obstacle():
    spec = GridSpec(origin=(-1.0, -2.0), res=0.25, shape=(16, 24))
    cost = np.ones(spec.shape)
    start_cell = spec.world_to_cell(np.array([0.1, 0.1]))
    cost[start_cell[0], start_cell[1]] = np.inf
    path = plan(cost, spec, np.array([0.1, 0.1]), np.array([4.0, 1.5]), snap_radius=0.5)
    assert path is not None
    assert np.isfinite(cost[tuple(path.cells[0])])
    assert np.linalg.norm(path.xy[0] - [0.1, 0.1]) <= 0.5
    np.testing.assert_allclose(path.xy, spec.cell_to_world(path.cells))
    assert tuple(path.cells[-1]) == tuple(spec.world_to_cell(np.array([4.0, 1.5])))


def test_plan_returns_none_when_nothing_passable_within_snap_radius():
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(20, 20))
    cost = np.ones(spec.shape)
    cost[:10, :10] = np.inf
    assert plan(cost, spec, np.array([0.3, 0.3]), np.array([1.5, 1.5]), snap_radius=0.2) is None


def test_snap_picks_nearest_passable_centre():
    spec = GridSpec(origin=(0.0, 0.0), res=1.0, shape=(3, 3))
    cost = np.ones(spec.shape)
    cost[1, 1] = np.inf
    # (1.9, 1.5) lies in blocked [1, 1]; the nearest passable centre is [1, 2] at (2.5, 1.5).
    assert snap_to_passable(cost, spec, np.array([1.9, 1.5]), 1.5) == (1, 2)


def test_compiled_astar_is_the_python_reference_path_for_path():
    """Same heap order and ties: the same cells and the same cost on random mazes."""
    from sos_mj.planning.astar import astar_reference

    rng = np.random.default_rng(7)
    for _ in range(40):
        ny, nx = rng.integers(3, 60, size=2)
        walls = rng.random((ny, nx)) < rng.uniform(0.0, 0.35)
        cost = np.where(walls, np.inf, rng.choice([1.0, 1.0, 2.0, 1 / 0.3], size=(ny, nx)))
        start = (int(rng.integers(ny)), int(rng.integers(nx)))
        goal = (int(rng.integers(ny)), int(rng.integers(nx)))
        cells, total = astar(cost, start, goal, 0.1)
        ref_cells, ref_total = astar_reference(cost, start, goal, 0.1)
        assert total == ref_total
        if ref_cells is None:
            assert cells is None
        else:
            np.testing.assert_array_equal(cells, ref_cells)


def test_compiled_astar_breaks_ties_as_the_reference_on_open_floor():
    """Open floor has many equal-cost paths: the heuristic and step costs the search works
    out per cell must be the very floats of heuristic() and edge_costs(), or the ties fall
    differently."""
    from sos_mj.planning.astar import astar_reference

    rng = np.random.default_rng(11)
    for _ in range(12):
        ny, nx = rng.integers(40, 150, size=2)
        cost = np.where(rng.random((ny, nx)) < 0.02, np.inf, 1.0)
        start = (int(rng.integers(ny)), int(rng.integers(nx)))
        goal = (int(rng.integers(ny)), int(rng.integers(nx)))
        cells, total = astar(cost, start, goal, 0.1)
        ref_cells, ref_total = astar_reference(cost, start, goal, 0.1)
        assert total == ref_total
        if ref_cells is not None:
            np.testing.assert_array_equal(cells, ref_cells)


def test_edge_costs_updated_where_cells_changed_are_edge_costs_made_afresh():
    """Obstacles added or cleared anywhere, the grid's edges included: the steps worked
    out again round the changed cells give the whole grid's table, value for value."""
    from sos_mj.planning.astar import edge_costs, update_edge_costs

    rng = np.random.default_rng(5)
    for _ in range(30):
        ny, nx = rng.integers(4, 40, size=2)
        cost = rng.choice([1.0, 1.0, 2.0, np.inf], size=(ny, nx))
        edges = edge_costs(cost, 0.1)
        new = cost.copy()
        cy, cx = int(rng.integers(ny)), int(rng.integers(nx))
        h, w = rng.integers(1, 5, size=2)
        new[cy : cy + h, cx : cx + w] = rng.choice([1.0, np.inf, 3.0])
        update_edge_costs(edges, cost, new, 0.1)
        np.testing.assert_array_equal(edges, edge_costs(new, 0.1))
