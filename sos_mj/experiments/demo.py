"""``sos-mj demo``: the paper's idea in one video — Proposed beside UGV Alone on one clock.

:func:`run_headline` films both missions on ``env08_wet_pocket`` (a dead-end
pocket whose far end is water the LiDAR cannot see: the UGV alone drives in and
falls in, the UAV sees the pool first and reroutes the UGV) in the top-down
view with overlays, runs ``ideal`` headless for T*, and composes
``renders/demo.mp4``: a title card per strategy, both missions side by side on
one clock (a pane that has ended holds its last frame, stamped with its
outcome), and a results card (times, hazard, saving). Progress bars on stderr
follow the filming and the composing. :func:`run_demo` keeps the first-look
clip: the UGV on a fixed command while the UAV takes off and hovers, both
cameras side by side.
"""

from __future__ import annotations

import dataclasses
import logging
import sys
import tempfile
from pathlib import Path

import numpy as np

from sos_mj.render import video
from sos_mj.sim import paths
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import World

log = logging.getLogger(__name__)

DEMO_SCENARIO = paths.SCENARIOS / "suite" / "env08_wet_pocket.xml"
# the lab profile's sensor ranges suit the lab-scale arenas (paper Fig. 10, at its scale)
LAB_DEMO_SCENARIO = paths.SCENARIOS / "lab" / "fig10_lab.xml"
FIRST_LOOK_SCENARIO = paths.SCENARIOS / "fig1_blocked.xml"
HOVER_HEIGHT = 1.5  # m, the UAV's working altitude


HEADLINE = ("proposed", "ugv_alone")


@dataclasses.dataclass(frozen=True)
class HeadlineOptions:
    """The headline video: each pane's size (px), frames per simulated second, the seed,
    and how long (s of video) the title cards and the results card stay."""

    scenario: Path = DEMO_SCENARIO
    fps: int = 15
    size: tuple[int, int] = (640, 480)
    seed: int = 0
    title_s: float = 2.0
    results_s: float = 4.0
    progress: bool = True  # progress bars on stderr
    profile: str = "default"  # the parameter set (sos_mj.mission.profiles)

    @classmethod
    def for_profile(cls, profile: str) -> HeadlineOptions:
        """The headline of ``profile``: the lab profile on its lab-scale arena."""
        return cls(
            scenario=LAB_DEMO_SCENARIO if profile == "lab" else DEMO_SCENARIO, profile=profile
        )


def run_headline(
    out: Path = paths.RENDERS / "demo.mp4", options: HeadlineOptions = HeadlineOptions()
):
    """Film Proposed and UGV Alone, compose them at ``out``; return (out, [proposed, ugv_alone,
    ideal] results)."""
    from sos_mj.experiments.run import run_mission

    o = options
    results = []
    with tempfile.TemporaryDirectory(prefix="sos_mj_demo_") as tmp:
        ideal = run_mission(o.scenario, "ideal", o.seed, profile=o.profile)
        clips = []
        for name in HEADLINE:
            clip = Path(tmp) / f"{name}.mp4"
            results.append(_film(name, clip, 2.0 * ideal.mission_time_s, o))
            clips.append(clip)
        _compose(out, clips, results, ideal, o)
    return out, [*results, ideal]


def _film(strategy: str, clip: Path, guess_s: float, o: HeadlineOptions):
    """One mission filmed into ``clip``, a progress bar over its simulated time."""
    from tqdm import tqdm

    from sos_mj.experiments.record import run_recorded
    from sos_mj.render.recorder import VideoOptions, strategy_title

    video_options = VideoOptions(view="overview", fps=o.fps, size=o.size)
    bar = tqdm(
        total=round(guess_s, 1),
        desc=f"filming {strategy_title(strategy)}",
        unit="sim s",
        file=sys.stderr,
        disable=not o.progress,
        bar_format="{desc}: {bar} {n:.1f}/{total:.1f} simulated s [{elapsed}]",
    )

    def progress(t: float) -> None:
        if t > bar.total:  # the mission runs longer than guessed: stretch the bar
            bar.total = round(1.25 * t, 1)
        bar.update(t - bar.n)

    try:
        result, _ = run_recorded(
            o.scenario,
            strategy,
            o.seed,
            video=clip,
            video_options=video_options,
            progress=progress,
            profile=o.profile,
        )
    finally:
        bar.total = bar.n
        bar.close()
    return result


def outcome_line(result) -> str:
    """``reached the goal in 31.2 s`` / ``drove into water at 14.9 s`` / …"""
    t = result.mission_time_s
    return {
        "reached": f"reached the goal in {t:.1f} s",
        "hazard": f"drove into water at {t:.1f} s",
        "timeout": f"timed out at {t:.1f} s",
        "unreachable": f"gave up at {t:.1f} s",
    }.get(result.outcome, f"{result.outcome} at {t:.1f} s")


def results_lines(results, ideal) -> list[str]:
    """The results card: each strategy's outcome, T*, and what the UAV saved."""
    from sos_mj.render.recorder import strategy_title

    proposed, alone = results
    lines = ["Results", *(f"{strategy_title(r.strategy)}: {outcome_line(r)}" for r in results)]
    lines.append(f"Ideal (ground truth known): {ideal.mission_time_s:.1f} s")
    if proposed.outcome == "reached" and alone.outcome == "reached":
        saving = 1.0 - proposed.mission_time_s / alone.mission_time_s
        lines.append(f"the UAV saved {100 * saving:.0f} % of the UGV's mission time")
    elif proposed.outcome == "reached" and alone.outcome == "hazard":
        lines.append("the UAV saw the water first: the mission was saved")
    return lines


BANNER_PX = 44  # the strip above the panes: titles, outcomes, the shared clock
SUBTITLES = {
    "proposed": "the UAV scouts ahead and reroutes the UGV",
    "ugv_alone": "LiDAR only: it cannot see water",
}


def _compose(out: Path, clips: list[Path], results, ideal, o: HeadlineOptions) -> None:
    """Title cards, the side-by-side missions on one clock, the results card, into ``out``.

    Above the panes a banner names each strategy with its state (running, or how
    it ended) and shows the one clock both missions share; nothing is drawn over
    a pane while its mission runs, so no card hides a robot.
    """
    import imageio_ffmpeg
    from tqdm import tqdm

    from sos_mj.render.recorder import strategy_title
    from sos_mj.render.text import burn_card

    w, h = o.size
    counts = [int(round(r.mission_time_s * o.fps)) for r in results]
    n_title, n_results = int(round(o.title_s * o.fps)), int(round(o.results_s * o.fps))
    total = n_title + max(counts) + n_results
    readers = []
    for clip in clips:
        reader = imageio_ffmpeg.read_frames(str(clip))
        next(reader)  # metadata
        readers.append(reader)
    sink = video.VideoSink(out, (2 * w, h + BANNER_PX), o.fps)
    bar = tqdm(total=total, desc="composing demo.mp4", unit="frame", file=sys.stderr,
               disable=not o.progress)  # fmt: skip
    titles = [strategy_title(r.strategy) for r in results]
    try:
        panes = [_next_frame(r, w, h) for r in readers]
        for _ in range(n_title):
            cards = [
                burn_card(p.copy(), [title, SUBTITLES.get(r.strategy, "")], 26)
                for p, title, r in zip(panes, titles, results, strict=True)
            ]
            sink.add(_join(cards, titles, ["", ""], 0.0))
            bar.update()
        last = list(panes)
        for k in range(max(counts)):
            states = []
            for i, reader in enumerate(readers):
                if k < counts[i]:
                    pane = panes[i] if k == 0 else _next_frame(reader, w, h)
                    last[i] = pane if pane is not None else last[i]
                    states.append("running")
                else:
                    states.append(outcome_line(results[i]))
            sink.add(_join(last, titles, states, k / o.fps))
            bar.update()
        ends = [outcome_line(r) for r in results]
        final = _join(last, titles, ends, max(counts) / o.fps)
        card = burn_card((final * 0.4).astype(np.uint8), results_lines(results, ideal), 30)
        for _ in range(n_results):
            sink.add(card)
            bar.update()
    except BaseException:
        sink.abort()
        raise
    finally:
        bar.close()
        for reader in readers:
            reader.close()
    sink.close()


def _next_frame(reader, w: int, h: int) -> np.ndarray | None:
    raw = next(reader, None)
    return None if raw is None else np.frombuffer(raw, np.uint8).reshape(h, w, 3).copy()


def _join(panes: list[np.ndarray], titles: list[str], states: list[str], t: float) -> np.ndarray:
    """Panes side by side under the banner (titles, states, the clock), a white seam between."""
    from sos_mj.render.text import burn_line

    h, w = panes[0].shape[:2]
    frame = np.empty((h + BANNER_PX, 2 * w, 3), np.uint8)
    frame[:BANNER_PX] = (18, 22, 34)
    frame[BANNER_PX:] = video.side_by_side(*panes)
    frame[:, w - 1 : w + 1] = 255
    for i, (title, state) in enumerate(zip(titles, states, strict=True)):
        centre = w // 2 + i * w
        burn_line(frame, title, 17, centre, 4)
        ok = state in ("", "running") or state.startswith("reached")
        burn_line(frame, state, 13, centre, 25, (150, 230, 150) if ok else (255, 110, 90))
    clock = f"t = {t:5.1f} s"
    burn_line(frame, clock, 15, w, 12, (255, 230, 120))
    return frame


def run_demo(
    out: Path = paths.RENDERS / "demo.mp4",
    duration: float = 8.0,
    fps: int = 30,
    size: tuple[int, int] = (640, 480),
    strategy: str | None = None,
    scenario: Path = FIRST_LOOK_SCENARIO,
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
    world = World.from_file(FIRST_LOOK_SCENARIO)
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
