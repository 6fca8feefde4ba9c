"""The UGV's closed loop as the particles run it: the waypoint-dropping rule of the UGV,
and frontier navigation (one particle selects the agent's x_f*)."""

import numpy as np
import pytest

from sos_mj.agents.particle_policy import ParticlePolicy
from sos_mj.agents.ugv import UgvAgent, UgvParams
from sos_mj.mapping.grid import FREE, OCCUPIED, UNKNOWN
from sos_mj.mapping.raycast import sweep
from sos_mj.planning.grid import GridSpec

SPEC = GridSpec(origin=(-5.0, -5.0), res=0.1, shape=(100, 100))
GOAL = np.array([4.0, 0.0])


# the crossing rule alone, without the look for a way past, so single cells stand for walls
CROSSING_ONLY = UgvParams(detour_slack=0.0)


def policy_with_waypoints(params=CROSSING_ONLY):
    policy = ParticlePolicy(
        SPEC, np.zeros(SPEC.shape, bool), GOAL, np.array([[0.0, 2.0], [2.0, 2.0], GOAL]), params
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


def test_particles_keep_or_drop_their_waypoints_as_the_ugv_does():
    """A cell one off a wall's corner (fig1_blocked seed 5) leaves a way past a few
    centimetres longer: particle and UGV keep the waypoints. A wall 3 m long across the
    leg: both drop them."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    south_wall = (x > -2.6) & (x < 1.6) & (y > -1.5) & (y < -1.3)
    corner = dict(
        obstacles=south_wall,
        xy=np.array([-2.66, -0.94]),
        waypoints=np.array([[-2.94, -1.3], [-2.95, -1.65], [-2.65, -1.85], [1.45, -2.85], GOAL]),
        hits=np.array([[-2.65, -1.25]]),
        kept=True,
    )
    across = dict(
        obstacles=np.zeros(SPEC.shape, bool),
        xy=np.array([-4.0, 0.0]),
        waypoints=np.array([[-2.0, 2.0], [2.0, 2.0], GOAL]),
        hits=np.array([-3.0, 1.0]) + np.outer(np.linspace(-1.5, 1.5, 31), [-0.7071, 0.7071]),
        kept=False,
    )
    for case in (corner, across):
        particles = case["xy"] + np.array([[0.0, 0.0], [0.03, -0.02], [-0.02, 0.03]])
        policy = ParticlePolicy(SPEC, case["obstacles"], GOAL, case["waypoints"])
        policy(np.column_stack([particles, np.zeros(3)]))
        policy.sense(case["hits"], particles)
        assert bool((policy._targets(particles) >= 0).all()) is case["kept"]
        ugv = UgvAgent(GOAL, SPEC)
        ugv.map.occupancy[case["obstacles"]] = OCCUPIED
        ugv.receive_waypoints(case["waypoints"])
        offsets = case["hits"] - case["xy"]
        angles, ranges = np.arctan2(offsets[:, 1], offsets[:, 0]), np.hypot(*offsets.T)
        ugv.observe_scan(case["xy"], angles, ranges, np.ones(len(ranges), bool), 3.0)
        assert (ugv.state.value == "waypoint_tracking") is case["kept"]


def test_a_particle_inside_a_walls_inflation_heads_out_of_it_as_the_ugv_does():
    """The UGV's A* starts from the nearest passable cell (astar.plan's snap); a particle
    pushed inside the inflation steers there instead of standing still."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    wall = (x > 0.4) & (x < 0.6) & (y < 3.0)
    policy = ParticlePolicy(SPEC, wall, GOAL)
    xy = np.array([[0.25, 0.0], [-2.0, 0.0]])  # 0.2 m from the wall's cells; in the open
    start = policy._route_starts(xy)
    cell = SPEC.world_to_cell(start[0])
    assert np.isfinite(policy._cost()[cell[0], cell[1]])
    assert start[0, 0] < xy[0, 0] and np.linalg.norm(start[0] - xy[0]) <= 0.5
    np.testing.assert_array_equal(start[1], xy[1])  # a particle in the open starts at itself
    carrot = policy._carrots(-1, xy[:1], start=start[:1])[0]
    assert carrot[0] < xy[0, 0]  # out of the inflation first, away from the wall
    ugv = UgvAgent(GOAL, SPEC)
    ugv.map.occupancy[wall] = OCCUPIED
    ugv.step(np.array([0.25, 0.0, 0.0]))
    assert ugv.route[1][0] <= xy[0, 0]  # the UGV's route starts at a snapped cell, west too


# ---------------------------------------------------------------- frontier navigation


def corridor_map():
    """Occupancy (ny, nx): a known corridor |y| < 1 from x = -3 to 3 between known walls,
    a known wall across it at x = 1.5 sealing off its east end, the rest unknown."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    x, y = centres[..., 0], centres[..., 1]
    occ = np.full(SPEC.shape, UNKNOWN, dtype=np.int8)
    occ[(np.abs(x) < 3.0) & (np.abs(y) < 1.3)] = FREE
    occ[(np.abs(x) < 3.0) & (np.abs(y) >= 1.0) & (np.abs(y) < 1.3)] = OCCUPIED
    occ[(np.abs(x - 1.5) < 0.1) & (np.abs(y) < 1.0)] = OCCUPIED
    occ[(np.abs(x + 1.0) < 0.5) & (np.abs(y) < 0.3)] = OCCUPIED  # a block mid-corridor
    return occ


@pytest.mark.parametrize(
    ("pose", "goal", "w_d", "w_theta"),
    [
        ((0.0, 0.0, 0.0), (4.5, 0.0), 1.0, 0.5),
        ((0.0, 0.5, np.pi / 2), (4.5, 3.0), 1.0, 0.5),
        ((-2.0, -0.6, np.pi), (-4.5, 2.0), 0.3, 1.0),
        ((0.5, -0.5, -2.0), (0.0, -4.0), 1.0, 0.0),
    ],
)
def test_one_particle_selects_the_agents_x_f(pose, goal, w_d, w_theta):
    occ = corridor_map()
    params = UgvParams(navigation="frontier", w_d=w_d, w_theta=w_theta)
    agent = UgvAgent(np.array(goal), SPEC, params)
    agent.map.occupancy[:] = occ
    expected = agent.select_frontier(np.array(pose), agent.goal)
    policy = ParticlePolicy(SPEC, occ == OCCUPIED, np.array(goal), None, params, occ != UNKNOWN)
    got = policy.select_frontiers(np.array([pose]), np.array([goal]))
    np.testing.assert_allclose(got[0], expected)
    # and the same among many particles at once, each row on its own
    many = policy.select_frontiers(np.array([pose, (0.0, 0.0, 3.0), pose]), np.array([goal] * 3))
    np.testing.assert_allclose(many[[0, 2]], [expected, expected])


WALL_GOAL = np.array([3.0, 0.0])  # beyond a 5 m wall across x = 0 from four starts at x = -3


def wall_truth() -> np.ndarray:
    """The ground truth (ny, nx) bool: a wall |x| < 0.15, |y| < 2.5."""
    centres = SPEC.cell_to_world(np.stack(np.indices(SPEC.shape), axis=-1))
    return (np.abs(centres[..., 0]) < 0.15) & (np.abs(centres[..., 1]) < 2.5)


def round_a_wall(policy: ParticlePolicy, cycles: int):
    """Drive four particles on ``policy`` towards :data:`WALL_GOAL` past :func:`wall_truth`,
    their beams sweeping it each cycle (unicycle steps of 0.1 s); yields (poses, v, omega)
    per cycle, the poses the commands were computed at."""
    truth = wall_truth()
    poses = np.array([[-3.0, y, 0.0] for y in (-0.4, 0.0, 0.3, 0.6)])
    angles = np.linspace(-np.pi, np.pi, 90, endpoint=False)
    for _ in range(cycles):
        hits, seen = sweep(truth, SPEC, poses[:, :2], poses[:, 2:3] + angles, 2.0)
        policy.sense(hits, poses[:, :2])
        policy.see(seen)
        v, omega = policy(poses)
        yield poses, v, omega
        poses = poses + 0.1 * np.column_stack(
            [v * np.cos(poses[:, 2]), v * np.sin(poses[:, 2]), omega]
        )


def frontier_policy() -> ParticlePolicy:
    params = UgvParams(navigation="frontier")
    return ParticlePolicy(SPEC, np.zeros(SPEC.shape, bool), WALL_GOAL, None, params)


def test_frontier_particles_reach_the_goal_round_a_wall_on_known_cells_only():
    truth, policy = wall_truth(), frontier_policy()
    done = np.zeros(4, bool)
    for poses, _, _ in round_a_wall(policy, 900):
        cells = SPEC.world_to_cell(poses[:, :2])
        assert policy.known[cells[:, 0], cells[:, 1]].all()
        assert not truth[cells[:, 0], cells[:, 1]].any()
        done |= np.linalg.norm(poses[:, :2] - WALL_GOAL, axis=1) < policy.params.goal_tolerance
        if done.all():
            break
    assert done.all()


def test_frontier_fields_of_former_frontier_cells_are_dropped_and_nothing_else_changes(
    monkeypatch,
):
    """A cell that is no frontier cell any more never becomes x_f* again, so its cost-to-go
    field is dropped at the next snapshot (they piled up to 0.85 GB on a 30 × 20 m
    mission); the particles steer exactly as a policy that keeps every field."""

    def drive(policy):
        commands, fields = [], 0
        for _, v, omega in round_a_wall(policy, 400):
            commands.append(np.column_stack([v, omega]))
            fields = max(fields, sum(isinstance(k, tuple) for k in policy._fields))
        return np.array(commands), fields

    policy = frontier_policy()
    steered, most = drive(policy)
    frontier = {int(c[0]) * SPEC.shape[1] + int(c[1]) for c in policy._snap().frontier}
    targeted = SPEC.world_to_cell(policy._per.xf) @ np.array([SPEC.shape[1], 1])
    held = {k[1] for k in policy._fields if isinstance(k, tuple)}
    assert held <= frontier | set(targeted.tolist())
    monkeypatch.setattr(ParticlePolicy, "_forget_frontier_fields", lambda self, cells: None)
    reference, most_kept = drive(frontier_policy())
    np.testing.assert_array_equal(steered, reference)
    assert most < most_kept, (most, most_kept)


def test_a_snapshot_mended_in_place_holds_the_edge_costs_of_its_own_map():
    """New obstacles, like newly known cells, mend the last snapshot's edge costs in place
    instead of making them afresh; they must stay those of the snapshot's map."""
    from sos_mj.planning.astar import edge_costs

    policy, previous, walls_before, mended_for_walls = frontier_policy(), None, 0, 0
    for _ in round_a_wall(policy, 150):
        snap, walls = policy._snap(), int(policy.obstacles.sum())
        np.testing.assert_array_equal(snap.edges, edge_costs(snap.cost, SPEC.res))
        if previous is not None and walls > walls_before:
            mended_for_walls += snap.edges is previous.edges
        previous, walls_before = snap, walls
    assert mended_for_walls > 5, mended_for_walls  # the wall came in over many scans


def test_route_particles_ignore_the_known_layer():

    policy = ParticlePolicy(
        SPEC, np.zeros(SPEC.shape, bool), GOAL, None, UgvParams(), np.zeros(SPEC.shape, bool)
    )
    assert not policy.frontier
    v, _ = policy(np.array([[-4.0, 0.0, 0.0]]))  # unknown floor ahead: straight on
    assert v[0] > 0.4


@pytest.mark.parametrize("drop_rule", ["ahead", "path"])
def test_the_particles_left_out_of_the_drop_test_are_never_blocked(drop_rule):
    """The cheap look over every particle at once leaves out only particles whose path no
    new cell comes near: blocks_waypoints says none of them is blocked, and it still
    leaves most of them out when the cells are off to one side."""
    from sos_mj.agents.ugv import blocks_waypoints, drop_reach

    params = UgvParams(detour_slack=0.0, drop_rule=drop_rule)
    policy, _ = policy_with_waypoints(params)
    reach = drop_reach(params, SPEC.res)
    rng = np.random.default_rng(2)
    left_out = 0
    for _ in range(200):
        xy = rng.uniform(-4.0, 4.0, size=(16, 2))
        targets = rng.integers(-1, 3, size=16)
        centres = rng.uniform(-4.0, 4.0, size=(int(rng.integers(1, 6)), 2))
        near = policy._may_block(centres, xy, targets, reach)
        assert not near[targets < 0].any()
        for i in np.flatnonzero((targets >= 0) & ~near):
            ahead = policy.waypoints[targets[i] :]
            assert not blocks_waypoints(centres, xy[i], ahead, GOAL, reach, params)
            left_out += 1
    assert left_out > 1000


@pytest.mark.parametrize("seed", range(8))
def test_a_frontier_field_swept_part_way_descends_as_the_whole_field_after_the_map_moves_on(
    seed,
):
    """A frontier cell's field is kept from the map it was made on while the particles'
    map grows (cells found passable, obstacles found): the partial sweep, carried on
    wherever a descent's cells or their neighbours lie beyond it, gives the very moves of
    the whole field on the map they are made on."""
    from sos_mj.agents.particle_policy import _FrontierField
    from sos_mj.planning.astar import edge_costs
    from sos_mj.planning.navfield import cost_to_go, descent_paths

    rng = np.random.default_rng(seed)
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(80, 120))
    made_on = np.where(rng.random(spec.shape) < 0.12, np.inf, 1.0)
    made_on[rng.random(spec.shape) < 0.1] = 2.5  # mud
    free = np.argwhere(np.isfinite(made_on))
    target = tuple(int(v) for v in free[rng.integers(len(free))])
    whole = cost_to_go(made_on, target, spec.res)
    field = _FrontierField(target, made_on, lambda f: edge_costs(f.cost, spec.res))
    now = made_on.copy()
    for _ in range(4):  # the map moves on: cells found passable, and obstacles
        now[rng.random(spec.shape) < 0.05] = 1.0
        now[rng.random(spec.shape) < 0.03] = np.inf
        edges = edge_costs(now, spec.res)
        near = free[np.linalg.norm(free - np.array(target), axis=1) < 10]
        xy = spec.cell_to_world(near[rng.choice(len(near), 6)]) + rng.uniform(-0.04, 0.04, (6, 2))
        toward = spec.cell_to_world(np.array(target))
        field.settle(np.clip(spec.world_to_cell(xy), 0, np.array(spec.shape) - 1))
        while True:
            paths = descent_paths(field.values, now, spec, xy, 30, toward, edges)
            if field.settled_round(spec.world_to_cell(paths)):
                break
        np.testing.assert_array_equal(paths, descent_paths(whole, now, spec, xy, 30, toward, edges))
    assert np.isfinite(field.values).sum() < np.isfinite(whole).sum()  # it did stop short


def test_a_waypoint_in_the_inflation_is_passed_in_the_cell_the_route_to_it_ends_in():
    """The route to a waypoint on a wall ends in the nearest passable cell, farther from the
    waypoint than waypoint_tolerance: only with pass_at_route_end does a particle standing
    there pass it. Elsewhere as far from it, it does not."""
    wall = np.zeros(SPEC.shape, bool)
    wall[30:60, 50] = True  # a wall along y at x = 0.05 m, y from -2 to 1 m
    waypoints = np.array([[0.05, 0.0], [2.0, 2.0], GOAL])  # the first on the wall
    for pass_at_route_end in (False, True):
        policy = ParticlePolicy(
            SPEC, wall, GOAL, waypoints, CROSSING_ONLY, pass_at_route_end=pass_at_route_end
        )
        end = SPEC.cell_to_world(np.array(policy._target_cell(waypoints[0])))
        assert np.linalg.norm(end - waypoints[0]) > CROSSING_ONLY.waypoint_tolerance
        away = waypoints[0] + (end - waypoints[0]) * np.array([1.0, -1.0])  # mirrored in y
        xy = np.array([end, away, [-3.0, 0.0]])
        expected = [1 if pass_at_route_end else 0, 0, 0]
        assert policy._targets(xy).tolist() == expected
