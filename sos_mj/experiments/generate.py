"""Random scenarios with a guaranteed safe route: the generator of
:mod:`sos_mj.scenario.generate` given the ground-truth route check of
:mod:`sos_mj.experiments.safe_route`.

This is the generator ``sos-mj generate`` and the shipped suite's generated files name
(their header comment: ``Random scenario from sos_mj.experiments.generate``); the layout,
the relief and the MJCF text are the scenario package's, the A* check on the truth that
accepts a draw sits here, above the planners it uses.
"""

from __future__ import annotations

from sos_mj.experiments.safe_route import safe_path
from sos_mj.scenario import generate
from sos_mj.scenario.semantics import ScenarioInfo


def has_safe_route(info: ScenarioInfo, clearance: float) -> bool:
    """Whether :func:`~sos_mj.experiments.safe_route.safe_path` finds a route start → goal
    with ``clearance`` m of room."""
    return safe_path(info, clearance=clearance) is not None


def generate_scenario(
    seed: int,
    size: tuple[float, float] = (16.0, 10.0),
    n_obstacles: int = 8,
    n_mud: int = 2,
    n_water: int = 2,
    *,
    name: str | None = None,
    max_attempts: int = generate.MAX_ATTEMPTS,
    relief: float = 0.0,
) -> str:
    """MJCF text of a random scenario drawn from ``seed`` that has a safe route of
    :data:`~sos_mj.scenario.generate.CLEARANCE` m of room; the arguments, the errors and
    the text are those of :func:`sos_mj.scenario.generate.generate_scenario`."""
    return generate.generate_scenario(
        seed,
        size,
        n_obstacles,
        n_mud,
        n_water,
        name=name,
        max_attempts=max_attempts,
        relief=relief,
        route=has_safe_route,
    )
