"""``sos-mj run … --video OUT.mp4 --plot DIR``: a mission with its video and figures.

:func:`run_recorded` runs a mission like :func:`~sos_mj.experiments.run.run_mission`
(same checks, same :class:`~sos_mj.experiments.run.RunError`), filming it when
``video`` is given (:class:`~sos_mj.render.recorder.MissionRecorder`) and
writing the mission figures into ``plot_dir`` when given
(:func:`~sos_mj.experiments.plots.mission_plots`). The result is the same as
without either: the recorder only reads the simulation.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

from sos_mj.experiments import plots
from sos_mj.experiments.run import RunError, run_mission
from sos_mj.mission.runner import MissionConfig, MissionObserver, MissionResult, Strategy
from sos_mj.render.recorder import MissionRecorder, VideoOptions
from sos_mj.scenario.load import load_scenario

log = logging.getLogger(__name__)


def run_recorded(
    path: str | Path,
    strategy: str | Strategy,
    seed: int = 0,
    config: MissionConfig | None = None,
    video: str | Path | None = None,
    video_options: VideoOptions = VideoOptions(),
    plot_dir: str | Path | None = None,
    progress=None,
    observer: MissionObserver | None = None,
    profile: str = "default",
    uav_settings: Sequence[tuple[str, str]] = (),
) -> tuple[MissionResult, list[Path]]:
    """Run the mission; return its result and the files written (video first, then plots).

    ``progress(t)`` hears the simulated time of every video frame taken; ``observer``
    (e.g. a ROS bag's :class:`~sos_mj.interop.tap.MissionTap`) watches beside the video.
    ``profile`` and ``uav_settings``: the parameters, as for
    :func:`~sos_mj.experiments.run.run_mission`.
    """
    for target in (video, plot_dir):
        if target is not None and not Path(target).parent.is_dir():
            raise RunError(f"{target}: directory {Path(target).parent} does not exist")
    recorder = None
    if video is not None:
        name = strategy if isinstance(strategy, str) else strategy.name
        recorder = MissionRecorder(video, video_options, name, progress)
    watchers = [o for o in (recorder, observer) if o is not None]
    try:
        result = run_mission(
            path,
            strategy,
            seed,
            config,
            observer=_Both(*watchers) if watchers else None,
            profile=profile,
            uav_settings=uav_settings,
        )
    except BaseException:
        if recorder is not None:
            recorder.abort()
        raise
    written = []
    if recorder is not None:
        try:
            written.append(recorder.finish(result.mission_time_s))
        except BaseException:  # e.g. a full disk under ffmpeg: no partial video stays
            recorder.abort()
            raise
    if plot_dir is not None:
        written += write_plots(result, path, plot_dir)
    return result, written


class _Both:
    """Several observers watching one mission, in order."""

    def __init__(self, *observers: MissionObserver):
        self.observers = observers

    def start(self, ctx) -> None:
        for o in self.observers:
            o.start(ctx)

    def __call__(self, world) -> None:
        for o in self.observers:
            o(world)


def write_plots(
    result: MissionResult, scenario_path: str | Path, plot_dir: str | Path
) -> list[Path]:
    """Mission figures of ``result`` (run on the scenario at ``scenario_path``) in ``plot_dir``."""
    plot_dir = Path(plot_dir)
    try:
        plot_dir.mkdir(exist_ok=True)
    except OSError as err:
        raise RunError(f"{plot_dir}: cannot create: {err.strerror}") from None
    return plots.mission_plots(result, load_scenario(scenario_path).info, plot_dir)
