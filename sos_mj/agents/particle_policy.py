"""The UGV's closed loop as the UAV predicts it, vectorised over virtual particles.

The UGV (:mod:`sos_mj.agents.ugv`) drives the A* route to its target over its
own map — unknown cells free, seen obstacles inflated — steering at a carrot
``lookahead`` ahead. Each particle does the same from its own pose: the route
from every cell at once is the descent of one cost-to-go field
(:mod:`sos_mj.planning.navfield`) over what the UGV knew when the particles were
seeded plus what the particles' own LiDARs have seen since, so a particle that
senses a wall replans around it, and particles either side of a fork part.
Mud and water never enter: the UGV cannot sense them.

Frontier navigation (``UgvParams.navigation == "frontier"``, the paper's
Sec. V-B, :class:`~sos_mj.agents.ugv.UgvAgent`'s frontier mode) plans over
*known* free cells only. The policy then also keeps the known cells: the UGV's
at seeding (its report's ``known`` layer) plus every cell the particles' beams
have swept since (:meth:`ParticlePolicy.see`), shared by all particles as the
obstacles are. Each particle, at its own replans, drives to its target when
the target's cell is known and the known-free cost-to-go field from it reaches
the particle; otherwise it selects its own x_f* by eq. 4–6 among the frontier
cells in its known-free component that it has not driven to yet, all particles
at once as one (particles × frontier cells) cost matrix, normalised per row
over the cells each may take — the agent's :meth:`UgvAgent.select_frontier`
exactly, tested equal. It then descends a cost-to-go field from x_f* (one per
distinct x_f*, kept until obstacles appear) and steers at a carrot in straight
sight, as towards the target. A particle re-selects when it comes within
``frontier_tolerance`` of x_f* (which it then counts visited), when x_f* stops
being a frontier cell, when its target changes, when new obstacles appear and
every ``replan_every`` cycles, as the agent does. Where this differs from the
agent: the known map is the union over all particles, rebuilt into the
planning snapshot only when a particle replans; a particle replans on any new
obstacle, not only one across its route; its visited cells start empty (the
agent's are not reported); a start inside inflation snaps to the nearest
passable cell by cell distance; and a field kept from an older snapshot may
miss a shortcut through cells swept since (it still runs over known free
cells only).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from scipy import ndimage

from sos_mj.agents.ugv import (
    UgvParams,
    _edge_band,
    blocks_waypoints,
    detour_past,
    distance_to_polyline,
    drop_reach,
    is_frontier,
    segment_distances,
    steer,
)
from sos_mj.distinct import distinct_cells
from sos_mj.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyMap
from sos_mj.planning import frontier
from sos_mj.planning.astar import edge_costs, update_edge_costs
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.navfield import (
    Field,
    cost_to_go,
    cost_to_go_until,
    descent_paths,
    unsettled_around,
)
from sos_mj.planning.smoothing import farthest_clear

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
        known: np.ndarray | None = None,
        pass_at_route_end: bool = False,
    ):
        """known_obstacles: (ny, nx) bool, the UGV's occupied cells at seeding.

        target: x_d (2,) m. waypoints: (m, 2) m still to be tracked, in order, or
        None in the *Final Goal* state. known: (ny, nx) bool, the UGV's observed
        cells at seeding; read only with frontier navigation, where None means
        only its obstacle cells are known until the particles' beams sweep more.
        pass_at_route_end: a particle also passes a waypoint when it stands where its
        route to it ends (:meth:`_at_route_end`), not only within ``waypoint_tolerance``.
        """
        self.spec, self.params = spec, params
        self.pass_at_route_end = pass_at_route_end
        self.obstacles = np.asarray(known_obstacles, dtype=bool).copy()
        self.frontier = params.navigation == "frontier"
        self.known = self.obstacles.copy()
        if known is not None:
            self.known |= np.asarray(known, dtype=bool)
        self._known_version = 0  # bumped whenever see() adds cells
        self._snapshot: _Snapshot | None = None  # the known-free map replans read
        # new obstacles: the snapshot is rebuilt on next use, its edge costs mended in place
        self._obstacles_moved = False
        self._per: _Particles | None = None  # each particle's frontier bookkeeping
        self.goal = np.asarray(target, dtype=float)
        self.waypoints = None if waypoints is None else np.asarray(waypoints, dtype=float)
        self._next = None  # (n,) index of each particle's next waypoint
        # cost-to-go fields: per target key (int), and per x_f* cell ("f", flat index)
        # target fields by key, frontier fields (_FrontierField) by ("f", cell)
        self._fields: dict[int | tuple[str, int], np.ndarray | _FrontierField] = {}
        # with A* navigation, per target key: fields kept, and those the map changed under
        self._trees: dict[int, Field] = {}
        self._stale: set[int] = set()
        self._cost_now: np.ndarray | None = None
        self._edges_now: np.ndarray | None = None
        self._edges_of: tuple[np.ndarray, np.ndarray] | None = None  # (cost, its edge costs)
        self._near_now: np.ndarray | None = None  # nearest passable cell of each cell
        self._edge = _edge_band(spec, params.inflate)
        # one map for every cost made again: its inflated mask grows by the new cells alone
        self._belief = OccupancyMap(spec)

    def sense(self, hits_xy: np.ndarray, xy: np.ndarray | None = None) -> bool:
        """Add LiDAR hit points (k, 2) m of any particle; True if the map changed.

        xy: every particle's position (n, 2) m; when given, particles whose
        waypoint path the new cells cross give up their waypoints for the goal,
        as the UGV does (:meth:`UgvAgent.observe_scan`).
        """
        cells = self.spec.world_to_cell(np.asarray(hits_xy, dtype=float).reshape(-1, 2))
        cells = cells[self.spec.in_bounds(cells)]
        new = distinct_cells(cells[~self.obstacles[cells[:, 0], cells[:, 1]]])
        if len(new) == 0:
            return False
        self.obstacles[new[:, 0], new[:, 1]] = True
        self.known[new[:, 0], new[:, 1]] = True
        self._fields.clear()
        self._stale = set(self._trees)
        self._cost_now = self._edges_now = self._near_now = None
        self._obstacles_moved = True
        if self._per is not None:
            self._per.replan[:] = True  # a route may be blocked: replan, as the UGV does
        if xy is not None:
            self._drop_blocked(self.spec.cell_to_world(new), np.asarray(xy, dtype=float))
        return True

    def _drop_blocked(self, centres: np.ndarray, xy: np.ndarray) -> None:
        """The UGV's rule (:func:`blocks_waypoints`, then :func:`detour_past`), per particle
        still tracking waypoints.

        The way past is planned once for the particles blocked on their way to the same
        waypoint, from their mean position: an A* per particle would cost more than the
        rest of the cycle, and the cloud is a few decimetres across.
        """
        targets = self._targets(xy)
        if self.waypoints is None or len(self.waypoints) == 0:
            return
        reach, p, goal = drop_reach(self.params, self.spec.res), self.params, self.goal
        near = self._may_block(centres, xy, targets, reach)
        left = [(i, self.waypoints[targets[i] :]) for i in np.flatnonzero(near)]
        blocked = np.array(
            [i for i, ahead in left if blocks_waypoints(centres, xy[i], ahead, goal, reach, p)],
            dtype=int,
        )
        for key in np.unique(targets[blocked]):
            mine = blocked[targets[blocked] == key]
            ahead = self.waypoints[key:]
            extra = detour_past(self._cost(), self.spec, xy[mine].mean(axis=0), ahead, goal, p)
            if not extra <= p.detour_slack:
                self._dropped[mine] = True

    def _may_block(
        self, centres: np.ndarray, xy: np.ndarray, targets: np.ndarray, reach: float
    ) -> np.ndarray:
        """(n,) bool: the particles tracking waypoints whose path xy → waypoints[target:]
        passes within ``reach`` (and a micrometre) of a new cell's centre (k, 2) m.

        The path :func:`blocks_waypoints` tests lies on this one, so no particle left out
        here is blocked; the test itself runs only for the rest, not for all 64.
        """
        near = np.zeros(len(xy), dtype=bool)
        slack = reach + 1e-6
        for key in np.unique(targets[targets >= 0]):
            mine = np.flatnonzero(targets == key)
            tail = self.waypoints[key:]
            if (distance_to_polyline(centres, tail) < slack).any():
                near[mine] = True
                continue
            legs = segment_distances(centres, xy[mine], np.broadcast_to(tail[0], xy[mine].shape))
            near[mine] = (legs < slack).any(axis=0)  # each particle's leg into waypoint key
        return near

    def see(self, seen: np.ndarray) -> bool:
        """Add cells (ny, nx) bool the particles' beams swept; True if any was unknown."""
        fresh = np.asarray(seen, dtype=bool) & ~self.known
        if not fresh.any():
            return False
        self.known |= fresh
        self._known_version += 1
        return True

    def __call__(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.frontier:
            return self._frontier_step(np.asarray(poses, dtype=float))
        xy = poses[:, :2]
        targets = self._targets(xy)
        start = self._route_starts(xy)
        carrots = np.empty((len(poses), 2))
        for key in np.unique(targets):
            mine = targets == key
            carrots[mine] = self._carrots(int(key), xy[mine], start=start[mine])
        return steer(poses, carrots, self.params)

    def _route_starts(self, xy: np.ndarray) -> np.ndarray:
        """Where each particle's route starts (n, 2) m: its own position, or, inside an
        obstacle's inflation, the nearest passable cell centre within ``snap_radius`` —
        where the UGV's A* starts (astar.plan). Without it a particle pushed into the
        inflation found no descent, stood still and stalled the whole prediction, while
        the UGV drove on round the wall (``arena30x20_pond`` seed 1)."""
        cost, spec = self._cost(), self.spec
        cells = np.clip(spec.world_to_cell(xy), 0, np.array(spec.shape) - 1)
        inside = ~np.isfinite(cost[cells[:, 0], cells[:, 1]])
        if not inside.any():
            return xy
        snapped = self._start_cells(xy[inside], cost, self._nearest())
        found = snapped[:, 0] >= 0
        start = xy.copy()
        start[np.flatnonzero(inside)[found]] = spec.cell_to_world(snapped[found])
        return start

    def _carrots(
        self,
        key,
        xy: np.ndarray,
        field: np.ndarray | None = None,
        toward: np.ndarray | None = None,
        start: np.ndarray | None = None,
    ) -> np.ndarray:
        """``lookahead`` m towards the farthest point of each descent path in straight sight.

        The UGV smooths its A* route by line of sight (planning.smoothing) and
        steers at a point ``lookahead`` along it; this is the same, per particle.
        field, toward: the cost-to-go field (or a :class:`_FrontierField`) and the point
        it leads to, when not the target ``key``'s; start: (n, 2) m where the descents
        start, when not ``xy``.
        """
        steps = int(round(SIGHT / self.spec.res))
        if field is None:
            field, toward = self._field(key), (self.goal if key < 0 else self.waypoints[key])
        partial = field if isinstance(field, _FrontierField) else None
        while True:
            paths = descent_paths(
                field if partial is None else partial.values,
                self._cost(),
                self.spec,
                xy if start is None else start,
                steps,
                toward,
                self._edges(),
            )  # (n, K, 2)
            if partial is None or partial.settled_round(self.spec.world_to_cell(paths)):
                break
        farthest = paths[np.arange(len(paths)), farthest_clear(self._cost(), self.spec, xy, paths)]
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
            near = np.linalg.norm(xy - at, axis=1) < self.params.waypoint_tolerance
            if self.pass_at_route_end:
                near |= self._at_route_end(xy)
            passed = near & (self._next < last)
            if not passed.any():
                break
            self._next = self._next + passed
        return np.where((self._next >= last) | self._dropped, -1, self._next)

    def _at_route_end(self, xy: np.ndarray) -> np.ndarray:
        """Per particle (n,): whether it stands in the cell its route to its next waypoint
        ends in, a waypoint in an obstacle's inflation snapped to the nearest passable cell.

        The UGV's route ends at the waypoint itself and the UGV creeps along its last leg
        into the inflation until it passes within ``waypoint_tolerance``; a particle's
        descent ends in the snapped cell, up to the inflation short of it, and the belief
        world's cells make a wall up to a cell thicker than it is. Without this every
        particle stood there for good while the UGV drove on (``b60_maze`` seed 0 with
        walls carried on 1 m: a waypoint on wall A's face, the particles 0.31 m from it
        from 50 s, the UGV past it and 4 m on at 62 s). A waypoint on a passable cell is
        passed by the tolerance first: the cell's half diagonal is shorter.
        """
        cells = self.spec.world_to_cell(xy)
        at_end = np.zeros(len(xy), dtype=bool)
        for j in np.unique(self._next[self._next < len(self.waypoints) - 1]):
            mine = self._next == j
            target = np.array(self._target_cell(self.waypoints[j]))
            at_end[mine] = (cells[mine] == target).all(axis=1)
        return at_end

    def _field(self, key: int) -> np.ndarray:
        """The cost-to-go field (ny, nx) to target ``key``'s cell.

        With A* navigation the particles' map only gains obstacles until they are seeded
        again, so a field is repaired where the new cells cut its routes rather than made
        afresh (on a 60 × 40 m map a sweep took a fifth of the prediction's time).
        """
        if self.frontier:
            if key not in self._fields:
                point = self.goal if key < 0 else self.waypoints[key]
                self._fields[key] = cost_to_go(
                    self._cost(), self._target_cell(point), self.spec.res, self._edges()
                )
            return self._fields[key]
        field = self._trees.get(key)
        if field is not None and key not in self._stale:
            return field.values
        self._stale.discard(key)
        target = self._target_cell(self.goal if key < 0 else self.waypoints[key])
        if not np.isfinite(self._cost()[target]):
            self._trees.pop(key, None)
            return np.full(self.spec.shape, np.inf)
        if field is None or field.target != target:
            field = self._trees[key] = Field(self._cost(), self._edges(), target)
        else:
            field.update(self._cost(), self._edges())
        return field.values

    def _cost(self) -> np.ndarray:
        """The UGV's own route cost (UgvAgent.cost) over the particles' obstacle cells.

        With frontier navigation: over their known cells as of the last snapshot.
        """
        if self.frontier:
            return self._snap().cost
        if self._cost_now is None:
            belief = self._belief
            belief.occupancy[:] = np.where(self.obstacles, OCCUPIED, UNKNOWN)
            cost = belief.cost_map(inflate=self.params.inflate, unknown_cost=1.0)
            cost[self._edge] = np.inf
            self._cost_now = cost
        return self._cost_now

    # ------------------------------------------------------------------ frontier navigation

    def occupancy(self) -> np.ndarray:
        """The particles' map (ny, nx) int8: unknown, free where known, their obstacles."""
        occ = np.where(self.known, FREE, UNKNOWN).astype(np.int8)
        occ[self.obstacles] = OCCUPIED
        return occ

    def _snap(self, refresh: bool = False) -> _Snapshot:
        """The known-free planning map: rebuilt when obstacles changed, and when known
        cells did if ``refresh`` (a replan). Driving between replans keeps the one it
        planned on, so the per-cycle cost stays that of the carrot search."""
        snap = self._snapshot
        known_grew = refresh and snap is not None and snap.version != self._known_version
        if snap is None or self._obstacles_moved or known_grew:
            self._obstacles_moved = False
            belief = self._belief  # kept: the inflated obstacles grow by new cells alone
            belief.occupancy[:] = self.occupancy()
            cost = belief.cost_map(inflate=self.params.inflate, unknown_cost=np.inf)
            cost[self._edge] = np.inf
            cells = frontier.frontier_cells(belief.occupancy)
            if snap is None:
                edges = edge_costs(cost, self.spec.res)
            else:  # the steps round the cells that changed since the last snapshot, in
                # place: no one keeps the old map's edges (a field made on it makes them
                # again from its cost, _edges_for), and a copy of the 8 × ny × nx floats
                # took a twentieth of a paper-profile mission on 60 × 40 m
                edges = snap.edges
                update_edge_costs(edges, snap.cost, cost, self.spec.res)
            snap = _Snapshot(self._known_version, cost, edges, cells, belief.occupancy != UNKNOWN)
            self._snapshot = snap
            for key in [k for k in self._fields if not isinstance(k, tuple)]:
                del self._fields[key]  # target fields: the target may be in reach now
            self._forget_frontier_fields(cells)
        return snap

    def _forget_frontier_fields(self, frontier_cells: np.ndarray) -> None:
        """Drop the cost-to-go fields of cells that are frontier cells no more and that no
        particle drives to now.

        Known cells and obstacles only grow, so a cell that is no frontier cell in this
        snapshot is none in any later one: x_f* is never set to it again and its field
        would never be read. Kept, one field a cell (ny · nx floats), they grew without
        bound between meetings: 1719 fields, 0.85 GB, on b30_fork_dead_branch (seed 1)
        under the paper's frontier UGV, and about 5 GB a mission on 60 × 40 m arenas.
        """
        keep = set(self.spec.flat_index(frontier_cells).tolist())
        per = self._per
        if per is not None:
            exploring = per.xf[per.mode == _EXPLORING]
            keep.update(self.spec.flat_index(self.spec.world_to_cell(exploring)).tolist())
        for key in [k for k in self._fields if isinstance(k, tuple) and k[1] not in keep]:
            del self._fields[key]

    def _start_cells(
        self, xy: np.ndarray, cost: np.ndarray | None = None, nearest: np.ndarray | None = None
    ) -> np.ndarray:
        """Each point's cell (n, 2), or the nearest passable one within ``snap_radius``;
        -1 where none is. On ``cost`` with its :func:`_nearest_passable` (the known-free
        snapshot's by default)."""
        snap = None
        if cost is None:
            snap = self._snap()
            cost = snap.cost
        spec = self.spec
        cells = np.clip(spec.world_to_cell(xy), 0, np.array(spec.shape) - 1)
        own = np.isfinite(cost[cells[:, 0], cells[:, 1]])
        if own.all():
            return cells
        if snap is not None:
            nearest = snap.near  # made on first need: most snapshots see no particle in it
        near = nearest[cells[:, 0], cells[:, 1]]
        far = np.linalg.norm(spec.cell_to_world(near) - xy, axis=1) > self.params.snap_radius
        out = np.where(own[:, None], cells, near)
        out[~own & far] = -1  # nothing passable near: no start
        return out

    def select_frontiers(
        self, poses: np.ndarray, targets_xy: np.ndarray, visited: np.ndarray | None = None
    ) -> np.ndarray:
        """x_f* (n, 2) m of eq. 4–6 per pose (n, 3) and target (n, 2); NaN where none.

        :meth:`UgvAgent.select_frontier` for every particle at once: the frontier
        cells of the particles' map in each one's known-free component, less its
        ``visited`` (n, ny·nx) bool cells, each row min-max normalised over its own.
        """
        snap, p = self._snap(refresh=True), self.params
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        n = len(poses)
        out = np.full((n, 2), np.nan)
        start = self._start_cells(poses[:, :2])
        has = start[:, 0] >= 0
        cells = snap.frontier
        if len(cells) == 0 or not has.any():
            return out
        mine = np.where(has, snap.labels[start[:, 0], start[:, 1]], 0)
        ok = (snap.labels[cells[:, 0], cells[:, 1]][None, :] == mine[:, None]) & (mine[:, None] > 0)
        if visited is not None:
            ok &= ~visited[:, self.spec.flat_index(cells)]
        points = self.spec.cell_to_world(cells)  # (m, 2)
        dist = np.linalg.norm(points[None] - np.asarray(targets_xy, float)[:, None], axis=-1)
        theta = frontier.heading_angles(points[None], poses[:, None, :2], poses[:, 2:3])
        cost = p.w_d * _row_normalise(dist, ok) + p.w_theta * _row_normalise(theta, ok)
        cost = np.where(ok, cost, np.inf)
        best = np.argmin(cost, axis=1)
        found = ok.any(axis=1)
        out[found] = points[best[found]]
        return out

    def _frontier_step(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One cycle of frontier navigation for every particle (see the module docstring)."""
        n, xy, p, spec = len(poses), poses[:, :2], self.params, self.spec
        keys = self._targets(xy)
        per = self._per
        if per is None or len(per.mode) != n:
            per = self._per = _Particles.empty(n, spec.shape[0] * spec.shape[1])
        per.age += 1
        goals = np.where((keys < 0)[:, None], self.goal, self._waypoint_rows(keys))
        exploring = per.mode == _EXPLORING
        reached = exploring & (np.linalg.norm(xy - per.xf, axis=1) <= p.frontier_tolerance)
        if reached.any():
            cells = spec.world_to_cell(per.xf[reached])
            per.visited[np.flatnonzero(reached), spec.flat_index(cells)] = True
        occ = self.occupancy() if exploring.any() else None
        explored = np.zeros(n, dtype=bool)
        for i in np.flatnonzero(exploring & ~reached):
            explored[i] = not is_frontier(occ, spec.world_to_cell(per.xf[i]))
        replan = per.replan | (keys != per.key) | reached | explored | (per.age >= p.replan_every)
        if replan.any():
            self._replan(np.flatnonzero(replan), poses, keys, goals)
        per.key = keys
        carrots = xy.copy()
        start = np.full((n, 2), np.nan)
        moving = per.mode != _STOPPED
        if moving.any():
            cells = self._start_cells(xy[moving])
            start[moving] = np.where(
                (cells[:, :1] >= 0), spec.cell_to_world(np.maximum(cells, 0)), xy[moving]
            )
        for key in np.unique(keys[per.mode == _DRIVING]):
            mine = (per.mode == _DRIVING) & (keys == key)
            carrots[mine] = self._carrots(int(key), xy[mine], start=start[mine])
        flat = spec.flat_index(spec.world_to_cell(per.xf))
        for cell in np.unique(flat[per.mode == _EXPLORING]):
            mine = (per.mode == _EXPLORING) & (flat == cell)
            field = self._frontier_field(int(cell), start[mine])  # settled at the starts
            carrots[mine] = self._carrots(None, xy[mine], field, per.xf[mine][0], start=start[mine])
        v, omega = steer(poses, carrots, p)
        stopped = per.mode == _STOPPED
        return np.where(stopped, 0.0, v), np.where(stopped, 0.0, omega)

    def _frontier_field(self, cell: int, starts: np.ndarray) -> _FrontierField:
        """The cost-to-go field to the frontier cell ``cell`` (flat index), settled at the
        cells of ``starts`` (m, 2) m.

        Made on the map of when it was first asked for and kept while ``cell`` is a
        frontier cell, as the whole sweep was; swept only as far as the descents need
        (:func:`cost_to_go_until`), and again on that map when they need more.
        """
        spec = self.spec
        kept = self._fields.get(("f", cell))
        if kept is None:
            kept = _FrontierField(divmod(cell, spec.shape[1]), self._cost(), self._edges_for)
            self._fields[("f", cell)] = kept
        kept.settle(np.clip(spec.world_to_cell(starts), 0, np.array(spec.shape) - 1))
        return kept

    def _edges_for(self, field: _FrontierField) -> np.ndarray:
        """The edge costs (8, ny, nx) of the map ``field`` was made on: the snapshot's
        while it is that map, else made again (a field keeps its map's cost alone)."""
        snap = self._snapshot
        if snap is not None and snap.cost is field.cost:
            return snap.edges
        return edge_costs(field.cost, self.spec.res)

    def _replan(self, rows: np.ndarray, poses, keys, goals) -> None:
        """The agent's _plan for the particles ``rows``: the target if in reach, else x_f*."""
        per, snap, spec = self._per, self._snap(refresh=True), self.spec
        per.replan[rows] = False
        per.age[rows] = 0
        start = self._start_cells(poses[rows, :2])
        goal_cells = spec.world_to_cell(goals[rows])
        inside = spec.in_bounds(goal_cells)
        known = np.zeros(len(rows), dtype=bool)  # an unknown target is out of reach (_plan)
        known[inside] = snap.known[goal_cells[inside, 0], goal_cells[inside, 1]]
        candidate = (start[:, 0] >= 0) & known
        driving = np.zeros(len(rows), dtype=bool)
        row_keys = keys[rows]
        for key in np.unique(row_keys[candidate]):
            mine = candidate & (row_keys == key)
            driving[mine] = np.isfinite(self._field(int(key))[start[mine, 0], start[mine, 1]])
        per.mode[rows[driving]] = _DRIVING
        rest = rows[~driving]
        if len(rest) == 0:
            return
        xf = self.select_frontiers(poses[rest], goals[rest], per.visited[rest])
        found = ~np.isnan(xf[:, 0])
        per.xf[rest] = np.where(found[:, None], xf, per.xf[rest])
        per.mode[rest] = np.where(found, _EXPLORING, _STOPPED)

    def _waypoint_rows(self, keys: np.ndarray) -> np.ndarray:
        """The waypoint (n, 2) m each key points at (rows of keys < 0 are left as x_d)."""
        if self.waypoints is None or len(self.waypoints) == 0:
            return np.broadcast_to(self.goal, (len(keys), 2)).copy()
        return np.where((keys < 0)[:, None], self.goal, self.waypoints[np.maximum(keys, 0)])

    def _edges(self) -> np.ndarray:
        """edge_costs of :meth:`_cost` (8, ny, nx), kept until the obstacles change."""
        if self.frontier:
            return self._snap().edges
        if self._edges_now is None:
            cost, kept = self._cost(), self._edges_of
            if kept is not None:  # only the steps round the new obstacles' cells change
                update_edge_costs(kept[1], kept[0], cost, self.spec.res)
                self._edges_now = kept[1]
            else:
                self._edges_now = edge_costs(cost, self.spec.res)
            self._edges_of = (cost, self._edges_now)
        return self._edges_now

    def _target_cell(self, point: np.ndarray) -> tuple[int, int]:
        """The target's cell, or the nearest passable one when inflation covers it."""
        cost = self._cost()
        cell = np.clip(self.spec.world_to_cell(point), 0, np.array(cost.shape) - 1)
        if np.isfinite(cost[tuple(cell)]):
            return int(cell[0]), int(cell[1])
        iy, ix = self._nearest()[cell[0], cell[1]]
        return int(iy), int(ix)

    def _nearest(self) -> np.ndarray:
        """:func:`_nearest_passable` of :meth:`_cost`, kept until the obstacles change and
        made only when asked for: the distance transform is not free."""
        if self.frontier:
            return self._snap().near
        if self._near_now is None:
            self._near_now = _nearest_passable(self._cost())
        return self._near_now


_DRIVING, _EXPLORING, _STOPPED = 0, 1, 2  # a frontier particle's mode (the agent's status)


def _nearest_passable(cost: np.ndarray) -> np.ndarray:
    """The nearest passable cell (ny, nx, 2) ``[iy, ix]`` of every cell of ``cost``."""
    _, near = ndimage.distance_transform_edt(~np.isfinite(cost), return_indices=True)
    return np.stack(near, axis=-1)


@dataclasses.dataclass
class _Snapshot:
    """The particles' known-free map as their replans see it."""

    version: int  # ParticlePolicy._known_version it was built at
    cost: np.ndarray  # (ny, nx) UgvAgent.cost in frontier mode: unknown impassable
    edges: np.ndarray  # (8, ny, nx) edge_costs(cost)
    frontier: np.ndarray  # (m, 2) frontier cells F
    known: np.ndarray  # (ny, nx) bool
    # made on first use (a snapshot lasts a replan: most never need them)
    _labels: np.ndarray | None = None
    _near: np.ndarray | None = None

    @property
    def labels(self) -> np.ndarray:
        """(ny, nx) 4-connected components of the passable cells (as UgvAgent.select_frontier)."""
        if self._labels is None:
            self._labels, _ = ndimage.label(np.isfinite(self.cost))
        return self._labels

    @property
    def near(self) -> np.ndarray:
        """(ny, nx, 2) the nearest passable cell of each cell."""
        if self._near is None:
            self._near = _nearest_passable(self.cost)
        return self._near


class _FrontierField:
    """A frontier cell's cost-to-go field on the map it was made on, swept only as far
    as the descents asked of it so far need (:func:`cost_to_go_until`).

    ``values`` (ny, nx) equals the whole sweep's wherever a descent reads it: at every
    cell it settled, and at cells impassable on its map (inf either way). A descent
    moves by its cells' neighbours, and after a field is made the map moves on (cells
    become known, obstacles appear), so a step can lead towards a neighbour the sweep
    had not reached: :meth:`settled_round` checks every neighbour of a descent's cells
    and sweeps on until they are settled, so that each move is the whole field's.
    """

    def __init__(self, target: tuple[int, int], cost: np.ndarray, edges: Callable):
        """target: cell [iy, ix]; cost (ny, nx): the map's; edges: gives its edge costs
        (8, ny, nx) when a sweep needs them (kept by the policy while the map is its
        current one, made again from ``cost`` after)."""
        self.target, self.cost, self._edges = target, cost, edges
        self.values = np.full(cost.shape, np.inf)
        # a target in an obstacle's inflation reaches nothing (cost_to_go): all settled
        self._bound = -np.inf if np.isfinite(cost[target]) else np.inf
        self._wait = np.zeros((0, 2), dtype=np.int64)

    def settle(self, cells: np.ndarray) -> bool:
        """Sweep on (from the target, on its map) until ``cells`` (m, 2) and their
        neighbours are settled; whether it had to."""
        missing = unsettled_around(self.values, self.cost, self._bound, cells)
        if len(missing) == 0:
            return False
        self._wait = np.vstack([self._wait, missing])  # repeats are harmless
        self.values, self._bound = cost_to_go_until(self._edges(self), self.target, self._wait)
        return True

    def settled_round(self, paths: np.ndarray) -> bool:
        """Whether every neighbour of the descents' cells ``paths`` (n, K, 2) was
        settled already; if not, sweeps on to them and returns False (descend again)."""
        return not self.settle(paths.reshape(-1, 2))


@dataclasses.dataclass
class _Particles:
    """Per-particle frontier state: the agent's route target, status and visited cells."""

    mode: np.ndarray  # (n,) _DRIVING / _EXPLORING / _STOPPED
    xf: np.ndarray  # (n, 2) m, x_f* of exploring particles
    age: np.ndarray  # (n,) cycles since the last replan
    key: np.ndarray  # (n,) target key at the last cycle
    replan: np.ndarray  # (n,) bool, replan next cycle
    visited: np.ndarray  # (n, ny·nx) bool, frontier cells driven to

    @classmethod
    def empty(cls, n: int, cells: int) -> _Particles:
        return cls(
            np.full(n, _STOPPED),
            np.zeros((n, 2)),
            np.zeros(n, dtype=int),
            np.full(n, -2),
            np.ones(n, dtype=bool),
            np.zeros((n, cells), dtype=bool),
        )


def _row_normalise(values: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """Eq. 5–6 per row of ``values`` (n, m) over its ``ok`` entries (frontier.min_max_normalise)."""
    lo = np.where(ok, values, np.inf).min(axis=1, keepdims=True)
    hi = np.where(ok, values, -np.inf).max(axis=1, keepdims=True)
    span = hi - lo
    safe = np.where(np.isfinite(span) & (span > 0.0), span, 1.0)
    return np.where(np.isfinite(span) & (span > 0.0), (values - lo) / safe, 0.0)
