"""A mission video: a :class:`~sos_mj.mission.runner.MissionObserver` that films a run.

:class:`MissionRecorder` is passed to ``mission.runner.run`` as its observer.
It samples frames on simulated time, frame k at the first physics state with
t ≥ k / fps, draws the overlays (the UGV's route and waypoints, and whatever
the strategy put in ``ctx.overlay``) into the scene, burns the mission clock
and the robots' states into the image, and streams the frames to ffmpeg. A
mission of T seconds gives round(T × fps) frames. It only reads the state, so
a mission gives the same result with or without it.
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

import numpy as np

from sos_mj.mission.overlay import OverlayFrame
from sos_mj.mission.runner import MissionContext
from sos_mj.render import video
from sos_mj.render.overlay import OverlayDrawer, OverlayStyle, UgvView
from sos_mj.render.text import burn_text

log = logging.getLogger(__name__)

# --view choices → the world's cameras, left to right
VIEWS: dict[str, tuple[str, ...]] = {
    "overview": ("overview",),
    "chase": ("chase",),
    "both": ("overview", "chase"),
}


@dataclasses.dataclass(frozen=True)
class VideoOptions:
    """How a mission is filmed.

    size is one view's (width, height) px, both even (h264); ``both`` puts the
    views side by side. ``samples`` is the offscreen multisampling (0 is
    fastest, 4 smoother edges). ``max_geom`` bounds model plus overlay geoms.
    """

    view: str = "overview"
    fps: float = 30.0
    size: tuple[int, int] = (640, 480)
    overlays: bool = True
    text: bool = True
    shadows: bool = False
    samples: int = 0
    max_geom: int = 10000
    text_px: int = 14
    style: OverlayStyle = OverlayStyle()

    def __post_init__(self) -> None:
        if self.view not in VIEWS:
            raise ValueError(f"unknown view {self.view!r} (choose from {', '.join(VIEWS)})")
        if not self.fps > 0:
            raise ValueError(f"fps must be positive, got {self.fps}")
        w, h = self.size
        if min(w, h) < 16 or w % 2 or h % 2:
            raise ValueError(f"size must be even and at least 16x16 px, got {w}x{h}")

    @property
    def frame_size(self) -> tuple[int, int]:
        """(width, height) px of a whole frame (views side by side)."""
        w, h = self.size
        return w * len(VIEWS[self.view]), h


class FrameRenderer:
    """Frames of a world through the cameras of a view, with overlays and a caption."""

    def __init__(self, model, options: VideoOptions = VideoOptions()):
        o = self.options = options
        self.drawer = OverlayDrawer(o.style)
        self._cameras = [
            video.Camera(model, name, o.size, o.shadows, max_geom=o.max_geom, samples=o.samples)
            for name in VIEWS[o.view]
        ]

    def render(
        self,
        data,
        ugv: UgvView | None = None,
        overlay: OverlayFrame | None = None,
        caption: list[str] | None = None,
    ) -> np.ndarray:
        """One frame (height, width × views, 3) uint8 of ``data``."""

        def decorate(scene) -> None:
            self.drawer.draw(scene, ugv, overlay)

        use = decorate if self.options.overlays else None
        frame = video.side_by_side(*[c.render(data, use) for c in self._cameras])
        if self.options.text and caption:
            burn_text(frame, caption, self.options.text_px)
        return frame

    def close(self) -> None:
        for cam in self._cameras:
            cam.close()
        self._cameras = []


class MissionRecorder:
    """Films a mission into ``out`` (mp4); call :meth:`finish` after the run, or :meth:`abort`."""

    def __init__(self, out: str | Path, options: VideoOptions = VideoOptions()):
        self.out, self.options = Path(out), options
        self.sampled = 0  # frames taken so far (the last one held back until the next)
        self._ctx: MissionContext | None = None
        self._frames: FrameRenderer | None = None
        self._sink: video.VideoSink | None = None
        self._held: np.ndarray | None = None

    # ------------------------------------------------------------------ observer

    def start(self, ctx: MissionContext) -> None:
        """Open the cameras and the video, and take frame 0 at t = 0."""
        self._ctx = ctx
        self._frames = FrameRenderer(ctx.world.model, self.options)
        self._sink = video.VideoSink(self.out, self.options.frame_size, self.options.fps)
        self(ctx.world)

    def __call__(self, world) -> None:
        while world.time >= self.sampled / self.options.fps - 1e-9:
            frame = self._frames.render(
                world.data, self._ugv_view(), self._ctx.overlay, self.caption(world)
            )
            if self._held is not None:
                self._sink.add(self._held)
            self._held = frame
            self.sampled += 1

    def caption(self, world) -> list[str]:
        """Lines burnt into the frame: mission clock and scenario, UGV and UAV states."""
        ctx = self._ctx
        ugv = ctx.ugv
        lines = [
            f"t = {world.time:5.1f} s  {ctx.scenario.info.name}",
            f"UGV: {ugv.state.value}, {len(ugv.waypoints)} waypoints",
        ]
        if ctx.overlay is not None and ctx.overlay.uav_state:
            lines.append(f"UAV: {ctx.overlay.uav_state}")
        return lines

    def _ugv_view(self) -> UgvView:
        ugv = self._ctx.ugv
        route = getattr(ugv, "route", None)
        if route is None:
            route = getattr(ugv, "_route", None)  # until the agent exposes its route
        return UgvView(route, ugv.waypoints)

    # ------------------------------------------------------------------ end

    def finish(self, duration: float) -> Path:
        """Write the last frame if it belongs (round(duration × fps) in all) and close."""
        total = int(round(duration * self.options.fps))
        if self._held is not None and self._sink.count < total:
            self._sink.add(self._held)
        self._held = None
        if self._sink.count != total:
            log.warning("video has %d frames, expected %d", self._sink.count, total)
        dropped = self._frames.drawer.dropped
        if dropped:
            log.warning("%d overlay geoms left out (raise max_geom)", dropped)
        self._frames.close()
        return self._sink.close()

    def abort(self) -> None:
        """Throw the partial video away (the mission failed)."""
        if self._frames is not None:
            self._frames.close()
        if self._sink is not None:
            self._sink.abort()
