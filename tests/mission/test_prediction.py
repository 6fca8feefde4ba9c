"""The UAV's particle prediction of the UGV (paper Sec. V-D)."""

import numpy as np
import pytest

from sos_mj.experiments.run import run_mission
from sos_mj.mapping.truth import grid_spec_for, rasterise
from sos_mj.mission.prediction import ParticlePredictor
from sos_mj.planning.clusters import cluster_particles, n_clusters
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import paths
from sos_mj.sim.world import World

DELTA_C = 1.0  # m, δ_c


def predictor_at_start(path, seed=0):
    """A predictor whose belief is the whole truth, seeded from the UGV at its start."""
    scen = load_scenario(path)
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    pred = ParticlePredictor(scen.info, spec, rng=np.random.default_rng(seed))
    pred.set_belief(truth.occupancy == 1, truth.ct)
    world = World(scen, with_uav=False)
    known = np.zeros(spec.shape, dtype=bool)  # the UGV has seen nothing yet
    pred.reseed(0.0, *world.ugv_state(), world.command, known)
    return pred


def test_open_field_particle_mean_tracks_the_real_ugv_alone_within_0_3_m_over_10_s(tmp_path):
    path = tmp_path / "open.xml"
    path.write_text(
        '<mujoco model="open"><worldbody><geom name="floor" type="plane" size="8 4 0.1"/>'
        '<site name="start" pos="-6 -1 0" euler="0 0 20"/><site name="goal" pos="6 1.5 0"/>'
        "</worldbody></mujoco>"
    )
    real = run_mission(path, "ugv_alone", seed=0).trajectory  # [t, x, y, yaw] per cycle
    pred = predictor_at_start(path)
    for _ in range(100):
        pred.step()
    mean, times = pred.trajectory()
    for t, xy in zip(times[1:], mean[1:], strict=True):
        row = real[np.argmin(np.abs(real[:, 0] - t))]
        assert np.linalg.norm(xy - row[1:3]) < 0.3, t


def test_fork_splits_the_particles_before_the_ugv_reaches_the_fork():
    pred = predictor_at_start(paths.SCENARIOS / "fork.xml")
    block_west = -1.0  # the splitting block's west face, m
    split_at = None
    for _ in range(250):
        positions = pred.step()
        if n_clusters(cluster_particles(positions, DELTA_C)) > 1:
            split_at = positions.mean(axis=0)
            break
    assert split_at is not None, "the particles never split"
    assert split_at[0] < block_west  # predicted while the mean is still short of the block
    sides = np.sign(positions[:, 1])
    assert (sides > 0).any() and (sides < 0).any()  # one cluster each way


def test_the_stacked_history_is_the_history_stacked_through_growth_and_replays():
    """The array grown in place equals np.stack of the history list at every period, past
    its first buffer's end, and again after a replay starts the history afresh."""
    pred = predictor_at_start(paths.SCENARIOS / "fig1_blocked.xml")
    for k in range(150):
        pred.step()
        if k % 7 == 0 or k > 120:
            stacked = pred.stacked_history()
            assert stacked.tobytes() == np.stack(pred.history).tobytes()
            assert not stacked.flags.writeable
    pred.replay(until=pred.times[0] + 2.0)
    assert pred.stacked_history().tobytes() == np.stack(pred.history).tobytes()


@pytest.mark.parametrize("seed", [0, 1])
def test_same_seed_gives_the_same_prediction(seed):
    runs = []
    for _ in range(2):
        pred = predictor_at_start(paths.SCENARIOS / "fig1_blocked.xml", seed)
        for _ in range(30):
            pred.step()
        runs.append(pred.trajectory()[0])
    assert runs[0].tobytes() == runs[1].tobytes()


def test_frontier_particles_track_the_real_frontier_ugv_in_the_open(tmp_path):
    from sos_mj.agents.ugv import UgvParams
    from sos_mj.mission.runner import MissionConfig, run
    from sos_mj.mission.strategies import UgvAlone
    from sos_mj.sim import rosbot

    path = tmp_path / "open.xml"
    path.write_text(
        '<mujoco model="open"><worldbody><geom name="floor" type="plane" size="8 4 0.1"/>'
        '<site name="start" pos="-6 -1 0" euler="0 0 20"/><site name="goal" pos="6 1.5 0"/>'
        "</worldbody></mujoco>"
    )
    ugv = UgvParams(radius=rosbot.RADIUS, navigation="frontier")
    real = run(load_scenario(path), UgvAlone(), 0, MissionConfig(ugv=ugv)).trajectory
    scen = load_scenario(path)
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    pred = ParticlePredictor(scen.info, spec, ugv_params=ugv, rng=np.random.default_rng(0))
    pred.set_belief(truth.occupancy == 1, truth.ct)
    world = World(scen, with_uav=False)
    nothing = np.zeros(spec.shape, dtype=bool)  # the UGV has seen nothing yet
    pred.reseed(0.0, *world.ugv_state(), world.command, nothing, None, nothing)
    for _ in range(100):
        pred.step()
    assert pred.policy.frontier and pred.policy.known.any()
    mean, times = pred.trajectory()
    for t, xy in zip(times[1:], mean[1:], strict=True):
        row = real[np.argmin(np.abs(real[:, 0] - t))]
        # looser than route mode's 0.3 m: the particles start from no known cells and pick
        # their own x_f* on a union map (agents.particle_policy's docstring)
        assert np.linalg.norm(xy - row[1:3]) < 0.5, t


def test_the_beams_cast_map_what_every_beam_of_every_particle_would():
    """Only beams aimed at a mapped cell the particles lack, from particles within reach,
    are cast: a scan gives the particles' map the cells every beam would hit. Each check
    starts the particles' map empty, so the scan has the walls in reach to find."""
    from sos_mj.mapping.raycast import sweep

    pred = predictor_at_start(paths.SCENARIOS / "fig1_blocked.xml")
    lidar = pred.params.lidar
    found = 0
    for _ in range(8):
        for _ in range(25):
            pred.step()
        poses = pred.poses()
        angles = poses[:, 2:3] + lidar.local_angles()[None]
        hits, _ = sweep(pred._belief, pred.spec, poses[:, :2], angles, lidar.max_range)
        cells = pred.spec.world_to_cell(hits)
        every = np.zeros(pred.spec.shape, dtype=bool)
        every[cells[:, 0], cells[:, 1]] = True
        pred.policy.obstacles[:] = False
        pred._sense()
        np.testing.assert_array_equal(pred.policy.obstacles, every)
        found += int(every.sum())
    assert found > 0  # the particles came within reach of walls


def test_a_prediction_replayed_after_every_particle_stalled_drives_round_the_new_block(tmp_path):
    """Particles that drove where a block is mapped later stand in it for good; a replay in
    the new belief drives them round it instead (the UAV's dead-prediction guard)."""
    path = tmp_path / "open.xml"
    path.write_text(
        '<mujoco model="open"><worldbody><geom name="floor" type="plane" size="8 4 0.1"/>'
        '<site name="start" pos="-6 0 0"/><site name="goal" pos="6 0 0"/>'
        "</worldbody></mujoco>"
    )
    pred = predictor_at_start(path)
    for _ in range(60):
        pred.step()
    front, spec = pred.front.copy(), pred.spec
    centres = spec.cell_to_world(np.stack(np.indices(spec.shape), axis=-1))
    block = (np.abs(centres - front) < 0.6).all(axis=-1)  # 1.2 m square on the front
    pred.set_belief(block, np.ones(spec.shape))
    assert pred.all_stalled()
    until = pred.times[-1]
    pred.replay(until)
    assert not pred.all_stalled()
    assert pred.times[-1] >= until - 1e-9
    inside = np.stack(pred.history).reshape(-1, 2)
    cells = spec.world_to_cell(inside)
    assert not block[cells[:, 0], cells[:, 1]].any()


def test_a_prediction_supposed_to_have_dropped_its_waypoints_heads_for_the_goal(tmp_path):
    """Waypoints north of the straight line pull the particles north; replayed as having
    dropped them, the particles drive at the goal as the UGV alone does; supposed to have
    kept them, they go north again."""
    path = tmp_path / "open.xml"
    path.write_text(
        '<mujoco model="open"><worldbody><geom name="floor" type="plane" size="8 4 0.1"/>'
        '<site name="start" pos="-6 0 0"/><site name="goal" pos="6 0 0"/>'
        "</worldbody></mujoco>"
    )
    scen = load_scenario(path)
    spec = grid_spec_for(scen.info)
    pred = ParticlePredictor(scen.info, spec, rng=np.random.default_rng(0))
    pred.set_belief(np.zeros(spec.shape, dtype=bool), np.ones(spec.shape))
    world = World(scen, with_uav=False)
    waypoints = np.array([[-3.0, 2.5], [6.0, 0.0]])
    pred.reseed(0.0, *world.ugv_state(), world.command, np.zeros(spec.shape, bool), waypoints)
    until = 8.0

    def north_at_end(dropped: bool) -> float:
        pred.suppose_dropped(dropped)
        pred.replay(until)
        assert pred.times[-1] >= until - 1e-9
        return float(np.abs(pred.trajectory()[0][:, 1]).max())

    assert north_at_end(False) > 1.5 and pred.waypoints is not None
    assert north_at_end(True) < 0.3 and pred.waypoints is None
    # the handed waypoints are kept for a replay supposing again that the UGV kept them
    assert north_at_end(False) > 1.5 and pred.waypoints is not None
    pred.reseed(0.0, *world.ugv_state(), world.command, np.zeros(spec.shape, bool))
    pred.suppose_dropped(True)
    assert not pred.supposes_dropped  # nothing was handed: nothing to drop


def test_particles_pass_a_waypoint_on_a_wall_face_only_at_their_route_end(tmp_path):
    """A waypoint on a wall's face lies inside the planning inflation: the particles'
    descent ends in the nearest passable cell, farther from it than the UGV's
    waypoint_tolerance. Passing it there, they drive on round the wall's end to the
    next waypoint; passing only within the tolerance, they stand at the wall for good."""
    path = tmp_path / "wall.xml"
    path.write_text(
        '<mujoco model="wall"><worldbody><geom name="floor" type="plane" size="8 4 0.1"/>'
        '<geom name="obstacle_wall" type="box" pos="0 -1.75 0.3" size="0.15 2.25 0.3"/>'
        '<site name="start" pos="-3 -3 0"/><site name="goal" pos="6 0 0"/>'
        "</worldbody></mujoco>"
    )
    scen = load_scenario(path)
    spec = grid_spec_for(scen.info)
    truth = rasterise(scen.info, spec)
    # north along the wall's west side, to a waypoint on its face (as on b60_maze's wall A)
    waypoints = np.array([[-0.5, -2.5], [-0.15, -0.5], [2.0, 2.0], [6.0, 0.0]])
    # the UGV's map: its LiDAR's hits on the west face fall in the cells west of those
    # the wall's body covers (b60_maze's wall A is mapped so)
    face = np.column_stack([np.full(46, -0.15), np.linspace(-4.0, 0.5, 46)])
    mapped_by_lidar = truth.occupancy == 1
    mapped_by_lidar[tuple(spec.world_to_cell(face).T)] = True

    def east_after(seconds: float, pass_at_route_end: bool) -> np.ndarray:
        pred = ParticlePredictor(
            scen.info, spec, rng=np.random.default_rng(0), pass_at_route_end=pass_at_route_end
        )
        pred.set_belief(truth.occupancy == 1, truth.ct)
        world = World(scen, with_uav=False)
        obstacles = mapped_by_lidar.copy()
        pred.reseed(0.0, *world.ugv_state(), world.command, obstacles, waypoints)
        while pred.times[-1] < seconds - 1e-9:
            pred.step()
        return pred.history[-1][:, 0]

    assert (east_after(25.0, pass_at_route_end=False) < -0.15).all()  # all west of the wall
    assert (east_after(25.0, pass_at_route_end=True) > 0.15).all()  # all past it
