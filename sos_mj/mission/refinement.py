"""MPPI waypoint refinement (paper Sec. V-F) on MuJoCo rollouts of the UGV in the belief world.

:class:`MppiRefiner` perturbs the waypoints of X* (eq. 16), rolls the UGV out
along each perturbed set in a particle engine built from the UAV's map, scores
the rollouts (eq. 17–21, :mod:`sos_mj.planning.mppi`) and returns X'. It is the
UAV agent's *Path Refinement* state's simulation (:class:`sos_mj.agents.uav.Refiner`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sos_mj.agents.uav_decisions import keeps_clearance
from sos_mj.agents.ugv import steer
from sos_mj.mapping.grid import OCCUPIED, OccupancyMap
from sos_mj.planning import mppi
from sos_mj.sim import rosbot
from sos_mj.sim.particles import ParticleEngine, ParticleParams

_OWN_BUDGET = object()  # refine(): the refiner's own time budget


class MppiRefiner:
    """MPPI waypoint refinement (eq. 16–21) on MuJoCo rollouts of the UGV in the belief world.

    One particle engine of ``n_samples`` simulations, built once; each
    refinement rewrites its belief from the UAV's map and restarts it from the
    state the UGV reported. ``budget_s``: s of wall time for one refinement;
    None runs all iterations, which keeps a mission bit-identical per seed on
    any machine (a wall-clock cut would not). Water counts as entered within the
    UGV's half width of a water cell, where its footprint would touch it.
    """

    def __init__(
        self,
        info,
        spec,
        params: mppi.MPPIParams,
        particle_params: ParticleParams,
        ugv_params,
        horizon: float,
        rng: np.random.Generator,
        budget_s: float | None = None,
        guard: bool = True,
    ):
        """guard: discard a refinement that brings the waypoint path closer to a mapped
        obstacle than the UGV's drop rule tolerates (ours; the paper always hands X' over)."""
        self.params, self.ugv_params, self.spec = params, ugv_params, spec
        self.guard = guard
        self.horizon, self.budget_s = horizon, budget_s
        self.rng = rng
        # a sample that diverges is dropped (no weight in eq. 16's estimate), not the mission
        self.engine = ParticleEngine(
            info,
            spec,
            dataclasses.replace(particle_params, n_particles=params.n_samples),
            rng,
            drop_diverged=True,
        )
        self.periods = int(round(horizon / particle_params.control_period))

    def rollouts(self, waypoint_sets: np.ndarray, state) -> np.ndarray:
        """Positions (N, T, 2) of the UGV tracking each waypoint set (N, m, 2) for T_H; NaN
        throughout for a sample whose simulation diverged, which then costs inf and gets no
        weight (:class:`sos_mj.planning.mppi.WaypointCost`)."""
        self.engine.reseed(*state)
        tracker = _WaypointTracker(waypoint_sets, self.ugv_params)
        out = np.empty((len(waypoint_sets), self.periods, 2))
        for k in range(self.periods):
            out[:, k] = self.engine.advance(tracker)
        out[self.engine.dropped] = np.nan
        return out

    def cost(self, uav_map: OccupancyMap) -> mppi.WaypointCost:
        half_width = rosbot.FOOTPRINT_HALF[1]
        return mppi.WaypointCost.from_params(
            # a rollout collides where the UGV's own planner would not go: within the
            # radius plus its clearance of a mapped obstacle
            _grid_lookup(uav_map.obstacle_mask(inflate=self.ugv_params.inflate), self.spec),
            _grid_lookup(uav_map.hazard_mask(inflate=half_width), self.spec),
            _grid_lookup(uav_map.ct, self.spec, fill=1.0),
            self.params,
        )

    def refine(self, uav_map: OccupancyMap, state, route: np.ndarray, budget=_OWN_BUDGET):
        """X' from X* = ``route`` (k, 2), its first point the UGV; state = (qpos, qvel, command).

        ``budget``: s of wall time (None: all iterations); by default the refiner's own.
        """
        if budget is _OWN_BUDGET:
            budget = self.budget_s
        self.engine.set_belief(uav_map.occupancy == OCCUPIED, uav_map.ct)
        movable = mppi.horizon_mask(route, self.horizon * self.ugv_params.cruise_speed)
        movable[0] = movable[-1] = False  # the UGV's own position and x_d stay
        refined = mppi.refine_waypoints(
            route,
            lambda sets: self.rollouts(sets, state),
            self.cost(uav_map),
            self.params,
            self.rng,
            time_budget_s=budget,
            movable=movable,
        )
        if self.guard and not self._keeps_clear(uav_map, refined, route):
            return route
        return refined

    def _keeps_clear(self, uav_map: OccupancyMap, refined: np.ndarray, route: np.ndarray) -> bool:
        """Whether the refined waypoints keep the clearance the UGV checks them against.

        The UGV drops waypoints whose path passes within its drop reach of an
        obstacle it sees (:func:`blocks_waypoints`); its LiDAR cells may lie a
        cell beyond the camera's, so a refinement may not bring the path closer
        than radius + one cell to a mapped obstacle, unless X* itself runs closer.
        """
        centres = self.spec.cell_to_world(np.argwhere(uav_map.occupancy == OCCUPIED))
        need = self.ugv_params.radius + self.spec.res
        return keeps_clearance(centres, refined, route, need)


class _WaypointTracker:
    """Vectorised waypoint following for MPPI rollouts: steer at each sample's next waypoint."""

    def __init__(self, waypoints: np.ndarray, params):
        self.waypoints, self.params = waypoints, params
        self.next = np.ones(len(waypoints), dtype=int)

    def __call__(self, poses: np.ndarray):
        n, m, _ = self.waypoints.shape
        rows = np.arange(n)
        target = self.waypoints[rows, np.minimum(self.next, m - 1)]
        passed = (
            np.linalg.norm(poses[:, :2] - target, axis=1) < self.params.waypoint_tolerance
        ) & (self.next < m - 1)
        self.next = self.next + passed
        return steer(poses, self.waypoints[rows, np.minimum(self.next, m - 1)], self.params)


def _grid_lookup(layer: np.ndarray, spec, fill=False):
    def lookup(xy):
        xy = np.asarray(xy, dtype=float)
        cells = spec.world_to_cell(xy)
        inside = spec.in_bounds(cells)
        out = np.full(xy.shape[:-1], fill, dtype=layer.dtype)
        out[inside] = layer[cells[inside][..., 0], cells[inside][..., 1]]
        return out

    return lookup
