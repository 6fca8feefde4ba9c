"""Mission videos: frame count, a reference frame, overlays within maxgeom, the same mission JSON.

Set ``SOS_MJ_UPDATE_REFERENCE=1`` to rewrite ``tests/data/render_reference.png``
(after a deliberate change to the look of the overlays).
"""

import json
import os
from pathlib import Path

import imageio_ffmpeg
import mediapy
import numpy as np
import pytest

from sos_mj import cli
from sos_mj.mapping.truth import grid_spec_for, terrain_truth
from sos_mj.mission.video_frame import OverlayFrame
from sos_mj.render import video
from sos_mj.render.overlay import OverlayDrawer, UgvView, merge_cells
from sos_mj.render.recorder import FrameRenderer, VideoOptions
from sos_mj.render.text import burn_text
from sos_mj.sim.world import World

REFERENCE = Path(__file__).parents[1] / "data" / "render_reference.png"
RMS_TOLERANCE = 6.0  # grey levels of 255; renderers differ in antialiasing, not in content

SCENE = """<mujoco model="rec"><custom><numeric name="ct_mud_a" data="0.5"/></custom><worldbody>
  <geom name="floor" type="plane" size="2.5 1.2 0.1"/>
  <site name="start" pos="-2 0 0"/><site name="goal" pos="2 0 0"/>
  <geom name="obstacle_a" type="box" pos="0 0.5 0.3" size="0.15 0.5 0.3"/>
  <geom name="water_a" type="box" pos="0.9 -0.8 0.003" size="0.4 0.3 0.003"/>
  <geom name="mud_a" type="box" pos="-0.9 -0.8 0.003" size="0.4 0.3 0.003"/>
</worldbody></mujoco>"""


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "rec.xml"
    path.write_text(SCENE)
    return path


def renderer_or_skip(model, options):
    try:
        return FrameRenderer(model, options)
    except video.RenderUnavailable as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")


def full_overlay(world: World) -> tuple[UgvView, OverlayFrame]:
    """A fixed overlay with every kind of item: the left half of the map known."""
    spec = grid_spec_for(world.info, 0.1)
    known, _ = terrain_truth(world.info, spec)
    known = known.astype(np.int8)
    known[:, spec.shape[1] // 2 :] = -1
    rng = np.random.default_rng(7)
    particles = np.concatenate(
        [rng.normal([-1, 0.4], 0.15, (40, 2)), rng.normal([-1, -0.4], 0.15, (40, 2))]
    )
    s = np.linspace(0, 1, 30)
    frame = OverlayFrame(
        predicted=np.stack([-2 + 4 * s, 0.6 * np.sin(np.pi * s)], 1),
        particles=particles,
        clusters=np.repeat([0, 1], 40),
        astar=np.array([[-1.0, -0.3], [0.5, -0.3], [2.0, 0.0]]),
        mppi=np.array([[-1.0, -0.4], [0.5, -0.4], [2.0, 0.0]]),
        rendezvous=np.array([-1.5, 0.3]),
        checkpoint=np.array([-0.4, 0.0]),
        uav_state="explore",
        known_map=known,
        map_spec=spec,
    )
    ugv = UgvView(route=np.array([[-2.0, 0.0], [-0.3, -0.2], [2.0, 0.0]]), waypoints=None)
    return ugv, frame


def test_reference_frame_matches(scene_file):
    world = World.from_file(scene_file, with_uav=False)
    frames = renderer_or_skip(world.model, VideoOptions(size=(160, 120), text_px=10))
    ugv, overlay = full_overlay(world)
    image = frames.render(world.data, ugv, overlay, ["t = 0.0 s", "UAV: explore"])
    assert frames.drawer.dropped == 0
    frames.close()
    if os.environ.get("SOS_MJ_UPDATE_REFERENCE"):
        mediapy.write_image(REFERENCE, image)
    reference = mediapy.read_image(REFERENCE)
    assert REFERENCE.stat().st_size <= 50_000
    rms = float(np.sqrt(np.mean((image.astype(float) - reference[..., :3]) ** 2)))
    print(f"reference frame RMS difference: {rms:.2f} grey levels")
    assert rms <= RMS_TOLERANCE
    bare = renderer_or_skip(world.model, VideoOptions(size=(160, 120), overlays=False, text=False))
    plain = bare.render(world.data)
    bare.close()
    assert np.sqrt(np.mean((plain.astype(float) - reference[..., :3]) ** 2)) > 3 * RMS_TOLERANCE


def test_overlays_never_pass_maxgeom(scene_file):
    world = World.from_file(scene_file, with_uav=False)
    frames = renderer_or_skip(
        world.model, VideoOptions(size=(64, 48), max_geom=world.model.ngeom + 20)
    )
    ugv, overlay = full_overlay(world)
    frames.render(world.data, ugv, overlay)  # must not raise
    assert frames.drawer.dropped > 0
    frames.close()


def test_video_has_duration_times_fps_frames_and_leaves_the_json_alone(
    scene_file, tmp_path, capsys
):
    plain, filmed, out = tmp_path / "plain.json", tmp_path / "filmed.json", tmp_path / "m.mp4"
    base = ["run", str(scene_file), "--strategy", "ugv_alone", "--seed", "2"]
    assert cli.main([*base, "--json", str(plain)]) == 0
    argv = [*base, "--json", str(filmed), "--video", str(out), "--size", "96x64", "--fps", "20"]
    try:
        code = cli.main([*argv, "--view", "both"])
    except video.RenderUnavailable as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")
    if code == 2 and "offscreen rendering failed" in capsys.readouterr().err:
        pytest.skip("no offscreen OpenGL here")
    assert code == 0
    a, b = json.loads(plain.read_text()), json.loads(filmed.read_text())
    for key in ("wall_time_s", "realtime_factor"):
        a.pop(key), b.pop(key)
    assert a == b
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == round(a["mission_time_s"] * 20)
    reader = imageio_ffmpeg.read_frames(str(out))
    assert next(reader)["size"] == (192, 64)  # two views side by side
    reader.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["filmed.json", "m.mp4", "plain.json"]


def test_merge_cells_tiles_the_mask_exactly_with_few_boxes():
    rng = np.random.default_rng(3)
    mask = rng.random((30, 40)) < 0.3
    mask[5:20, 10:30] = True  # one blob
    rects = merge_cells(mask)
    cover = np.zeros(mask.shape, dtype=int)
    for iy0, iy1, ix0, ix1 in rects:
        cover[iy0:iy1, ix0:ix1] += 1
    np.testing.assert_array_equal(cover, mask.astype(int))  # disjoint, exact
    blob = np.zeros((100, 160), dtype=bool)
    blob[10:60, 20:90] = True
    assert len(merge_cells(blob)) == 1
    assert len(merge_cells(np.zeros((4, 4), dtype=bool))) == 0


def test_known_map_boxes_are_cached_while_the_map_stands(scene_file):
    world = World.from_file(scene_file, with_uav=False)
    _, overlay = full_overlay(world)
    drawer = OverlayDrawer()
    scene = _FakeScene(2000)
    drawer.draw(scene, None, overlay)
    tiles = drawer._tiles
    drawer.draw(_FakeScene(2000), None, overlay)
    assert drawer._tiles is tiles


def test_burn_text_draws_in_the_corner_only():
    frame = np.full((60, 200, 3), 200, dtype=np.uint8)
    burn_text(frame, ["t = 12.5 s", "UAV: explore"], size_px=12)
    assert (frame[:30, :100] != 200).any()
    assert (frame[45:, 150:] == 200).all()


class _FakeScene:
    """Enough of an mjvScene for the drawer: geoms, ngeom, maxgeom."""

    def __init__(self, maxgeom: int):
        import mujoco

        self.geoms = [mujoco.MjvGeom() for _ in range(maxgeom)]
        self.ngeom, self.maxgeom = 0, maxgeom


def test_the_caption_names_the_strategy():
    from sos_mj.render.recorder import MissionRecorder, strategy_title

    assert MissionRecorder("x.mp4", strategy="proposed").title == "Proposed (UAV-assisted)"
    assert strategy_title("ugv_alone") == "UGV Alone" and strategy_title("other") == "other"
