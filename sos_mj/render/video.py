"""Offscreen video through EGL: frames from named cameras, written with mediapy.

The OpenGL backend is chosen once, in :mod:`sos_mj.gl`, before mujoco is imported.
"""

from __future__ import annotations

import contextlib
import logging
import os
from pathlib import Path

import numpy as np

from sos_mj.files import PendingFile

log = logging.getLogger(__name__)


class RenderUnavailable(RuntimeError):
    """No OpenGL context could be made (EGL missing); the message is one line."""


class Camera:
    """Renders one camera of a model at a fixed size (RGB uint8 frames): a camera name, or
    an ``mjvCamera`` (e.g. a free camera placed by the caller).

    ``max_geom`` bounds the scene's geoms (model geoms plus overlays);
    ``samples`` sets the offscreen multisampling (None: the model's
    ``visual.quality.offsamples``; 0 is fastest on a software renderer). The
    model is left as it was.
    """

    def __init__(
        self,
        model,
        camera: str,
        size: tuple[int, int] = (640, 480),
        shadows: bool = False,
        max_geom: int = 10000,
        samples: int | None = None,
    ):
        import mujoco

        width, height = size
        saved = int(model.vis.quality.offsamples)
        if samples is not None:
            model.vis.quality.offsamples = samples
        try:
            self._renderer = mujoco.Renderer(model, height=height, width=width, max_geom=max_geom)
        except Exception as err:  # GL context creation failed
            reason = " ".join(str(err).split())
            raise RenderUnavailable(
                f"offscreen rendering failed (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): {reason}"
            ) from None
        finally:
            model.vis.quality.offsamples = saved
        self._camera = camera
        self._options = scene_option()
        self._shadows = shadows
        self.size = (width, height)

    def render(self, data, decorate=None) -> np.ndarray:
        """One frame (height, width, 3); ``decorate(scene)`` may add overlay geoms."""
        import mujoco

        self._renderer.update_scene(data, camera=self._camera, scene_option=self._options)
        scene = self._renderer.scene
        scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self._shadows
        if decorate is not None:
            decorate(scene)
        return self._renderer.render()

    def close(self) -> None:
        self._renderer.close()


def scene_option():
    """MuJoCo's default render options with the terrain group (mud, water) shown.

    ``mjvOption.geomgroup`` hides groups 3-5 by default; mud and water live in
    ``groups.TERRAIN`` (4), so every view of the world must switch it on.
    """
    import mujoco

    from sos_mj.sim import groups

    option = mujoco.MjvOption()
    option.geomgroup[groups.TERRAIN] = 1
    return option


class FrameSampler:
    """Samples frames on simulated time: frame k is taken at the first state with t ≥ k / fps.

    Use an instance as a ``World.step`` observer; ``frames`` holds duration × fps frames.
    """

    def __init__(self, cameras: list[Camera], fps: float, duration: float):
        self.cameras, self.fps = cameras, fps
        self.count = int(round(duration * fps))
        self.frames: list[np.ndarray] = []

    def __call__(self, world) -> None:
        while len(self.frames) < self.count and world.time >= len(self.frames) / self.fps - 1e-9:
            self.frames.append(side_by_side(*[c.render(world.data) for c in self.cameras]))


def write_video(frames: list[np.ndarray] | np.ndarray, path: str | Path, fps: float) -> Path:
    """Write frames to an mp4 atomically: a failure leaves no partial file at ``path``."""
    import mediapy

    _use_bundled_ffmpeg()
    path = Path(path)
    with _pending(path) as pending:
        mediapy.write_video(pending.tmp, np.asarray(frames), fps=fps)
    log.info("wrote %s (%d frames at %g fps)", path, len(frames), fps)
    return path


class VideoSink:
    """Frames streamed to ffmpeg as they come; the video appears at ``path`` only on close.

    Memory stays flat however long the mission. ``abort`` (or an exception
    inside a ``with`` block) removes the partial file.
    """

    def __init__(self, path: str | Path, size: tuple[int, int], fps: float):
        import mediapy

        _use_bundled_ffmpeg()
        self.path, self.fps, self.count = Path(path), fps, 0
        self._file = _pending(self.path)
        width, height = size
        try:
            self._writer = mediapy.VideoWriter(self._file.tmp, (height, width), fps=fps)
            self._writer.__enter__()
        except BaseException:
            self._file.discard()
            raise

    def add(self, frame: np.ndarray) -> None:
        """Append one frame (height, width, 3) uint8."""
        self._writer.add_image(frame)
        self.count += 1

    def close(self) -> Path:
        """Finish the file and move it into place; returns ``path``."""
        try:
            self._writer.__exit__(None, None, None)
        except BaseException:
            self._file.discard()
            raise
        self._file.commit()
        log.info("wrote %s (%d frames at %g fps)", self.path, self.count, self.fps)
        return self.path

    def abort(self) -> None:
        with contextlib.suppress(Exception):  # the file is being thrown away
            self._writer.__exit__(None, None, None)
        self._file.discard()

    def __enter__(self) -> VideoSink:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def _use_bundled_ffmpeg() -> None:
    import imageio_ffmpeg
    import mediapy

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())


def _pending(path: Path) -> PendingFile:
    """The video's temporary file beside ``path`` (its folder made if need be); it keeps the
    suffix, by which ffmpeg picks the container."""
    path.parent.mkdir(parents=True, exist_ok=True)
    return PendingFile(path, suffix=path.suffix or ".mp4")


def side_by_side(*frames: np.ndarray) -> np.ndarray:
    return np.concatenate(frames, axis=1)
