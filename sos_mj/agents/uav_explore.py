"""The UAV of the UAV Explore baseline: map the optimal route first, then hand it over.

The UAV explores along the best route through its map (unknown cells taken as
free): it flies over that route's first unknown cell, or to a frontier when no
route exists, until the best route runs over known cells only. Then it flies
back to where the UGV waits and sends the route when the radio carries it
(within r_c). Its states are three of Fig. 4's: Frontier Exploration, UGV
Rendezvous and Done. The mission wiring (:mod:`sos_mj.mission.uav_explore`)
keeps the UGV standing until the agent is done.
"""

from __future__ import annotations

import numpy as np

from sos_mj.agents.messages import MAX_WAYPOINTS, Message, StateReport, Waypoints
from sos_mj.agents.uav import Body, Log, MissionBrief, Send, UavMap, UavParams, UavState
from sos_mj.agents.uav_decisions import cap_waypoints, first_unknown


class ExploreAgent:
    """State machine FRONTIER_EXPLORATION → RENDEZVOUS → DONE of the UAV Explore baseline."""

    def __init__(
        self,
        brief: MissionBrief,
        params: UavParams,
        body: Body,
        send: Send,
        log: Log,
        start_xy: np.ndarray,
    ):
        """start_xy: where the UGV waits (2,) m, from its first state report."""
        self.p, self.body, self._send, self._log = params, body, send, log
        self.map = UavMap(brief, params)
        self.state = UavState.FRONTIER_EXPLORATION
        self.start_xy = np.array(start_xy, dtype=float)
        self.target = self.start_xy.copy()  # where the UAV flies
        self.route: np.ndarray | None = None  # the optimal route once mapped, (k, 2) m
        self._frame_every = max(1, int(round(brief.control_rate / params.camera.rate)))

    def cycle(self, time: float, cycle: int, inbox: list[Message]) -> None:
        """One control cycle at mission ``time``: sense, decide, fly, talk."""
        reports = [m for m in inbox if isinstance(m, StateReport)]
        report = reports[-1] if reports else None
        seen = self._look(cycle)
        if self.state is UavState.FRONTIER_EXPLORATION and seen:
            self._explore()
        if self.state is UavState.RENDEZVOUS:
            sighted = self.body.sight_ugv()
            if sighted is not None:
                self.target = sighted
            if report is not None and self._handover(time):
                self._set_state(UavState.DONE, "route handed over")
        self.body.fly(self.target if self.state is not UavState.DONE else self.body.position()[:2])

    def _set_state(self, state: UavState, why: str) -> None:
        if state is not self.state:
            self.state = state
            self._log("uav_state", f"{state.value}: {why}")

    def _look(self, cycle: int) -> bool:
        """Fold a camera frame into the map at the camera's rate, once at altitude."""
        if cycle % self._frame_every or self.body.position()[2] < 0.5 * self.p.altitude:
            return False
        self.map.fold(self.body.camera_frame())
        return True

    def _explore(self) -> None:
        m = self.map
        best = m.route(self.start_xy, m.goal)
        if best is None:
            self.target = m.frontier_target(self.body.position()[:2])
            return
        gap = first_unknown(best[0], m.known, m.spec)
        if gap is not None:
            self.target = gap
            return
        self.route = best[0]
        self._log("plan", f"optimal route mapped: {len(self.route)} waypoints")
        self._set_state(UavState.RENDEZVOUS, "optimal route validated")
        self.target = self.start_xy

    def _handover(self, time: float) -> bool:
        waypoints = cap_waypoints(self.route[1:], MAX_WAYPOINTS)
        if not self._send(Waypoints("uav", time, waypoints)):
            return False
        self._log("delivery", f"{len(waypoints)} waypoints within r_c")
        return True
