"""Sensors into maps: a scripted UGV drive (LiDAR) and a scripted UAV flight (camera)."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from sos_mj.mapping.grid import FREE, OCCUPIED, OccupancyMap, Terrain
from sos_mj.mapping.truth import grid_spec_for, rasterise
from sos_mj.sensing.camera import CameraParams, DownCamera
from sos_mj.sensing.lidar import Lidar, LidarParams
from sos_mj.sensing.rate import Throttle
from sos_mj.sim import paths
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import World

FIG1 = paths.SCENARIOS / "fig1_blocked.xml"


def _drive(world: World, script, params: LidarParams = LidarParams()) -> OccupancyMap:
    """Drive the UGV through ``script`` [(seconds, v, ω)], scanning at the LiDAR's rate."""
    lidar = Lidar(world.model, params)
    throttle = Throttle(params.rate)
    grid = OccupancyMap(grid_spec_for(world.info))
    for duration, v, omega in script:
        for _ in range(round(duration / world.control_period)):
            world.command_ugv(v, omega)
            world.step()
            if throttle.ready(world.time):
                s = lidar.scan(world.data)
                grid.integrate_scan(s.origin[:2], s.angles, s.ranges, s.hit, params.max_range)
    return grid


def _fully_inside(info, spec) -> np.ndarray:
    """Cells (ny, nx) whose centre and four corners all lie in an obstacle or off the arena."""
    iy, ix = np.indices(spec.shape)
    cells = np.stack([iy, ix], axis=-1)
    inside = np.ones(spec.shape, dtype=bool)
    for dx, dy in [(0, 0), (-1, -1), (-1, 1), (1, -1), (1, 1)]:
        xy = spec.cell_to_world(cells) + 0.5 * spec.res * np.array([dx, dy])
        inside &= info.obstacle_at(xy) | ~info.in_bounds(xy)
    return inside


def test_lidar_map_of_a_drive_has_no_phantom_obstacles_and_no_free_cells_in_obstacles():
    world = World.from_file(FIG1, with_uav=False)
    # Into the pocket until the back wall is in range, then a turn towards its north side.
    grid = _drive(world, [(8.0, 0.8, 0.0), (2.0, 0.3, 1.0)])
    assert world.ugv_pose()[0] > -1.0
    truth = rasterise(world.info, grid.spec)
    true_obstacle = truth.terrain() == Terrain.OBSTACLE  # walls too: off the arena is occupied
    occupied = grid.occupancy == OCCUPIED
    # The pocket's back wall, and the arena's west wall seen from the start.
    for x in (1.45, -8.05):
        assert occupied[:, grid.spec.world_to_cell(np.array([x, 0.0]))[1]].sum() > 15, x
    assert occupied.sum() > 80
    near_obstacle = ndimage.binary_dilation(true_obstacle, structure=np.ones((3, 3), bool))
    assert not (occupied & ~near_obstacle).any()
    free = grid.occupancy == FREE
    assert free.sum() > 1000
    assert not (free & _fully_inside(world.info, grid.spec)).any()


def test_water_never_appears_in_the_ugv_map(hazard_path):
    world = World.from_file(hazard_path, with_uav=False)
    grid = _drive(world, [(10.0, 0.6, 0.0)])
    assert world.ugv_pose()[0] > -1.5 and not world.in_water()
    truth = rasterise(world.info, grid.spec).terrain()
    water_seen = grid.observed & (truth == Terrain.WATER)
    mud_seen = grid.observed & (truth == Terrain.MUD)
    assert water_seen.sum() > 20 and mud_seen.sum() > 50  # the beams swept over both
    assert not grid.water.any()
    assert np.all(grid.occupancy[water_seen | mud_seen] == FREE)
    assert np.all(grid.ct == 1.0)


def test_camera_map_of_a_flight_matches_the_truth_with_the_scenario_ct(hazard_path, backend):
    world = World.from_file(hazard_path)
    params = CameraParams()
    grid = OccupancyMap(grid_spec_for(world.info))
    x0, y0 = world.info.start[:2]
    legs = [(x0, y0, 4.0), (-2.3, -1.7, 4.0), (1.7, -0.4, 4.0), (4.3, 2.2, 4.0)]
    throttle = Throttle(params.rate)
    with DownCamera(world.model, world.info, params, backend=backend) as cam:
        for x, y, duration in legs:
            world.command_uav(Setpoint(z=params.altitude, xy=(x, y)))
            for _ in range(round(duration / world.control_period)):
                world.step()
                at_altitude = abs(world.uav_position()[2] - params.altitude) < 0.1
                if at_altitude and throttle.ready(world.time):
                    view = cam.capture(world.data)
                    grid.integrate_classes(view.points, view.classes, view.ct)
    truth = rasterise(world.info, grid.spec)
    seen = grid.observed
    match = np.mean(grid.terrain()[seen] == truth.terrain()[seen])
    print(f"camera flight: {seen.sum()} footprint cells, {match:.2%} match the truth")
    assert seen.sum() > 3000
    assert match >= 0.95
    mud = seen & (grid.terrain() == Terrain.MUD) & (truth.terrain() == Terrain.MUD)
    assert mud.sum() > 500
    np.testing.assert_allclose(grid.ct[mud], truth.ct[mud], atol=1e-12)
    assert set(np.round(np.unique(grid.ct[mud]), 6)) == {0.4, 0.7}
