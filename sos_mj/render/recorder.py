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

from sos_mj.mission.runner import MissionRun
from sos_mj.mission.video_frame import OverlayFrame
from sos_mj.render import overlay as overlay_colours
from sos_mj.render import video
from sos_mj.render.overlay import OverlayDrawer, OverlayStyle, UgvView, robot_marks
from sos_mj.render.text import burn_legend, burn_text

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


# strategy names → the title a video shows
STRATEGY_TITLES = {
    "proposed": "Proposed (UAV-assisted)",
    "ugv_alone": "UGV Alone",
    "ideal": "Ideal (ground truth known)",
    "uav_explore": "UAV explores first",
}

TOP_DOWN = ("overview",)  # cameras that look straight down: robots get halos there


def strategy_title(name: str) -> str:
    return STRATEGY_TITLES.get(name, name)


class FrameRenderer:
    """Frames of a world through the cameras of a view, with overlays, caption and legend.

    The robots are found through their body names; in a top-down view each gets a
    halo scaled to the view, and the UAV camera's footprint is outlined in every
    view. The legend (along the bottom of the first view) names the world's
    terrain and the robots, and each overlay kind once it has appeared.
    """

    def __init__(self, model, options: VideoOptions = VideoOptions(), cameras=None):
        """``cameras``: (camera, halos) pairs, left to right, where camera is a camera name or
        an ``mjvCamera`` and halos says whether the robots get halos in it; by default the
        cameras of ``options.view``, with halos in the top-down one."""
        o = self.options = options
        self.model = model
        self.drawer = OverlayDrawer(o.style)
        if cameras is None:
            cameras = [(name, name in TOP_DOWN) for name in VIEWS[o.view]]
        self._halos = [halos for _, halos in cameras]
        self._cameras = [
            video.Camera(model, cam, o.size, o.shadows, max_geom=o.max_geom, samples=o.samples)
            for cam, _ in cameras
        ]
        self._seen: set[str] = set()
        self._terrain = _terrain_kinds(model)

    def render(
        self,
        data,
        ugv: UgvView | None = None,
        overlay: OverlayFrame | None = None,
        caption: list[str] | None = None,
    ) -> np.ndarray:
        """One frame (height, width × views, 3) uint8 of ``data``."""
        marks = robot_marks(self.model, data)
        views = []
        for halos, camera in zip(self._halos, self._cameras, strict=True):

            def decorate(scene, halos=halos) -> None:
                per_px = self._metres_per_px(scene, marks) if halos else None
                self.drawer.draw(scene, ugv, overlay, marks, per_px)

            views.append(camera.render(data, decorate if self.options.overlays else None))
        if self.options.text:
            self._note(ugv, overlay, marks)
            burn_legend(views[0], self.legend(), max(10, self.options.text_px - 2))
        frame = video.side_by_side(*views)
        if self.options.text and caption:
            burn_text(frame, caption, self.options.text_px)
        return frame

    def legend(self) -> list[tuple[tuple[float, float, float], str]]:
        """(rgb, label) of what the frames show: the world first, then the overlays seen."""
        items = [(overlay_colours.UGV_RGB, "UGV")]
        if "uav" in self._seen:
            items.append((overlay_colours.UAV_RGB, "UAV"))
        if "footprint" in self._seen:
            items.append((overlay_colours.FOOTPRINT_RGB, "UAV camera"))
        items += [(rgb, label) for kind, rgb, label in _TERRAIN_LEGEND if kind in self._terrain]
        items += [(rgb, label) for kind, rgb, label in _OVERLAY_LEGEND if kind in self._seen]
        return items

    def _note(self, ugv: UgvView | None, overlay: OverlayFrame | None, marks) -> None:
        if marks is not None and marks.uav is not None:
            self._seen.add("uav")
            if marks.footprint > 0:
                self._seen.add("footprint")
        if ugv is not None and ugv.route is not None and len(ugv.route) > 1:
            self._seen.add("route")
        if overlay is None:
            return
        for kind in ("predicted", "particles", "astar", "mppi", "rendezvous", "checkpoint"):
            if getattr(overlay, kind) is not None:
                self._seen.add(kind)
        if overlay.known_map is not None:
            for code in np.unique(overlay.known_map):
                if code >= 0:
                    self._seen.add(f"known_map_{int(code)}")

    def _metres_per_px(self, scene, marks) -> float | None:
        """Metres per pixel at the UGV's distance from the scene's camera."""
        if marks is None:
            return None
        eye = scene.camera[0]
        if eye.frustum_near <= 0:
            return None
        distance = float(np.linalg.norm(np.asarray(eye.pos) - marks.ugv[:3]))
        tan_half = (eye.frustum_top - eye.frustum_bottom) / (2 * eye.frustum_near)
        return 2.0 * distance * tan_half / self.options.size[1]

    def close(self) -> None:
        for cam in self._cameras:
            cam.close()
        self._cameras = []


_TERRAIN_LEGEND = (
    ("mud", (0.55, 0.39, 0.24), "mud"),
    ("water", (0.25, 0.5, 0.95), "water"),
    ("obstacle", (0.3, 0.3, 0.32), "obstacle"),
    ("goal", (0.1, 0.8, 0.2), "goal"),
)
_OVERLAY_LEGEND = (
    ("route", overlay_colours.ROUTE_RGB, "UGV route"),
    ("predicted", overlay_colours.PREDICTED_RGB, "predicted"),
    ("particles", overlay_colours.CLUSTER_RGB[0], "particles"),
    ("astar", overlay_colours.ASTAR_RGB, "A*"),
    ("mppi", overlay_colours.MPPI_RGB, "MPPI"),
    ("rendezvous", overlay_colours.RENDEZVOUS_RGB, "x_r"),
    ("checkpoint", overlay_colours.CHECKPOINT_RGB, "x_c"),
    ("known_map_0", overlay_colours.TILE_RGB[0], "UAV map: free"),
    ("known_map_1", overlay_colours.TILE_RGB[1], "UAV map: obstacle"),
    ("known_map_2", overlay_colours.TILE_RGB[2], "UAV map: mud"),
    ("known_map_3", overlay_colours.TILE_RGB[3], "UAV map: water"),
)


def _terrain_kinds(model) -> set[str]:
    """Which of mud, water, obstacle and goal the model holds (by material and site names)."""
    import mujoco

    kinds = set()
    for kind, material in (
        ("mud", "sos_mud"),
        ("water", "sos_water"),
        ("obstacle", "sos_obstacle"),
    ):
        mat = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_MATERIAL, material)
        if mat >= 0 and (model.geom_matid == mat).any():
            kinds.add(kind)
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "goal_marker") >= 0:
        kinds.add("goal")
    return kinds


class MissionRecorder:
    """Films a mission into ``out`` (mp4); call :meth:`finish` after the run, or :meth:`abort`."""

    def __init__(
        self,
        out: str | Path,
        options: VideoOptions = VideoOptions(),
        strategy: str = "",
        progress=None,
    ):
        """``strategy`` names the title line; ``progress(t)`` (if given) hears the simulated
        time of each frame taken."""
        self.out, self.options = Path(out), options
        self.title = strategy_title(strategy) if strategy else ""
        self.progress = progress
        self.sampled = 0  # frames taken so far (the last one held back until the next)
        self._run: MissionRun | None = None
        self._frames: FrameRenderer | None = None
        self._sink: video.VideoSink | None = None
        self._held: np.ndarray | None = None

    # ------------------------------------------------------------------ observer

    def start(self, run: MissionRun) -> None:
        """Open the cameras and the video, and take frame 0 at t = 0."""
        self._run = run
        self._frames = FrameRenderer(run.world.model, self.options)
        self._sink = video.VideoSink(self.out, self.options.frame_size, self.options.fps)
        self(run.world)

    def __call__(self, world) -> None:
        while world.time >= self.sampled / self.options.fps - 1e-9:
            frame = self._frames.render(
                world.data, self._ugv_view(), self._run.overlay, self.caption(world)
            )
            if self._held is not None:
                self._sink.add(self._held)
            self._held = frame
            self.sampled += 1
            if self.progress is not None:
                self.progress(world.time)

    def caption(self, world) -> list[str]:
        """Lines burnt into the frame: mission clock and scenario, UGV and UAV states."""
        run = self._run
        ugv = run.ugv
        name = run.scenario.info.name
        lines = [
            f"{self.title} · {name}" if self.title else name,
            f"t = {world.time:5.1f} s",
            f"UGV: {ugv.state.value}, {len(ugv.waypoints)} waypoints",
        ]
        if run.overlay is not None and run.overlay.uav_state:
            lines.append(f"UAV: {run.overlay.uav_state}")
        return lines

    def _ugv_view(self) -> UgvView:
        ugv = self._run.ugv
        return UgvView(ugv.route, ugv.waypoints)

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
