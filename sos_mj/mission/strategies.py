"""The mission strategies ``--strategy`` selects.

``ugv_alone``  the UGV with only its own LiDAR and frontier navigation (Fig. 1(a)).
``ideal``      the UGV handed by the runner, at the start, waypoints of the best
               route on the ground-truth map (:meth:`Ideal.plan_on_truth`): A* with
               cost 1/C_t on mud (the worst within
               the UGV's terrain reach of each cell), water impassable,
               obstacles inflated, the eq. 12 heuristic, then line-of-sight
               smoothing to a few waypoints (the lower bound the paper compares with).
               Full knowledge includes the dynamics: the route is planned for a few
               clearances and terrain reaches (:meth:`Ideal.plans_on_truth`), the
               runner rehearses each plan as a whole mission (same seed, so the same
               noise) and hands over the fastest safe one; the mission then repeats
               that rehearsal exactly.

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
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import rosbot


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
    # further plans rehearsed beside the one above: (clearance m, terrain reach m or None
    # for the UGV's own). A route that brushes a mud disc or hugs a wall can be faster than
    # the cautious one (env13: 28.8 s against 29.9 s); the rehearsal, not a guess, decides,
    # and rejects a plan the UGV would drop or that ends in water. Empty: the cautious plan.
    alternatives: tuple[tuple[float, float | None], ...] = (
        (0.25, rosbot.RADIUS),
        (0.15, None),
        (0.15, rosbot.RADIUS),
    )
    # "rehearsed" (ours): the plans above, each rehearsed, the fastest dry one delivered;
    # "single" (the paper's A* on the full map): one plan, with the clearance the UAV keeps
    # from obstacles and water (single_clearance) and each cell's own 1/C_t, not rehearsed.
    # A single cautious plan is not a lower bound: on env13 it is slower than UGV Alone.
    plan: str = "rehearsed"
    single_clearance: float = 0.2  # m beyond the radius: UgvParams.clearance + UavParams.clearance
    # as UavParams.terrain_cost: the worst 1/C_t within the terrain reach ("reach") or each
    # cell's own ("cell", the paper's)
    terrain_cost: str = "reach"

    def __post_init__(self) -> None:
        if self.plan not in ("rehearsed", "single"):
            raise ValueError(f"plan must be rehearsed or single, got {self.plan!r}")
        if self.terrain_cost not in ("reach", "cell"):
            raise ValueError(f"terrain_cost must be reach or cell, got {self.terrain_cost!r}")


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

    def plans_on_truth(
        self, info: ScenarioInfo, spec: GridSpec, config: MissionConfig
    ) -> list[np.ndarray]:
        """The distinct candidate waypoint sets (k, 2) m, the cautious plan first."""
        p, truth = self.params, rasterise(info, spec)
        if p.plan == "single":
            one = self._plan(truth, info, spec, config, p.single_clearance, None)
            return [] if one is None else [one]
        plans: list[np.ndarray] = []
        for clearance, reach in [(p.clearance, None), *p.alternatives]:
            waypoints = self._plan(truth, info, spec, config, clearance, reach)
            if waypoints is not None and not any(_same(waypoints, q) for q in plans):
                plans.append(waypoints)
        return plans

    def plan_on_truth(
        self,
        info: ScenarioInfo,
        spec: GridSpec,
        config: MissionConfig,
        clearance: float | None = None,
        reach: float | None = None,
    ) -> np.ndarray | None:
        """Waypoints (k, 2) m from the start to x_d on the truth map, the start left out.

        clearance: m beyond the UGV's radius (default ``params.clearance``);
        reach: m of terrain reach (default the UGV's own).
        """
        return self._plan(rasterise(info, spec), info, spec, config, clearance, reach)

    def _plan(self, truth, info, spec, config, clearance, reach) -> np.ndarray | None:
        """:meth:`plan_on_truth` on the rasterised truth ``truth`` (one per scenario)."""
        inflate = rosbot.RADIUS + (self.params.clearance if clearance is None else clearance)
        reach = config.ugv.terrain_reach if reach is None else reach
        cost = truth.cost_map(
            inflate=inflate,
            water_impassable=True,
            water_inflate=inflate,
            terrain_reach=0.0 if self.params.terrain_cost == "cell" else reach,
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


class FixedRoute:
    """The UGV handed ``waypoints`` at the start and nothing after: a rehearsal of a plan."""

    with_uav = False
    uav_params = None

    def __init__(self, waypoints: np.ndarray, name: str = "fixed_route") -> None:
        self.waypoints, self.name = np.asarray(waypoints, dtype=float), name

    def plans_on_truth(self, info, spec, config) -> list[np.ndarray]:
        return [self.waypoints]

    def start(self, ctx: MissionContext) -> None:
        pass

    def cycle(self, ctx: MissionContext) -> None:
        pass


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b))


def _proposed(params=None) -> Strategy:
    """Proposed, with ``params`` (a ProposedParams) or its defaults."""
    from sos_mj.mission.proposed import Proposed  # heavy: particles, camera

    return Proposed() if params is None else Proposed(params)


def _uav_explore(params=None) -> Strategy:
    """UAV Explore, with ``params`` (a ProposedParams: its UAV) or its defaults."""
    from sos_mj.mission.uav_explore import UavExplore

    return UavExplore() if params is None else UavExplore(params)


# each factory takes no argument, or the strategy's parameters (profiles.Method)
STRATEGIES: dict[str, Callable[..., Strategy]] = {
    UgvAlone.name: UgvAlone,
    Ideal.name: Ideal,
    "proposed": _proposed,
    "uav_explore": _uav_explore,
}
