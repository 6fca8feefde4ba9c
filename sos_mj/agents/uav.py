"""The UAV's autonomy: Fig. 4's state machine over its own map, its particles and its radio.

:class:`UavAgent` is the counterpart of :class:`~sos_mj.agents.ugv.UgvAgent`.
It knows the mission (the arena's bounds, its map lattice and x_d), reads only
its own body's sensors (its position, the downward camera, the UGV when the
camera's footprint holds it) and its radio inbox, and acts by setting its
flight target and sending messages. Each control cycle (Sec. V-C to V-F) it

1. folds a camera frame (2 Hz) into its map and gives the map to the particles;
2. in *Particle Follow* advances the virtual particles until their front is R_a
   ahead, checks them for water (→ *Frontier Exploration*) and for a split into
   clusters (a fork: follow the largest), keeping the last safe mean position
   as the rerouting checkpoint x_c; computes x_r (Algorithm 1), X* and Δ_X
   (eq. 13) and fires the self trigger (eq. 14–15) or, at a fork, the event
   trigger ‖x_c − x_r‖ < δ_t;
3. in *Frontier Exploration* / *Optimal Path Check* maps a safe route from x_c
   past the hazard and fires the event trigger;
4. once triggered checks the first metres of the route it will hand over
   (*Optimal Path Check*), flies to the UGV (*UGV Rendezvous*), and when the
   UGV's state report arrives (within r_c) plans from the pose the UGV believes,
   refines the route with MPPI (*Path Refinement*), sends at most K waypoints
   and restarts the particles from the report.

The states are :class:`Phase` members, each shown as one Fig. 4 state
(:class:`UavState`); a fork seen by the particles is tracked beside them by
:class:`Fork`. The particles and the MPPI refiner are simulations the mission
layer builds (:class:`Predictor`, :class:`Refiner`); the decisions that need
no state are pure functions in :mod:`sos_mj.agents.uav_decisions`.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Callable
from typing import Protocol

import numpy as np

from sos_mj.agents.messages import MAX_WAYPOINTS, Message, StateReport, Waypoints
from sos_mj.agents.uav_decisions import (
    CHECKPOINTS,
    cap_waypoints,
    delta_x,
    first_unknown,
    last_safe_mean,
    particles_in_hazard,
    parting_point,
    polyline_cost,
    route_ahead,
    water_near_route,
)
from sos_mj.agents.ugv import UgvParams, blocks_waypoints, drop_reach
from sos_mj.mapping.grid import OCCUPIED, WALL_FACES, OccupancyMap
from sos_mj.mapping.truth import cell_centres
from sos_mj.planning import astar, frontier, smoothing
from sos_mj.planning.clusters import cluster_particles, largest_cluster, n_clusters
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.rendezvous import Rendezvous, rendezvous_point
from sos_mj.planning.triggers import SelfTrigger, TriggerParams, event_trigger
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sensing.camera import BACKENDS, CameraParams, GroundView


class UavState(enum.Enum):
    """Fig. 4's states, as the mission log and the video name them."""

    PARTICLE_FOLLOW = "particle_follow"
    FRONTIER_EXPLORATION = "frontier_exploration"
    OPTIMAL_PATH_CHECK = "optimal_path_check"
    RENDEZVOUS = "rendezvous"
    PATH_REFINEMENT = "path_refinement"
    DONE = "done"  # the UGV is on a safe, efficient path: hold position


class Phase(enum.Enum):
    """The agent's states; ``.shown`` is the Fig. 4 state each one is."""

    FOLLOW = ("follow", UavState.PARTICLE_FOLLOW)  # scout along the predicted V_g
    EXPLORE = ("explore", UavState.FRONTIER_EXPLORATION)  # hazard: no safe route from x_c yet
    CHECK_ROUTE = ("check_route", UavState.OPTIMAL_PATH_CHECK)  # hazard: fly its unknown cells
    # triggered: fly over the unknown start of the route to hand over, then meet
    CHECK_HANDOVER = ("check_handover", UavState.OPTIMAL_PATH_CHECK)
    RENDEZVOUS = ("rendezvous", UavState.RENDEZVOUS)  # fly to the UGV until its report arrives
    REFINE = ("refine", UavState.PATH_REFINEMENT)  # MPPI on the route (within one cycle)
    RESEND = ("resend", UavState.RENDEZVOUS)  # refined waypoints were lost: send them again
    DONE = ("done", UavState.DONE)

    @property
    def shown(self) -> UavState:
        return self.value[1]


HAZARD_PHASES = (Phase.EXPLORE, Phase.CHECK_ROUTE)
MEETING_PHASES = (Phase.RENDEZVOUS, Phase.RESEND)
# m: the UAV counts as over a search point this close, and searches back in steps this long
SEARCH_STEP = 0.5


class Fork(enum.Enum):
    """The particles' split (Fig. 5a) since the last delivery, tracked beside the phase."""

    NONE = "none"  # one cluster
    SPLIT = "split"  # the particles parted: x_c set, the fork not yet weighed
    WEIGHED = "weighed"  # the event trigger weighed it (harmless, or a rendezvous asked)


@dataclasses.dataclass(frozen=True)
class UavParams:
    """The UAV's behaviour; the paper gives no values, these defaults are ours."""

    camera: CameraParams = CameraParams()  # R_a and the working altitude are the camera's
    camera_backend: str = "ray"  # GL-free and deterministic; "render" uses EGL
    speed: float = 1.5  # m/s, v_a: 3 × the UGV's cruise (paper Sec. VI)
    delta_c: float = 1.0  # m, δ_c, cluster diameter (eq. 11)
    trigger: TriggerParams = TriggerParams()  # δ_X, δ_m (eq. 14–15) and δ_t (Sec. V-E)
    periods_per_cycle: int = 4  # particle control periods advanced per UAV cycle at most
    compare_every: int = 5  # cycles between evaluations of X* and Δ_X (A* is the costly step)
    horizon: float = 60.0  # s, longest prediction ahead of the UGV
    clearance: float = 0.1  # m, extra margin of delivered routes from obstacles and water
    # Optimal Path Check before a rendezvous: fly over the unmapped cells within the
    # first path_check_reach m of the route about to be handed over, for path_check_s at most
    path_check_reach: float = 6.0  # m, two camera footprints
    path_check_s: float = 4.0  # s
    # s: at a fork the check ends this long before the UAV could no longer reach x_c
    # ahead of the UGV (speeding up, turning, finding it by sight)
    meet_margin_s: float = 2.0
    # s between predictions replayed from the last meeting (a replay costs every period
    # since then; the camera maps a wall across the waypoints over several frames)
    replay_every: float = 2.0
    # Where this method departs from the paper (each a switch of sos_mj.mission.profiles;
    # the README's "Profiles and switches" gives the measured effect):
    # Δ_X (eq. 13) scores X̂ and X* on to x_d ("goal"); the paper ends X* at the
    # prediction's front x̂_g(N_k) ("front"), which misses a prediction heading into a dead end
    delta_x_to: str = "goal"
    # the Optimal Path Check before a rendezvous flies the unknown cells of the route's first
    # path_check_reach m for path_check_s at most ("near"); the paper checks every unknown
    # cell of the route ("route"), which can keep the UAV away until the UGV has passed x_c
    path_check: str = "near"
    # at a fork the event trigger fires only when the branches cost more than δ_X over X*
    # ("weighed"); the paper fires at every fork ("always"), and most particle forks rejoin
    fork_trigger: str = "weighed"
    # predict again from the last meeting when an obstacle mapped later crosses the
    # delivered waypoints (True); the paper has no replay (False)
    replay: bool = True
    # route costs charge each cell the worst 1/C_t within the UGV's terrain reach
    # ("reach": its slowest wheel sets its speed); the paper charges the cell's own ("cell")
    terrain_cost: str = "reach"
    # x_c is the mean before the particles' *first* split or water since the last meeting
    # ("first"); the paper's "last known safe position" reads as the mean before the latest
    # ("latest"), which lies past a pool the particles drove through and out of
    checkpoint: str = "first"
    # the particles advance until their front is R_a from the UAV, and only while every
    # particle's next half metre has been seen ("seen"); the paper's advance to R_a alone
    # ("range") lets particles drive past an obstacle the camera has yet to map
    particle_advance: str = "seen"
    # while X* beats the prediction by more than δ_X, an event trigger also fires when x_r
    # comes within δ_t of where X* parts from the predicted path ("parting"); the paper waits
    # for the self trigger alone ("none"), by when the UGV may be past the turn-off
    reroute_trigger: str = "parting"
    # a particle meets water when the UGV's body there would: its position within the UGV's
    # radius of a water cell ("body"); the paper's eq. 3 tests the position alone ("point"),
    # and a UGV whose centre passes a pool's corner a wheel's width off drives into it
    hazard_check: str = "body"
    # once the particles have split, the predicted path V_g is the mean path of the largest
    # cluster, the branch the UAV follows ("branch"); the paper's V_g is the mean of all
    # particles ("mean"), which after a split runs through the obstacle between the branches
    predicted_path: str = "branch"
    # water the camera maps within the UGV's planner margin of the waypoints it holds calls a
    # meeting at once with a route planned round it ("meet"); the paper looks at a delivered
    # route through its particles alone ("particles"), and a route planned before a pool's
    # corner was mapped can pass it closer than the UGV keeps to its own path
    water_on_route: str = "meet"
    # an unknown cell costs at least the worst known 1/C_t within unknown_terrain_reach m
    # ("nearby": mud goes on past its mapped edge, as under a wall's camera shadow); the
    # paper plans through every unknown cell as plain floor ("floor"), and on b16_dead_end a
    # route ran along an unseen strip between a wall and mapped mud, through that mud
    unknown_terrain: str = "nearby"
    unknown_terrain_reach: float = 0.5  # m
    # the paper plans round a wall's mapped end through the unknown as plain floor
    # ("floor"); on b60_maze each meeting then moved the route a few metres on along the
    # wall. "continues": the unknown within the planning inflation of a wall's line
    # carried on for unknown_wall_reach m past where it was mapped into the unknown costs
    # at least unknown_wall_cost (OccupancyMap.wall_continuations). At 4 m its gain on
    # b60_maze's ten seeds stayed within their spread and it cost b30_dead_end some 20 s;
    # 1 m, with the faces, scope, search, particle and handover settings below, raised the
    # benchmark's mean gap closure from 0.56 to 0.61 and holds eq. 2 by seed on the suite
    # and every shipped scenario (benchmarks/notebook.md, "Tried at stop 46")
    unknown_wall: str = "continues"
    unknown_wall_reach: float = 1.0  # m
    # m of floor per m. At 3-5 the carried banks of fork's corridor leave it open, but
    # b60_maze's routes then cut across the carried lines and lose the gain
    # (benchmarks/notebook.md, "Tried at stop 44")
    unknown_wall_cost: float = 10.0
    # which mapped runs of wall cells are carried on: any run of WALL_RUN m ("any"), or
    # only a run with floor seen beside it ("seen", a face). With "any", where the round
    # edge of the camera's footprint cut fork's northern bank, the bank's columns were
    # carried south across the corridor in front of its face and closed it
    # (benchmarks/notebook.md, "Tried at stop 45"). "junctions": as "seen" for a diagonal
    # run, but a run along a grid axis needs floor beside one of its last cells only; with
    # "seen", where fig1_blocked's pocket wall meets the back wall, the back wall's end was
    # not carried and a route went round it through the unseen gap to the arena's bound
    # that a block closes (benchmarks/notebook.md, "Tried at stop 46")
    unknown_wall_faces: str = "junctions"
    # which routes carry the walls on: every route the UAV plans ("all"), or only the routes
    # it checks and hands over, while Δ_X and a fork's weighing price the unknown as floor
    # ("handover"). With "all", env13 seed 2 met the UGV at a harmless fork (Δ_X 0.6 s
    # without the walls) on a route that cost it 9 s; sparing only the fork's weighing
    # left fork seed 1 and env12 seed 9 as slow as before. "handover" holds eq. 2 by seed
    # on the suite but not on fork seed 2, and lowers the benchmark's mean gap closure
    # from 0.64 to 0.59 (benchmarks/notebook.md, "A candidate default"). "fork": every
    # route but those of a fork's weighing (the branches' ways on and X* beside them),
    # which asks whether the UGV's own choice at a fork may cost it: a branch that passes a
    # wall's mapped end is no worse for the line carried on past it
    unknown_wall_scope: str = "handover"
    # the UAV has searched V_g back to the last meeting and not seen the UGV: hover there
    # ("hover"), or predict again from the meeting as if the UGV had dropped the handed
    # waypoints (or kept them, if that was the supposition searched) and search along that
    # ("suppose"; README, the method's item 5)
    search_exhausted: str = "suppose"
    # how the particles pass a waypoint inside an obstacle's inflation, which the UGV's
    # route ends at and the UGV creeps into: within the UGV's waypoint_tolerance ("near"),
    # which their descent, ending in the nearest passable cell, may never bring them;
    # or also on reaching that cell ("route_end", ParticlePolicy._at_route_end; README,
    # the method's item 2)
    particle_waypoints: str = "route_end"
    # which way the route handed over goes round what lies ahead: the best route on the
    # UAV's map ("best"), or the way the UGV's own prediction goes on from its front,
    # through the first turn of the best route from there, when that costs at most
    # δ_X × cruise more ("predicted": δ_X's own purpose, no reroute for a minimal gain).
    # On b60_maze seed 4 the first meeting's best route went round the south end of the
    # 5 m of wall A then mapped, its two ends as far from the line to the goal; the
    # meetings after it moved that end south along the wall while the gap is at its north
    # end (benchmarks/notebook.md, "Tried at stop 46")
    handover_way: str = "predicted"

    def __post_init__(self) -> None:
        _choose("camera_backend", self.camera_backend, BACKENDS)
        _choose("delta_x_to", self.delta_x_to, ("goal", "front"))
        _choose("path_check", self.path_check, ("near", "route"))
        _choose("fork_trigger", self.fork_trigger, ("weighed", "always"))
        _choose("terrain_cost", self.terrain_cost, ("reach", "cell"))
        _choose("checkpoint", self.checkpoint, CHECKPOINTS)
        _choose("particle_advance", self.particle_advance, ("seen", "range"))
        _choose("reroute_trigger", self.reroute_trigger, ("parting", "none"))
        _choose("hazard_check", self.hazard_check, ("body", "point"))
        _choose("predicted_path", self.predicted_path, ("branch", "mean"))
        _choose("water_on_route", self.water_on_route, ("meet", "particles"))
        _choose("unknown_terrain", self.unknown_terrain, ("nearby", "floor"))
        _choose("unknown_wall", self.unknown_wall, ("continues", "floor"))
        _choose("unknown_wall_scope", self.unknown_wall_scope, ("all", "handover", "fork"))
        _choose("unknown_wall_faces", self.unknown_wall_faces, WALL_FACES)
        _choose("search_exhausted", self.search_exhausted, ("hover", "suppose"))
        _choose("particle_waypoints", self.particle_waypoints, ("near", "route_end"))
        _choose("handover_way", self.handover_way, ("best", "predicted"))
        # a value set by name (--uav-param) must fail here, in one line, not mid-mission
        _numbers(self, lambda v: v > 0, "positive", "speed", "delta_c", "horizon", "replay_every")
        _numbers(self, lambda v: v >= 1, "at least 1", "periods_per_cycle", "compare_every")
        _numbers(
            self,
            lambda v: v >= 0,
            "at least 0",
            "clearance",
            "path_check_reach",
            "path_check_s",
            "meet_margin_s",
            "unknown_terrain_reach",
            "unknown_wall_reach",
            "unknown_wall_cost",
        )

    @property
    def path_check_limits(self) -> tuple[float, float]:
        """(m, s): how far along the route, and how long, the Optimal Path Check looks."""
        if self.path_check == "route":
            return np.inf, np.inf
        return self.path_check_reach, self.path_check_s

    @property
    def altitude(self) -> float:
        """m, the working height."""
        return self.camera.altitude

    @property
    def sensor_range(self) -> float:
        """R_a, m: the camera's footprint radius on the ground."""
        return self.camera.radius


def _choose(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")


def _numbers(params, holds: Callable[[float], bool], what: str, *names: str) -> None:
    for name in names:
        value = getattr(params, name)
        if not (np.isfinite(value) and holds(value)):
            raise ValueError(f"{name} must be {what}, got {value!r}")


class Body(Protocol):
    """The Crazyflie's own sensors and flight command."""

    def position(self) -> np.ndarray: ...

    def camera_frame(self) -> GroundView: ...

    def sight_ugv(self) -> np.ndarray | None: ...

    def fly(self, xy) -> None: ...


class Predictor(Protocol):
    """The virtual particles (:class:`~sos_mj.mission.prediction.ParticlePredictor`)."""

    history: list[np.ndarray]
    times: list[float]
    waypoints: np.ndarray | None
    handed: np.ndarray | None  # the waypoints held at the last reseed
    supposes_dropped: bool

    def set_belief(self, occupied: np.ndarray, ct: np.ndarray) -> np.ndarray: ...

    def reseed(
        self, time, qpos, qvel, command, ugv_obstacles, waypoints=None, ugv_known=None
    ) -> None: ...

    def replay(self, until: float) -> None: ...

    def suppose_dropped(self, dropped: bool) -> None: ...

    def all_stalled(self) -> bool: ...

    def step(self) -> np.ndarray: ...

    def stacked_history(self) -> np.ndarray: ...

    def poses(self) -> np.ndarray: ...

    @property
    def front(self) -> np.ndarray: ...

    def trajectory(self) -> tuple[np.ndarray, np.ndarray]: ...


class Refiner(Protocol):
    """MPPI waypoint refinement (:class:`~sos_mj.mission.refinement.MppiRefiner`)."""

    def refine(self, uav_map: OccupancyMap, state, route: np.ndarray) -> np.ndarray: ...


@dataclasses.dataclass(frozen=True)
class MissionBrief:
    """What both robots know before the start: the arena, the maps' lattice, x_d."""

    arena: ScenarioInfo  # bounds, start and goal only: no obstacles, mud or water
    spec: GridSpec
    ugv: UgvParams  # the UGV's planner, which the particles copy
    control_rate: float  # Hz
    goal_tolerance: float  # m
    comm_radius: float  # m, r_c

    @property
    def goal(self) -> np.ndarray:
        return np.asarray(self.arena.goal, dtype=float)


Log = Callable[[str, str], None]  # (kind, detail) into the mission's events
Send = Callable[[Message], bool]  # a radio message; True when it arrived (link-layer ack)


class UavMap:
    """The UAV's camera map and the routes it plans on it (water impassable)."""

    def __init__(self, brief: MissionBrief, params: UavParams):
        self.spec = brief.spec
        self.map = OccupancyMap(self.spec)
        self.goal = brief.goal
        self.inflate = brief.ugv.inflate + params.clearance
        self.terrain_reach = brief.ugv.terrain_reach if params.terrain_cost == "reach" else 0.0
        nearby = params.unknown_terrain == "nearby"
        self.unknown_terrain_reach = params.unknown_terrain_reach if nearby else None
        continues = params.unknown_wall == "continues"
        self.unknown_wall = (
            (params.unknown_wall_reach, params.unknown_wall_cost) if continues else None
        )
        self.wall_faces = params.unknown_wall_faces
        # The arena's bounds are part of the mission, known to both robots: its walls stand
        # on them, so a route keeps its inflation from them even where the UAV has not yet
        # seen a wall (the grid's margin beyond the bounds is unknown, not free).
        centres = cell_centres(self.spec)
        self._off_arena = ~brief.arena.in_bounds(centres, pad=self.inflate)
        self._beyond = ~brief.arena.in_bounds(centres)

    def fold(self, view: GroundView) -> None:
        if len(view.points):
            self.map.integrate_classes(view.points, view.classes, view.ct)

    def cost(self, unknown_cost: float = 1.0, walls: bool = True) -> np.ndarray:
        """Cost per m of each cell; ``walls``: carry mapped walls on into the unknown
        (when :attr:`UavParams.unknown_wall` asks for it)."""
        cost = self.map.cost_map(
            inflate=self.inflate,
            unknown_cost=unknown_cost,
            water_inflate=self.inflate,
            terrain_reach=self.terrain_reach,
            unknown_terrain_reach=self.unknown_terrain_reach,
            unknown_wall=self.unknown_wall if walls else None,
            beyond=self._beyond,
            wall_faces=self.wall_faces,
        )
        cost[self._off_arena] = np.inf
        return cost

    def route(
        self, start, goal, unknown_cost: float = 1.0, walls: bool = True
    ) -> tuple[np.ndarray, float] | None:
        """Smoothed route (k, 2) from ``start`` to ``goal`` and its cost (m of floor)."""
        return self.routes([start], goal, unknown_cost, walls)[0]

    def routes(
        self, starts, goal, unknown_cost: float = 1.0, walls: bool = True
    ) -> list[tuple[np.ndarray, float] | None]:
        """:meth:`route` from each of ``starts`` (k, 2) m on one cost map, made once."""
        plan = self.planner(unknown_cost, walls)
        return [plan(start, goal) for start in starts]

    def planner(
        self, unknown_cost: float = 1.0, walls: bool = True
    ) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, float] | None]:
        """:meth:`route` as a function of (start, goal), each (2,) m, on one cost map of
        the map as it is now, made once, for routes that are planned one after another."""
        cost = self.cost(unknown_cost, walls)
        cost.flags.writeable = False  # shared by the routes: none may change it
        return lambda start, goal: self._route_on(cost, start, goal)

    def _route_on(self, cost, start, goal) -> tuple[np.ndarray, float] | None:
        path = astar.plan(cost, self.spec, np.asarray(start), np.asarray(goal), snap_radius=0.6)
        if path is None:
            return None
        xy = smoothing.smooth_path(cost, self.spec, path.xy)
        # A* may snap either end onto a passable cell: the stubs to the true ends
        # count as plain floor, where a segment into an inflated cell would cost inf
        total = smoothing.path_cost_world(cost, self.spec, xy)
        total += np.linalg.norm(xy[0] - start) + np.linalg.norm(xy[-1] - goal)
        xy[0], xy[-1] = start, goal
        return xy, float(total)

    @property
    def known(self) -> np.ndarray:
        return self.map.observed

    def frontier_target(self, xy: np.ndarray) -> np.ndarray:
        """The frontier point of eq. 4–6 nearest the goal (the UAV has no heading cost)."""
        cells = frontier.frontier_cells(self.map.occupancy)
        if len(cells) == 0:
            return self.goal
        points = self.spec.cell_to_world(cells)
        i = frontier.select_frontier(points, xy, 0.0, self.goal, 1.0, 0.0)
        return points[i]


class UavAgent:
    """Fig. 4 over the UAV's map, its particles and its radio."""

    def __init__(
        self,
        brief: MissionBrief,
        params: UavParams,
        body: Body,
        predictor: Predictor,
        refiner: Refiner,
        send: Send,
        log: Log,
        series: dict[str, list[list[float]]],
        first_report: StateReport,
    ):
        self.brief, self.p, self.body = brief, params, body
        self.predictor, self.refiner = predictor, refiner
        self._send, self._log, self.series = send, log, series
        self.world_map = UavMap(brief, params)
        # whether Δ_X and a fork's weighing see the walls carried on (unknown_wall_scope)
        self._walls_judged = params.unknown_wall_scope in ("all", "fork")
        self._walls_in_fork = params.unknown_wall_scope == "all"
        # X* priced again for a fork's weighing: only where the walls priced it otherwise
        self._reprice_fork = (
            params.unknown_wall_scope == "fork" and self.world_map.unknown_wall is not None
        )
        self.spec, self.goal = brief.spec, brief.goal
        self.phase = Phase.FOLLOW
        self.fork = Fork.NONE
        self.trigger = SelfTrigger(params.trigger)
        self.checkpoint: np.ndarray | None = None  # x_c
        self.rendezvous: Rendezvous | None = None  # x_r
        self.optimal: np.ndarray | None = None  # X*
        self.mppi_route: np.ndarray | None = None  # X'
        self.delivered: np.ndarray | None = None
        self.time, self.cycle_index = first_report.time, 0
        self._frame_every = max(1, int(round(brief.control_rate / params.camera.rate)))
        # s: when the prediction is to be made again from the last meeting (None: not due);
        # at most every replay_every, from the last replay
        self._replay_at: float | None = None
        self._last_replay = -np.inf
        self._checked = 0  # particle periods already checked for water
        self._water_seen = np.zeros(self.spec.shape, dtype=bool)  # water cells already weighed
        self._lag = 0.0  # m the UAV has searched back along V_g for a UGV not where predicted
        self._handover: _Handover | None = None  # the check before a meeting (CHECK_HANDOVER)
        self._refined: np.ndarray | None = None  # waypoints to send again (RESEND)
        self._refined_on: np.ndarray | None = None  # the water map they were refined on
        self._reseed(first_report, None)

    @property
    def map(self) -> OccupancyMap:
        return self.world_map.map

    @property
    def state(self) -> UavState:
        """The Fig. 4 state the agent is in."""
        return self.phase.shown

    # ------------------------------------------------------------------ the cycle

    def cycle(self, time: float, cycle: int, inbox: list[Message]) -> None:
        """One control cycle at mission ``time``: sense, decide, fly, talk."""
        self.time, self.cycle_index = time, cycle
        reports = [m for m in inbox if isinstance(m, StateReport)]
        report = reports[-1] if reports else None
        if self._look():
            fresh = self.predictor.set_belief(self.map.occupancy == OCCUPIED, self.map.ct)
            if self.p.replay and fresh.any() and self._crosses_prediction_waypoints(fresh):
                self._replay_at = self._last_replay + self.p.replay_every
            self._check_route_for_water()
        self._predict_again_if_due()
        if self.phase in MEETING_PHASES:
            self._fly_to_meet(report)
        elif self.phase is Phase.CHECK_HANDOVER:
            self._check_handover()
        elif self.phase is Phase.DONE:
            self.body.fly(self._xy())
        else:
            self._scout()
        if cycle % 5 == 0:
            self.series.setdefault("uav_trajectory", []).append([time, *self.body.position()])

    def _predict_again_if_due(self) -> None:
        """Replay the prediction when a new obstacle crossed the waypoints a while ago, or
        when every particle stands in an obstacle mapped after it drove there.

        The second is a dead prediction: no particle moves again until the next meeting,
        and the UAV hovered over them while the UGV drove on alone (paper profile,
        ``b30_challenge`` seed 7: from 4.6 s until the UGV drove into water at 46.4 s).
        """
        if self._replay_at is not None and self.time >= self._replay_at:
            self._replay("a newly mapped obstacle crosses the UGV's waypoints")
        elif self.predictor.all_stalled():
            self._replay("every particle stands in a newly mapped obstacle")

    def _replay(self, why: str) -> None:
        """Predict again from the last meeting, in today's belief, up to now."""
        self._log("replay", why)
        self.predictor.replay(self.time)
        self._checked = 0
        self._replay_at, self._last_replay = None, self.time
        self._forget_trouble()

    def _forget_trouble(self) -> None:
        """After a replay: the hazard or fork and its x_c belonged to the prediction replaced.

        Kept, x_c could lie where the new prediction never passes, so that x_r never
        came within δ_t of it and the event trigger never fired: on
        ``arena30x20_pond`` (seed 1) the UGV drove into the pond 18 s after a replay.
        The new prediction is checked for water and forks afresh.
        """
        if self.phase in HAZARD_PHASES:
            self._enter(Phase.FOLLOW, "the prediction was made again")
        self.fork = Fork.NONE

    def _enter(self, phase: Phase, why: str) -> None:
        if phase.shown is not self.phase.shown:
            self._log("uav_state", f"{phase.shown.value}: {why}")
        self.phase = phase

    def _xy(self) -> np.ndarray:
        return self.body.position()[:2]

    def _look(self) -> bool:
        """Fold a camera frame into the map at the camera's rate; True if one was taken."""
        if self.cycle_index % self._frame_every or self.body.position()[2] < 0.5 * self.p.altitude:
            return False
        self.world_map.fold(self.body.camera_frame())
        return True

    # ------------------------------------------------------------------ scouting

    def _scout(self) -> None:
        """Particle Follow, Frontier Exploration and Optimal Path Check of a hazard's route."""
        p = self.p
        self._extend()
        positions = self.predictor.history[-1]
        labels = cluster_particles(positions, p.delta_c)
        if n_clusters(labels) > 1 and self.fork is Fork.NONE:
            self.fork = Fork.SPLIT
            self.checkpoint = self._last_safe_mean()
            self._log(
                "particle_split", f"{n_clusters(labels)} clusters; x_c = {_fmt(self.checkpoint)}"
            )
        # particles only drive over seen ground, so each position needs checking once
        fresh = self.predictor.history[self._checked :]
        self._checked = len(self.predictor.history)
        hazard = (
            bool(fresh)
            and particles_in_hazard(np.concatenate(fresh), self._hazard(), self.spec).any()
        )
        if hazard and self.phase not in HAZARD_PHASES:
            self.checkpoint = self._last_safe_mean()
            self._log("hazard_predicted", f"particles in water; x_c = {_fmt(self.checkpoint)}")
            self._enter(Phase.EXPLORE, "hazard on the predicted path")
        traj_xy, traj_t = self._predicted_path(labels)
        self.rendezvous = rendezvous_point(self._xy(), p.speed, traj_xy, traj_t, self.time)
        if self.phase in HAZARD_PHASES:
            self._explore_for_safe_route()
        else:
            self._follow_and_compare(traj_xy, traj_t, labels)

    def _predicted_path(self, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """V_g: positions (k, 2) m and times t_p (k,) s of the UGV's predicted path.

        The particles' mean path, or once they have split (``labels`` (n,), the newest
        period's clusters) the mean path of the largest cluster, which the UAV follows
        (``predicted_path`` "branch"). The mean of two branches lies between them: on
        b16_fork it stood inside the block the corridors part round, so no route on
        from it existed and Δ_X was never scored while the UGV took the longer branch.
        """
        traj_xy, traj_t = self.predictor.trajectory()
        if self.p.predicted_path == "mean" or n_clusters(labels) == 1:
            return traj_xy, traj_t
        branch = labels == largest_cluster(labels)
        return self.predictor.stacked_history()[:, branch].mean(axis=1), traj_t

    def _extend(self) -> None:
        """Advance the particles until their front is R_a from the UAV (or the goal).

        A particle may only drive over ground the UAV has seen: the prediction
        stops while any particle's next half metre is unobserved, so that no
        particle passes an obstacle the camera has yet to map (``particle_advance``
        "seen"; the paper's "range" stops at R_a alone).
        """
        p = self.p
        for _ in range(p.periods_per_cycle):
            front = self.predictor.front
            if np.linalg.norm(front - self._xy()) >= p.sensor_range:
                break
            if np.linalg.norm(front - self.goal) < self.brief.goal_tolerance:
                break
            if self.predictor.times[-1] - self.time > p.horizon:
                break
            if p.particle_advance == "seen" and not self._ahead_is_seen():
                break
            self.predictor.step()

    def _ahead_is_seen(self, reach: float = 0.5) -> bool:
        """Whether every particle's own cell and the cell ``reach`` m ahead are observed.

        The cell ahead need not be where a mapped obstacle lies between: the particle
        meets the obstacle first, and the camera above the particles may never see the
        ground just behind a wall's top. Waiting for it stalled the prediction at a wall
        for good, with the UAV hovering over it, while the UGV drove round the wall's end
        into a pond (``arena30x20_pond`` seed 1).
        """
        poses = self.predictor.poses()
        heading = np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
        # half-cell steps, so that no cell the heading crosses is skipped
        steps = np.linspace(0.0, reach, int(np.ceil(2.0 * reach / self.spec.res)) + 1)
        along = poses[:, None, :2] + steps[None, :, None] * heading[:, None, :]  # (n, k, 2)
        cells = self.spec.world_to_cell(along.reshape(-1, 2))
        inside = self.spec.in_bounds(cells)
        iy, ix = np.where(inside[:, None], cells, 0).T
        observed = (~inside | self.map.observed[iy, ix]).reshape(along.shape[:2])
        occupied = (inside & (self.map.occupancy[iy, ix] == OCCUPIED)).reshape(along.shape[:2])
        walled = occupied.any(axis=1)
        return bool((observed[:, 0] & (observed[:, -1] | walled)).all())

    def _hazard(self) -> np.ndarray:
        """(ny, nx) bool: where a particle's position puts the UGV in water (hazard_check)."""
        if self.p.hazard_check == "point":
            return self.map.water
        return self.map.hazard_mask(inflate=self.brief.ugv.radius)

    def _last_safe_mean(self) -> np.ndarray:
        """x_c: the last mean position before the particles first split or met water."""
        water, spec, delta_c = self._hazard(), self.spec, self.p.delta_c

        def unsafe(positions: np.ndarray) -> bool:
            split = n_clusters(cluster_particles(positions, delta_c)) > 1
            return split or bool(particles_in_hazard(positions, water, spec).any())

        return last_safe_mean(self.predictor.history, unsafe, self.p.checkpoint)

    def _follow_and_compare(self, traj_xy, traj_t, labels) -> None:
        p, m = self.p, self.world_map
        follow = self.predictor.history[-1][labels == largest_cluster(labels)].mean(axis=0)
        self.body.fly(follow)
        if self.cycle_index % p.compare_every:
            return
        r = self.rendezvous
        walls = self._walls_judged
        best, onward = m.routes([r.point, traj_xy[-1]], self.goal, walls=walls)
        if best is None or onward is None:
            return
        self.optimal = best[0]
        # S_X(X̂): the predicted path from x_r, then the best way on from its front;
        # S_X(X*): the best route from x_r. Scoring both to x_d, not to the front,
        # also counts a prediction that heads the wrong way (into a dead end).
        ahead = traj_xy[np.searchsorted(traj_t, r.time) :]
        x_hat = np.vstack([r.point, ahead])  # X̂ from x_r
        predicted = polyline_cost(x_hat, self.map.ct, self.spec)
        dx = self._delta_x(predicted, onward[1], best[1], r.point, traj_xy[-1])
        if dx is None:
            return
        self.series.setdefault("delta_x", []).append([self.time, dx])
        if self.trigger.update(dx):
            self._log(
                "self_trigger", f"ΔX = {dx:.1f} s below its peak {self.trigger.delta_max:.1f} s"
            )
            self._prepare("self trigger")
        elif self.fork is Fork.SPLIT and event_trigger(self.checkpoint, r.point, p.trigger.delta_t):
            self._weigh_fork(traj_t, labels, best)
        elif dx > p.trigger.delta_x and self._at_turn_off(x_hat, best[0]):
            return
        elif self._predicted_reaches_goal(traj_xy) and dx <= p.trigger.delta_x:
            self._enter(Phase.DONE, "the UGV is on a safe, efficient route")

    def _at_turn_off(self, predicted: np.ndarray, optimal: np.ndarray) -> bool:
        """Event trigger at the turn-off: x_r within δ_t of where X* parts from X̂.

        The self trigger waits for Δ_X to peak, and the UGV drives on meanwhile. When
        the better route leaves the predicted path just ahead of x_r, a later meeting
        hands it over past the turn-off: on env06 the UGV met the UAV inside deep mud
        and had to turn there to reach the firm band X* crosses on (seeds 1, 3, 6, 7
        and 8, 49-60 s against 33 s). ``predicted``: X̂ from x_r (k, 2) m;
        ``optimal``: X* from x_r (m, 2) m. Returns whether it fired.
        """
        if self.p.reroute_trigger == "none":
            return False
        turn_off = parting_point(optimal, predicted, 0.5 * self.p.delta_c, self.spec.res)
        if turn_off is None or not event_trigger(
            turn_off, self.rendezvous.point, self.p.trigger.delta_t
        ):
            return False
        self._log("event_trigger", f"‖x_p − x_r‖ < δ_t where X* parts from X̂ ({_fmt(turn_off)})")
        self._prepare("event trigger (turn-off)", meet_at=turn_off)
        return True

    def _delta_x(self, predicted, onward, optimal, start, front) -> float | None:
        """Δ_X in s from the costs (m of floor) of X̂ from x_r to x̂_g(N_k), of the best
        route on from there and of X* from x_r to x_d (:attr:`UavParams.delta_x_to`)."""
        cruise = self.brief.ugv.cruise_speed
        if self.p.delta_x_to == "goal":
            return delta_x(predicted + onward, optimal, cruise)
        # eq. 13: X* ends at x̂_g(N_k)
        to_front = self.world_map.route(start, front, walls=self._walls_judged)
        return None if to_front is None else delta_x(predicted, to_front[1], cruise)

    def _weigh_fork(self, traj_t, labels, best) -> None:
        """Event trigger at a fork, unless every branch is about as good as X*.

        Particles part around any obstacle, and most such forks rejoin. The
        UGV's expected travel over the branches (each branch's mean path from
        x_r, then the UAV's best route on from its end, weighted by the share of
        particles on it) is compared with X* from x_r to the goal: only a fork
        that may cost the UGV more than δ_X is worth a rendezvous. A split of
        particles that track the UAV's own waypoints always is: some of them
        left the route it vouched for. ``best``: X* and its cost as Δ_X priced them;
        priced again when a fork's weighing sees the walls otherwise (unknown_wall_scope).
        """
        r = self.rendezvous
        self.fork = Fork.WEIGHED
        if self.predictor.waypoints is not None or self.p.fork_trigger == "always":
            why = "fork off the delivered route" if self.predictor.waypoints is not None else "fork"
            self._log("event_trigger", f"‖x_c − x_r‖ < δ_t at a fork ({_fmt(r.point)})")
            self._prepare(f"event trigger ({why})")
            return
        if self._reprice_fork:
            best = self.world_map.route(r.point, self.goal, walls=False) or best
        k0 = int(np.searchsorted(traj_t, r.time))
        history = self.predictor.stacked_history()[k0:]  # (K, n, 2)
        shares = [labels == label for label in np.unique(labels)]
        branches = [history[:, mine].mean(axis=1) for mine in shares]
        onward = self.world_map.routes(
            [branch[-1] for branch in branches], self.goal, walls=self._walls_in_fork
        )
        expected = 0.0
        for mine, branch, on in zip(shares, branches, onward, strict=True):
            leg = polyline_cost(np.vstack([r.point, branch]), self.map.ct, self.spec)
            expected += mine.mean() * (leg + (np.inf if on is None else on[1]))
        gain = delta_x(expected, best[1], self.brief.ugv.cruise_speed)
        if gain <= self.p.trigger.delta_x:
            self._log("fork_harmless", f"branches within δ_X of X* (ΔX = {gain:.1f} s)")
            return
        self._log("event_trigger", f"‖x_c − x_r‖ < δ_t at a fork ({_fmt(r.point)})")
        self._prepare("event trigger (fork)")

    def _predicted_reaches_goal(self, traj_xy) -> bool:
        return bool(np.linalg.norm(traj_xy[-1] - self.goal) < 0.5)

    def _explore_for_safe_route(self) -> None:
        """Frontier Exploration / Optimal Path Check: map a safe route from x_c to the goal.

        Water counts as an obstacle. The UAV flies over the first unknown cell of
        the best route (or to a frontier when none exists) and meets the UGV only
        when it must: when x_r comes within δ_t of the checkpoint (event trigger).
        """
        m = self.world_map
        planned = m.route(self.checkpoint, self.goal)
        if planned is None:
            self._enter(Phase.EXPLORE, "no route past the hazard yet")
            self.body.fly(m.frontier_target(self._xy()))
        else:
            self.optimal = planned[0]
            gap = first_unknown(self.optimal, m.known, self.spec)
            if gap is not None:
                self._enter(Phase.CHECK_ROUTE, f"unknown cells at {_fmt(gap)}")
                self.body.fly(gap)
            else:  # a safe route is mapped: wait near the checkpoint
                self.body.fly(self.checkpoint)
        if event_trigger(self.checkpoint, self.rendezvous.point, self.p.trigger.delta_t):
            self._log("event_trigger", f"‖x_c − x_r‖ < δ_t at {_fmt(self.rendezvous.point)}")
            self._prepare("event trigger (hazard)", check=False)

    # ------------------------------------------------------------------ rendezvous

    def _prepare(self, why: str, check: bool = True, meet_at: np.ndarray | None = None) -> None:
        """Triggered: Optimal Path Check of the route to hand over, then UGV Rendezvous.

        A hazard's safe route is checked before its event trigger fires, and the
        UGV is closing on the hazard then: it goes straight to the rendezvous. The
        check of any other route ends while the UAV can still meet the UGV ahead of
        ``meet_at`` (x_c at a fork, the turn-off of a reroute).
        """
        if meet_at is None and self.fork is not Fork.NONE:
            meet_at = self.checkpoint
        self._handover = _Handover(
            why=why,
            until=self.time + (self.p.path_check_limits[1] if check else 0.0),
            meet_at=meet_at if check else None,
        )
        self._check_handover()

    def _check_handover(self) -> None:
        """Fly over the first unmapped point near the start of the route the UGV will get.

        The route runs from where the UGV is predicted now to the goal; once its
        first ``path_check_reach`` m (all of it with ``path_check`` "route") are
        mapped, or the check's time is up, the UAV goes to meet the UGV.
        """
        m, h = self.world_map, self._handover
        planned = m.route(self._predicted_now(), self.goal)
        gap = None
        if planned is not None and self.time < h.until and self._can_wait(h.meet_at):
            gap = first_unknown(planned[0], m.known, self.spec, self.p.path_check_limits[0])
        if gap is not None:
            self._enter(Phase.CHECK_HANDOVER, f"unknown cells at {_fmt(gap)}")
            self.body.fly(gap)
            return
        self._enter(Phase.RENDEZVOUS, h.why)
        self._handover = None
        self._lag = 0.0

    def _can_wait(self, meet_at: np.ndarray | None) -> bool:
        """At a fork: whether the UAV could still reach x_c before the UGV is predicted there."""
        if meet_at is None:
            return True
        traj_xy, traj_t = self.predictor.trajectory()
        near = np.linalg.norm(traj_xy - meet_at, axis=1) < self.brief.comm_radius
        arrival = traj_t[np.argmax(near)] if near.any() else traj_t[-1]
        flight = np.linalg.norm(self._xy() - meet_at) / self.p.speed
        return bool(self.time + flight + self.p.meet_margin_s < arrival)

    def _fly_to_meet(self, report: StateReport | None) -> None:
        """Meet the UGV once its report arrives; fly at it by sight, else where it is predicted."""
        if report is not None:
            self._meet(report)
            return
        seen = self.body.sight_ugv()
        if seen is not None:
            self.body.fly(seen)  # the UGV is in the camera's footprint: track it by sight
            return
        target = self._predicted_now(behind=self._lag)
        if np.linalg.norm(target - self._xy()) < SEARCH_STEP:
            if self.p.search_exhausted == "suppose" and self._searched_back(target):
                self._search_elsewhere()
            else:
                # arrived and the UGV is not in sight: it is behind its prediction (slower
                # in mud than the particles were); search back along V_g towards the last
                # meeting
                self._lag += SEARCH_STEP
            target = self._predicted_now(behind=self._lag)
        self.body.fly(target)

    def _searched_back(self, target: np.ndarray) -> bool:
        """Whether the search point ``target`` is V_g's start, reached by searching back."""
        return self._lag > 0.0 and np.array_equal(target, self.predictor.trajectory()[0][0])

    def _search_elsewhere(self) -> None:
        """Searched back along V_g to the last meeting and the UGV was nowhere on it.

        The UGV did not do what the particles did with the waypoints it was handed: it
        dropped them where they kept them, or the other way round. Predict again from
        the meeting with the other supposition and search along that from its front.
        With ``search_exhausted`` "hover" the UAV stays over the meeting to the mission's
        end (``b60_fork_clutter`` seed 0 with walls carried on 1 m: from 66 s, while the
        UGV drove the northern corridor alone, 258.8 s against 119–126 s on other seeds).
        Without handed waypoints there is nothing else to suppose: V_g is searched again.
        """
        self._lag = 0.0
        if self.predictor.handed is None:
            return
        dropped = not self.predictor.supposes_dropped
        self.predictor.suppose_dropped(dropped)
        how = "dropped" if dropped else "kept"
        self._replay(f"the UGV is not along V_g: predicted as having {how} its waypoints")

    def _predicted_now(self, behind: float = 0.0) -> np.ndarray:
        """V_g at the current time (its last point if the prediction ends sooner), (2,) m;
        ``behind``: that many m back along V_g from there (at most to its start)."""
        traj_xy, traj_t = self.predictor.trajectory()
        k = int(np.clip(np.searchsorted(traj_t, self.time), 0, len(traj_xy) - 1))
        if behind <= 0.0 or k == 0:
            return traj_xy[k]
        arc = np.concatenate(
            [[0.0], np.cumsum(np.linalg.norm(np.diff(traj_xy[: k + 1], axis=0), axis=1))]
        )
        return traj_xy[int(np.searchsorted(arc, arc[-1] - behind))]

    def _meet(self, report: StateReport) -> None:
        """Within r_c: plan from the pose the UGV believes, refine, send, restart the particles."""
        if self.phase is Phase.RESEND and self._wet_since_refined(report):
            self._log("event_trigger", "water mapped by the waypoints to send again: planned again")
            self._refined, self.phase = None, Phase.RENDEZVOUS
        if self.phase is Phase.RENDEZVOUS:
            planned = self._handover_route(report.xy)
            if planned is not None:
                self._enter(Phase.REFINE, "met the UGV")
                self._refined = self._refine(report, planned[0])[1:]
                self._refined_on = self.map.water.copy()
        delivered = None
        if self._refined is not None:
            waypoints = cap_waypoints(self._refined, MAX_WAYPOINTS)
            if not self._send(Waypoints("uav", self.time, waypoints)):
                # lost: the same waypoints go again from the next cycle
                self._enter(Phase.RESEND, "waypoints lost on the radio")
                return
            self._refined = None
            self.delivered = delivered = waypoints
            self._log("delivery", f"{len(waypoints)} waypoints within r_c")
        self._reseed(report, delivered)
        self.trigger.reset()
        self.fork = Fork.NONE
        self._enter(Phase.FOLLOW, "waypoints delivered")

    def _handover_route(self, start: np.ndarray) -> tuple[np.ndarray, float] | None:
        """The route (k, 2) m from ``start`` to the goal to hand over, and its cost (m of
        floor): the best on the UAV's map, or with ``handover_way`` "predicted" the best
        through the first turn of the best way on from the prediction's front, the way
        the UGV was predicted to go, when it costs at most δ_X × cruise more."""
        if self.p.handover_way == "best":
            return self.world_map.route(start, self.goal)
        plan = self.world_map.planner()  # one cost map for the four routes
        front = self.predictor.trajectory()[0][-1]
        best, onward = plan(start, self.goal), plan(front, self.goal)
        if best is None or onward is None or len(onward[0]) < 3:
            return best  # no route, or the way on from the front turns nowhere
        turn = onward[0][1]
        to_turn, on = plan(start, turn), plan(turn, self.goal)
        if to_turn is None or on is None:
            return best
        cost = to_turn[1] + on[1]
        if cost > best[1] + self.p.trigger.delta_x * self.brief.ugv.cruise_speed:
            return best
        self._log("handover_way", f"the predicted way, through {_fmt(turn)}: {cost:.1f} m "
                  f"against the best's {best[1]:.1f} m")  # fmt: skip
        return np.vstack([to_turn[0], on[0][1:]]), cost

    def _wet_since_refined(self, report: StateReport) -> bool:
        """Whether water mapped since the waypoints to send again were refined lies within
        the margin of the route they make from the UGV's reported position.

        The water check on the route the UGV holds (:meth:`_check_route_for_water`) waits
        during a meeting, and marks what was mapped then as weighed; a route planned at
        this meeting avoids it, but waypoints lost on the radio and sent again were
        planned on the map of an earlier cycle.
        """
        if self._refined is None or self._refined_on is None:
            return False
        new = self.map.water & ~self._refined_on
        if not new.any():
            return False
        route = np.vstack([np.asarray(report.xy, float)[None], self._refined])
        return len(self._water_by(new, route)) > 0

    def _water_margin(self) -> float:
        """m: the margin a route keeps from water cells' centres (the UGV's inflation and
        half a cell for the cells' size)."""
        return self.brief.ugv.inflate + 0.5 * self.spec.res

    def _water_by(self, water: np.ndarray, route: np.ndarray) -> np.ndarray:
        """Centres (m, 2) m of the ``water`` cells (ny, nx) within the margin of ``route``."""
        return water_near_route(
            self.spec.cell_to_world(np.argwhere(water)), route, self._water_margin()
        )

    def _refine(self, report: StateReport, route: np.ndarray) -> np.ndarray:
        """MPPI (eq. 16–21) from the UGV's reported state."""
        state = (report.qpos, report.qvel, report.command)
        self.mppi_route = self.refiner.refine(self.map, state, route)
        return self.mppi_route

    def _crosses_prediction_waypoints(self, fresh: np.ndarray) -> bool:
        """Whether new obstacle cells (ny, nx) lie where the UGV would drop its waypoints."""
        waypoints = self.predictor.waypoints
        if waypoints is None:
            return False
        ugv = self.brief.ugv
        return blocks_waypoints(
            self.spec.cell_to_world(np.argwhere(fresh)),
            self.predictor.history[0].mean(axis=0),  # where the UGV was when it got them
            waypoints,
            self.goal,
            drop_reach(ugv, self.spec.res),
            ugv,
        )

    def _check_route_for_water(self) -> None:
        """Meet the UGV at once if newly mapped water lies near the waypoints it holds.

        The particles see a pool only where their positions come within the UGV's radius
        of it; the UGV strays up to its clearance off the line they predict. A route
        handed over before a pool's corner was mapped can run nearer than the margin any
        planner here keeps (the UGV's radius plus clearance, and half a cell for the
        cells' size): on env20 (seeds 0 and 7) the route ran 0.21 m from the corner's
        cells, the particles passed dry and the UGV, 6 cm off their line, drove into it.
        """
        water = self.map.water
        new = water & ~self._water_seen
        self._water_seen |= water
        waypoints = self.predictor.waypoints
        if (
            self.p.water_on_route != "meet"
            or waypoints is None
            or not new.any()
            or self.phase in MEETING_PHASES
            or self.phase is Phase.CHECK_HANDOVER
        ):
            return
        held = np.vstack([self.predictor.history[0].mean(axis=0)[None], waypoints])
        near = self._water_by(new, route_ahead(held, self._predicted_now()))
        if len(near):
            where, reach = _fmt(near[0]), self._water_margin()
            self._log("event_trigger", f"water mapped within {reach:.2f} m of the route at {where}")
            self._prepare("event trigger (water by the route)", check=False)

    def _reseed(self, report: StateReport, delivered: np.ndarray | None) -> None:
        """Restart the particles from the report; the UGV holds ``delivered`` if it just got
        them, else the waypoints it reported."""
        waypoints = delivered if delivered is not None else report.waypoints
        self.predictor.reseed(
            report.time,
            report.qpos,
            report.qvel,
            report.command,
            report.obstacles,
            waypoints if len(waypoints) else None,
            ugv_known=report.known,
        )
        self.predictor.set_belief(self.map.occupancy == OCCUPIED, self.map.ct)
        self._checked = 0


@dataclasses.dataclass(frozen=True)
class _Handover:
    """What the check before a meeting is for (the CHECK_HANDOVER state's data)."""

    why: str  # the trigger, logged when the UAV sets off to meet
    until: float  # s, the check's deadline
    meet_at: np.ndarray | None  # x_c at a fork: the check ends while the UAV can reach it first


def _fmt(xy) -> str:
    return "none" if xy is None else f"({xy[0]:.2f}, {xy[1]:.2f})"
