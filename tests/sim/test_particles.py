"""Virtual particles: MuJoCo copies of the UGV in a belief world."""

import mujoco
import numpy as np
import pytest

from sos_mj.experiments import fidelity
from sos_mj.mapping.truth import grid_spec_for, rasterise
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths, rosbot
from sos_mj.sim.particles import (
    Grid,
    ParticleEngine,
    ParticleParams,
    _all_healthy,
    _terrain_under,
    _under_footprint,
    _vertex_heights,
    _vertex_heights_reference,
)
from sos_mj.sim.world import SimulationDiverged, World

OPEN_FIELD = """
<geom name="floor" type="plane" size="8 8 0.1"/>
<site name="start" pos="-6 0 0"/>
<site name="goal" pos="6 0 0"/>
"""


def engine_for(scen, **overrides):
    spec = grid_spec_for(scen.info)
    return ParticleEngine(scen.info, spec, ParticleParams(**overrides), np.random.default_rng(3))


@pytest.fixture(scope="module")
def field(tmp_path_factory):
    path = tmp_path_factory.mktemp("s") / "field.xml"
    path.write_text(f'<mujoco model="field"><worldbody>{OPEN_FIELD}</worldbody></mujoco>')
    return load_scenario(path)


def run_both(scen, engine, seconds=5.0, control=None):
    """Final positions of the world (2,) and of the particles (n, 2) under one closed loop."""
    truth, particles = fidelity.run_both(scen, engine, seconds, control)
    return truth[-1], particles[-1]


def test_coarse_particle_model_tracks_the_full_world_within_5_cm_after_10_s(field):
    """The 20 ms particle model against the 2 ms world, same closed loop, no noise."""
    engine = engine_for(field, n_particles=4, sigma_v=0, sigma_omega=0)
    truth, particles = run_both(field, engine, seconds=10.0)
    assert np.max(np.linalg.norm(particles - truth, axis=1)) < 0.05
    assert np.ptp(particles, axis=0).max() < 1e-12  # noise off: identical copies


@pytest.mark.parametrize("ct", [0.3, 0.5, 0.8])
def test_particles_track_the_world_within_5_cm_after_10_s_across_mud(tmp_path, ct):
    """Floor, the mud's edge and 10 s of mud, with the UAV's map of the mud as the belief."""
    scen = fidelity.mud_strip(ct)
    engine = fidelity.engine_for(scen, n_particles=4, sigma_v=0, sigma_omega=0)
    control = fidelity.slalom_controller((7, 0))
    truth, particles = run_both(scen, engine, seconds=10.0, control=control)
    assert truth[0] > -5.5 + 0.5  # it drove onto the mud
    assert np.max(np.linalg.norm(particles - truth, axis=1)) < 0.05


def test_noisy_particle_mean_tracks_the_full_world_within_5_cm_after_5_s(field):
    truth, particles = run_both(field, engine_for(field))
    assert np.linalg.norm(particles.mean(axis=0) - truth) < 0.05
    assert particles.std(axis=0).max() > 0.005  # the noise really spreads them


def test_mapped_obstacles_rise_from_the_heightfield_and_stop_particles():
    scen = load_scenario(paths.SCENARIOS / "fig1_blocked.xml")
    engine = engine_for(scen, n_particles=8)
    truth = rasterise(scen.info, grid_spec_for(scen.info))
    engine.set_belief(truth.occupancy == 1, truth.ct)
    model = engine.batch.get_model(0)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geom = np.zeros(1, np.int32)
    top = 2.0 - mujoco.mj_ray(model, data, [1.5, 0.5, 2.0], [0, 0, -1.0], None, 1, -1, geom)
    assert model.geom(geom[0]).name == "belief_obstacles" and top == pytest.approx(0.598, abs=1e-6)
    world = World(scen, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    for _ in range(200):  # 20 s straight at the pocket's back wall (x = 1.4)
        engine.advance(lambda p: (np.full(len(p), 0.5), np.zeros(len(p))))
    assert np.all(engine.positions()[:, 0] < 1.4 - 0.09)


def _drive(engine, periods):
    for _ in range(periods):
        engine.advance(lambda p: (np.full(len(p), 0.5), np.zeros(len(p))))


def _block_at(spec, xy, half):
    """Occupied cells (ny, nx) of a square of half side ``half`` m centred on ``xy``."""
    centres = spec.cell_to_world(np.argwhere(np.ones(spec.shape, dtype=bool)))
    inside = np.all(np.abs(centres - np.asarray(xy)) <= half, axis=1)
    return inside.reshape(spec.shape)


def test_a_particle_under_a_newly_mapped_obstacle_stalls_instead_of_being_flung(field):
    """An obstacle mapped where particles already drove: they stop, none is thrown out."""
    engine = engine_for(field, n_particles=8)
    world = World(field, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    _drive(engine, 20)  # 2 s east at 0.5 m/s
    spec = grid_spec_for(field.info)
    here = engine.positions().mean(axis=0)
    ahead = here + [3.0, 0.0]
    occupied = _block_at(spec, here, 0.3) | _block_at(spec, ahead, 0.3)
    engine.set_belief(occupied, np.ones(spec.shape))
    assert engine.stalled.all()
    stalled_at = engine.positions()
    _drive(engine, 10)
    np.testing.assert_array_equal(engine.positions(), stalled_at)
    assert np.all(engine._qpos[:, 2] < 0.2)  # still on the ground


def test_an_obstacle_mapped_away_from_the_particles_stalls_none(field):
    engine = engine_for(field, n_particles=8)
    world = World(field, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    _drive(engine, 5)
    spec = grid_spec_for(field.info)
    # a wall 0.4 m ahead: its nearest cell centre lies beyond the footprint plus a cell
    ahead = engine.positions().mean(axis=0) + [0.4 + 0.3, 0.0]
    engine.set_belief(_block_at(spec, ahead, 0.3), np.ones(spec.shape))
    assert not engine.stalled.any()
    before = engine.positions()
    _drive(engine, 2)
    assert np.all(engine.positions()[:, 0] > before[:, 0])  # they drive on
    engine.reseed(*world.ugv_state(), world.command)
    assert not engine.stalled.any()


def test_a_ugv_reseeded_inside_a_mapped_block_is_not_flung_and_the_block_beyond_holds(field):
    """The map's cells can overstate a wall under a UGV driving along it: the particles
    start on the ground the UGV stands on, and the rest of the block still stops them."""
    engine = engine_for(field, n_particles=8)
    world = World(field, with_uav=False)
    spec = grid_spec_for(field.info)
    x = world.ugv_state()[0][0]
    centres = spec.cell_to_world(np.argwhere(np.ones(spec.shape, dtype=bool)))
    # from 5 cm behind the robot's centre: the block's top lies under its front half
    block = (centres[:, 0] > x) & (centres[:, 0] < x + 2.0) & (np.abs(centres[:, 1]) < 1)
    engine.set_belief(block.reshape(spec.shape), np.ones(spec.shape))
    engine.reseed(*world.ugv_state(), world.command)
    for _ in range(10):  # 1 s at the block, turning
        engine.advance(lambda p: (np.full(len(p), 0.5), np.full(len(p), 0.5)))
    assert np.all(engine._qpos[:, 2] < 0.1)  # on the ground (0.042 m at rest), not 4 m up
    _drive(engine, 30)  # into the block: its cells clear of the footprint stop them
    assert np.all(engine.positions()[:, 0] < x + 0.1)


@pytest.mark.parametrize("seed", range(5))
def test_the_footprint_cells_are_those_a_fine_sampling_of_the_rosbot_overlaps(seed):
    """Each cell's raised block, slope included, is the square of half side one cell about
    its centre; the exact overlap test agrees with points sampled over the footprint."""
    rng = np.random.default_rng(seed)
    grid = Grid(origin=(-2.0, -1.0), res=0.1, shape=(20, 40))
    qpos = np.zeros(7)
    qpos[:2] = rng.uniform([-1.0, -0.5], [1.0, 0.5])
    yaw = rng.uniform(-np.pi, np.pi)
    qpos[3:7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    exact = _under_footprint(grid, qpos)

    def sampled(grow):
        hu, hv = rosbot.FOOTPRINT_HALF[0] + grow, rosbot.FOOTPRINT_HALF[1] + grow
        u, v = np.meshgrid(np.linspace(-hu, hu, 120), np.linspace(-hv, hv, 120))
        xy = qpos[:2] + np.stack(
            [u * np.cos(yaw) - v * np.sin(yaw), u * np.sin(yaw) + v * np.cos(yaw)], -1
        ).reshape(-1, 2)
        out = np.zeros(grid.shape, dtype=bool)
        for iy, ix in np.argwhere(out | True):
            centre = grid.cell_to_world(np.array([iy, ix]))
            out[iy, ix] = np.any(np.max(np.abs(xy - centre), axis=1) <= grid.res)
        return out

    assert exact.any()
    assert not np.any(sampled(0.0) & ~exact)  # every overlapped cell is found
    assert not np.any(exact & ~sampled(0.005))  # and none 5 mm clear of the footprint


def test_steps_taken_counts_each_particles_mujoco_steps_and_none_of_a_stalled_one(field):
    """The engine's step count is what MuJoCo's own clocks say each particle stepped."""
    engine = engine_for(field, n_particles=6)
    world = World(field, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    clocks = engine._time.copy()
    _drive(engine, 3)
    engine.stalled[[1, 4]] = True
    _drive(engine, 4)
    stepped = np.rint((engine._time - clocks) / engine.params.timestep).astype(int)
    assert stepped.tolist() == [35, 15, 35, 35, 15, 35]  # 5 substeps a period
    assert engine.steps_taken == stepped.sum()


def test_a_particle_mujoco_resets_raises_simulation_diverged(field):
    """MuJoCo resets a simulation whose accelerations blow up; the engine must not go on."""
    engine = engine_for(field, n_particles=4)
    world = World(field, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    engine._qvel[2, :3] = 1e12  # absurd speed: the unstable-acceleration check fires
    with pytest.raises(SimulationDiverged, match=r"virtual particles \[2\]"):
        _drive(engine, 1)


def test_a_dropping_engine_drops_a_diverged_simulation_and_steps_the_others_alike(field):
    """For a sampling planner one diverged sample is no loss: the engine holds it at its
    last sound pose and steps the rest as it would have without it."""
    world = World(field, with_uav=False)
    runs = []
    for sabotage in (False, True):
        spec = grid_spec_for(field.info)
        engine = ParticleEngine(
            field.info, spec, ParticleParams(n_particles=4), np.random.default_rng(3), True
        )
        engine.reseed(*world.ugv_state(), world.command)
        start = engine.positions()
        if sabotage:
            engine._qvel[2, :3] = 1e12  # absurd speed: the unstable-acceleration check fires
        _drive(engine, 3)
        runs.append((start, engine.positions(), engine.dropped.copy()))
    (_, clean, none), (start, spoilt, dropped) = runs
    assert not none.any() and dropped.tolist() == [False, False, True, False]
    assert spoilt[[0, 1, 3]].tobytes() == clean[[0, 1, 3]].tobytes()
    assert spoilt[2].tolist() == start[2].tolist()
    engine.reseed(*world.ugv_state(), world.command)
    assert not engine.dropped.any() and not engine.stalled.any()


def test_particles_on_mapped_mud_slow_to_its_ct(tmp_path):
    path = tmp_path / "mudfield.xml"
    path.write_text(f'<mujoco model="mudfield"><worldbody>{OPEN_FIELD}</worldbody></mujoco>')
    scen = load_scenario(path)
    engine = engine_for(scen, n_particles=4, sigma_v=0, sigma_omega=0)
    spec = grid_spec_for(scen.info)
    ct = np.ones(spec.shape)
    xy = spec.cell_to_world(np.indices(spec.shape).transpose(1, 2, 0))
    ct[xy[..., 0] > -3.0] = 0.5
    engine.set_belief(np.zeros(spec.shape, bool), ct)
    world = World(scen, with_uav=False)
    engine.reseed(*world.ugv_state(), world.command)
    straight = lambda p: (np.full(len(p), 0.5), np.zeros(len(p)))  # noqa: E731
    track = [engine.advance(straight)[0, 0] for _ in range(150)]
    floor_speed = (track[25] - track[5]) / 2.0
    mud_speed = (track[140] - track[110]) / 3.0
    assert mud_speed / floor_speed == pytest.approx(0.5, rel=0.10)


def test_same_seed_gives_identical_particles(field):
    first = run_both(field, engine_for(field, n_particles=8), seconds=2.0)[1]
    second = run_both(field, engine_for(field, n_particles=8), seconds=2.0)[1]
    assert first.tobytes() == second.tobytes()


def test_batched_particles_step_exactly_as_each_one_alone_in_mujoco(field):
    """The batch (persistent MjData, C++ threads) is plain mj_step per particle, bit for bit."""
    engine = engine_for(field, n_particles=4)
    world = World(field, with_uav=False)
    qpos, qvel = world.ugv_state()
    engine.reseed(qpos, qvel, np.zeros(2))
    turning = lambda poses: (np.full(len(poses), 0.4), 0.5 * np.sin(poses[:, 0]))  # noqa: E731
    controls, positions = [], []
    for _ in range(15):
        positions.append(engine.advance(turning))
        controls.append(engine._ctrl.copy())  # the wheel targets of the period just stepped
    for i in range(engine.n):
        data = mujoco.MjData(engine._models[i])
        data.qpos[:], data.qvel[:] = qpos, qvel
        mujoco.mj_forward(engine._models[i], data)
        for ctrl, expected in zip(controls, positions, strict=True):
            data.ctrl[:] = ctrl[i]
            for _ in range(engine._substeps):
                mujoco.mj_step(engine._models[i], data)
            assert data.qpos[:2].tobytes() == expected[i].tobytes()


def test_particles_alike_share_a_model_and_each_keeps_its_drawn_grip_across_terrain(field):
    spec = grid_spec_for(field.info)
    world = World(field, with_uav=False)
    alike = engine_for(field, n_particles=6)
    alike.reseed(*world.ugv_state(), world.command)
    assert len({id(model) for model in alike._models}) == 1
    drawn = engine_for(field, n_particles=6, friction_spread=0.3)
    drawn.reseed(*world.ugv_state(), world.command)
    traction = drawn._traction[0]
    grips = [model.geom_solref[traction, 1] for model in drawn._models]
    assert len(set(grips)) == 6
    drawn.set_belief(np.zeros(spec.shape, bool), np.full(spec.shape, 0.5))  # all mud now
    floor = drawn.model.geom("floor").id
    assert [model.geom_solref[traction, 1] for model in drawn._models] == grips
    assert all(
        model.geom_priority[floor] != drawn.model.geom_priority[floor] for model in drawn._models
    )  # every particle stands on mud's contact now
    assert len(drawn._shared) == 6  # the floor models no particle uses are dropped


def cells_under(grid, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The reference: rows and columns of the map cells under positions (n, 2), clipped."""
    cells = np.floor((xy - np.asarray(grid.origin)) / grid.res).astype(int)[:, ::-1]
    return tuple(np.clip(cells, 0, np.asarray(grid.shape) - 1).T)


def test_the_compiled_terrain_lookup_finds_the_cells_the_numpy_reference_finds(field):
    """_terrain_under against the numpy cell lookup on positions on and off the grid."""
    engine = engine_for(field, n_particles=4)
    g, rng = engine.grid, np.random.default_rng(7)
    ct_map = rng.choice([1.0, 0.3, 0.5], size=g.shape)
    xy = rng.uniform(-9.0, 9.0, size=(200, 2))  # the arena is 16 × 16 m: some fall off it
    xy[:50] = np.round(xy[:50] / g.res) * g.res + g.origin[0] % g.res  # on cell edges
    qpos = np.zeros((len(xy), 11))
    qpos[:, :2] = xy
    expected = ct_map[cells_under(g, xy)]
    ct, unchanged = np.empty(len(xy)), expected.copy()
    assert not _terrain_under(qpos, *g.origin, g.res, ct_map, unchanged, ct)
    assert ct.tobytes() == expected.tobytes()
    moved = unchanged.copy()
    moved[17] = np.nan  # a forced rewrite
    assert _terrain_under(qpos, *g.origin, g.res, ct_map, moved, ct)


def test_the_period_check_flags_a_non_finite_state_or_a_lagging_clock_but_a_stalled_one():
    qpos, started = np.zeros((3, 11)), np.zeros(3)
    time, stalled = np.full(3, 0.1), np.zeros(3, bool)
    assert _all_healthy(qpos, time, started, 0.09, stalled)
    time[1] = 0.0  # MuJoCo reset it: its clock did not advance
    assert not _all_healthy(qpos, time, started, 0.09, stalled)
    stalled[1] = True  # a stalled particle is not stepped, so its clock stands
    assert _all_healthy(qpos, time, started, 0.09, stalled)
    qpos[2, 5] = np.inf
    assert not _all_healthy(qpos, time, started, 0.09, stalled)


def test_vertex_heights_are_the_maximum_filter_reference_exactly():
    """The belief heightfield's vertices from slices of ORs equal the 3 × 3 maximum filter
    over the vertex grid, on grids from one cell to a 60 × 40 m arena's."""
    rng = np.random.default_rng(2)
    for shape in [(1, 1), (1, 7), (5, 3), (40, 60), (400, 600)]:
        for density in (0.0, 0.02, 0.3, 1.0):
            occupied = rng.random(shape) < density
            fast, slow = _vertex_heights(occupied), _vertex_heights_reference(occupied)
            assert fast.dtype == slow.dtype and fast.tobytes() == slow.tobytes()
