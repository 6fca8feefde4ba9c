"""The mission strategies ``--strategy`` selects.

``ugv_alone``  the UGV with only its own LiDAR and frontier navigation (Fig. 1(a)).
``ideal``      the UGV handed, at the start, waypoints of the best route on the
               ground-truth map: A* with cost 1/C_t on mud (the worst within
               the UGV's terrain reach of each cell), water impassable,
               obstacles inflated, the eq. 12 heuristic, then line-of-sight
               smoothing to a few waypoints (the lower bound the paper compares with).
               Full knowledge includes the dynamics: the route is planned for a few
               clearances and terrain reaches, each plan is rehearsed as a whole
               mission (same seed, so the same noise), and the fastest safe one is
               delivered; the mission then repeats that rehearsal exactly.

A later UAV strategy (the paper's Proposed, or UAV exploration) is one more
class with ``start`` and ``cycle`` hooks, registered in :data:`STRATEGIES`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from sos_mj.mapping.truth import rasterise
from sos_mj.mission.runner import MissionContext, Strategy
from sos_mj.planning import astar, smoothing
from sos_mj.sim import rosbot


class UgvAlone:
    """No help: the UGV's own agent does everything."""

    name = "ugv_alone"
    with_uav = False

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


class Ideal:
    """Waypoints of the best ground-truth route, delivered once at the start."""

    name = "ideal"
    with_uav = False

    def __init__(self, params: IdealParams = IdealParams()) -> None:
        self.params = params

    def start(self, ctx: MissionContext) -> None:
        waypoints, detail = self._choose(ctx)
        if waypoints is None:
            ctx.log_event("plan", "no route to the goal on the ground-truth map")
            ctx.request_end("unreachable", "no route on the ground-truth map")
            return
        ctx.log_event("plan", f"ground-truth route with {len(waypoints)} waypoints{detail}")
        ctx.ugv.receive_waypoints(waypoints)

    def cycle(self, ctx: MissionContext) -> None:
        pass

    def plans(self, ctx: MissionContext) -> list[np.ndarray]:
        """The distinct candidate waypoint sets (k, 2) m, the cautious plan first."""
        p = self.params
        settings = [(p.clearance, None), *p.alternatives]
        plans: list[np.ndarray] = []
        for clearance, reach in settings:
            waypoints = self.plan(ctx, clearance, reach)
            if waypoints is not None and not any(_same(waypoints, q) for q in plans):
                plans.append(waypoints)
        return plans

    def plan(
        self, ctx: MissionContext, clearance: float | None = None, reach: float | None = None
    ) -> np.ndarray | None:
        """Waypoints (k, 2) m from the start to x_d on the truth map, the start left out.

        clearance: m beyond the UGV's radius (default ``params.clearance``);
        reach: m of terrain reach (default the UGV's own).
        """
        info, spec = ctx.scenario.info, ctx.ugv.map.spec
        inflate = rosbot.RADIUS + (self.params.clearance if clearance is None else clearance)
        cost = rasterise(info, spec).cost_map(
            inflate=inflate,
            water_impassable=True,
            water_inflate=inflate,
            terrain_reach=ctx.config.ugv.terrain_reach if reach is None else reach,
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

    def _choose(self, ctx: MissionContext) -> tuple[np.ndarray | None, str]:
        """The plan whose rehearsal reaches x_d dry soonest, and a note of the choice."""
        plans = self.plans(ctx)
        if not plans:
            return None, ""
        if len(plans) == 1 or ctx.rehearse is None:
            return plans[0], ""
        times: list[float] = []
        for waypoints in plans:
            # a rehearsal still driving when the best so far arrived cannot win: cut it there
            best_so_far = min(times, default=np.inf)
            limit = best_so_far + 1.0 if np.isfinite(best_so_far) else None
            result = ctx.rehearse(FixedRoute(waypoints, self.name), limit)
            safe = result.outcome == "reached" and result.hazard_entries == 0
            times.append(result.mission_time_s if safe else np.inf)
        best = int(np.argmin(times))
        if not np.isfinite(times[best]):
            return plans[0], " (no rehearsal reached the goal dry)"
        shown = ", ".join(f"{t:.1f}" if np.isfinite(t) else "slower or failed" for t in times)
        return plans[best], f" (plan {best + 1} of {len(plans)} rehearsed: {shown} s)"


class FixedRoute:
    """The UGV handed ``waypoints`` at the start and nothing after: a rehearsal of a plan."""

    with_uav = False

    def __init__(self, waypoints: np.ndarray, name: str = "fixed_route") -> None:
        self.waypoints, self.name = np.asarray(waypoints, dtype=float), name

    def start(self, ctx: MissionContext) -> None:
        ctx.ugv.receive_waypoints(self.waypoints)

    def cycle(self, ctx: MissionContext) -> None:
        pass


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b))


def _proposed() -> Strategy:
    from sos_mj.mission.uav import Proposed  # heavy: particles, camera

    return Proposed()


def _uav_explore() -> Strategy:
    from sos_mj.mission.uav import UavExplore

    return UavExplore()


STRATEGIES: dict[str, Callable[[], Strategy]] = {
    UgvAlone.name: UgvAlone,
    Ideal.name: Ideal,
    "proposed": _proposed,
    "uav_explore": _uav_explore,
}
