"""The UGV's autonomy: Fig. 2's two-state machine over a frontier navigator (Sec. V-A, V-B).

The UGV knows only its own :class:`~sos_mj.mapping.grid.OccupancyMap`, built
from its LiDAR (the mission layer feeds the scans in), and the goal x_d. Each
control cycle :meth:`UgvAgent.step` turns the robot pose into a (v, ω) command:

1. **Target.** *Final Goal* aims at x_d; *Waypoint Tracking* at the current
   waypoint delivered by the UAV (:meth:`UgvAgent.receive_waypoints`). A
   newly detected obstacle within the robot's radius of the remaining waypoint
   path drops the waypoints and returns to *Final Goal* (Sec. V-A).
2. **Route.** The target is "in reach" when A* finds a path to it over the
   UGV's map with obstacles inflated by the robot's radius and unknown cells
   treated as free (optimistic). That path is followed directly. Because
   unknown space is assumed free, the robot heads straight for the goal in an
   open field and drives into a dead end until its 2 m LiDAR shows the walls,
   then replans round them, as the UGV of Fig. 1(a) does. When even the
   optimistic map has no path to the target, the robot explores: it selects
   the frontier point x_f* of eq. 4–6 (distance to the target against the
   turn needed) among the frontier cells it can reach, and drives there. With
   no reachable frontier left either, the agent reports ``UNREACHABLE``.
   With ``UgvParams.navigation == "frontier"`` the robot navigates as the
   paper's UGV does (Sec. V-B): A* runs over *known* free cells only (unknown
   impassable), so the target is in reach only once the map has free cells all
   the way to it, and otherwise the robot drives the known-free route to x_f*,
   selected again when it is reached, stops being a frontier cell (the LiDAR
   saw past it), the route is blocked, or every ``replan_every`` cycles.
3. **Drive.** A carrot point ``lookahead`` m along the route, moved closer
   until the straight segment to it crosses only *known* free cells (inflated),
   is tracked by a proportional heading controller; speed falls with the
   heading error, so the robot turns on the spot rather than swinging wide.

Replanning runs only when the map gained obstacle cells that block the route,
the target changed, or every ``replan_every`` cycles (to pick up shortcuts the
map revealed), so most cycles cost only the carrot search.
"""

from __future__ import annotations

import dataclasses
import enum
import logging

import numpy as np
from scipy import ndimage

from sos_mj.agents.messages import Message, StateReport, Waypoints
from sos_mj.mapping.grid import FREE, OCCUPIED, UNKNOWN, OccupancyMap
from sos_mj.planning import astar, frontier, smoothing
from sos_mj.planning.grid import GridSpec

log = logging.getLogger(__name__)

# The ROSbot's circumscribed radius (sim.rosbot.RADIUS); agents may not import the
# simulator, so the mission layer passes the real value and this is only the default.
ROSBOT_RADIUS = 0.15  # m


NAVIGATION = ("route", "frontier")  # UgvParams.navigation's values
DROP_RULES = ("ahead", "path")  # UgvParams.drop_rule's values


class UgvState(enum.Enum):
    """The two states of Fig. 2."""

    FINAL_GOAL = "final_goal"
    WAYPOINT_TRACKING = "waypoint_tracking"


class UgvStatus(enum.Enum):
    """How the last control cycle went."""

    DRIVING = "driving"  # following a route to the target
    EXPLORING = "exploring"  # target out of reach, driving to a frontier point
    REACHED = "reached"  # within goal_tolerance of x_d
    UNREACHABLE = "unreachable"  # no route to the target and no reachable frontier


@dataclasses.dataclass(frozen=True)
class UgvParams:
    """Tuning of the UGV agent. The paper gives no values; these suit the ROSbot."""

    w_d: float = frontier.FrontierParams.w_d  # w_d, eq. 4 weight of the distance cost
    w_theta: float = frontier.FrontierParams.w_theta  # w_θ, eq. 4 weight of the heading cost
    cruise_speed: float = 0.5  # m/s, nominal forward speed (paper Sec. VI)
    omega_max: float = 2.0  # rad/s, turn-rate cap of the controller (below the drive limit)
    k_heading: float = 2.5  # 1/s, ω per rad of heading error
    turn_in_place: float = np.pi / 3  # rad, heading error above which v = 0
    radius: float = ROSBOT_RADIUS  # m, robot radius used to inflate obstacles
    clearance: float = 0.1  # m, extra margin kept from seen obstacles on top of radius
    lookahead: float = 0.6  # m, carrot distance along the route
    goal_tolerance: float = 0.2  # m, x_d counts as reached within this distance
    waypoint_tolerance: float = 0.2  # m, an intermediate waypoint counts as passed
    frontier_tolerance: float = 0.3  # m, a frontier point counts as visited
    replan_every: int = 20  # cycles between unconditional replans (2 s at 10 Hz)
    # cycles a blocked route is kept before replanning: the carrot only ever crosses known
    # free cells, so a route made stale by a wall being revealed beam by beam is safe
    # to follow briefly, and A* is the costliest step of a cycle
    replan_min: int = 3
    snap_radius: float = 0.5  # m, start/target may move this far to a passable cell
    # How the robot gets to its target (x_d or the next waypoint). The paper's UGV
    # (Sec. V-B) drives, every control cycle, to the frontier point x_f* of eq. 4–6
    # (free cells next to unknown ones, nearest the target against the turn needed) and
    # to the target itself once known free cells reach it. "frontier" does that: A*
    # only over known free cells, x_f* among the frontier cells they reach. "route"
    # (the default, what the shipped results use) plans A* through unknown cells as if
    # free and falls back on x_f* only when even that fails: in the open it drives the
    # straight line the paper's UGV converges to anyway, without stopping at the edge
    # of its 2 m LiDAR map every few metres, so a mission costs fewer replans.
    navigation: str = "route"
    # When a newly seen obstacle makes the UGV give up its waypoints. The paper (Sec. V-A):
    # an obstacle "that crosses the current path plan", the whole path from the robot
    # through x_d ("path"). Ours ("ahead", see blocks_waypoints) leaves out the leg into
    # x_d, which Final Goal drives anyway, and the robot's own reach, where what it sees is
    # beside it, not across the way ahead: a wall end seen at the flank dropped a sound route.
    drop_rule: str = "ahead"
    # m: with "ahead", a new obstacle across the waypoints drops them only if the UGV's
    # own map has no way along them past it within this much more than the waypoint
    # path (0: any such obstacle drops them). The waypoints come from the UAV's map; a
    # cell one off a wall's corner, a hit pulled short by the range noise, crossed a
    # route that cleared the real corner by 0.12 m and dropped it (fig1_blocked seed 5:
    # 84.9 s against 40 s); a wall across the route costs metres, not decimetres.
    detour_slack: float = 0.5

    def __post_init__(self) -> None:
        if self.navigation not in NAVIGATION:
            raise ValueError(f"navigation must be one of {NAVIGATION}, got {self.navigation!r}")
        if self.drop_rule not in DROP_RULES:
            raise ValueError(f"drop_rule must be one of {DROP_RULES}, got {self.drop_rule!r}")
        if not self.detour_slack >= 0:
            raise ValueError(f"detour_slack must be >= 0 m, got {self.detour_slack!r}")

    @property
    def inflate(self) -> float:
        """m, obstacle inflation of the route planner: radius plus clearance."""
        return self.radius + self.clearance

    @property
    def terrain_reach(self) -> float:
        """m, how far from a route a planner that knows the terrain looks for worse ground.

        Radius plus clearance: the wheels reach the half width, and the robot
        strays about the clearance from a straight line where one wheel drags
        in mud. The UGV itself never senses terrain; the UAV and the ideal
        baseline plan with this.
        """
        return self.inflate


@dataclasses.dataclass(frozen=True)
class UgvCommand:
    """One cycle's output: the unicycle command and what the agent is doing."""

    v: float  # m/s
    omega: float  # rad/s
    status: UgvStatus
    target: np.ndarray | None  # (2,) m, point being driven to (x_d, waypoint or x_f*)
    carrot: np.ndarray | None  # (2,) m, point the controller steered at


class UgvAgent:
    """Fig. 2's state machine, frontier navigation and a carrot controller on one map."""

    def __init__(self, goal_xy, spec: GridSpec, params: UgvParams = UgvParams()) -> None:
        self.goal = np.asarray(goal_xy, dtype=float)
        self.params = params
        self.map = OccupancyMap(spec)
        self._edge = _edge_band(spec, params.inflate)  # fixed: made once, not per plan
        self.state = UgvState.FINAL_GOAL
        self.waypoints = np.zeros((0, 2))
        self.events: list[tuple[str, str]] = []  # (kind, detail), drained by the mission
        self.dropped = 0  # waypoint sets given up because a new obstacle crossed their path
        self._route: np.ndarray | None = None  # (k, 2) m polyline to the target
        self._route_target: np.ndarray | None = None
        self._exploring = False
        self._since_plan = 0
        self._blocked_check = False  # new obstacles since the route was last checked
        self._visited = np.zeros(spec.shape, dtype=bool)  # frontier points already driven to
        self._cost: np.ndarray | None = None  # caches of cost() and known_cost()
        self._known_cost: np.ndarray | None = None
        self._xy = np.zeros(2)  # m, robot position of the current cycle
        # its own state estimate (odometry and the drive's feedback): qpos, qvel, command
        self.estimate: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    # ------------------------------------------------------------------ inputs

    def observe_scan(self, origin_xy, angles, ranges, hit, max_range: float) -> np.ndarray:
        """Fold a LiDAR scan into the map; return the cells (k, 2) it turned occupied.

        New obstacle cells near the waypoint path send the UGV back to *Final Goal*.
        """
        new = self.map.integrate_scan(origin_xy, angles, ranges, hit, max_range)
        self._cost = self._known_cost = None  # the map changed: derived costs are stale
        if len(new):
            self._blocked_check = True
            self.events.append(("detection", f"{len(new)} new obstacle cells"))
            if (
                self.state is UgvState.WAYPOINT_TRACKING
                and self._crosses_waypoints(origin_xy, new)
                and not self._way_past(origin_xy)
            ):
                self._set_state(UgvState.FINAL_GOAL, "new obstacle crosses the waypoint path")
                self.waypoints = np.zeros((0, 2))
                self.dropped += 1
        return new

    def observe_state(self, qpos, qvel, command) -> None:
        """The UGV's own state estimate: joint state (11,), (10,) and the command in force (2,)."""
        self.estimate = (np.array(qpos, float), np.array(qvel, float), np.array(command, float))

    def report(self, time: float) -> StateReport:
        """The UGV's report of itself (:class:`~sos_mj.agents.messages.StateReport`)."""
        if self.estimate is None:
            raise RuntimeError("the UGV has no state estimate yet")
        qpos, qvel, command = self.estimate
        # the particles of a frontier UGV need its known cells; a route UGV's report
        # stays what it always was, byte for byte
        known = self.map.occupancy != UNKNOWN if self.params.navigation == "frontier" else None
        return StateReport(
            "ugv", time, qpos, qvel, command, self.waypoints, self.map.occupancy == OCCUPIED, known
        )

    def receive(self, message: Message) -> None:
        """A radio message from the UAV: waypoints reroute the UGV."""
        if isinstance(message, Waypoints):
            self.receive_waypoints(message.waypoints)

    def receive_waypoints(self, waypoints, source: str = "the UAV") -> None:
        """Take an ordered waypoint list X_g (k, 2) m; the last one should be x_d.

        source: who planned them, for the state event (the UAV, or the ground-truth plan
        the runner hands the ``ideal`` bound).
        """
        waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        if len(waypoints) == 0:
            return
        self.waypoints = waypoints.copy()
        self.events.append(("waypoints", f"{len(waypoints)} waypoints received"))
        self._set_state(UgvState.WAYPOINT_TRACKING, f"rerouted by {source}")
        self._route = None

    @property
    def route(self) -> np.ndarray | None:
        """The polyline (k, 2) m the agent drives along now (None before its first plan)."""
        return None if self._route is None else self._route.copy()

    # ------------------------------------------------------------------ control

    def target(self) -> np.ndarray:
        """Target position of the current state: the next waypoint or x_d."""
        if self.state is UgvState.WAYPOINT_TRACKING and len(self.waypoints):
            return self.waypoints[0]
        return self.goal

    def step(self, pose) -> UgvCommand:
        """One control cycle from the pose (x, y, yaw) m, rad to a command."""
        pose = np.asarray(pose, dtype=float)
        xy, p = pose[:2], self.params
        self._xy = xy
        if np.linalg.norm(xy - self.goal) <= p.goal_tolerance:
            return UgvCommand(0.0, 0.0, UgvStatus.REACHED, self.goal.copy(), None)
        self._advance_waypoints(xy)
        if (
            self._exploring
            and self._route is not None
            and (np.linalg.norm(xy - self._route_target) <= p.frontier_tolerance)
        ):
            self._mark_visited(self._route_target)
            self._route = None
        if self._frontier_explored():
            self._route = None  # x_f* is no frontier any more: the cycle selects another
        if self._needs_plan():
            self._plan(pose)
        if self._route is None:
            return UgvCommand(0.0, 0.0, UgvStatus.UNREACHABLE, None, None)
        self._since_plan += 1
        carrot = self._carrot(xy)
        v, omega = self._track(pose, carrot)
        status = UgvStatus.EXPLORING if self._exploring else UgvStatus.DRIVING
        return UgvCommand(v, omega, status, self._route_target.copy(), carrot)

    def drain_events(self) -> list[tuple[str, str]]:
        events, self.events = self.events, []
        return events

    # ------------------------------------------------------------------ state machine

    def _set_state(self, state: UgvState, why: str) -> None:
        if state is not self.state:
            self.events.append(("state", f"{self.state.value} -> {state.value}: {why}"))
            log.debug("UGV %s -> %s (%s)", self.state.value, state.value, why)
            self.state = state
            self._route = None

    def _advance_waypoints(self, xy: np.ndarray) -> None:
        # x_d itself is handled by goal_tolerance; only intermediate waypoints are popped.
        while len(self.waypoints) > 1 and (
            np.linalg.norm(xy - self.waypoints[0]) <= self.params.waypoint_tolerance
        ):
            self.waypoints = self.waypoints[1:]
            self._route = None

    def _crosses_waypoints(self, xy, cells: np.ndarray) -> bool:
        """Whether obstacle cells (k, 2) block the waypoints left (:func:`blocks_waypoints`)."""
        centres = self.map.spec.cell_to_world(cells)
        reach = drop_reach(self.params, self.map.spec.res)
        return blocks_waypoints(centres, xy, self.waypoints, self.goal, reach, self.params)

    def _way_past(self, xy) -> bool:
        """Whether the UGV's own map still leads along the waypoints, now that new obstacle
        cells lie across them (:func:`detour_past` within ``detour_slack``)."""
        extra = detour_past(self.cost(), self.map.spec, xy, self.waypoints, self.goal, self.params)
        kept = extra <= self.params.detour_slack
        if kept:
            why = f"kept: a way past the new obstacle is {extra:.2f} m longer"
            self.events.append(("waypoints_kept", why))  # not a delivery: no reroute
        return kept

    # ------------------------------------------------------------------ route planning

    def cost(self) -> np.ndarray:
        """Route cost: seen obstacles and the arena edge inflated; unknown cells free
        ("route" navigation, optimistic) or impassable ("frontier", the paper's)."""
        if self._cost is None:
            unknown = np.inf if self.params.navigation == "frontier" else 1.0
            cost = self.map.cost_map(inflate=self.params.inflate, unknown_cost=unknown)
            cost[self._edge] = np.inf
            self._cost = cost
        return self._cost

    def known_cost(self) -> np.ndarray:
        """Cost over known free cells only, obstacles inflated by the bare radius."""
        if self._known_cost is None:
            self._known_cost = self.map.cost_map(inflate=self.params.radius, unknown_cost=np.inf)
        return self._known_cost

    def _needs_plan(self) -> bool:
        if self._route is None or self._since_plan >= self.params.replan_every:
            return True
        if not self._exploring and not np.array_equal(self._route_target, self.target()):
            return True
        if self._blocked_check and self._since_plan >= self.params.replan_min:
            self._blocked_check = False
            ahead = _route_ahead(self._route, self._xy)
            return not np.isfinite(smoothing.path_cost_world(self.cost(), self.map.spec, ahead))
        return False

    def _plan(self, pose: np.ndarray) -> None:
        self._since_plan = 0
        self._blocked_check = False
        cost, spec, p = self.cost(), self.map.spec, self.params
        target = self.target()
        if p.navigation == "frontier" and not self._known(target):
            # no known free cells lead into the unknown: snapping an unknown target to
            # the nearest known cell would end the route with a leg through the unknown
            path = None
        else:
            path = astar.plan(cost, spec, pose[:2], target, snap_radius=p.snap_radius)
        exploring = path is None
        if exploring:
            goal_xy = self.select_frontier(pose, target, cost)
            if goal_xy is not None:
                path = astar.plan(cost, spec, pose[:2], goal_xy, snap_radius=p.snap_radius)
                target = goal_xy
        if exploring != self._exploring:
            what = f"frontier exploration towards ({target[0]:.2f}, {target[1]:.2f})"
            self.events.append(("mode", what if exploring else "route to target found"))
        self._exploring = exploring
        if path is None:
            self._route, self._route_target = None, None
            return
        route = smoothing.smooth_path(cost, spec, path.xy)
        # The route runs from the robot itself to the target itself, not between their
        # cell centres (half a cell off the line); a snapped start keeps its centre.
        if len(route) > 1:
            route = np.vstack([route[:-1], target])
        own = spec.world_to_cell(pose[:2])
        if spec.in_bounds(own) and np.isfinite(cost[own[0], own[1]]):
            route = np.vstack([pose[:2], route[1:]]) if len(route) > 1 else route
        self._route = route
        self._route_target = np.asarray(target, dtype=float).copy()

    def select_frontier(self, pose, target, cost: np.ndarray | None = None) -> np.ndarray | None:
        """x_f* of eq. 4–6 among the frontier cells the robot can reach, or None.

        Reachable means passable in ``cost`` and 4-connected to the robot's
        cell; cells already driven to without being explored are left out.
        """
        pose = np.asarray(pose, dtype=float)
        cost = self.cost() if cost is None else cost
        spec = self.map.spec
        start = astar.snap_to_passable(cost, spec, pose[:2], self.params.snap_radius)
        if start is None:
            return None
        labels, _ = ndimage.label(np.isfinite(cost))
        cells = frontier.frontier_cells(self.map.occupancy)
        keep = (labels[cells[:, 0], cells[:, 1]] == labels[start]) & ~self._visited[
            cells[:, 0], cells[:, 1]
        ]
        cells = cells[keep]
        if len(cells) == 0:
            return None
        points = spec.cell_to_world(cells)
        best = frontier.select_frontier(
            points, pose[:2], float(pose[2]), target, self.params.w_d, self.params.w_theta
        )
        return points[best]

    def _known(self, xy: np.ndarray) -> bool:
        """Whether the cell holding ``xy`` (2,) m is on the grid and observed."""
        cell = self.map.spec.world_to_cell(xy)
        if not self.map.spec.in_bounds(cell):
            return False
        return bool(self.map.occupancy[cell[0], cell[1]] != UNKNOWN)

    def _frontier_explored(self) -> bool:
        """Frontier navigation driving to an x_f* that is no longer a frontier cell."""
        if self.params.navigation != "frontier" or not self._exploring or self._route is None:
            return False
        return not is_frontier(self.map.occupancy, self.map.spec.world_to_cell(self._route_target))

    def _mark_visited(self, xy: np.ndarray) -> None:
        cell = self.map.spec.world_to_cell(xy)
        if self.map.spec.in_bounds(cell):
            self._visited[cell[0], cell[1]] = True

    # ------------------------------------------------------------------ driving

    def _carrot(self, xy: np.ndarray) -> np.ndarray:
        """Farthest point up to ``lookahead`` along the route reachable over known free cells."""
        p, spec = self.params, self.map.spec
        candidates = _points_along(self._route, xy, p.lookahead, n=6)
        clear = smoothing.segments_clear(self.known_cost(), spec, xy, candidates)
        # Candidates run from far to near; the nearest is the fallback when none is clear.
        return candidates[int(np.argmax(clear))] if clear.any() else candidates[-1]

    def _track(self, pose: np.ndarray, carrot: np.ndarray) -> tuple[float, float]:
        v, omega = steer(pose, carrot, self.params)
        return float(v), float(omega)


def steer(pose, carrot, params: UgvParams = UgvParams()) -> tuple[np.ndarray, np.ndarray]:
    """Proportional heading control with speed shaped by the heading error.

    pose: (..., 3) [x, y, yaw] m, rad; carrot: (..., 2) m. Returns v (...) m/s and
    ω (...) rad/s; vectorised, so the virtual particles drive with the same law.
    """
    pose, carrot = np.asarray(pose, dtype=float), np.asarray(carrot, dtype=float)
    offset = carrot - pose[..., :2]
    error = np.angle(np.exp(1j * (np.arctan2(offset[..., 1], offset[..., 0]) - pose[..., 2])))
    omega = np.clip(params.k_heading * error, -params.omega_max, params.omega_max)
    shaped = params.cruise_speed * np.cos(error * (0.5 * np.pi / params.turn_in_place))
    v = np.where(np.abs(error) >= params.turn_in_place, 0.0, shaped)
    return v, omega


def is_frontier(occupancy: np.ndarray, cell) -> bool:
    """Whether ``cell`` [iy, ix] is FREE with an UNKNOWN 4-neighbour (planning.frontier's F)."""
    ny, nx = occupancy.shape
    iy, ix = int(cell[0]), int(cell[1])
    if not (0 <= iy < ny and 0 <= ix < nx) or occupancy[iy, ix] != FREE:
        return False
    around = ((iy - 1, ix), (iy + 1, ix), (iy, ix - 1), (iy, ix + 1))
    return any(0 <= y < ny and 0 <= x < nx and occupancy[y, x] == UNKNOWN for y, x in around)


def _edge_band(spec: GridSpec, width: float) -> np.ndarray:
    """Cells (ny, nx) whose centre lies within ``width`` m of the grid's outer edge."""
    ny, nx = spec.shape
    iy, ix = np.indices((ny, nx))
    to_edge = np.minimum.reduce([iy + 0.5, ny - iy - 0.5, ix + 0.5, nx - ix - 0.5]) * spec.res
    return to_edge <= width


def _route_ahead(route: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """The part of ``route`` (k, 2) past the robot's projection onto it, from that point."""
    if len(route) == 1:
        return route
    index, point = _project(route, xy)
    return np.vstack([point, route[index + 1 :]])


def _project(route: np.ndarray, xy: np.ndarray) -> tuple[int, np.ndarray]:
    """Segment index and nearest point (2,) of the polyline ``route`` (k >= 2, 2) to ``xy``."""
    a, d = route[:-1], np.diff(route, axis=0)
    u = np.clip(np.einsum("ij,ij->i", xy - a, d) / np.maximum((d**2).sum(axis=1), 1e-12), 0.0, 1.0)
    nearest = a + u[:, None] * d
    index = int(np.argmin(np.linalg.norm(nearest - xy, axis=1)))
    return index, nearest[index]


def _points_along(route: np.ndarray, xy: np.ndarray, lookahead: float, n: int) -> np.ndarray:
    """n points (n, 2) on ``route`` from ``lookahead`` m past the robot's projection back to it."""
    if len(route) == 1:
        return np.repeat(route, n, axis=0)
    length = np.linalg.norm(np.diff(route, axis=0), axis=1)
    along = np.concatenate([[0.0], np.cumsum(length)])
    index, point = _project(route, xy)
    s0 = along[index] + np.linalg.norm(point - route[index])
    s = np.clip(s0 + np.linspace(lookahead, lookahead / n, n), 0.0, along[-1])
    x = np.interp(s, along, route[:, 0])
    y = np.interp(s, along, route[:, 1])
    return np.stack([x, y], axis=-1)


def drop_reach(params: UgvParams, res: float) -> float:
    """m: how near the waypoint path an obstacle cell's centre blocks it.

    The radius, not the planner's inflation: the waypoints come from a map the
    UGV does not have, and an obstacle only "crosses" the path if the robot
    would hit it there; half a cell allows for the cells' size.
    """
    return params.radius + 0.5 * res


def blocks_waypoints(
    centres: np.ndarray, xy, waypoints: np.ndarray, goal: np.ndarray, reach: float, params
) -> bool:
    """Whether obstacle points (k, 2) m lie within ``reach`` of the path xy → waypoints (m, 2).

    The UGV's rule for giving up its waypoints. The leg into x_d is left out:
    driving it is what the *Final Goal* state does anyway, so an obstacle there
    is no reason to give up the waypoints before it. So is the path's first
    ``reach`` m: what lies within the robot's reach of itself is beside it now
    (its own route and carrot steer it past what it sees), not across the way
    ahead. Rounding a wall end the UAV routed it round, the robot cuts the corner
    and first sees the wall's end at its flank; counting that cell dropped a sound
    route (env02). With ``params.drop_rule == "path"`` (the paper's rule) the whole
    path counts, from the robot through x_d.
    """
    waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    whole = params.drop_rule == "path"
    if (
        not whole
        and len(waypoints)
        and np.linalg.norm(waypoints[-1] - goal) <= params.goal_tolerance
    ):
        waypoints = waypoints[:-1]
    if len(waypoints) == 0 or len(centres) == 0:
        return False
    path = np.vstack([np.asarray(xy, dtype=float)[None, :2], waypoints])
    ahead = path if whole else _trim_start(path, reach)
    return bool((distance_to_polyline(np.asarray(centres, dtype=float), ahead) < reach).any())


def detour_past(cost: np.ndarray, spec: GridSpec, xy, waypoints, goal, params) -> float:
    """m: how much longer the routes on ``cost`` from ``xy`` to each waypoint (m, 2) in turn
    are than the waypoint path; inf where the drop rule has no such test.

    The leg into x_d is left out, as the drop rule leaves it out. Every other leg counts,
    not only the one the new cells touch: a waypoint can lie just short of a wall the
    next leg runs through (env04 seed 1, where the UAV routed round a wall end that is the
    arena's edge). The paper's rule ("path") drops the waypoints with no such test.
    """
    if params.drop_rule != "ahead" or params.detour_slack <= 0:
        return np.inf
    waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    if len(waypoints) and np.linalg.norm(waypoints[-1] - goal) <= params.goal_tolerance:
        waypoints = waypoints[:-1]
    legs = np.vstack([np.asarray(xy, dtype=float)[None, :2], waypoints])
    return detour_along(cost, spec, legs, params.snap_radius)


def detour_along(cost: np.ndarray, spec: GridSpec, points: np.ndarray, snap_radius: float) -> float:
    """m: how much longer planned routes through ``points`` (k, 2) m in turn are than the
    straight legs between them (inf if a leg has no route on ``cost``)."""
    points = np.asarray(points, dtype=float)
    total = 0.0
    for a, b in zip(points[:-1], points[1:], strict=True):
        path = astar.plan(cost, spec, a, b, snap_radius=snap_radius)
        if path is None:
            return np.inf
        route = smoothing.smooth_path(cost, spec, path.xy)
        route = np.vstack([a, route[1:-1], b])
        total += np.linalg.norm(np.diff(route, axis=0), axis=1).sum() - np.linalg.norm(b - a)
    return float(total)


def _trim_start(polyline: np.ndarray, length: float) -> np.ndarray:
    """The polyline (k, 2) without its first ``length`` m (at least its last point)."""
    steps = np.linalg.norm(np.diff(polyline, axis=0), axis=1)
    walked = np.concatenate([[0.0], np.cumsum(steps)])
    if walked[-1] <= length:
        return polyline[-1:]
    i = int(np.searchsorted(walked, length, side="right")) - 1  # segment holding the cut
    frac = (length - walked[i]) / steps[i]
    cut = polyline[i] + frac * (polyline[i + 1] - polyline[i])
    return np.vstack([cut[None], polyline[i + 1 :]])


def distance_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance (n,) m from each point (n, 2) to the polyline (k, 2)."""
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    return segment_distances(points, polyline[:-1], polyline[1:]).min(axis=1)


def segment_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance (n, k) m from each point (n, 2) to each segment a[j] → b[j] (k, 2)."""
    d = b - a
    rel = points[:, None, :] - a[None, :, :]
    u = np.clip(np.einsum("nkj,kj->nk", rel, d) / np.maximum((d**2).sum(axis=1), 1e-12), 0.0, 1.0)
    nearest = a[None] + u[..., None] * d[None]
    return np.linalg.norm(points[:, None, :] - nearest, axis=-1)
