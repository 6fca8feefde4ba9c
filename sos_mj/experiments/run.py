"""``sos-mj run PATH --strategy NAME [--seed N] [--json OUT]``: one mission, end to end.

:func:`run_mission` checks its inputs, raising :class:`RunError` with a
one-line message for anything the user got wrong, runs the mission and
returns its :class:`~sos_mj.mission.runner.MissionResult`; :func:`write_json`
stores the result as JSON.
"""

from __future__ import annotations

import logging
import numbers
from collections.abc import Sequence
from pathlib import Path

from sos_mj.files import OutputError, write_json_atomic
from sos_mj.mission.profiles import DEFAULT_PROFILE, Resolved, resolve
from sos_mj.mission.runner import MissionConfig, MissionObserver, MissionResult, Strategy, run
from sos_mj.mission.strategies import STRATEGIES
from sos_mj.scenario.format import ScenarioError
from sos_mj.scenario.load import load_scenario

log = logging.getLogger(__name__)


class RunError(ValueError):
    """A bad ``run`` request (strategy, seed or scenario); the message is one line."""


def run_mission(
    path: str | Path,
    strategy: str | Strategy,
    seed: int = 0,
    config: MissionConfig | None = None,
    observer: MissionObserver | None = None,
    profile: str = DEFAULT_PROFILE,
    paper_switches: Sequence[str] = (),
    uav_settings: Sequence[tuple[str, str]] = (),
) -> MissionResult:
    """Run ``strategy`` on the scenario at ``path`` with ``seed``; raise RunError on bad input.

    ``strategy``: a name of :data:`STRATEGIES`, or one made from it with
    :func:`make_strategy` (an observer that reads the strategy, such as a ROS bag's
    radio topic, needs the instance). ``profile``, ``paper_switches`` and
    ``uav_settings`` choose the parameter set (:mod:`sos_mj.mission.profiles`), applied on
    ``config`` (faults, timeouts). ``observer`` (a video recorder, :mod:`sos_mj.experiments.record`)
    watches the mission.
    """
    name = strategy if isinstance(strategy, str) else strategy.name
    check_strategy(name)
    seed = _check_seed(seed)
    method = resolve_method(profile, paper_switches, config, uav_settings)
    try:
        scen = load_scenario(path)
    except ScenarioError as err:
        raise RunError(str(err)) from None
    log.info("running %s on %s with seed %d (profile %s)", name, scen.info.name, seed, profile)
    if isinstance(strategy, str):
        strategy = method.method.strategy(name)
    return run(
        scen,
        strategy,
        seed,
        method.method.mission,
        observer=observer,
        profile=method.profile,
        switches=method.switches(),
    )


def resolve_method(
    profile: str = DEFAULT_PROFILE,
    paper_switches: Sequence[str] = (),
    config: MissionConfig | None = None,
    uav_settings: Sequence[tuple[str, str]] = (),
) -> Resolved:
    """:func:`sos_mj.mission.profiles.resolve`, with RunError (one line) for a bad name or
    a UAV parameter's bad value."""
    try:
        return resolve(profile, tuple(paper_switches), config, tuple(uav_settings))
    except ValueError as err:
        raise RunError(str(err)) from None


def make_strategy(
    name: str, profile: str = DEFAULT_PROFILE, paper_switches=(), uav_settings=()
) -> Strategy:
    """The strategy ``name`` with the parameters of ``profile``; RunError for bad names."""
    method = resolve_method(profile, paper_switches, None, uav_settings).method
    return method.strategy(check_strategy(name))


def check_strategy(name: str) -> str:
    """``name`` if :data:`STRATEGIES` holds it now; RunError (one line) otherwise."""
    if name not in STRATEGIES:
        known = ", ".join(sorted(STRATEGIES))
        raise RunError(f"unknown strategy {name!r} (choose from {known})")
    return name


def write_json(result: MissionResult, out: str | Path) -> Path:
    out = Path(out)
    try:
        write_json_atomic(out, result.to_json_dict())
    except OutputError as err:
        raise RunError(str(err)) from None
    return out


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral | str):
        raise RunError(f"seed must be a non-negative integer, got {seed!r}")
    try:
        value = int(seed)
    except ValueError:
        raise RunError(f"seed must be a non-negative integer, got {seed!r}") from None
    if value < 0:
        raise RunError(f"seed must be a non-negative integer, got {seed!r}")
    return value
