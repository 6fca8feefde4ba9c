"""The mission strategies ``--strategy`` selects.

``ugv_alone``  the UGV with only its own LiDAR and frontier navigation (Fig. 1(a)).
``ideal``      the UGV handed by the runner, at the start, waypoints of the best
               route on the ground-truth map (:meth:`Ideal.plan_on_truth`): A* with
               cost 1/C_t on mud (the worst within
               the UGV's terrain reach of each cell), water impassable,
               obstacles inflated, the eq. 12 heuristic, then line-of-sight
               smoothing to a few waypoints (the lower bound the paper compares with).

The UAV strategies, ``proposed`` (:mod:`sos_mj.mission.proposed`) and
``uav_explore`` (:mod:`sos_mj.mission.uav_explore`), are registered here too.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from sos_mj.mapping.truth import rasterise
from sos_mj.mission.runner import MissionConfig, MissionContext, Strategy
from sos_mj.planning import astar, smoothing
from sos_mj.planning.grid import GridSpec
from sos_mj.sim import rosbot
from sos_mj.sim.semantics import ScenarioInfo


class UgvAlone:
    """No help: the UGV's own agent does everything."""

    name = "ugv_alone"
    with_uav = False
    uav_params = None

    def start(self, ctx: MissionContext) -> None:
        pass

    def cycle(self, ctx: MissionContext) -> None:
        pass


@dataclasses.dataclass(frozen=True)
class IdealParams:
    """Ground-truth route planning of the ``ideal`` strategy."""

    # m kept between the UGV's circumscribed radius and obstacles or water: enough that
    # the UGV's own LiDAR map (one cell coarser than the truth at worst) never sees the
    # route cross an obstacle, and that cutting a waypoint corner stays out of the water
    clearance: float = 0.25
    snap_radius: float = 0.5  # m


class Ideal:
    """Waypoints of the best ground-truth route, handed to the UGV by the runner at the start."""

    name = "ideal"
    with_uav = False
    uav_params = None

    def __init__(self, params: IdealParams = IdealParams()) -> None:
        self.params = params

    def start(self, ctx: MissionContext) -> None:
        pass

    def cycle(self, ctx: MissionContext) -> None:
        pass

    def plan_on_truth(
        self, info: ScenarioInfo, spec: GridSpec, config: MissionConfig
    ) -> np.ndarray | None:
        """Waypoints (k, 2) m from the start to x_d on the truth map, the start left out."""
        inflate = rosbot.RADIUS + self.params.clearance
        cost = rasterise(info, spec).cost_map(
            inflate=inflate,
            water_impassable=True,
            water_inflate=inflate,
            terrain_reach=config.ugv.terrain_reach,
        )
        start, goal = np.asarray(info.start[:2]), np.asarray(info.goal)
        path = astar.plan(cost, spec, start, goal, snap_radius=self.params.snap_radius)
        if path is None:
            return None
        waypoints = smoothing.smooth_path(cost, spec, path.xy)[1:]
        if len(waypoints) == 0:
            return goal[None, :]
        waypoints[-1] = goal  # the last waypoint is x_d itself, not its cell centre
        return waypoints


def _proposed() -> Strategy:
    from sos_mj.mission.proposed import Proposed  # heavy: particles, camera

    return Proposed()


def _uav_explore() -> Strategy:
    from sos_mj.mission.uav_explore import UavExplore

    return UavExplore()


STRATEGIES: dict[str, Callable[[], Strategy]] = {
    UgvAlone.name: UgvAlone,
    Ideal.name: Ideal,
    "proposed": _proposed,
    "uav_explore": _uav_explore,
}
