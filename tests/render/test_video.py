"""Frames are sampled on simulated time and written atomically."""

import imageio_ffmpeg
import pytest

from sos_mj.experiments.demo import run_demo
from sos_mj.render import video


def test_demo_video_has_duration_times_fps_frames(tmp_path):
    out = tmp_path / "demo.mp4"
    try:
        run_demo(out=out, duration=1.0, fps=30, size=(160, 120))
    except video.RenderUnavailable as err:
        pytest.skip(f"no offscreen OpenGL here: {err}")
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 30 and seconds == pytest.approx(1.0)
    assert [p.name for p in tmp_path.iterdir()] == ["demo.mp4"]  # no partial file left


def test_a_failed_write_leaves_no_file(tmp_path):
    out = tmp_path / "bad.mp4"
    with pytest.raises(Exception):  # noqa: B017 - whatever ffmpeg raises for ragged frames
        video.write_video([[[0]]], out, fps=30)
    assert list(tmp_path.iterdir()) == []
