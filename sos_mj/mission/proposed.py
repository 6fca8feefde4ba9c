"""The paper's Proposed strategy, wired: the UAV agent, its particles and its MPPI refiner.

:class:`Proposed` builds the virtual particles
(:class:`~sos_mj.mission.prediction.ParticlePredictor`) and the MPPI refiner
(:class:`~sos_mj.mission.refinement.MppiRefiner`) in the belief world, and
starts the UAV agent (:class:`~sos_mj.agents.uav.UavAgent`) with the UGV's
first state report; until one arrives the Crazyflie stays perched with its
rotors off. Each cycle it hands the agent its radio inbox.

Faults (``MissionConfig.radio_loss``, ``uav_fail_at``). A lost radio message is
simply not there: a UAV that hears no report within r_c flies on towards the
UGV, and refined waypoints whose delivery failed go again from the next cycle
(they are not planned again). A lost UAV stops at once: no frames, no messages;
it holds its position, and the UGV goes on with what it has, its waypoints if
it got any and its own planner after them.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sos_mj.agents.messages import StateReport
from sos_mj.agents.uav import UavAgent, UavParams
from sos_mj.mission.prediction import ParticlePredictor, PredictionParams
from sos_mj.mission.refinement import MppiRefiner
from sos_mj.mission.runner import MissionContext
from sos_mj.mission.video_frame import OverlayFrame
from sos_mj.planning import mppi
from sos_mj.planning.clusters import cluster_particles


@dataclasses.dataclass(frozen=True)
class ProposedParams:
    uav: UavParams = UavParams()
    prediction: PredictionParams = PredictionParams()
    mppi: mppi.MPPIParams = mppi.MPPIParams(n_samples=64, n_iter=2, sigma=0.15)
    mppi_horizon: float = 4.0  # s, T_H
    # s of wall time for one refinement; None runs all n_iter iterations, which keeps
    # a mission bit-identical per seed on any machine (a wall-clock cut would not)
    mppi_budget_s: float | None = None
    # a refinement that brings the waypoints closer to a mapped obstacle than the UGV's drop
    # rule tolerates is discarded for X* (True, ours: the UGV would drop them at once);
    # the paper always delivers X' (False)
    mppi_guard: bool = True


class UavLoss:
    """The UAV lost for good (``MissionConfig.uav_fail_at``): it holds where it was."""

    def __init__(self) -> None:
        self.hold: np.ndarray | None = None

    def __call__(self, ctx: MissionContext) -> bool:
        """True once the UAV is lost; it then holds its position and does nothing else."""
        if self.hold is None and ctx.uav_lost():
            self.hold = ctx.uav.position()[:2].copy()
            ctx.log_event("uav_lost", f"the UAV is lost at {_fmt(self.hold)}")
        if self.hold is not None:
            ctx.uav.fly(self.hold)
        return self.hold is not None


def first_report(ctx: MissionContext) -> StateReport | None:
    reports = [m for m in ctx.inbox if isinstance(m, StateReport)]
    return reports[-1] if reports else None


class Proposed:
    """The paper's UAV-assisted strategy."""

    name = "proposed"
    with_uav = True

    def __init__(self, params: ProposedParams = ProposedParams()):
        self.params = params
        self.uav_params = params.uav
        self.agent: UavAgent | None = None

    def start(self, ctx: MissionContext) -> None:
        p, brief = self.params, ctx.brief
        self.predictor = ParticlePredictor(
            brief.arena,
            brief.spec,
            p.prediction,
            brief.ugv,
            np.random.default_rng(ctx.rng.integers(2**32)),
            pass_at_route_end=p.uav.particle_waypoints == "route_end",
        )
        self.refiner = MppiRefiner(
            brief.arena,
            brief.spec,
            p.mppi,
            p.prediction.particles,
            brief.ugv,
            p.mppi_horizon,
            np.random.default_rng(ctx.rng.integers(2**32)),
            budget_s=p.mppi_budget_s,
            guard=p.mppi_guard,
        )
        self.lost = UavLoss()

    def cycle(self, ctx: MissionContext) -> None:
        if self.lost(ctx):
            return
        if self.agent is None:
            report = first_report(ctx)
            if report is None:
                return  # perched: nothing to predict from yet
            self.agent = UavAgent(
                ctx.brief,
                self.params.uav,
                ctx.uav,
                self.predictor,
                self.refiner,
                ctx.send,
                ctx.log_event,
                ctx.series,
                report,
            )
        self.agent.cycle(ctx.time, ctx.cycle, ctx.inbox)
        if ctx.overlay_wanted:
            ctx.overlay = self._overlay()

    def _overlay(self) -> OverlayFrame:
        agent = self.agent
        traj_xy, _ = self.predictor.trajectory()
        positions = self.predictor.history[-1]
        return OverlayFrame(
            predicted=traj_xy,
            particles=positions,
            clusters=cluster_particles(positions, agent.p.delta_c),
            astar=agent.optimal,
            mppi=agent.mppi_route,
            rendezvous=None if agent.rendezvous is None else agent.rendezvous.point,
            checkpoint=agent.checkpoint,
            uav_state=agent.state.value,
            known_map=agent.map.terrain(),
            map_spec=agent.spec,
        )


def _fmt(xy) -> str:
    return "none" if xy is None else f"({xy[0]:.2f}, {xy[1]:.2f})"
