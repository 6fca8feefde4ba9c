"""Offscreen video through EGL: frames from named cameras, written with mediapy.

``MUJOCO_GL`` must be ``egl`` before mujoco is imported; :func:`ensure_egl` sets
it when the user has not chosen another backend, and the CLI calls it first.
"""

from __future__ import annotations

import logging
import os
import tempfile
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)


class RenderUnavailable(RuntimeError):
    """No OpenGL context could be made (EGL missing); the message is one line."""


def ensure_egl() -> None:
    os.environ.setdefault("MUJOCO_GL", "egl")


class Camera:
    """Renders one named camera of a model at a fixed size (RGB uint8 frames)."""

    def __init__(
        self, model, camera: str, size: tuple[int, int] = (640, 480), shadows: bool = False
    ):
        import mujoco

        width, height = size
        try:
            self._renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as err:  # GL context creation failed
            reason = " ".join(str(err).split())
            raise RenderUnavailable(
                f"offscreen rendering failed (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): {reason}"
            ) from None
        self._camera = camera
        self._options = mujoco.MjvOption()
        self._shadows = shadows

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
    import imageio_ffmpeg
    import mediapy

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=path.suffix or ".mp4", dir=path.parent, prefix=".partial-")
    os.close(fd)
    try:
        mediapy.write_video(tmp, np.asarray(frames), fps=fps)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    log.info("wrote %s (%d frames at %g fps)", path, len(frames), fps)
    return path


def side_by_side(*frames: np.ndarray) -> np.ndarray:
    return np.concatenate(frames, axis=1)
