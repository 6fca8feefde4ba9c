"""The UAV Explore baseline, wired: the UGV waits while the UAV maps the optimal route.

The UAV (:class:`~sos_mj.agents.uav_explore.ExploreAgent`) starts with the UGV's
first state report, which says where the UGV waits; until then the Crazyflie stays
perched. The UGV is held until the agent has handed the route over (the mission
time includes the wait); a lost UAV releases the waiting UGV at once.
"""

from __future__ import annotations

from sos_mj.agents.uav import UavState
from sos_mj.agents.uav_explore import ExploreAgent
from sos_mj.mission.proposed import ProposedParams, UavLoss, first_report
from sos_mj.mission.runner import MissionContext
from sos_mj.mission.video_frame import OverlayFrame


class UavExplore:
    """Baseline: the UGV waits while the UAV maps the optimal route, then follows it."""

    name = "uav_explore"
    with_uav = True

    def __init__(self, params: ProposedParams = ProposedParams()):
        self.params = params
        self.uav_params = params.uav
        self.agent: ExploreAgent | None = None

    def start(self, ctx: MissionContext) -> None:
        self.lost = UavLoss()
        ctx.hold_ugv = True

    def cycle(self, ctx: MissionContext) -> None:
        if self.lost(ctx):
            ctx.hold_ugv = False  # nothing will come: the UGV goes on its own
            return
        if self.agent is None:
            report = first_report(ctx)
            if report is None:
                return  # perched until the UGV has said where it is
            self.agent = ExploreAgent(
                ctx.brief, self.params.uav, ctx.uav, ctx.send, ctx.log_event, report.xy
            )
        self.agent.cycle(ctx.time, ctx.cycle, ctx.inbox)
        if self.agent.state is UavState.DONE:
            ctx.hold_ugv = False
        if ctx.cycle % 5 == 0:
            ctx.series.setdefault("uav_trajectory", []).append([ctx.time, *ctx.uav.position()])
        if ctx.overlay_wanted:
            ctx.overlay = OverlayFrame(
                astar=self.agent.route,
                uav_state=self.agent.state.value,
                known_map=self.agent.map.map.terrain(),
                map_spec=self.agent.map.spec,
            )
