"""The UAV's downward camera: footprint, classification, hidden robots, and the two backends."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sos_mj.mapping.grid import OccupancyMap
from sos_mj.mapping.truth import grid_spec_for
from sos_mj.scenario.compose import compile_world
from sos_mj.sensing import camera as camera_mod
from sos_mj.sensing.camera import CameraParams, DownCamera, RenderUnavailable
from sos_mj.sensing.geometry import surface_normals
from sos_mj.sensing.terrain import Terrain
from sos_mj.sim import paths

from .conftest import egl_reason, load

EMPTY = (
    '<geom name="floor" type="plane" size="6 6 0.1"/>'
    '<site name="start" pos="-5 -5 0"/><site name="goal" pos="5 5 0"/>'
)


def _world(path):
    scen = load(path)
    model = compile_world(scen)
    return scen.info, model, mujoco.MjData(model)


def _hover(model, data, x, y, z=3.0, roll=0.0, pitch=0.0):
    """Put the UAV at (x, y, z) m with the given attitude (rad) and update kinematics."""
    adr = model.joint("crazyflie/root").qposadr[0]
    quat = np.zeros(4)
    mujoco.mju_euler2Quat(quat, np.array([roll, pitch, 0.0]), "xyz")
    data.qpos[adr : adr + 7] = [x, y, z, *quat]
    mujoco.mj_forward(model, data)


def _needs_egl():
    reason = egl_reason()
    if reason:
        print(f"skipping: {reason}")
        pytest.skip(reason)


def test_surface_normals_match_mujoco_ray_normals():
    xml = """
    <mujoco><compiler angle="radian"/><worldbody>
      <geom type="box" pos="0 0 0.3" size="0.3 0.2 0.3" euler="0 0 0.4"/>
      <geom type="cylinder" pos="2 0 0.3" size="0.3 0.3"/>
      <geom type="sphere" pos="4 0 0.3" size="0.3"/>
      <geom type="ellipsoid" pos="6 0 0.3" size="0.4 0.2 0.3" euler="0 0 -0.7"/>
      <geom type="capsule" pos="8 0 0.2" size="0.2 0.4" euler="0 1.5707963 0.3"/>
    </worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    rng = np.random.default_rng(0)
    for gid in range(model.ngeom):
        centre = data.geom_xpos[gid]
        vec = rng.normal(size=(400, 3))
        vec /= np.linalg.norm(vec, axis=1, keepdims=True)
        origin = centre - 2.0 * vec[0]  # rays from one point, fanned around the geom
        aim = centre + rng.uniform(-0.25, 0.25, (400, 3)) - origin
        aim /= np.linalg.norm(aim, axis=1, keepdims=True)
        geomid = np.zeros(400, dtype=np.int32)
        dist, normal = np.zeros(400), np.zeros(1200)
        mujoco.mj_multiRay(
            model, data, origin, aim.ravel(), None, 1, -1, geomid, dist, normal, 400, np.inf
        )
        hit = geomid == gid
        assert hit.sum() > 100
        points = origin + dist[hit, None] * aim[hit]
        ours = surface_normals(model, data, geomid[hit], points)
        theirs = normal.reshape(-1, 3)[hit]
        # Rays that end exactly on an edge may take either face's normal.
        agree = np.einsum("ij,ij->i", ours, theirs) > 1 - 1e-6
        assert agree.mean() > 0.99, model.geom(gid).type


def test_footprint_is_the_disc_of_radius_ra_below_the_uav(write_scenario):
    info, model, data = _world(write_scenario(EMPTY))
    params = CameraParams()
    cam = DownCamera(model, info, params, backend="ray")
    h = params.altitude + model.cam_pos[cam.cam][2]
    assert model.cam_fovy[cam.cam] == pytest.approx(np.degrees(2 * np.arctan(3.0 / h)))
    assert params.radius == 3.0
    _hover(model, data, 0.5, -0.3)
    np.testing.assert_allclose(data.cam_xmat[cam.cam].reshape(3, 3)[:, 2], [0, 0, 1], atol=1e-9)
    view = cam.capture(data)
    np.testing.assert_allclose(view.nadir, [0.5, -0.3], atol=1e-9)
    dist = np.linalg.norm(view.points - view.nadir, axis=1)
    assert dist.max() <= 3.0 and dist.max() > 2.97
    assert np.all(view.classes == Terrain.FREE)
    # Every 0.1 m cell of the disc gets samples.
    spec = grid_spec_for(info)
    grid = OccupancyMap(spec)
    grid.integrate_classes(view.points, view.classes, view.ct)
    centres = spec.cell_to_world(np.indices(spec.shape).transpose(1, 2, 0))
    inside = np.linalg.norm(centres - view.nadir, axis=-1) < 2.9
    assert grid.observed[inside].all()


def test_a_tilted_uav_still_reports_only_the_disc_below_it(write_scenario):
    info, model, data = _world(write_scenario(EMPTY))
    cam = DownCamera(model, info, backend="ray")
    _hover(model, data, 0.0, 0.0, roll=0.3)
    view = cam.capture(data)
    assert np.linalg.norm(view.points - view.nadir, axis=1).max() <= 3.0
    # Rolled 17 degrees, the 45 degree half view reaches one end of the disc's y diameter only.
    near_axis = np.abs(view.points[:, 0]) < 0.5
    y = view.points[:, 1]
    caps = [np.sum(near_axis & (y > 2.6)), np.sum(near_axis & (y < -2.6))]
    assert min(caps) == 0 < max(caps)


def test_robots_are_hidden_from_the_camera(write_scenario, backend):
    info, model, data = _world(write_scenario(EMPTY))
    x, y = info.start[:2]
    _hover(model, data, x + 0.02, y, z=1.2)  # straight above the UGV
    with DownCamera(model, info, backend=backend) as cam:
        view = cam.capture(data)
    under = np.linalg.norm(view.points - [x, y], axis=1) < 0.09
    assert under.sum() > 20  # the floor under the UGV is seen through it
    assert np.all(view.classes == Terrain.FREE)


def _yawed_box_seen_from_aside(write_scenario):
    """A 0.6 m box yawed 30°, with the UAV hovering off its corner; (info, model, data, box)."""
    path = write_scenario(
        EMPTY + '<geom name="obstacle_box" type="box" pos="1 0.5 0.3" size="0.4 0.3 0.3"'
        ' euler="0 0 30"/>'
    )
    info, model, data = _world(path)
    _hover(model, data, -0.8, -0.6)
    return info, model, data, info.obstacles[0]


def test_obstacle_tops_report_the_obstacle_at_its_xy(write_scenario):
    info, model, data, box = _yawed_box_seen_from_aside(write_scenario)
    view = DownCamera(model, info, backend="ray").capture(data)
    obstacle = view.points[view.classes == Terrain.OBSTACLE]
    assert len(obstacle) > 500
    assert box.contains(obstacle, pad=1e-6).all()
    assert not box.contains(view.points[view.classes == Terrain.FREE]).any()
    # The sides project onto the outline; only a few top samples lie that close to it.
    assert _near_outline(box, obstacle).sum() < 20
    sides = DownCamera(model, info, CameraParams(min_up=-1.0), backend="ray").capture(data)
    assert _near_outline(box, sides.points[sides.classes == Terrain.OBSTACLE]).sum() > 200


def test_occluding_edges_are_the_rim_away_from_the_camera(write_scenario, backend):
    info, model, data, box = _yawed_box_seen_from_aside(write_scenario)
    with DownCamera(model, info, backend=backend) as cam:
        view = cam.capture(data)
    rim = view.points[view.edge]
    assert len(rim) > 50
    assert np.all(view.classes[view.edge] == Terrain.OBSTACLE)
    assert _near_outline(box, rim, tol=0.05).all()
    # Only the sides facing away from the camera hide floor behind them (a pixel at a
    # corner may be put on the other side).
    local = box.local(rim) / np.asarray(box.half_size)
    axis = np.argmax(np.abs(local), axis=1)
    normal_local = np.zeros_like(local)
    normal_local[np.arange(len(rim)), axis] = np.sign(local[np.arange(len(rim)), axis])
    c, s = np.cos(box.yaw), np.sin(box.yaw)
    normal = normal_local @ np.array([[c, s], [-s, c]])
    facing_away = np.einsum("ij,ij->i", normal, rim - view.nadir)
    assert np.mean(facing_away > -0.02) > 0.97
    assert np.sum(facing_away > 0.1) > 0.8 * len(rim)


def _near_outline(box, points, tol=5e-4):
    """Points (k, 2) within tol m inside a box footprint's outline."""
    margin = np.min(np.asarray(box.half_size) - np.abs(box.local(points)), axis=1)
    return margin < tol


def test_mud_and_water_carry_their_class_and_ct(hazard_path):
    info, model, data = _world(hazard_path)
    _hover(model, data, -2.3, -1.7)  # over the C_t = 0.4 bog
    view = DownCamera(model, info, backend="ray").capture(data)
    mud = view.classes == Terrain.MUD
    bog = info.mud[0]
    assert bog.footprint.name == "mud_bog"
    np.testing.assert_array_equal(bog.footprint.contains(view.points), mud)
    np.testing.assert_array_equal(view.ct[mud], 0.4)
    np.testing.assert_array_equal(view.ct[~mud], 1.0)
    _hover(model, data, 1.7, -0.4)  # over the pond
    view = DownCamera(model, info, backend="ray").capture(data)
    np.testing.assert_array_equal(info.water_at(view.points), view.classes == Terrain.WATER)


@pytest.mark.parametrize("backend", ["ray", "render"])
def test_water_wins_over_the_mud_it_lies_in(backend):
    if backend == "render":
        _needs_egl()
    info, model, data = _world(paths.SCENARIOS / "water_in_mud.xml")
    wet, muddy = 0, 0
    with DownCamera(model, info, backend=backend) as cam:
        for x, y in [(0.3, 0.3), (2.5, -1.6), (1.0, -1.0)]:  # the inner pool, the edge pool
            _hover(model, data, x, y)
            view = cam.capture(data)
            in_water = info.water_at(view.points)
            in_mud = info.ct_at(view.points) < 1.0
            np.testing.assert_array_equal(view.classes[in_water], Terrain.WATER)
            np.testing.assert_array_equal(view.ct[in_water], 1.0)
            dry_mud = in_mud & ~in_water
            np.testing.assert_array_equal(view.classes[dry_mud], Terrain.MUD)
            wet, muddy = wet + int((in_water & in_mud).sum()), muddy + int(dry_mud.sum())
    assert wet > 1000 and muddy > 1000  # both were seen, where they overlap and beside


def test_render_and_ray_backends_agree_on_footprint_cells(hazard_path):
    _needs_egl()
    info, model, data = _world(hazard_path)
    spec = grid_spec_for(info)
    agree = []
    with (
        DownCamera(model, info, backend="render") as rendered,
        DownCamera(model, info, backend="ray") as cast,
    ):
        for x, y, roll in [(0.5, 2.0, 0.0), (2.5, -2.0, 0.1), (-3.5, 1.0, -0.05), (4.0, 2.5, 0.0)]:
            _hover(model, data, x, y, roll=roll)
            maps = []
            for cam in (rendered, cast):
                grid = OccupancyMap(spec)
                view = cam.capture(data)
                grid.integrate_classes(view.points, view.classes, view.ct)
                maps.append(grid)
            seen = maps[0].observed | maps[1].observed
            agree.append(np.mean(maps[0].terrain()[seen] == maps[1].terrain()[seen]))
    print(f"render/ray agreement on footprint cells: {[f'{a:.2%}' for a in agree]}")
    assert min(agree) >= 0.98


def test_missing_egl_names_the_ray_backend(monkeypatch, write_scenario):
    info, model, data = _world(write_scenario(EMPTY))

    def no_gl(*args, **kwargs):
        raise mujoco.FatalError("an OpenGL platform library has not been loaded\ninto this process")

    monkeypatch.setattr(camera_mod.mujoco, "Renderer", no_gl)
    with pytest.raises(RenderUnavailable) as err:
        DownCamera(model, info, backend="render")
    message = str(err.value)
    assert "\n" not in message
    assert "EGL" in message and "--backend ray" in message
    with pytest.raises(ValueError, match="render or ray"):
        DownCamera(model, info, backend="lidar")
