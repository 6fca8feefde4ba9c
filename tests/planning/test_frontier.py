import math

import numpy as np
import pytest

from sos_mj.planning.frontier import (
    FrontierParams,
    frontier_cells,
    frontier_mask,
    frontier_points,
    heading_angles,
    select_frontier,
)
from sos_mj.planning.grid import GridSpec

U, F, X = -1, 0, 1


def brute_force_frontier(occupancy: np.ndarray) -> set[tuple[int, int]]:
    ny, nx = occupancy.shape
    out = set()
    for iy in range(ny):
        for ix in range(nx):
            if occupancy[iy, ix] != F:
                continue
            for dy, dx in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                jy, jx = iy + dy, ix + dx
                if 0 <= jy < ny and 0 <= jx < nx and occupancy[jy, jx] == U:
                    out.add((iy, ix))
    return out


def test_frontier_on_a_hand_made_map():
    occupancy = np.array(
        [
            [F, F, U, U],
            [F, X, U, U],
            [F, F, F, U],
            [F, F, F, F],
        ],
        dtype=np.int8,
    )
    # [1, 1] is occupied next to unknown: not frontier. [3, 2] touches unknown [2, 3]
    # only diagonally: not frontier either.
    expected = {(0, 1), (2, 2), (3, 3)}
    assert {tuple(c) for c in frontier_cells(occupancy)} == expected


@pytest.mark.parametrize(
    "seed, shape",
    [(0, (17, 23)), (1, (17, 23)), (2, (17, 23)), (3, (17, 23)), (4, (1, 9)), (5, (8, 1))],
)
def test_frontier_matches_brute_force_on_random_grids(seed, shape):
    rng = np.random.default_rng(seed)
    occupancy = rng.choice(np.array([U, F, X], dtype=np.int8), size=shape, p=[0.3, 0.6, 0.1])
    assert {tuple(c) for c in frontier_cells(occupancy)} == brute_force_frontier(occupancy)


def test_fully_known_map_has_no_frontier():
    occupancy = np.zeros((5, 5), dtype=np.int8)
    occupancy[2, 2] = X
    assert not frontier_mask(occupancy).any()


def test_frontier_points_are_cell_centres():
    spec = GridSpec(origin=(1.0, 2.0), res=0.5, shape=(2, 2))
    occupancy = np.array([[F, U], [X, X]], dtype=np.int8)
    np.testing.assert_allclose(frontier_points(occupancy, spec), [[1.25, 2.25]])


def test_pure_distance_weights_pick_the_point_nearest_the_target():
    rng = np.random.default_rng(0)
    points = rng.uniform(-5.0, 5.0, size=(50, 2))
    target = np.array([4.0, -3.0])
    best = select_frontier(points, np.zeros(2), 0.7, target, w_d=1.0, w_theta=0.0)
    assert best == int(np.argmin(np.linalg.norm(points - target, axis=1)))


def test_pure_heading_weights_pick_the_point_straight_ahead():
    yaw = 2.0
    ahead = 3.0 * np.array([np.cos(yaw), np.sin(yaw)])
    points = np.array([[5.0, 0.0], [-4.0, -1.0], ahead, [0.0, -3.0], [1.0, 4.0]])
    target = np.array([5.0, 0.0])  # the distance term would pick point 0
    assert select_frontier(points, np.zeros(2), yaw, target, w_d=0.0, w_theta=1.0) == 2


def test_heading_angle_wraps_to_zero_pi():
    # Heading 3.0 rad and bearing -3.0 rad are 2π − 6 apart, not 6.
    point = np.array([[math.cos(-3.0), math.sin(-3.0)]])
    assert heading_angles(point, np.zeros(2), 3.0)[0] == pytest.approx(2 * math.pi - 6.0)
    behind = np.array([[-1.0, 0.0]])
    assert heading_angles(behind, np.zeros(2), 0.0)[0] == pytest.approx(math.pi)


def eq_4_to_6_brute_force(points, robot, yaw, target, w_d, w_theta) -> int:
    d = [math.dist(p, target) for p in points]
    theta = []
    for p in points:
        diff = math.atan2(p[1] - robot[1], p[0] - robot[0]) - yaw
        theta.append(abs(math.atan2(math.sin(diff), math.cos(diff))))

    def norm(v, lo, hi):
        return 0.0 if hi == lo else (v - lo) / (hi - lo)

    costs = [
        w_d * norm(di, min(d), max(d)) + w_theta * norm(ti, min(theta), max(theta))
        for di, ti in zip(d, theta, strict=True)
    ]
    return costs.index(min(costs))


@pytest.mark.parametrize("seed", range(10))
def test_mixed_weights_match_a_brute_force_evaluation_of_eq_4_to_6(seed):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-10.0, 10.0, size=(int(rng.integers(2, 40)), 2))
    robot, target = rng.uniform(-10.0, 10.0, size=(2, 2))
    yaw = rng.uniform(-math.pi, math.pi)
    w_d, w_theta = rng.uniform(0.1, 2.0, size=2)
    expected = eq_4_to_6_brute_force(points.tolist(), robot, yaw, target, w_d, w_theta)
    assert select_frontier(points, robot, yaw, target, w_d, w_theta) == expected


def test_zero_distance_range_leaves_heading_to_decide():
    # Every point is 2 m from the target: the distance term normalises to zero.
    angles = np.array([0.3, 1.5, 2.8, -2.0])
    points = 2.0 * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    robot = np.array([0.0, -5.0])
    best = select_frontier(points, robot, math.pi / 2, np.zeros(2), w_d=1.0, w_theta=0.0)
    assert best == 0  # all costs tie at zero: the first point
    by_heading = select_frontier(points, robot, math.pi / 2, np.zeros(2), w_d=1.0, w_theta=1.0)
    assert by_heading == int(np.argmin(heading_angles(points, robot, math.pi / 2)))


def test_default_weights_and_empty_frontier():
    assert FrontierParams() == FrontierParams(w_d=1.0, w_theta=0.5)
    with pytest.raises(ValueError):
        select_frontier(np.empty((0, 2)), np.zeros(2), 0.0, np.ones(2))
