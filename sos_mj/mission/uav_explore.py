"""The UAV Explore baseline: the UGV waits while the UAV maps the optimal route.

The UAV explores along the best route through its map (unknown cells taken as
free): it flies over that route's first unknown cell, or to a frontier when no
route exists, until the best route runs over known cells only. Then it flies
back to the UGV and sends the route once the UGV's report says it is within
r_c; the UGV drives (the mission time includes the wait). Its states are Fig.
4's Frontier Exploration, UGV Rendezvous and Done; it starts with the UGV's
first state report, and a lost UAV releases the waiting UGV.
"""

from __future__ import annotations

import numpy as np

from sos_mj.agents.messages import MAX_WAYPOINTS, StateReport, Waypoints
from sos_mj.agents.uav import UavMap, UavState
from sos_mj.agents.uav_decisions import cap_waypoints, first_unknown
from sos_mj.mission.overlay import OverlayFrame
from sos_mj.mission.proposed import ProposedParams, UavLoss, first_report
from sos_mj.mission.runner import MissionContext


class UavExplore:
    """Baseline: the UGV waits while the UAV maps the optimal route, then follows it."""

    name = "uav_explore"
    with_uav = True

    def __init__(self, params: ProposedParams = ProposedParams()):
        self.params = params
        self.uav_params = params.uav

    def start(self, ctx: MissionContext) -> None:
        self.map = UavMap(ctx.brief, self.params.uav)
        self.state = UavState.FRONTIER_EXPLORATION
        self.start_xy: np.ndarray | None = None  # where the UGV waits, from its first report
        self.route: np.ndarray | None = None
        self.target: np.ndarray | None = None
        self.lost = UavLoss()
        self._frame_every = max(
            1, int(round(ctx.config.control_rate / self.params.uav.camera.rate))
        )
        ctx.hold_ugv = True

    def cycle(self, ctx: MissionContext) -> None:
        if self.lost(ctx):
            ctx.hold_ugv = False  # nothing will come: the UGV goes on its own
            return
        report = first_report(ctx)
        if self.start_xy is None:
            if report is None:
                return  # perched until the UGV has said where it is
            self.start_xy = self.target = report.xy.copy()
        body = ctx.uav
        seen = self._look(ctx)
        if self.state is UavState.FRONTIER_EXPLORATION and seen:
            self._explore(ctx)
        if self.state is UavState.RENDEZVOUS:
            sighted = body.sight_ugv()
            if sighted is not None:
                self.target = sighted
            if report is not None and self._handover(ctx, report):
                self._set_state(ctx, UavState.DONE, "route handed over")
        body.fly(self.target if self.state is not UavState.DONE else body.position()[:2])
        if ctx.cycle % 5 == 0:
            ctx.series.setdefault("uav_trajectory", []).append([ctx.time, *body.position()])
        if ctx.overlay_wanted:
            ctx.overlay = OverlayFrame(
                astar=self.route,
                uav_state=self.state.value,
                known_map=self.map.map.terrain(),
                map_spec=self.map.spec,
            )

    def _set_state(self, ctx: MissionContext, state: UavState, why: str) -> None:
        if state is not self.state:
            self.state = state
            ctx.log_event("uav_state", f"{state.value}: {why}")

    def _look(self, ctx: MissionContext) -> bool:
        body = ctx.uav
        if ctx.cycle % self._frame_every or body.position()[2] < 0.5 * self.params.uav.altitude:
            return False
        self.map.fold(body.camera_frame())
        return True

    def _explore(self, ctx: MissionContext) -> None:
        m = self.map
        best = m.route(self.start_xy, m.goal)
        if best is None:
            self.target = m.frontier_target(ctx.uav.position()[:2])
            return
        gap = first_unknown(best[0], m.known, m.spec)
        if gap is not None:
            self.target = gap
            return
        self.route = best[0]
        ctx.log_event("plan", f"optimal route mapped: {len(self.route)} waypoints")
        self._set_state(ctx, UavState.RENDEZVOUS, "optimal route validated")
        self.target = self.start_xy

    def _handover(self, ctx: MissionContext, report: StateReport) -> bool:
        waypoints = cap_waypoints(self.route[1:], MAX_WAYPOINTS)
        if not ctx.send(Waypoints("uav", ctx.time, waypoints)):
            return False
        ctx.log_event("delivery", f"{len(waypoints)} waypoints within r_c")
        ctx.hold_ugv = False
        return True
