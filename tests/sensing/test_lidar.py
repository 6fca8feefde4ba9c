"""The planar LiDAR: exact ranges, what it must not see, noise, and the batched variant."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from mujoco import batch as mjbatch

from sos_mj.scenario.compose import compile_world
from sos_mj.sensing.lidar import BatchLidar, Lidar, LidarParams
from sos_mj.sim import groups

from .conftest import load

# A free body carrying the LiDAR site, a yawed box and a cylinder at known poses.
ANALYTIC_XML = """
<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" group="0"/>
    <geom name="box" type="box" pos="1.2 0.3 0.3" size="0.2 0.4 0.3" euler="0 0 0.5" group="1"/>
    <geom name="post" type="cylinder" pos="-0.8 -0.9 0.3" size="0.25 0.3" group="1"/>
    <geom name="far" type="box" pos="0 4 0.3" size="1 0.1 0.3" group="1"/>
    <body name="bot" pos="0 0 0.1">
      <freejoint/>
      <geom type="sphere" size="0.05" group="3"/>
      <site name="rosbot/lidar" pos="0.02 0.01 0.05"/>
    </body>
  </worldbody>
</mujoco>
"""
BOX = ((1.2, 0.3), 0.5, (0.2, 0.4))  # centre, yaw, half extents
POST = ((-0.8, -0.9), 0.25)  # centre, radius


def _ray_box(o, d, centre, yaw, half):
    """Distance along unit rays d (n, 2) from o (2,) to a yawed rectangle, inf on a miss."""
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, s], [-s, c]])  # world -> local
    lo, ld = rot @ (o - centre), d @ rot.T
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (-np.asarray(half) - lo) / ld
        t2 = (np.asarray(half) - lo) / ld
    near = np.nanmax(np.minimum(t1, t2), axis=1)
    far = np.nanmin(np.maximum(t1, t2), axis=1)
    return np.where((near <= far) & (near > 0), near, np.inf)


def _ray_circle(o, d, centre, radius):
    m = o - centre
    b = d @ m
    disc = b**2 - (m @ m - radius**2)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0) & (t > 0), t, np.inf)


def _analytic_world(x=0.1, y=-0.2, yaw=0.7):
    model = mujoco.MjModel.from_xml_string(ANALYTIC_XML)
    data = mujoco.MjData(model)
    data.qpos[:3] = [x, y, 0.1]
    data.qpos[3:7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    mujoco.mj_forward(model, data)
    return model, data


def test_ranges_to_a_box_and_a_cylinder_are_exact():
    model, data = _analytic_world()
    scan = Lidar(model).scan(data)
    site = data.site("rosbot/lidar")
    np.testing.assert_allclose(scan.origin, site.xpos, atol=1e-12)
    d = np.stack([np.cos(scan.angles), np.sin(scan.angles)], axis=1)
    o = scan.origin[:2]
    expected = np.minimum(_ray_box(o, d, *BOX), _ray_circle(o, d, *POST))
    in_range = expected <= 2.0
    assert in_range.sum() > 40  # both shapes are in view
    np.testing.assert_array_equal(scan.hit, in_range)
    np.testing.assert_allclose(scan.ranges[in_range], expected[in_range], atol=1e-3)


def test_beam_angles_follow_the_sensor_yaw_in_the_world_frame():
    model, data = _analytic_world(yaw=0.7)
    scan = Lidar(model, LidarParams(beams=8)).scan(data)
    expected = 0.7 + np.arange(8) * np.pi / 4
    np.testing.assert_allclose(np.exp(1j * scan.angles), np.exp(1j * expected), atol=1e-12)
    assert np.all((scan.angles >= -np.pi) & (scan.angles < np.pi))


def test_beams_past_the_range_report_no_hit_at_max_range():
    model, data = _analytic_world()
    # The wall at y = 4 is in the beam plane but 4 m away.
    scan = Lidar(model, LidarParams(max_range=1.5)).scan(data)
    north = np.abs(scan.angles - np.pi / 2) < 0.2
    assert not scan.hit[north].any()
    np.testing.assert_array_equal(scan.ranges[~scan.hit], 1.5)
    assert scan.hit.any()
    long = Lidar(model, LidarParams(max_range=5.0)).scan(data)
    assert long.hit[north].all()


def test_water_mud_and_floor_give_no_returns(write_scenario):
    # Water and mud all round the start, every wall beyond the 2 m range.
    path = write_scenario(
        """
        <geom name="floor" type="plane" size="4 4 0.1"/>
        <site name="start" pos="0 0 0"/><site name="goal" pos="3 3 0"/>
        <geom name="water_east" type="box" pos="1.0 0 0" size="0.4 1.5 0.01"/>
        <geom name="water_west" type="cylinder" pos="-1.2 0 0" size="0.5 0.01"/>
        <geom name="mud_north" type="box" pos="0 1.2 0" size="1.5 0.4 0.01"/>
        <geom name="mud_south" type="box" pos="0 -1.0 0" size="1.5 0.3 0.01"/>
        """,
        custom='<numeric name="ct_mud_north" data="0.3"/>',
    )
    scen = load(path)
    assert len(scen.info.water) == 2 and len(scen.info.mud) == 2
    model = compile_world(scen)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    scan = Lidar(model).scan(data)
    assert not scan.hit.any()
    np.testing.assert_array_equal(scan.ranges, 2.0)
    # The same rays without the group mask would have hit the robot itself.
    geomid = np.zeros(1, dtype=np.int32)
    assert mujoco.mj_ray(model, data, scan.origin, np.array([1.0, 0, 0]), None, 1, -1, geomid) > 0


def test_the_uav_hovering_in_the_beam_plane_is_not_seen(write_scenario):
    path = write_scenario(
        '<geom name="floor" type="plane" size="4 4 0.1"/>'
        '<site name="start" pos="0 0 0"/><site name="goal" pos="3 3 0"/>'
    )
    model = compile_world(load(path))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    origin = data.site("rosbot/lidar").xpos.copy()
    uav = model.joint("crazyflie/root").qposadr[0]
    data.qpos[uav : uav + 3] = origin + [0.6, 0.0, 0.0]
    mujoco.mj_forward(model, data)
    # Sanity: a ray that may see the UAV's collision group does hit it at 0.6 m - 0.046 m.
    geomid = np.zeros(1, dtype=np.int32)
    seen = np.array(groups.mask(groups.UAV_COLLISION), dtype=np.uint8)
    dist = mujoco.mj_ray(model, data, origin, np.array([1.0, 0, 0]), seen, 1, -1, geomid)
    assert dist == pytest.approx(0.6 - 0.046, abs=1e-6)
    scan = Lidar(model).scan(data)
    assert not scan.hit.any()


def test_noise_is_reproducible_for_a_seed_and_leaves_misses_alone():
    model, data = _analytic_world()
    params = LidarParams(noise_std=0.01)
    a = Lidar(model, params, np.random.default_rng(7)).scan(data)
    b = Lidar(model, params, np.random.default_rng(7)).scan(data)
    c = Lidar(model, params, np.random.default_rng(8)).scan(data)
    exact = Lidar(model).scan(data)
    np.testing.assert_array_equal(a.ranges, b.ranges)
    assert not np.array_equal(a.ranges, c.ranges)
    np.testing.assert_array_equal(a.hit, exact.hit)
    np.testing.assert_array_equal(a.ranges[~a.hit], 2.0)
    error = a.ranges[a.hit] - exact.ranges[a.hit]
    assert 0.005 < error.std() < 0.02
    with pytest.raises(ValueError, match="Generator"):
        Lidar(model, params)


def test_batched_scans_equal_single_scans():
    model, data = _analytic_world()
    poses = [(0.1, -0.2, 0.7), (0.6, 0.2, -2.0), (-0.3, -0.5, 3.0)]
    sims = mjbatch.Batch(model, nsim=len(poses), nthread=1)
    qpos = sims.bind("qpos")
    for i, (x, y, yaw) in enumerate(poses):
        qpos[i, :3] = [x, y, 0.1]
        qpos[i, 3:7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
    scans = BatchLidar(model).scan(sims)
    assert scans.ranges.shape == (3, 360)
    for i, (x, y, yaw) in enumerate(poses):
        model_i, data_i = _analytic_world(x, y, yaw)
        single = Lidar(model_i).scan(data_i)
        np.testing.assert_allclose(scans.origin[i], single.origin, atol=1e-12)
        np.testing.assert_allclose(scans.angles[i], single.angles, atol=1e-12)
        np.testing.assert_array_equal(scans.hit[i], single.hit)
        np.testing.assert_allclose(scans.ranges[i], single.ranges, atol=1e-9)
    subset = BatchLidar(model).scan(sims, ids=np.array([2]))
    np.testing.assert_allclose(subset.ranges[0], scans.ranges[2])
