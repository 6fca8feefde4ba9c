"""``sos-mj run … --bag OUT.mcap --foxglove``: a mission with its ROS 2 topics.

:func:`run_with_topics` runs a mission like
:func:`~sos_mj.experiments.record.run_recorded` (same checks, the video and the plots
too when asked) with a :class:`~sos_mj.interop.tap.MissionTap` watching it, whose
topics go into a bag (:class:`~sos_mj.interop.bag.BagWriter`, written whole at the end
or not at all) and/or live to Foxglove (:class:`~sos_mj.interop.live.LiveServer`).
The result is the same as without them: the tap only reads.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path

from sos_mj.experiments.record import run_recorded
from sos_mj.experiments.run import make_strategy
from sos_mj.interop.bag import BagWriter
from sos_mj.interop.live import LiveServer
from sos_mj.interop.tap import MissionTap, TapRates, topics_for
from sos_mj.mission.runner import MissionConfig, MissionResult
from sos_mj.render.recorder import VideoOptions

log = logging.getLogger(__name__)


def run_with_topics(
    path: str | Path,
    strategy: str,
    seed: int = 0,
    config: MissionConfig | None = None,
    bag: str | Path | None = None,
    live_port: int | None = None,
    on_live: Callable[[LiveServer], None] | None = None,
    video: str | Path | None = None,
    video_options: VideoOptions = VideoOptions(),
    plot_dir: str | Path | None = None,
    rates: TapRates = TapRates(),
    pace: float | None = 1.0,
    profile: str = "default",
    uav_settings: Sequence[tuple[str, str]] = (),
) -> tuple[MissionResult, list[Path], dict[str, int]]:
    """Run the mission; return its result, the files written (video, plots, bag) and the
    messages per topic. ``live_port`` (0: any free port) serves the topics on Foxglove,
    held to ``pace`` × real time; ``on_live(server)`` hears where, before the mission.
    ``profile`` and ``uav_settings``: the parameter set (:mod:`sos_mj.mission.profiles`)."""
    instance = make_strategy(strategy, profile, (), uav_settings)
    sinks = []
    writer = server = None
    try:
        if bag is not None:
            writer = BagWriter(bag)
            sinks.append(writer)
        if live_port is not None:
            server = LiveServer(topics_for(instance.with_uav), live_port, pace)
            sinks.append(server)
            if on_live is not None:
                on_live(server)
        tap = MissionTap(sinks, rates=rates)
        result, written = run_recorded(
            path,
            instance,
            seed,
            config,
            video=video,
            video_options=video_options,
            plot_dir=plot_dir,
            observer=tap,
            profile=profile,
            uav_settings=uav_settings,
        )
        counts = tap.finish(result.mission_time_s)
        if writer is not None:
            written.append(writer.close())
            writer = None
    except BaseException:
        if writer is not None:
            writer.abort()
        raise
    finally:
        if server is not None:
            server.close()
    return result, written, counts
