"""The UGV agent on hand-made maps: eq. 4-6 frontier choice, routes, Fig. 2 transitions."""

import numpy as np
import pytest

from sos_mj.agents.ugv import UgvAgent, UgvParams, UgvState, UgvStatus, detour_along
from sos_mj.mapping.grid import FREE, OCCUPIED, UNKNOWN
from sos_mj.planning.grid import GridSpec

SPEC = GridSpec(origin=(-5.0, -5.0), res=0.1, shape=(100, 100))


def agent_with(occupancy: np.ndarray, goal=(4.0, 0.0), **params) -> UgvAgent:
    agent = UgvAgent(np.array(goal), SPEC, UgvParams(**params))
    agent.map.occupancy[:] = occupancy
    agent.map.observed[:] = occupancy != UNKNOWN
    return agent


def known_box(x0, x1, y0, y1) -> np.ndarray:
    """All unknown except a free rectangle (world bounds, m)."""
    occ = np.full(SPEC.shape, UNKNOWN, dtype=np.int8)
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    inside = (x > x0) & (x < x1) & (y > y0) & (y < y1)
    occ[inside] = FREE
    return occ


def eq4_brute_force(points, robot_xy, yaw, target, w_d, w_theta) -> np.ndarray:
    """Eq. 4-6 written out directly, one point at a time."""
    d = np.array([np.hypot(*(p - target)) for p in points])
    theta = []
    for p in points:
        bearing = np.arctan2(p[1] - robot_xy[1], p[0] - robot_xy[0])
        theta.append(abs((bearing - yaw + np.pi) % (2 * np.pi) - np.pi))
    theta = np.array(theta)

    def norm(v):
        return (v - v.min()) / (v.max() - v.min()) if v.max() > v.min() else np.zeros_like(v)

    return points[int(np.argmin(w_d * norm(d) + w_theta * norm(theta)))]


def frontier_points(occupancy) -> np.ndarray:
    """Free cells 4-adjacent to unknown ones (world centres), for the brute force."""
    pts = []
    ny, nx = occupancy.shape
    for iy in range(ny):
        for ix in range(nx):
            if occupancy[iy, ix] != FREE:
                continue
            for dy, dx in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                y, x = iy + dy, ix + dx
                if 0 <= y < ny and 0 <= x < nx and occupancy[y, x] == UNKNOWN:
                    pts.append(SPEC.cell_to_world(np.array([iy, ix])))
                    break
    return np.array(pts)


@pytest.mark.parametrize(
    ("w_d", "w_theta"), [(1.0, 0.0), (0.0, 1.0), (1.0, 0.5), (1.0, 2.0), (0.3, 1.0)]
)
def test_frontier_choice_trades_distance_against_heading_as_eq4(w_d, w_theta):
    # The robot faces +y (away from the target at +x, down a corridor of known floor).
    occ = known_box(-3.0, 3.0, -1.0, 1.0)
    agent = agent_with(occ, goal=(4.5, 3.0), w_d=w_d, w_theta=w_theta, clearance=0.0, radius=0.0)
    pose = np.array([0.0, 0.0, np.pi / 2])
    chosen = agent.select_frontier(pose, agent.goal)
    expected = eq4_brute_force(frontier_points(occ), pose[:2], pose[2], agent.goal, w_d, w_theta)
    np.testing.assert_allclose(chosen, expected)


def test_distance_weight_picks_point_near_target_and_heading_weight_the_point_ahead():
    occ = known_box(-3.0, 3.0, -1.0, 1.0)
    pose = np.array([0.0, 0.0, np.pi / 2])  # facing +y; target far along +x
    near_target = agent_with(occ, goal=(4.5, 0.0), w_d=1.0, w_theta=0.0, clearance=0.0, radius=0.0)
    ahead = agent_with(occ, goal=(4.5, 0.0), w_d=0.0, w_theta=1.0, clearance=0.0, radius=0.0)
    assert near_target.select_frontier(pose, near_target.goal)[0] > 2.8
    xf = ahead.select_frontier(pose, ahead.goal)
    assert abs(xf[0]) < 0.1 and xf[1] > 0.8  # straight ahead, on the corridor's north edge


def test_frontier_behind_known_walls_is_not_chosen():
    # a corridor between known walls, open (unknown) at both ends, with a known wall
    # across it at x = 1.5 that seals the east end from the robot
    occ = known_box(-3.0, 3.0, -1.0, 1.0)
    band = known_box(-5.0, 5.0, -1.0, 1.0) == FREE
    occ[~band] = OCCUPIED
    ix = SPEC.world_to_cell(np.array([1.5, 0.0]))[1]
    occ[:, ix : ix + 2] = OCCUPIED
    agent = agent_with(occ, goal=(4.5, 0.0), w_d=1.0, w_theta=0.0)
    xf = agent.select_frontier(np.array([0.0, 0.0, 0.0]), agent.goal)
    assert xf[0] < 1.5


def test_unknown_world_drives_straight_at_the_goal():
    agent = agent_with(np.full(SPEC.shape, UNKNOWN, dtype=np.int8), goal=(4.0, 0.0))
    cmd = agent.step(np.array([-4.0, 0.0, 0.0]))
    assert cmd.status is UgvStatus.DRIVING
    assert cmd.v == pytest.approx(agent.params.cruise_speed)
    assert abs(cmd.omega) < 1e-9 or cmd.carrot is None
    np.testing.assert_allclose(cmd.target, [4.0, 0.0])


def test_goal_behind_the_robot_turns_on_the_spot():
    agent = agent_with(np.full(SPEC.shape, FREE, dtype=np.int8), goal=(-4.0, 0.0))
    cmd = agent.step(np.array([0.0, 0.0, 0.0]))
    assert cmd.v == 0.0 and abs(cmd.omega) == pytest.approx(agent.params.omega_max)


def walled_goal_map(unknown_outside: bool) -> np.ndarray:
    occ = np.full(SPEC.shape, UNKNOWN if unknown_outside else FREE, dtype=np.int8)
    occ[:, :30] = FREE  # the robot's side is known
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    ring = np.max(np.abs(centres - np.array([3.0, 0.0])), axis=-1)
    occ[(ring > 0.8) & (ring < 1.0)] = OCCUPIED
    return occ


def test_goal_sealed_off_explores_the_frontier():
    agent = agent_with(walled_goal_map(unknown_outside=True), goal=(3.0, 0.0))
    pose = np.array([-4.0, 0.0, 0.0])
    cmd = agent.step(pose)
    assert cmd.status is UgvStatus.EXPLORING
    np.testing.assert_allclose(cmd.target, agent.select_frontier(pose, agent.goal))


def test_goal_sealed_off_without_frontier_is_unreachable():
    agent = agent_with(walled_goal_map(unknown_outside=False), goal=(3.0, 0.0))
    agent.map.occupancy[(agent.map.occupancy == FREE) & ~agent.map.observed] = FREE
    # The ring's inside is never seen: unknown but sealed, so no frontier reachable.
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    inside = np.max(np.abs(centres - np.array([3.0, 0.0])), axis=-1) <= 0.8
    agent.map.occupancy[inside] = UNKNOWN
    cmd = agent.step(np.array([-4.0, 0.0, 0.0]))
    assert cmd.status is UgvStatus.UNREACHABLE and cmd.v == 0.0


def test_reached_within_tolerance():
    agent = agent_with(np.full(SPEC.shape, FREE, dtype=np.int8), goal=(1.0, 1.0))
    assert agent.step(np.array([1.1, 1.1, 0.0])).status is UgvStatus.REACHED


def scan_with_hit_at(origin, point):
    """A 4-beam scan with one beam ending on ``point``."""
    offset = np.asarray(point) - origin
    a = np.arctan2(offset[1], offset[0])
    angles = np.array([a, a + np.pi / 2, a + np.pi, a - np.pi / 2])
    ranges = np.array([np.hypot(*offset), 2.0, 2.0, 2.0])
    return angles, ranges, np.array([True, False, False, False])


# The crossing rule alone: any new obstacle across the waypoints drops them, with no
# look for a way past (UgvParams.detour_slack), so that single cells can stand for walls.
CROSSING_ONLY = {"detour_slack": 0.0}


def scan_with_hits_at(origin, points):
    """A scan with one beam ending on each of ``points`` (k, 2) m and four that see nothing."""
    offsets = np.asarray(points, dtype=float) - origin
    free = np.arctan2(offsets[0, 1], offsets[0, 0]) + np.array([0.5, 1.0, 1.5, 2.0]) * np.pi
    angles = np.concatenate([np.arctan2(offsets[:, 1], offsets[:, 0]), free])
    ranges = np.concatenate([np.hypot(offsets[:, 0], offsets[:, 1]), np.full(4, 0.3)])
    return angles, ranges, np.arange(len(angles)) < len(offsets)


def test_a_wall_across_the_waypoints_drops_them_a_cell_off_a_corner_does_not():
    """fig1_blocked seed 5: a cell one off the wall's corner (a hit pulled short by the
    range noise) crossed a route that cleared the real corner; the way past is a few
    centimetres longer, so the waypoints stay. A wall across the leg costs metres."""
    wall = np.zeros(SPEC.shape, dtype=bool)
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    wall[(x > -2.6) & (x < 1.6) & (y > -1.5) & (y < -1.3)] = True  # the south wall, mapped
    occupancy = np.where(wall, OCCUPIED, UNKNOWN).astype(np.int8)
    origin = np.array([-2.66, -0.94])
    waypoints = [[-2.94, -1.3], [-2.95, -1.65], [-2.65, -1.85], [1.45, -2.85], [4.0, 0.0]]
    corner = [[-2.65, -1.25]]  # 0.195 m from the leg, the real corner 0.27 m
    for params, kept in (({}, True), (CROSSING_ONLY, False)):
        agent = agent_with(occupancy, goal=(4.0, 0.0), **params)
        agent.receive_waypoints(waypoints)
        assert len(agent.observe_scan(origin, *scan_with_hits_at(origin, corner), max_range=2.0))
        assert (agent.state is UgvState.WAYPOINT_TRACKING) is kept, params
        kept_events = [d for k, d in agent.drain_events() if d.startswith("kept: ")]
        assert len(kept_events) == kept
    # a wall 3 m long across the first leg of a route from (-4, 0)
    agent = agent_with(np.full(SPEC.shape, UNKNOWN, dtype=np.int8), goal=(4.0, 0.0))
    agent.receive_waypoints([[-2.0, 2.0], [2.0, 2.0], [4.0, 0.0]])
    origin = np.array([-4.0, 0.0])
    across = np.array([-3.0, 1.0]) + np.outer(np.linspace(-1.5, 1.5, 31), [-0.7071, 0.7071])
    agent.observe_scan(origin, *scan_with_hits_at(origin, across), max_range=3.0)
    assert agent.state is UgvState.FINAL_GOAL and agent.dropped == 1


def test_a_waypoint_short_of_a_wall_the_next_leg_runs_through_drops_them():
    """env04 seed 1: the UAV routed round the north end of a wall that reaches the arena's
    edge. The new cells lie by the first waypoint, which the UGV can still reach; the leg
    after it runs through the wall, so every leg counts and the waypoints go."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    wall = (x > 0.4) & (x < 0.6) & (y > 2.4)  # mapped before, up to the grid's edge at y = 5
    occupancy = np.where(wall, OCCUPIED, UNKNOWN).astype(np.int8)
    agent = agent_with(occupancy, goal=(4.0, -3.0))
    agent.receive_waypoints([[0.27, 4.51], [0.65, 4.55], [3.0, -2.45], [4.0, -3.0]])
    origin = np.array([-1.45, 3.51])
    agent.observe_scan(origin, *scan_with_hits_at(origin, [[0.35, 4.45]]), max_range=3.0)
    assert agent.state is UgvState.FINAL_GOAL and agent.dropped == 1


def test_detour_along_measures_the_way_round_an_obstacle():
    """detour_along: 0 on open ground, about the way round a wall across a leg, inf if sealed."""
    free = np.ones(SPEC.shape)
    legs = np.array([[-4.0, 0.0], [0.0, 0.0], [0.0, 3.0]])
    assert detour_along(free, SPEC, legs, 0.5) == pytest.approx(0.0, abs=1e-9)
    cost = free.copy()
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    cost[(np.abs(x + 2.0) < 0.1) & (np.abs(y) < 1.0)] = np.inf  # a 2 m wall across leg one
    # round one end: two legs of hypot(2, 1) instead of 4 m, within a cell or two
    extra = detour_along(cost, SPEC, legs, 0.5)
    assert 2 * np.hypot(2.0, 1.0) - 4.0 - 0.05 < extra < 2 * np.hypot(2.0, 1.05) - 4.0 + 0.1
    cost[np.abs(x + 2.0) < 0.1] = np.inf  # the wall from edge to edge
    assert detour_along(cost, SPEC, legs, 0.5) == np.inf


def test_waypoints_then_new_obstacle_on_them_returns_to_final_goal():
    unknown = np.full(SPEC.shape, UNKNOWN, dtype=np.int8)
    agent = agent_with(unknown, goal=(4.0, 0.0), **CROSSING_ONLY)
    origin = np.array([-4.0, 0.0])
    agent.receive_waypoints([[-2.0, 2.0], [2.0, 2.0], [4.0, 0.0]])
    assert agent.state is UgvState.WAYPOINT_TRACKING
    np.testing.assert_allclose(agent.target(), [-2.0, 2.0])
    # an obstacle far from the waypoint path does not matter
    agent.observe_scan(origin, *scan_with_hit_at(origin, [-3.0, -1.5]), max_range=2.0)
    assert agent.state is UgvState.WAYPOINT_TRACKING and agent.dropped == 0
    # one on the leg towards the first waypoint does, and the dropped delivery is counted
    agent.observe_scan(origin, *scan_with_hit_at(origin, [-3.0, 1.0]), max_range=2.0)
    assert agent.state is UgvState.FINAL_GOAL and agent.dropped == 1
    np.testing.assert_allclose(agent.target(), agent.goal)
    kinds = [k for k, _ in agent.drain_events()]
    assert kinds.count("state") == 2 and "waypoints" in kinds and "detection" in kinds


def test_an_obstacle_on_the_leg_into_the_goal_keeps_the_waypoints_before_it():
    unknown = np.full(SPEC.shape, UNKNOWN, dtype=np.int8)
    agent = agent_with(unknown, goal=(4.0, 0.0), **CROSSING_ONLY)
    origin = np.array([1.0, 2.0])
    agent.receive_waypoints([[2.0, 2.0], [4.0, 0.0]])
    # on the leg (2, 2) -> x_d, which Final Goal would drive just the same (2.24 m away)
    assert len(agent.observe_scan(origin, *scan_with_hit_at(origin, [3.0, 1.0]), max_range=3.0))
    assert agent.state is UgvState.WAYPOINT_TRACKING
    np.testing.assert_allclose(agent.target(), [2.0, 2.0])
    # on the leg towards (2, 2) it still counts
    agent.observe_scan(origin, *scan_with_hit_at(origin, [1.5, 2.05]), max_range=2.0)
    assert agent.state is UgvState.FINAL_GOAL


def test_an_obstacle_beside_the_robot_keeps_its_waypoints():
    """A wall end at the robot's flank, within its reach of itself, blocks nothing ahead."""
    unknown = np.full(SPEC.shape, UNKNOWN, dtype=np.int8)
    agent = agent_with(unknown, goal=(4.0, 0.0), **CROSSING_ONLY)
    origin = np.array([-2.0, 2.72])
    agent.receive_waypoints([[-2.15, 3.25], [2.0, 3.45], [4.0, 0.0]])
    # cell (-1.85, 2.85): 0.198 m from the robot, 0.18 m from its leg to the next waypoint
    agent.observe_scan(origin, *scan_with_hit_at(origin, [-1.85, 2.85]), max_range=2.0)
    assert agent.state is UgvState.WAYPOINT_TRACKING
    # the same wall seen further along that leg, out of the robot's reach, still counts
    agent.observe_scan(origin, *scan_with_hit_at(origin, [-2.0, 3.05]), max_range=2.0)
    assert agent.state is UgvState.FINAL_GOAL


def test_the_papers_drop_rule_counts_the_whole_path_through_the_goal():
    """drop_rule="path": an obstacle by the leg into x_d, or beside the robot, drops them."""
    for origin, hit, waypoints in (
        ([1.0, 2.0], [3.0, 1.0], [[2.0, 2.0], [4.0, 0.0]]),  # on the leg into x_d
        ([-2.0, 2.72], [-1.85, 2.85], [[-2.15, 3.25], [2.0, 3.45], [4.0, 0.0]]),  # at the flank
    ):
        for rule, kept in (("ahead", True), ("path", False)):
            agent = agent_with(
                np.full(SPEC.shape, UNKNOWN, dtype=np.int8), goal=(4.0, 0.0), drop_rule=rule
            )
            agent.receive_waypoints(waypoints)
            origin_xy = np.asarray(origin)
            new = agent.observe_scan(origin_xy, *scan_with_hit_at(origin_xy, hit), max_range=3.0)
            assert len(new)
            assert (agent.state is UgvState.WAYPOINT_TRACKING) is kept, (origin, rule)
    with pytest.raises(ValueError, match="drop_rule must be one of"):
        UgvParams(drop_rule="never")
    with pytest.raises(ValueError, match="detour_slack must be >= 0"):
        UgvParams(detour_slack=-0.1)


def test_waypoints_are_passed_in_order():
    agent = agent_with(np.full(SPEC.shape, FREE, dtype=np.int8), goal=(4.0, 0.0))
    agent.receive_waypoints([[-2.0, 0.0], [0.0, 1.0], [4.0, 0.0]])
    agent.step(np.array([-2.05, 0.0, 0.0]))
    np.testing.assert_allclose(agent.target(), [0.0, 1.0])
    cmd = agent.step(np.array([-2.0, 0.0, 0.0]))
    np.testing.assert_allclose(cmd.target, [0.0, 1.0])


def test_carrot_stays_on_known_free_cells():
    # Unknown ahead: the route goes through it optimistically, the carrot may not.
    occ = known_box(-5.0, -3.7, -1.0, 1.0)
    agent = agent_with(occ, goal=(4.0, 0.0))
    cmd = agent.step(np.array([-4.0, 0.0, 0.0]))
    assert cmd.carrot[0] < -3.7 and cmd.v > 0.0


# ---------------------------------------------------------------- frontier navigation


def frontier_agent(occupancy, goal=(4.0, 0.0), **params) -> UgvAgent:
    return agent_with(occupancy, goal=goal, navigation="frontier", **params)


def test_navigation_must_be_route_or_frontier():
    assert UgvParams().navigation == "route"
    with pytest.raises(ValueError, match="navigation must be one of"):
        UgvParams(navigation="optimistic")


def test_frontier_mode_never_routes_through_unknown_cells():
    # known floor round the robot, the goal far off in the unknown: route mode drives
    # straight at it, frontier mode only to the edge of what it knows
    occ = known_box(-4.5, -1.0, -1.5, 1.5)
    route = agent_with(occ).step(np.array([-4.0, 0.0, 0.0]))
    assert route.status is UgvStatus.DRIVING
    agent = frontier_agent(occ)
    cmd = agent.step(np.array([-4.0, 0.0, 0.0]))
    assert cmd.status is UgvStatus.EXPLORING
    path = agent.route
    steps = np.linspace(0.0, 1.0, 20)[:, None, None]
    samples = (path[:-1] + steps * (path[1:] - path[:-1])).reshape(-1, 2)
    cells = SPEC.world_to_cell(samples)
    assert (agent.map.occupancy[cells[:, 0], cells[:, 1]] != UNKNOWN).all()


def test_frontier_mode_drives_to_x_f_by_eq4():
    # a known corridor facing +y, the target beyond its east end: the frontier point nearest
    # the target (distance only) is the east end; with the heading term it is eq. 4's pick
    occ = known_box(-3.0, 3.0, -1.0, 1.0)
    pose = np.array([0.0, 0.0, np.pi / 2])
    nearest = frontier_agent(occ, goal=(4.5, 0.0), w_d=1.0, w_theta=0.0, radius=0.0, clearance=0.0)
    cmd = nearest.step(pose)
    assert cmd.status is UgvStatus.EXPLORING
    assert cmd.target[0] > 2.9 and abs(cmd.target[1]) < 0.1
    weighted = frontier_agent(occ, goal=(4.5, 3.0), w_d=1.0, w_theta=0.5, radius=0.0, clearance=0.0)
    cmd = weighted.step(pose)
    expected = eq4_brute_force(frontier_points(occ), pose[:2], pose[2], weighted.goal, 1.0, 0.5)
    np.testing.assert_allclose(cmd.target, expected)


def test_frontier_mode_drives_to_a_target_known_free_cells_reach():
    occ = known_box(-4.5, 4.5, -1.0, 1.0)
    cmd = frontier_agent(occ).step(np.array([-4.0, 0.0, 0.0]))
    assert cmd.status is UgvStatus.DRIVING
    np.testing.assert_allclose(cmd.target, [4.0, 0.0])


def grid_scan(truth: np.ndarray, xy, n=180, max_range=2.0):
    """A planar LiDAR on a truth grid (ny, nx) bool: angles, ranges, hit."""
    angles = np.linspace(-np.pi, np.pi, n, endpoint=False)
    dist = np.arange(1, int(max_range / 0.025) + 1) * 0.025
    points = xy + dist[None, :, None] * np.stack([np.cos(angles), np.sin(angles)], -1)[:, None]
    cells = np.clip(SPEC.world_to_cell(points), 0, np.array(SPEC.shape) - 1)
    blocked = truth[cells[..., 0], cells[..., 1]]
    hit = blocked.any(axis=1)
    ranges = np.where(hit, dist[np.argmax(blocked, axis=1)], max_range)
    return angles, ranges, hit


def drive(agent: UgvAgent, truth: np.ndarray, pose, cycles=900, dt=0.1):
    """The agent's closed loop on a unicycle; returns the last command and every pose."""
    pose, poses = np.array(pose, float), []
    for _ in range(cycles):
        angles, ranges, hit = grid_scan(truth, pose[:2])
        agent.observe_scan(pose[:2], angles, ranges, hit, 2.0)
        cmd = agent.step(pose)
        poses.append(pose.copy())
        if cmd.status in (UgvStatus.REACHED, UgvStatus.UNREACHABLE):
            break
        pose = pose + dt * np.array([cmd.v * np.cos(pose[2]), cmd.v * np.sin(pose[2]), cmd.omega])
    return cmd, np.array(poses)


def blocking_wall() -> np.ndarray:
    """Truth (ny, nx) bool: a wall across the straight line x = 0, |y| < 2.5."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    return (np.abs(x) < 0.15) & (np.abs(y) < 2.5)


def test_frontier_mode_reaches_the_goal_round_a_blocking_wall():
    truth = blocking_wall()
    agent = frontier_agent(np.full(SPEC.shape, UNKNOWN, dtype=np.int8), goal=(3.0, 0.0))
    cmd, poses = drive(agent, truth, [-3.0, 0.0, 0.0])
    assert cmd.status is UgvStatus.REACHED
    cells = SPEC.world_to_cell(poses[:, :2])
    assert not truth[cells[:, 0], cells[:, 1]].any()
    assert np.abs(poses[:, 1]).max() > 2.5  # it went round the wall's end
