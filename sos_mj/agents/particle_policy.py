"""The UGV's closed loop as the UAV predicts it, vectorised over virtual particles.

The UGV (:mod:`sos_mj.agents.ugv`) drives the A* route to its target over its
own map — unknown cells free, seen obstacles inflated — steering at a carrot
``lookahead`` ahead. Each particle does the same from its own pose: the route
from every cell at once is the descent of one cost-to-go field
(:mod:`sos_mj.planning.navfield`) over what the UGV knew when the particles were
seeded plus what the particles' own LiDARs have seen since, so a particle that
senses a wall replans around it, and particles either side of a fork part.
Mud and water never enter: the UGV cannot sense them.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from sos_mj.agents.ugv import UgvParams, _edge_band, blocks_waypoints, drop_reach, steer
from sos_mj.mapping.grid import OCCUPIED, OccupancyMap
from sos_mj.planning.astar import edge_costs
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.navfield import cost_to_go, descent_paths
from sos_mj.planning.smoothing import segments_clear

SIGHT = 2.0  # m of each descent path searched for the farthest point in straight sight


class ParticlePolicy:
    """Controller ``poses (n, 3) -> (v, ω) (n,)`` for the particle engine."""

    def __init__(
        self,
        spec: GridSpec,
        known_obstacles: np.ndarray,
        target: np.ndarray,
        waypoints: np.ndarray | None = None,
        params: UgvParams = UgvParams(),
    ):
        """known_obstacles: (ny, nx) bool, the UGV's occupied cells at seeding.

        target: x_d (2,) m. waypoints: (m, 2) m still to be tracked, in order, or
        None in the *Final Goal* state.
        """
        self.spec, self.params = spec, params
        self.obstacles = np.asarray(known_obstacles, dtype=bool).copy()
        self.goal = np.asarray(target, dtype=float)
        self.waypoints = None if waypoints is None else np.asarray(waypoints, dtype=float)
        self._next = None  # (n,) index of each particle's next waypoint
        self._fields: dict[int, np.ndarray] = {}
        self._cost_now: np.ndarray | None = None
        self._edges_now: np.ndarray | None = None
        self._edge = _edge_band(spec, params.inflate)

    def sense(self, hits_xy: np.ndarray, xy: np.ndarray | None = None) -> bool:
        """Add LiDAR hit points (k, 2) m of any particle; True if the map changed.

        xy: every particle's position (n, 2) m; when given, particles whose
        waypoint path the new cells cross give up their waypoints for the goal,
        as the UGV does (:meth:`UgvAgent.observe_scan`).
        """
        cells = self.spec.world_to_cell(np.asarray(hits_xy, dtype=float).reshape(-1, 2))
        cells = cells[self.spec.in_bounds(cells)]
        new = np.unique(cells[~self.obstacles[cells[:, 0], cells[:, 1]]], axis=0)
        if len(new) == 0:
            return False
        self.obstacles[new[:, 0], new[:, 1]] = True
        self._fields.clear()
        self._cost_now = self._edges_now = None
        if xy is not None:
            self._drop_blocked(self.spec.cell_to_world(new), np.asarray(xy, dtype=float))
        return True

    def _drop_blocked(self, centres: np.ndarray, xy: np.ndarray) -> None:
        """The UGV's rule (:func:`blocks_waypoints`), per particle still tracking waypoints."""
        targets = self._targets(xy)
        if self.waypoints is None or len(self.waypoints) == 0:
            return
        reach = drop_reach(self.params, self.spec.res)
        for i in np.flatnonzero(targets >= 0):
            left = self.waypoints[targets[i] :]
            if blocks_waypoints(centres, xy[i], left, self.goal, reach, self.params):
                self._dropped[i] = True

    def __call__(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        targets = self._targets(poses[:, :2])
        carrots = np.empty((len(poses), 2))
        for key in np.unique(targets):
            mine = targets == key
            carrots[mine] = self._carrots(int(key), poses[mine, :2])
        return steer(poses, carrots, self.params)

    def _carrots(self, key: int, xy: np.ndarray) -> np.ndarray:
        """``lookahead`` m towards the farthest point of each descent path in straight sight.

        The UGV smooths its A* route by line of sight (planning.smoothing) and
        steers at a point ``lookahead`` along it; this is the same, per particle.
        """
        steps = int(round(SIGHT / self.spec.res))
        toward = self.goal if key < 0 else self.waypoints[key]
        paths = descent_paths(
            self._field(key), self._cost(), self.spec, xy, steps, toward, self._edges()
        )  # (n, K, 2)
        n, k, _ = paths.shape
        starts = np.repeat(xy, k, axis=0)
        clear = segments_clear(self._cost(), self.spec, starts, paths.reshape(-1, 2)).reshape(n, k)
        clear[:, 0] = True
        farthest = paths[np.arange(n), k - 1 - np.argmax(clear[:, ::-1], axis=1)]
        offset = farthest - xy
        dist = np.linalg.norm(offset, axis=1, keepdims=True)
        reach = np.minimum(dist, self.params.lookahead)
        return xy + np.where(dist > 1e-9, offset / np.maximum(dist, 1e-9) * reach, 0.0)

    def _targets(self, xy: np.ndarray) -> np.ndarray:
        """Per particle: index of the waypoint it drives to, or -1 for the goal."""
        if self.waypoints is None or len(self.waypoints) == 0:
            return np.full(len(xy), -1)
        if self._next is None or len(self._next) != len(xy):
            self._next = np.zeros(len(xy), dtype=int)
            self._dropped = np.zeros(len(xy), dtype=bool)
        last = len(self.waypoints) - 1
        for _ in range(len(self.waypoints)):
            at = self.waypoints[np.minimum(self._next, last)]
            passed = (np.linalg.norm(xy - at, axis=1) < self.params.waypoint_tolerance) & (
                self._next < last
            )
            if not passed.any():
                break
            self._next = self._next + passed
        return np.where((self._next >= last) | self._dropped, -1, self._next)

    def _field(self, key: int) -> np.ndarray:
        if key not in self._fields:
            point = self.goal if key < 0 else self.waypoints[key]
            self._fields[key] = cost_to_go(self._cost(), self._target_cell(point), self.spec.res)
        return self._fields[key]

    def _cost(self) -> np.ndarray:
        """The UGV's own route cost (UgvAgent.cost) over the particles' obstacle cells."""
        if self._cost_now is None:
            belief = OccupancyMap(self.spec)
            belief.occupancy[self.obstacles] = OCCUPIED
            cost = belief.cost_map(inflate=self.params.inflate, unknown_cost=1.0)
            cost[self._edge] = np.inf
            self._cost_now = cost
        return self._cost_now

    def _edges(self) -> np.ndarray:
        """edge_costs of :meth:`_cost` (8, ny, nx), kept until the obstacles change."""
        if self._edges_now is None:
            self._edges_now = edge_costs(self._cost(), self.spec.res)
        return self._edges_now

    def _target_cell(self, point: np.ndarray) -> tuple[int, int]:
        """The target's cell, or the nearest passable one when inflation covers it."""
        cost = self._cost()
        cell = np.clip(self.spec.world_to_cell(point), 0, np.array(cost.shape) - 1)
        if np.isfinite(cost[tuple(cell)]):
            return int(cell[0]), int(cell[1])
        _, (iy, ix) = ndimage.distance_transform_edt(~np.isfinite(cost), return_indices=True)
        return int(iy[tuple(cell)]), int(ix[tuple(cell)])
