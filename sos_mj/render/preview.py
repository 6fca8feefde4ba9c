"""``sos-mj preview``: a scenario's composed world, top-down and in perspective, no mission.

:func:`render_preview` composes the world exactly as a mission does (both
robots attached, mud and water laid, arena walls, cameras), renders the top-down
camera ``overview`` beside a free perspective camera looking over the arena from
the south, with the robots' halos, the legend and the scenario's summary, and
writes one PNG. It takes a few seconds: the authoring loop for a scenario file.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from pathlib import Path

import numpy as np

from sos_mj.files import write_bytes_atomic
from sos_mj.render.recorder import FrameRenderer, VideoOptions
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim.world import World

log = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class PreviewOptions:
    """size: (width, height) px of each of the two views; elevation, azimuth: deg, of the
    perspective camera (MuJoCo's free-camera convention: azimuth 90 looks north)."""

    size: tuple[int, int] = (640, 480)
    elevation: float = -42.0
    azimuth: float = 90.0
    fovy: float = 45.0  # deg, MuJoCo's default free-camera field of view
    margin: float = 1.2  # the arena (walls included) fills about 1 / margin of the view


def perspective_camera(info: ScenarioInfo, options: PreviewOptions = PreviewOptions()):
    """A free ``mjvCamera`` whose view holds the whole arena, looking at its centre."""
    import mujoco

    x0, x1, y0, y1 = info.bounds
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = (0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0)
    cam.azimuth, cam.elevation = options.azimuth, options.elevation
    width, depth = (x1 - x0) + 0.4, (y1 - y0) + 0.4
    aspect = options.size[0] / options.size[1]
    tan = math.tan(math.radians(options.fovy) / 2)
    # the arena's far half shrinks with distance: fit the width across, the depth foreshortened
    sin = abs(math.sin(math.radians(options.elevation)))
    cam.distance = options.margin * max(
        0.5 * width / (aspect * tan), 0.5 * depth * sin / tan + 0.5 * depth
    )
    return cam


def preview_image(path: str | Path, options: PreviewOptions = PreviewOptions()) -> np.ndarray:
    """The preview (height, 2 × width, 3) uint8 of the scenario at ``path``."""
    world = World.from_file(path)
    video_options = VideoOptions(view="overview", size=options.size)
    cameras = [("overview", True), (perspective_camera(world.info, options), True)]
    frames = FrameRenderer(world.model, video_options, cameras=cameras)
    try:
        x, y, _ = world.info.start
        gx, gy = world.info.goal
        caption = [
            f"preview · {world.info.summary()}",
            f"start ({x:g}, {y:g}) m → goal ({gx:g}, {gy:g}) m",
        ]
        return frames.render(world.data, caption=caption)
    finally:
        frames.close()


def render_preview(
    path: str | Path, out: str | Path, options: PreviewOptions = PreviewOptions()
) -> Path:
    """Write the preview of the scenario at ``path`` to ``out`` (PNG, atomically)."""
    import mediapy

    image = preview_image(path, options)
    out = write_bytes_atomic(out, mediapy.compress_image(image, fmt="png"))
    log.info("wrote %s", out)
    return out
