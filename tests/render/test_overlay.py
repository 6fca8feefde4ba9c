"""The world as it is in every render: terrain from the first frame, robots found and marked."""

import math

import mujoco
import numpy as np
import pytest

from sos_mj.render import video
from sos_mj.render.overlay import UGV_RGB, RobotMarks, robot_marks
from sos_mj.render.recorder import FrameRenderer, VideoOptions
from sos_mj.sensing.camera import CameraParams
from sos_mj.sim import paths
from sos_mj.sim.world import World

SCENE = """<mujoco model="look"><custom><numeric name="ct_mud_a" data="0.5"/></custom><worldbody>
  <geom name="floor" type="plane" size="4 3 0.1"/>
  <site name="start" pos="-3 0 0"/><site name="goal" pos="3 0 0"/>
  <geom name="water_a" type="box" pos="1.5 -1.5 0.003" size="0.8 0.6 0.003"/>
  <geom name="mud_a" type="box" pos="-1.5 -1.5 0.003" size="0.8 0.6 0.003"/>
</worldbody></mujoco>"""


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    path = tmp_path_factory.mktemp("look") / "look.xml"
    path.write_text(SCENE)
    return World.from_file(path)


def renderer_or_skip(model, options):
    try:
        return FrameRenderer(model, options)
    except video.RenderUnavailable as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")


def overview_pixel(model, data, xy, size) -> tuple[int, int]:
    """(row, col) of ground point ``xy`` in the top-down camera ``overview``."""
    cam = model.camera("overview").id
    cx, cy, height = data.cam_xpos[cam]
    width, rows = size
    focal = 0.5 * rows / math.tan(math.radians(model.cam_fovy[cam]) / 2)
    return int(rows / 2 - (xy[1] - cy) * focal / height), int(
        width / 2 + (xy[0] - cx) * focal / height
    )


def test_mud_and_water_show_from_the_first_frame(world):
    size = (320, 240)
    frames = renderer_or_skip(world.model, VideoOptions(size=size, overlays=False, text=False))
    image = frames.render(world.data).astype(float) / 255
    frames.close()
    r, c = overview_pixel(world.model, world.data, (-1.5, -1.5), size)
    mud = image[r - 3 : r + 4, c - 3 : c + 4].reshape(-1, 3).mean(0)
    r, c = overview_pixel(world.model, world.data, (1.5, -1.5), size)
    water = image[r - 3 : r + 4, c - 3 : c + 4].reshape(-1, 3).mean(0)
    r, c = overview_pixel(world.model, world.data, (0.0, 1.5), size)
    floor = image[r - 3 : r + 4, c - 3 : c + 4].reshape(-1, 3).mean(0)
    assert mud[0] > mud[1] + 0.08 > mud[2] + 0.16  # earth-brown: red > green > blue
    assert water[2] > water[0] + 0.3  # blue
    assert np.abs(mud - floor).max() > 0.15 and np.abs(water - floor).max() > 0.15


def test_robots_are_found_by_body_name_and_the_footprint_grows_with_height(world):
    data = mujoco.MjData(world.model)
    mujoco.mj_forward(world.model, data)
    marks = robot_marks(world.model, data)
    np.testing.assert_allclose(marks.ugv[:2], world.ugv_pose()[:2], atol=1e-9)
    np.testing.assert_allclose(marks.uav, world.uav_position(), atol=1e-9)
    assert marks.footprint == 0.0  # perched on the UGV
    qadr = world.model.jnt_qposadr[world.model.body("crazyflie/body").jntadr[0]]
    data.qpos[qadr : qadr + 3] = (0.0, 1.0, CameraParams().altitude)
    mujoco.mj_forward(world.model, data)
    marks = robot_marks(world.model, data)
    np.testing.assert_allclose(marks.uav[:2], (0.0, 1.0), atol=1e-9)
    assert marks.footprint == pytest.approx(CameraParams().radius, rel=0.02)


def test_the_ugv_reads_in_a_640x480_overview():
    world = World.from_file(paths.SCENARIOS / "fig1_blocked.xml", with_uav=False)
    size = (640, 480)
    bare = renderer_or_skip(world.model, VideoOptions(size=size, overlays=False, text=False))
    marked = renderer_or_skip(world.model, VideoOptions(size=size, text=False))
    plain, image = bare.render(world.data), marked.render(world.data)
    bare.close(), marked.close()
    r, c = overview_pixel(world.model, world.data, world.ugv_pose()[:2], size)
    halo = np.asarray(UGV_RGB) * 255
    near = np.abs(image.astype(float) - halo).max(axis=2) < 40
    near &= np.abs(plain.astype(float) - halo).max(axis=2) >= 40  # not in the bare frame
    rows, cols = np.nonzero(near[r - 40 : r + 41, c - 40 : c + 41])
    assert rows.size and cols.max() - cols.min() >= 24 and rows.max() - rows.min() >= 24


def test_legend_names_the_world_and_each_overlay_once_seen(world):
    frames = renderer_or_skip(world.model, VideoOptions(size=(640, 480)))
    labels = [label for _, label in frames.legend()]
    assert labels[:1] == ["UGV"] and {"mud", "water", "goal"} <= set(labels)
    assert "A*" not in labels
    from sos_mj.mission.video_frame import OverlayFrame

    with_legend = frames.render(world.data, None, OverlayFrame(astar=np.array([[0, 0], [1, 1]])))
    frames.close()
    assert "A*" in [label for _, label in frames.legend()]
    from sos_mj.planning.grid import GridSpec

    known = np.full((4, 4), -1, dtype=np.int8)
    known[0, :2] = 0  # free
    known[1, 0] = 3  # water, no mud
    frames._note(
        None, OverlayFrame(known_map=known, map_spec=GridSpec((0.0, 0.0), 0.1, (4, 4))), None
    )
    labels = [label for _, label in frames.legend()]
    assert "UAV map: free" in labels and "UAV map: water" in labels
    assert "UAV map: mud" not in labels and "UAV map: obstacle" not in labels
    bare = renderer_or_skip(world.model, VideoOptions(size=(640, 480), text=False))
    plain = bare.render(world.data, None, OverlayFrame(astar=np.array([[0, 0], [1, 1]])))
    bare.close()
    changed = np.abs(with_legend.astype(int) - plain).max(axis=2) > 0
    assert changed[-40:].mean() > 0.5  # the legend strip along the bottom


def test_marks_without_a_uav():
    assert RobotMarks(np.zeros(4)).uav is None


def test_no_overlay_is_drawn_over_a_robot(world):
    """Within a robot's footprint every overlay geom lies below the robot's body origin."""
    from sos_mj.render.overlay import OverlayDrawer
    from tests.render.test_recorder import _FakeScene, full_overlay

    ugv, overlay = full_overlay(world)
    data = mujoco.MjData(world.model)
    mujoco.mj_forward(world.model, data)
    marks = robot_marks(world.model, data)  # the UAV perched on the UGV
    # the overlay's items placed right on the robots
    centre = marks.ugv[:2]
    overlay = type(overlay)(
        **{**overlay.__dict__, "rendezvous": centre, "checkpoint": centre,
           "particles": np.repeat(centre[None], 5, 0), "clusters": np.zeros(5, int)}
    )  # fmt: skip
    scene = _FakeScene(4000)
    OverlayDrawer().draw(scene, ugv, overlay, marks, metres_per_px=0.03)
    body_z = min(marks.ugv[2], marks.uav[2])
    line = mujoco.mjtGeom.mjGEOM_LINE
    for geom in scene.geoms[: scene.ngeom]:
        start = np.asarray(geom.pos, dtype=float)
        if geom.type == line:  # a connector: from pos along the frame's z axis, size[2] long
            end = start + np.asarray(geom.mat).reshape(3, 3)[:, 2] * geom.size[2]
            top = max(start[2], end[2])
        else:
            end, top = start, start[2] + geom.size[2]
        s = np.clip(
            np.dot(centre - start[:2], (end - start)[:2])
            / max(1e-12, np.sum((end - start)[:2] ** 2)),
            0,
            1,
        )
        if np.hypot(*(start[:2] + s * (end - start)[:2] - centre)) < 0.12:
            assert top <= body_z, (geom.type, start, end)
