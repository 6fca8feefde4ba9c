"""``sos-mj demo``: the headline — Proposed against UGV Alone on the paper's Fig. 1.

:func:`run_headline` films both missions on ``fig1_blocked.xml`` (top-down view
with the UAV's overlays), joins them one after the other into
``renders/demo.mp4`` and returns both records for the printed comparison.
:func:`run_demo` keeps the first-look clip: the UGV on a fixed command while the
UAV takes off and hovers, both cameras side by side.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from sos_mj.render import video
from sos_mj.sim import paths
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import World

log = logging.getLogger(__name__)

DEMO_SCENARIO = paths.SCENARIOS / "fig1_blocked.xml"
HOVER_HEIGHT = 1.5  # m, the UAV's working altitude


HEADLINE = ("proposed", "ugv_alone")


def run_headline(
    out: Path = paths.RENDERS / "demo.mp4",
    fps: int = 15,
    size: tuple[int, int] = (640, 480),
    seed: int = 0,
):
    """Film Proposed, then UGV Alone, on fig1; one video at ``out``; return both results."""
    import tempfile

    import imageio_ffmpeg

    from sos_mj.experiments.record import run_recorded
    from sos_mj.render.recorder import VideoOptions

    options = VideoOptions(view="overview", fps=fps, size=size)
    results = []
    with tempfile.TemporaryDirectory(prefix="sos_mj_demo_") as tmp:
        clips = []
        for name in HEADLINE:
            clip = Path(tmp) / f"{name}.mp4"
            result, _ = run_recorded(DEMO_SCENARIO, name, seed, video=clip, video_options=options)
            results.append(result)
            clips.append(clip)
        sink = video.VideoSink(out, size, fps)
        try:
            for clip in clips:
                frames = imageio_ffmpeg.read_frames(str(clip))
                meta = next(frames)
                width, height = meta["size"]
                for raw in frames:
                    sink.add(np.frombuffer(raw, np.uint8).reshape(height, width, 3))
        except BaseException:
            sink.abort()
            raise
        sink.close()
    return out, results


def run_demo(
    out: Path = paths.RENDERS / "demo.mp4",
    duration: float = 8.0,
    fps: int = 30,
    size: tuple[int, int] = (640, 480),
    strategy: str | None = None,
    scenario: Path = DEMO_SCENARIO,
    seed: int = 0,
) -> Path:
    """Simulate ``duration`` s and write the video; returns its path.

    With ``strategy``, film a whole mission of that strategy on ``scenario``
    instead (both views, overlays; ``duration`` is then the mission's own).
    """
    if strategy is not None:
        from sos_mj.experiments.record import run_recorded
        from sos_mj.render.recorder import VideoOptions

        options = VideoOptions(view="both", fps=fps, size=size)
        _, written = run_recorded(scenario, strategy, seed, video=out, video_options=options)
        return written[0]
    world = World.from_file(DEMO_SCENARIO)
    cameras = [video.Camera(world.model, name, size) for name in ("overview", "chase")]
    record = video.FrameSampler(cameras, fps, duration)
    takeoff_xy = tuple(world.ugv_pose()[:2])
    record(world)
    while world.time < duration - 1e-9:
        # a fixed gentle arc for the UGV; the UAV takes off over the start, hovers, then
        # holds station a metre ahead of the UGV so the chase camera shows both
        world.command_ugv(0.5, 0.15)
        x, y, yaw = world.ugv_pose()
        ahead = (x + np.cos(yaw), y + np.sin(yaw))
        world.command_uav(Setpoint(z=HOVER_HEIGHT, xy=takeoff_xy if world.time < 3.0 else ahead))
        world.step(observer=record)
    for cam in cameras:
        cam.close()
    log.info(
        "demo: UGV at %s, UAV at %s",
        np.round(world.ugv_pose(), 2),
        np.round(world.uav_position(), 2),
    )
    return video.write_video(record.frames, out, fps)
