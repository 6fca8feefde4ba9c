"""The mission runner: World → sensors → agents → commands, one control cycle at a time.

:func:`run` steps the full MuJoCo world at its physics rate (``World.step``
runs the substeps of one control period), runs planning and control at the
control rate and each sensor at its own rate, which must be a whole number of
control periods. A :class:`Strategy` adds what the UGV alone does not have (the
UAV, or a route planned on the ground truth) through two hooks, so new
strategies plug in without changing the loop.

The runner alone holds the ground truth: the :class:`~sos_mj.sim.world.World`
and the scenario. The UGV agent gets its LiDAR scans and its own state
estimate; a strategy gets a :class:`MissionContext` without the world: the
mission brief, its UAV's body (:class:`~sos_mj.mission.bodies.UavBody`, the
Crazyflie's own sensors) and the radio (:mod:`sos_mj.mission.radio`), over
which the UGV reports its state every cycle and the UAV sends waypoints. Only a
strategy that declares ``plans_on_truth`` (the ``ideal`` bound, T_f*) is handed
a route planned on the ground truth, once, by the runner (the fastest of its
candidates, each rehearsed as a whole mission). Observers (the video)
get the whole :class:`MissionRun`.

A mission ends as

``reached``      the UGV is within ``goal_tolerance`` of x_d;
``hazard``       the UGV's footprint entered water;
``timeout``      simulated time passed the limit (by default scaled to the arena);
``unreachable``  the UGV agent found no route to its target and no reachable
                 frontier for ``unreachable_patience`` cycles in a row (or a
                 strategy declared the goal unreachable).
"""

from __future__ import annotations

import dataclasses
import logging
import time
from typing import Literal, Protocol

import numpy as np

from sos_mj import provenance
from sos_mj.agents.messages import Message
from sos_mj.agents.uav import MissionBrief, UavParams
from sos_mj.agents.ugv import UgvAgent, UgvCommand, UgvParams, UgvStatus
from sos_mj.mapping.truth import grid_spec_for, missed_feature_warnings
from sos_mj.mission.bodies import UavBody
from sos_mj.mission.radio import Radio, RadioParams, Transmission
from sos_mj.mission.video_frame import OverlayFrame
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.load import Scenario
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sensing.lidar import Lidar, LidarParams, Scan
from sos_mj.sim import rosbot
from sos_mj.sim.world import World

log = logging.getLogger(__name__)

Outcome = Literal["reached", "hazard", "timeout", "unreachable"]
OUTCOMES: tuple[Outcome, ...] = ("reached", "hazard", "timeout", "unreachable")


@dataclasses.dataclass(frozen=True)
class MissionConfig:
    """Rates, limits and agent parameters of a mission."""

    control_rate: float = 10.0  # Hz, planning and control; its period must be whole physics steps
    # 1 cm range noise (hits only): the seed's randomness; LidarParams(noise_std=0) is exact
    lidar: LidarParams = LidarParams(noise_std=0.01)
    ugv: UgvParams = UgvParams(radius=rosbot.RADIUS)
    map_res: float = 0.1  # m, cell side of every map
    goal_tolerance: float = 0.2  # m, "reached" radius about x_d
    timeout_s: float | None = None  # s of simulated time; None: the arena-scaled default
    timeout_factor: float = 5.0  # default limit = factor × (width + depth) / cruise speed
    unreachable_patience: int = 10  # cycles the agent must report UNREACHABLE in a row
    comm_radius: float = 1.0  # m, r_c: the radio carries nothing farther
    # faults: each radio message within r_c is lost with this probability (drawn from the
    # mission's faults generator), and the UAV is lost for good at this time (s)
    radio_loss: float = 0.0
    radio_latency: float = 0.0  # s from sending a message to its arrival
    uav_fail_at: float | None = None

    def __post_init__(self) -> None:
        self.radio  # noqa: B018 - validates r_c, the loss and the latency
        if self.uav_fail_at is not None and not 0.0 <= self.uav_fail_at < float("inf"):
            raise ValueError(f"uav_fail_at must be a time of at least 0 s, got {self.uav_fail_at}")
        if not (self.control_rate > 0 and self.timeout_factor > 0):
            raise ValueError("need control_rate > 0 and timeout_factor > 0")
        if self.unreachable_patience < 1:
            raise ValueError("unreachable_patience must be at least 1 cycle")
        if self.timeout_s is not None and not self.timeout_s > 0:
            raise ValueError(f"timeout_s must be positive, got {self.timeout_s}")
        self.lidar_every  # noqa: B018 - validates the rate ratio

    @property
    def radio(self) -> RadioParams:
        return RadioParams(self.comm_radius, self.radio_loss, self.radio_latency)

    @property
    def control_period(self) -> float:
        return 1.0 / self.control_rate

    @property
    def lidar_every(self) -> int:
        """Control cycles between LiDAR scans."""
        return _cycles_per(self.lidar.rate, self.control_rate, "LiDAR")

    def timeout_for(self, scen: Scenario) -> float:
        if self.timeout_s is not None:
            return self.timeout_s
        width, depth = scen.info.size
        return self.timeout_factor * (width + depth) / self.ugv.cruise_speed


@dataclasses.dataclass(frozen=True)
class Event:
    t: float  # s, simulated time
    kind: str  # start, state, waypoints, detection, mode, hazard, end, ...
    detail: str

    def to_json_dict(self) -> dict:
        return {"t": round(self.t, 3), "kind": self.kind, "detail": self.detail}


@dataclasses.dataclass
class MissionContext:
    """What a strategy may see and touch during a mission: no world, no scenario.

    ``brief`` is what both robots know before the start; ``uav`` the UAV's body
    (None without one); ``inbox`` the UAV's radio messages of this cycle, and
    :meth:`send` its radio.
    """

    brief: MissionBrief
    config: MissionConfig
    rng: np.random.Generator
    uav: UavBody | None = None
    time: float = 0.0  # s, the mission clock
    cycle: int = 0
    inbox: list[Message] = dataclasses.field(default_factory=list)
    events: list[Event] = dataclasses.field(default_factory=list)
    end_request: tuple[Outcome, str] | None = None
    overlay: OverlayFrame | None = None  # what a video shows of the strategy; set each cycle
    # whether anyone watches (a video): strategies build ``overlay`` only then
    overlay_wanted: bool = False
    # time series a strategy records for the JSON and the plots, name -> rows [t, ...]
    series: dict[str, list[list[float]]] = dataclasses.field(default_factory=dict)
    hold_ugv: bool = False  # a strategy keeps the UGV standing (UAV Explore's wait)
    _send: object = None  # the runner's radio link for the UAV
    # (t, scan) of the UGV's latest LiDAR scan, for observers (a ROS bag's /ugv/scan)
    last_scan: tuple[float, Scan] | None = None

    def uav_lost(self) -> bool:
        """Whether the UAV is gone (``config.uav_fail_at`` has passed)."""
        fail_at = self.config.uav_fail_at
        return fail_at is not None and self.time >= fail_at - 1e-9

    def send(self, message: Message) -> bool:
        """Radio ``message`` from the UAV to the UGV; True when it arrives."""
        return self._send(message)

    def log_event(self, kind: str, detail: str) -> None:
        self.events.append(Event(self.time, kind, detail))
        log.debug("t=%.2f %s: %s", self.time, kind, detail)

    def request_end(self, outcome: Outcome, detail: str) -> None:
        """End the mission after this cycle (e.g. a strategy proved the goal unreachable)."""
        self.end_request = (outcome, detail)


@dataclasses.dataclass
class MissionRun:
    """Everything of a running mission, ground truth included: what observers get."""

    scenario: Scenario
    world: World
    ugv: UgvAgent
    ctx: MissionContext
    radio: Radio | None

    @property
    def overlay(self) -> OverlayFrame | None:
        return self.ctx.overlay


class Strategy(Protocol):
    """A mission strategy: hooks around the UGV agent's control cycle.

    ``name`` is what ``--strategy`` selects; ``with_uav`` whether the world
    holds the Crazyflie, and then ``uav_params`` its sensors. ``start`` runs
    once after the first scan, ``cycle`` every control cycle after the UGV's
    sensors and its state report and before its controller (where the UAV
    agent flies, senses and sends waypoints). A strategy may also define
    ``plans_on_truth(info, spec, config) -> [waypoints]``: the runner then
    hands the UGV the fastest of those routes at the start (the ``ideal`` bound).
    """

    name: str
    with_uav: bool
    uav_params: UavParams | None

    def start(self, ctx: MissionContext) -> None: ...

    def cycle(self, ctx: MissionContext) -> None: ...


class MissionObserver(Protocol):
    """Watches a mission without changing it (a video recorder).

    ``start`` runs once, before the first cycle; the observer is then called with
    the world after every physics substep. It must not change the state.
    """

    def start(self, run: MissionRun) -> None: ...

    def __call__(self, world: World) -> None: ...


@dataclasses.dataclass(frozen=True)
class MissionResult:
    """What a mission did: outcome, metrics, events and the UGV's trajectory."""

    scenario: str
    strategy: str
    seed: int
    outcome: Outcome
    mission_time_s: float
    path_length_m: float
    hazard_entries: int
    reroutes: int  # waypoint sets delivered to the UGV
    sim_steps: int  # physics steps
    wall_time_s: float
    events: tuple[Event, ...]
    trajectory: np.ndarray  # (n, 4) [t s, x m, y m, yaw rad], one row per control cycle
    series: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)  # e.g. delta_x
    radio_loss: float = 0.0  # the faults the mission ran under (MissionConfig)
    uav_fail_at: float | None = None
    radio: dict = dataclasses.field(default_factory=dict)  # Radio.stats(); {} without a UAV
    transmissions: tuple[Transmission, ...] = ()  # every message's fate, in order
    dropped_deliveries: int = 0  # waypoint sets the UGV gave up (a new obstacle crossed them)
    replays: int = 0  # predictions the UAV made again from the last meeting (replay events)
    # the resolved parameters the mission ran with (resolved_config), enough with the scenario
    # and the seed to run it again
    config: dict = dataclasses.field(default_factory=dict)
    # the code that made it (sos_mj.provenance): the package's sources, models and libraries
    code_version: str = ""
    library_versions: dict = dataclasses.field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.mission_time_s / self.wall_time_s if self.wall_time_s > 0 else float("inf")

    def to_json_dict(self) -> dict:
        return {
            "scenario": self.scenario,
            "strategy": self.strategy,
            "seed": self.seed,
            "outcome": self.outcome,
            "mission_time_s": round(self.mission_time_s, 3),
            "path_length_m": round(self.path_length_m, 4),
            "hazard_entries": self.hazard_entries,
            "reroutes": self.reroutes,
            "dropped_deliveries": self.dropped_deliveries,
            "replays": self.replays,
            "config": self.config,
            "code_version": self.code_version,
            "library_versions": self.library_versions,
            "sim_steps": self.sim_steps,
            "wall_time_s": round(self.wall_time_s, 3),
            "realtime_factor": round(self.realtime_factor, 2),
            "radio_loss": self.radio_loss,
            "uav_fail_at": self.uav_fail_at,
            "radio": self.radio or _NO_RADIO,
            "events": [e.to_json_dict() for e in self.events],
            "ugv_trajectory": np.round(self.trajectory, 4).tolist(),
            **{name: np.round(rows, 4).tolist() for name, rows in sorted(self.series.items())},
        }

    def summary(self) -> str:
        counts: dict[str, int] = {}
        for e in self.events:
            counts[e.kind] = counts.get(e.kind, 0) + 1
        kinds = ", ".join(f"{n} {k}" for k, n in sorted(counts.items()))
        return (
            f"{self.strategy} on {self.scenario} (seed {self.seed}): {self.outcome} after "
            f"{self.mission_time_s:.1f} s of simulated time, driving {self.path_length_m:.2f} m "
            f"with {self.hazard_entries} hazard entries and {self.reroutes} reroutes; "
            f"{self.sim_steps} physics steps in {self.wall_time_s:.2f} s wall time "
            f"({self.realtime_factor:.1f}x real time); events: {kinds}."
        )


def run(
    scen: Scenario,
    strategy: Strategy,
    seed: int,
    config: MissionConfig | None = None,
    observer: MissionObserver | None = None,
    profile: str = "default",
    switches: dict[str, str] | None = None,
) -> MissionResult:
    """Run one mission of ``strategy`` on ``scen`` to its end; ``seed`` drives all randomness.

    ``observer`` (e.g. a video recorder) watches every physics substep; it does
    not change the result. ``profile`` and ``switches`` name the parameter set
    ``config`` and the strategy came from (:mod:`sos_mj.mission.profiles`), for
    the JSON's ``config``.
    """
    # before the clock starts: a process's first call reads and hashes the package's files
    stamp = provenance.stamp()
    wall0 = time.perf_counter()
    config = config or MissionConfig()
    if observer is None:  # an observer must watch the mission itself
        rehearsed = _rehearsed_result(strategy, scen, seed, config)
        if rehearsed is not None:
            return dataclasses.replace(
                rehearsed,
                config=resolved_config(config, strategy, profile, switches),
                wall_time_s=time.perf_counter() - wall0,
            )
    rng = np.random.default_rng(seed)
    world = World(scen, with_uav=strategy.with_uav, control_period=config.control_period)
    # the UGV's sensor noise has its own stream, so for one seed every strategy's UGV sees
    # the same noise whatever its UAV draws (common random numbers for T_f against T̂_f)
    lidar = Lidar(world.model, config.lidar, rng=np.random.default_rng([seed, _LIDAR_STREAM]))
    spec = grid_spec_for(scen.info, config.map_res)
    ugv = UgvAgent(scen.info.goal, spec, config.ugv)
    ctx = MissionContext(_brief(scen.info, spec, config), config, rng)
    radio = None
    if strategy.with_uav:
        # the faults' own stream (radio losses), apart from ``rng`` so that a mission
        # without faults draws exactly what it drew before
        radio = Radio(config.radio, np.random.default_rng([seed, _FAULTS_STREAM]))
        ctx.uav = UavBody(world, scen.info, strategy.uav_params)
        ctx._send = lambda message: radio.send(
            message, "ugv", world.uav_position(), world.ugv_pose()
        )
    timeout = config.timeout_for(scen)
    goal = np.asarray(scen.info.goal)
    ctx.log_event("start", _start_detail(strategy.name, timeout))
    for warning in missed_feature_warnings(scen.info, spec):
        log.warning("%s: %s", scen.info.name, warning)
        ctx.log_event("warning", warning)
    if observer is not None:
        ctx.overlay_wanted = True
        observer.start(MissionRun(scen, world, ugv, ctx, radio))

    poses: list[np.ndarray] = []
    unreachable_run = 0
    outcome: Outcome | None = None
    detail = ""
    while outcome is None:
        ctx.time = world.time
        pose = world.ugv_pose()
        poses.append(np.concatenate([[world.time], pose]))
        if ctx.cycle % config.lidar_every == 0:
            ctx.last_scan = (world.time, _scan(lidar, world, ugv))
        ugv.observe_state(*world.ugv_state(), world.command)  # perfect odometry
        if radio is not None:
            radio.send(ugv.report(world.time), "uav", world.ugv_pose(), world.uav_position())
            ctx.inbox = radio.receive("uav", world.time)
        if ctx.cycle == 0:
            _plan_on_truth(strategy, scen, seed, spec, ctx, ugv)
            strategy.start(ctx)
        strategy.cycle(ctx)
        if radio is not None:
            for message in radio.receive("ugv", world.time):
                ugv.receive(message)
        command = ugv.step(pose)
        _take_agent_events(ctx, ugv)
        unreachable_run = unreachable_run + 1 if command.status is UgvStatus.UNREACHABLE else 0
        outcome, detail = _check_end(ctx, pose, goal, command, unreachable_run, timeout)
        if outcome is not None:
            break
        if ctx.hold_ugv:
            world.command_ugv(0.0, 0.0)
        else:
            world.command_ugv(command.v, command.omega)
        world.step(observer=observer)
        ctx.cycle += 1
        if world.hazards:
            hz = world.hazards[0]
            ctx.time = world.time
            ctx.log_event("hazard", f"UGV entered water {hz.water}")
            outcome, detail = "hazard", f"entered {hz.water}"
            poses.append(np.concatenate([[world.time], world.ugv_pose()]))
    ctx.time = world.time
    ctx.log_event("end", f"{outcome}: {detail}")
    trajectory = np.array(poses)
    return MissionResult(
        scenario=scen.info.name,
        strategy=strategy.name,
        seed=seed,
        outcome=outcome,
        mission_time_s=world.time,
        path_length_m=float(np.linalg.norm(np.diff(trajectory[:, 1:3], axis=0), axis=1).sum()),
        hazard_entries=len(world.hazards),
        reroutes=sum(e.kind == "waypoints" for e in ctx.events),
        dropped_deliveries=ugv.dropped,
        replays=sum(e.kind == "replay" for e in ctx.events),
        config=resolved_config(config, strategy, profile, switches),
        **stamp,
        sim_steps=ctx.cycle * world.substeps,
        wall_time_s=time.perf_counter() - wall0,
        events=tuple(ctx.events),
        trajectory=trajectory,
        series={name: np.asarray(rows, dtype=float) for name, rows in ctx.series.items() if rows},
        radio_loss=config.radio_loss,
        uav_fail_at=config.uav_fail_at,
        radio={} if radio is None else radio.stats(),
        transmissions=() if radio is None else tuple(radio.log),
    )


def _brief(info: ScenarioInfo, spec: GridSpec, config: MissionConfig) -> MissionBrief:
    """What both robots know before the start: the arena's bounds, x_0, x_d, the lattice."""
    arena = ScenarioInfo(name=info.name, bounds=info.bounds, start=info.start, goal=info.goal)
    return MissionBrief(
        arena, spec, config.ugv, config.control_rate, config.goal_tolerance, config.comm_radius
    )


def resolved_config(
    config: MissionConfig,
    strategy: Strategy,
    profile: str = "default",
    switches: dict[str, str] | None = None,
) -> dict:
    """The mission's parameters as JSON values: the profile (:mod:`sos_mj.mission.profiles`)
    and its switches, the MissionConfig (rates, sensors, the UGV's planner, radio and
    faults) and the strategy's own parameters."""
    params = getattr(strategy, "params", None)
    return {
        "profile": profile,
        "switches": dict(switches or {}),
        "strategy": strategy.name,
        "mission": dataclasses.asdict(config),
        "strategy_params": dataclasses.asdict(params) if dataclasses.is_dataclass(params) else {},
    }


def _plan_on_truth(
    strategy, scen: Scenario, seed: int, spec: GridSpec, ctx: MissionContext, ugv: UgvAgent
) -> None:
    """The ``ideal`` bound: a route planned on the ground truth, handed to the UGV at t = 0.

    A strategy that declares ``plans_on_truth(info, spec, config) -> [waypoints]``
    offers candidate routes; with more than one, each is rehearsed as a whole
    mission of this seed and config (:class:`~sos_mj.mission.strategies.FixedRoute`,
    cut off 1 s after the best so far arrived: it could not win) and the fastest
    that reaches x_d dry is handed over, so this mission repeats that rehearsal.
    """
    offer = getattr(strategy, "plans_on_truth", None)
    if offer is None:
        return
    plans = offer(scen.info, spec, ctx.config)
    if not plans:
        ctx.log_event("plan", "no route to the goal on the ground-truth map")
        ctx.request_end("unreachable", "no route on the ground-truth map")
        return
    best, detail = 0, ""
    if len(plans) > 1:
        best, detail, _ = _rehearse(plans, scen, seed, ctx.config, strategy.name)
    ctx.log_event("plan", f"ground-truth route with {len(plans[best])} waypoints{detail}")
    ugv.receive_waypoints(plans[best], source="the ground-truth plan")


def _rehearsed_result(
    strategy, scen: Scenario, seed: int, config: MissionConfig
) -> MissionResult | None:
    """The mission of a strategy that offers several plans on the truth, as a rehearsal.

    The mission hands the UGV the plan :func:`_rehearse` chose and nothing after, with
    the same seed: it would repeat that plan's rehearsal step for step, so the rehearsal
    is the mission, its start event with the mission's own timeout (the rehearsal may
    have run under a cut-off it beat) and its plan event noting the rehearsals. None
    when there is nothing to rehearse.
    """
    offer = getattr(strategy, "plans_on_truth", None)
    if offer is None:
        return None
    plans = offer(scen.info, grid_spec_for(scen.info, config.map_res), config)
    if len(plans) < 2:
        return None
    _, detail, result = _rehearse(plans, scen, seed, config, strategy.name)
    start = _start_detail(strategy.name, config.timeout_for(scen))

    def as_mission(event: Event) -> Event:
        if event.kind == "start":
            return dataclasses.replace(event, detail=start)
        if event.kind == "plan":
            return dataclasses.replace(event, detail=event.detail + detail)
        return event

    return dataclasses.replace(result, events=tuple(as_mission(e) for e in result.events))


def _start_detail(name: str, timeout: float) -> str:
    return f"strategy {name}, timeout {timeout:.0f} s"


def _rehearse(
    plans: list[np.ndarray], scen: Scenario, seed: int, config: MissionConfig, name: str
) -> tuple[int, str, MissionResult]:
    """Index of the plan whose rehearsal reaches x_d dry soonest (the first if none does),
    a note of the times and that plan's rehearsal. The first plan's rehearsal runs under
    the mission's own timeout, and a later one wins only by arriving before its cut-off,
    so the chosen plan's rehearsal is always complete."""
    from sos_mj.mission.strategies import FixedRoute  # strategies build on this module

    times: list[float] = []
    results: list[MissionResult] = []
    for waypoints in plans:
        best_so_far = min(times, default=np.inf)
        limit = config if not np.isfinite(best_so_far) else _cut_off(config, scen, best_so_far + 1)
        result = run(scen, FixedRoute(waypoints, name), seed, limit)
        dry = result.outcome == "reached" and result.hazard_entries == 0
        times.append(result.mission_time_s if dry else np.inf)
        results.append(result)
    best = int(np.argmin(times))
    if not np.isfinite(times[best]):
        return 0, " (no rehearsal reached the goal dry)", results[0]
    shown = ", ".join(f"{t:.1f}" if np.isfinite(t) else "slower or failed" for t in times)
    return best, f" (plan {best + 1} of {len(plans)} rehearsed: {shown} s)", results[best]


_NO_RADIO = {"sent": 0, "delivered": 0, "lost": 0, "out_of_range": 0, "bytes": 0, "bytes_sent": 0}
_FAULTS_STREAM = 0xFA17  # second word of the faults generator's seed: [seed, this]
_LIDAR_STREAM = 0x11DA  # second word of the UGV LiDAR noise generator's seed


def _cut_off(config: MissionConfig, scen: Scenario, limit_s: float) -> MissionConfig:
    """``config`` ending at ``limit_s`` (or its own timeout): the same run until then."""
    return dataclasses.replace(config, timeout_s=min(limit_s, config.timeout_for(scen)))


def _scan(lidar: Lidar, world: World, ugv: UgvAgent) -> Scan:
    scan = lidar.scan(world.data)
    ugv.observe_scan(scan.origin[:2], scan.angles, scan.ranges, scan.hit, lidar.params.max_range)
    return scan


def _take_agent_events(ctx: MissionContext, ugv: UgvAgent) -> None:
    for kind, detail in ugv.drain_events():
        ctx.log_event(kind, detail)


def _check_end(
    ctx: MissionContext,
    pose: np.ndarray,
    goal: np.ndarray,
    command: UgvCommand,
    unreachable_run: int,
    timeout: float,
) -> tuple[Outcome | None, str]:
    if np.linalg.norm(pose[:2] - goal) <= ctx.config.goal_tolerance:
        return "reached", f"within {ctx.config.goal_tolerance:g} m of the goal"
    if ctx.end_request is not None:
        return ctx.end_request
    if unreachable_run >= ctx.config.unreachable_patience:
        return "unreachable", "no route to the target and no reachable frontier"
    if ctx.time >= timeout - 1e-9:
        return "timeout", f"{timeout:.0f} s limit"
    return None, ""


def _cycles_per(sensor_rate: float, control_rate: float, what: str) -> int:
    ratio = control_rate / sensor_rate
    n = int(round(ratio))
    if n < 1 or abs(n - ratio) > 1e-9:
        raise ValueError(
            f"the {what} rate {sensor_rate:g} Hz must divide the control rate {control_rate:g} Hz"
        )
    return n
