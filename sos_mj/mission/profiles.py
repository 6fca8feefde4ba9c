"""Parameter profiles: our method, the paper's, and the paper's lab experiments.

A :class:`Method` is everything a profile decides: the mission's configuration
(rates, sensors, the UGV's planner) and each strategy's own parameters. Every
place where our default departs from the paper is one :class:`Switch` of
:data:`SWITCHES`, which names what the paper does, what we do and why, and
flips a method back to the paper's choice; ``bench --ablate`` flips them one at
a time (:mod:`sos_mj.experiments.ablation`).

``default``  our method (all switches ours).
``paper``    the paper's definitions wherever it gives one (all switches the paper's):
             the frontier UGV in both states (Sec. V-A/B), Δ_X per eq. 13, the
             Optimal Path Check over every unexplored cell of the route, an event
             trigger at every fork, no replays, each cell's own 1/C_t, MPPI's X'
             always delivered, waypoints dropped for any new obstacle on the whole
             path, x_c before the latest trouble, particles advanced to R_a alone,
             a better route asked for at Δ_X's peak alone, a particle in water
             only where its position is, V_g the mean of all particles,
             and the ideal bound as one A* plan on the full map.
``lab``      the paper's method with its lab experiments' parameters (Sec. VI-B):
             LiDAR range 1 m, UAV sensor range 1.6 m, the UAV 4 × the UGV's speed;
             for the lab-scale arenas of ``scenarios/lab``.

:func:`resolve` gives a profile's method, with further switches flipped and any
UAV parameter set by name (``--uav-param NAME=VALUE``: an opt-in such as
``unknown_wall_faces=seen``, or a value to sweep); :func:`rebuild` the method a
mission JSON's ``config`` records, so that any row of a campaign can be run again
exactly.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable, Sequence

from sos_mj.mission.proposed import ProposedParams
from sos_mj.mission.runner import MissionConfig, Strategy
from sos_mj.mission.strategies import STRATEGIES, IdealParams


@dataclasses.dataclass(frozen=True)
class Method:
    """The mission's configuration and the parameters of the strategies that have any."""

    mission: MissionConfig = MissionConfig()
    proposed: ProposedParams = ProposedParams()  # Proposed's and UAV Explore's UAV
    ideal: IdealParams = IdealParams()

    def strategy(self, name: str) -> Strategy:
        """The strategy ``name`` of :data:`STRATEGIES` with this method's parameters."""
        field = _PARAMS_FIELD.get(name)
        return STRATEGIES[name]() if field is None else STRATEGIES[name](getattr(self, field))

    def with_uav(self, **changes) -> Method:
        """This method with ``changes`` to the UAV's parameters."""
        uav = dataclasses.replace(self.proposed.uav, **changes)
        return dataclasses.replace(self, proposed=dataclasses.replace(self.proposed, uav=uav))


# the Method field holding each strategy's parameters (UAV Explore flies Proposed's UAV)
_PARAMS_FIELD = {"ideal": "ideal", "proposed": "proposed", "uav_explore": "proposed"}


@dataclasses.dataclass(frozen=True)
class Switch:
    """One place where our default departs from the paper."""

    name: str
    paper: str  # what the paper does
    ours: str  # what the default does
    why: str  # why we depart
    to_paper: Callable[[Method], Method]  # the method with this switch flipped to the paper's


def _ugv(method: Method, **changes) -> Method:
    mission = method.mission
    return dataclasses.replace(
        method,
        mission=dataclasses.replace(mission, ugv=dataclasses.replace(mission.ugv, **changes)),
    )


def _terrain_per_cell(method: Method) -> Method:
    method = method.with_uav(terrain_cost="cell")
    return dataclasses.replace(method, ideal=dataclasses.replace(method.ideal, terrain_cost="cell"))


def _single_ideal_plan(method: Method) -> Method:
    return dataclasses.replace(method, ideal=dataclasses.replace(method.ideal, plan="single"))


def _mppi_unguarded(method: Method) -> Method:
    return dataclasses.replace(
        method, proposed=dataclasses.replace(method.proposed, mppi_guard=False)
    )


SWITCHES: tuple[Switch, ...] = (
    Switch(
        "ugv_navigation",
        "the frontier method (eq. 4–6) in both UGV states, over known free cells",
        "A* with unknown cells free; a frontier point only when no such route exists",
        "the optimistic route heads for the goal through the unknown at once instead of "
        "edging from frontier point to frontier point",
        lambda m: _ugv(m, navigation="frontier"),
    ),
    Switch(
        "delta_x_to",
        "Δ_X (eq. 13) compares X̂ and X* from x_r to the prediction's front x̂_g(N_k)",
        "both are scored on to x_d (X̂ plus the best route on from its front)",
        "a prediction that heads into a dead end looks as good as X* up to its front",
        lambda m: m.with_uav(delta_x_to="front"),
    ),
    Switch(
        "path_check",
        "the Optimal Path Check flies over every unexplored cell of the new route",
        "only the route's first 6 m, for at most 4 s",
        "checking a long route's far end keeps the UAV away while the UGV closes on x_c",
        lambda m: m.with_uav(path_check="route"),
    ),
    Switch(
        "fork_trigger",
        "the event trigger fires at every particle split when ‖x_c − x_r‖ < δ_t",
        "only when the branches are expected to cost more than δ_X over X*",
        "particles part around any obstacle and most such forks rejoin",
        lambda m: m.with_uav(fork_trigger="always"),
    ),
    Switch(
        "replay",
        "no replays: the prediction restarts only at a meeting",
        "predict again from the last meeting when an obstacle mapped later crosses the "
        "delivered waypoints",
        "particles may already have driven past the obstacle the UGV will drop its waypoints at",
        lambda m: m.with_uav(replay=False),
    ),
    Switch(
        "terrain_cost",
        "each cell costs its own 1/C_t",
        "each cell costs the worst 1/C_t within the UGV's terrain reach",
        "the robot is as slow as its slowest wheel: a route along a mud edge drags one wheel",
        _terrain_per_cell,
    ),
    Switch(
        "mppi_guard",
        "MPPI's X' is always delivered",
        "X' is discarded for X* when it brings the waypoints closer to a mapped obstacle "
        "than the UGV's drop rule tolerates",
        "the UGV would drop such waypoints as soon as its LiDAR saw the obstacle",
        _mppi_unguarded,
    ),
    Switch(
        "drop_rule",
        "the UGV drops its waypoints for a new obstacle that crosses its path plan, "
        "from the robot through x_d",
        "the leg into x_d and the robot's own reach (radius plus half a cell) are left out, "
        "and an obstacle its own map has a way past within 0.5 m more keeps them",
        "Final Goal drives the leg into x_d anyway; a wall end seen at the robot's flank "
        "while it rounds that wall dropped a sound route (env02), and so did a LiDAR hit "
        "one cell off a wall's corner (fig1_blocked seed 5)",
        lambda m: _ugv(m, drop_rule="path"),
    ),
    Switch(
        "checkpoint",
        "x_c is the particles' last known safe position (before the latest split or water)",
        "the mean before the first split or water since the last meeting",
        "particles drive through water they do not know of and come out dry: the latest "
        "safe position can lie past the pool",
        lambda m: m.with_uav(checkpoint="latest"),
    ),
    Switch(
        "particle_advance",
        "the particles advance each cycle until their front is R_a from the UAV",
        "also only while every particle's next half metre has been seen by the camera",
        "the camera maps at its frame rate: a particle ahead of the latest frame can drive "
        "through a wall the UAV has yet to see",
        lambda m: m.with_uav(particle_advance="range"),
    ),
    Switch(
        "reroute_trigger",
        "a better route is asked for by the self trigger (eq. 14–15) alone, at Δ_X's peak",
        "also by an event trigger when x_r comes within δ_t of where X* parts from the "
        "predicted path, while Δ_X > δ_X",
        "Δ_X keeps rising while the UGV drives on towards the turn-off: on env06 the meeting "
        "came past it, in the deep mud, where the skid-steer UGV had to turn",
        lambda m: m.with_uav(reroute_trigger="none"),
    ),
    Switch(
        "hazard_check",
        "a particle is in a hazard when its position x_p lies on a hazard cell (eq. 3)",
        "when its position lies within the UGV's radius of a water cell: where the UGV's "
        "body would overlap the water",
        "the UGV drives into water with its side, not its centre: on b16_challenge_relief "
        "the particles passed a pool's corner 0.1 m off, and the UGV drove into it",
        lambda m: m.with_uav(hazard_check="point"),
    ),
    Switch(
        "predicted_path",
        "V_g is the mean position of all particles, period by period",
        "once the particles have split, the mean path of the largest cluster (the branch "
        "the UAV follows)",
        "the mean of two branches runs between them: on b16_fork it stood inside the block "
        "the corridors part round, so Δ_X went unscored while the UGV took the longer branch",
        lambda m: m.with_uav(predicted_path="mean"),
    ),
    Switch(
        "water_on_route",
        "a delivered route is checked for water only through the particles that track it",
        "water the camera maps within the UGV's planner margin (radius plus clearance, and "
        "half a cell) of the waypoints it holds calls a meeting at once, with a route planned "
        "round it",
        "a route planned before a pool's corner was mapped can pass it nearer than the UGV "
        "keeps to a line: on env20 the particles passed 0.21 m from the corner's cells dry, "
        "and the UGV, 6 cm off their line, drove into it",
        lambda m: m.with_uav(water_on_route="particles"),
    ),
    Switch(
        "unknown_terrain",
        "the UAV plans through every unknown cell as plain floor",
        "an unknown cell costs at least the worst mapped 1/C_t within 0.5 m",
        "mud goes on past its mapped edge: on b16_dead_end the camera could not see the strip "
        "between a wall and the mud beyond it, and the route handed over ran along that "
        "strip, through the mud, instead of round the clear side",
        lambda m: m.with_uav(unknown_terrain="floor"),
    ),
    Switch(
        "unknown_wall",
        "the UAV plans round a wall's mapped end through the unknown as plain floor",
        "a mapped wall with floor seen beside it is carried 1 m on into the unknown, at "
        "10 m of floor per m, on the routes the UAV checks and hands over",
        "on b60_maze each meeting moved the route round the wall's mapped end a few metres "
        "on along a 37 m wall",
        lambda m: m.with_uav(unknown_wall="floor"),
    ),
    Switch(
        "particle_waypoints",
        "the particles, copies of the UGV, pass a waypoint within the UGV's tolerance of it",
        "also on reaching the end of their route to it, the nearest passable cell, when the "
        "waypoint lies inside an obstacle's inflation",
        "their descent ends at that cell, where the UGV creeps on: on b60_maze the particles "
        "stood at a waypoint on a wall's face and the prediction froze",
        lambda m: m.with_uav(particle_waypoints="near"),
    ),
    Switch(
        "search_exhausted",
        "the UAV flies to the rendezvous point (Algorithm 1); the paper gives no rule for a "
        "UGV it does not find there, and the UAV stays over the last meeting",
        "having searched the prediction back to the last meeting, it predicts again as if "
        "the UGV had dropped (or kept) the handed waypoints and searches along that",
        "on b60_fork_clutter seed 0, walls carried on, the UAV lost the UGV and hovered over "
        "the last meeting while the UGV drove on alone: 258.8 s against UGV Alone's 248.5 s",
        lambda m: m.with_uav(search_exhausted="hover"),
    ),
    Switch(
        "handover_way",
        "the UAV hands over the best route it has found (X*, refined by MPPI)",
        "the best route through the first turn of the way the UGV was predicted to go on, "
        "when that costs at most δ_X × cruise more",
        "on b60_maze seed 4 the best route went round the south end of a wall mapped 5 m "
        "long; later meetings moved that end south while the gap was at the north end",
        lambda m: m.with_uav(handover_way="best"),
    ),
    Switch(
        "ideal_plan",
        "T*_f: one A* plan on the full map",
        "four plans (two clearances, two terrain reaches), each rehearsed, the fastest dry one",
        "full knowledge includes the dynamics; a single cautious plan was slower than UGV "
        "Alone on env13, so it was no lower bound",
        _single_ideal_plan,
    ),
)
SWITCH_NAMES = tuple(s.name for s in SWITCHES)


LAB_CRUISE = 0.25  # m/s: half the simulations' 0.5, as the lab arenas are half their size
LAB_DELTA_T = 1.0  # m, δ_t: likewise half the simulations' 2 m


def _lab(method: Method) -> Method:
    """The paper's lab experiments (Sec. VI-B): LiDAR 1 m, UAV sensing 1.6 m, UAV 4 × UGV.

    The paper gives no lab speed; Fig. 7 (the blockage seen at 12 s, the trigger at
    22.5 s) rules out the simulations' 0.5 m/s on a lab floor, so the UGV cruises at
    LAB_CRUISE, and the event trigger's δ_t scales with the arena.
    """
    method = _ugv(method, cruise_speed=LAB_CRUISE)
    mission = method.mission
    lidar = dataclasses.replace(mission.lidar, max_range=1.0)
    mission = dataclasses.replace(mission, lidar=lidar)
    proposed = method.proposed
    prediction = dataclasses.replace(
        proposed.prediction, lidar=dataclasses.replace(proposed.prediction.lidar, max_range=1.0)
    )
    proposed = dataclasses.replace(proposed, prediction=prediction)
    method = dataclasses.replace(method, mission=mission, proposed=proposed)
    uav = method.proposed.uav
    camera = dataclasses.replace(uav.camera, radius=1.6)
    trigger = dataclasses.replace(uav.trigger, delta_t=LAB_DELTA_T)
    return method.with_uav(camera=camera, speed=4.0 * mission.ugv.cruise_speed, trigger=trigger)


def _paper(method: Method) -> Method:
    for switch in SWITCHES:
        method = switch.to_paper(method)
    return method


PROFILES = {
    "default": "our method",
    "paper": "the paper's definitions wherever it gives one",
    "lab": "the paper's method with its lab experiments' parameters",
}
DEFAULT_PROFILE = "default"


@dataclasses.dataclass(frozen=True)
class Resolved:
    """A profile's name, the switches flipped to the paper's beyond it, and its method."""

    profile: str
    paper_switches: tuple[str, ...]
    method: Method
    uav_settings: tuple[tuple[str, str], ...] = ()  # (name, value as given), in given order

    @property
    def label(self) -> str:
        """The profile's name, with the switches flipped and the UAV parameters set beyond
        it: ``default+paper:replay``, ``default+uav:unknown_wall_faces=seen``."""
        label = self.profile
        if self.paper_switches:
            label += f"+paper:{','.join(self.paper_switches)}"
        if self.uav_settings:
            label += "+uav:" + ",".join(f"{name}={text}" for name, text in self.uav_settings)
        return label

    def switches(self) -> dict[str, str]:
        """Each switch's setting, "ours" or "paper"."""
        paper = set(self.paper_switches) | (
            set(SWITCH_NAMES) if self.profile != "default" else set()
        )
        return {name: "paper" if name in paper else "ours" for name in SWITCH_NAMES}


def resolve(
    profile: str = DEFAULT_PROFILE,
    paper_switches: Sequence[str] = (),
    mission: MissionConfig | None = None,
    uav_settings: Sequence[tuple[str, str]] = (),
) -> Resolved:
    """The method of ``profile`` with ``paper_switches`` flipped to the paper's choice.

    ``mission``: a MissionConfig to start from instead of the default one (faults,
    timeouts); the profile's changes are made on it. ``uav_settings``: (name, value)
    pairs of :class:`~sos_mj.agents.uav.UavParams` fields, each value as text, set last
    (on Proposed's and UAV Explore's UAV). ValueError (one line) for an unknown profile,
    switch or UAV parameter, or a value the parameter does not take.
    """
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r} (choose from {', '.join(PROFILES)})")
    unknown = [s for s in paper_switches if s not in SWITCH_NAMES]
    if unknown:
        raise ValueError(f"unknown switch {unknown[0]!r} (choose from {', '.join(SWITCH_NAMES)})")
    base = Method() if mission is None else Method(mission=mission)
    method = _apply_profile(profile, base)
    for switch in SWITCHES:
        if switch.name in paper_switches:
            method = switch.to_paper(method)
    settings = tuple((str(name), str(text)) for name, text in uav_settings)
    if settings:
        method = method.with_uav(**uav_changes(method.proposed.uav, settings))
    flipped = tuple(s for s in SWITCH_NAMES if s in paper_switches)
    return Resolved(profile, flipped, method, settings)


def uav_changes(params, settings: Sequence[tuple[str, str]]) -> dict:
    """``settings`` ((name, text) pairs) as changes to the UAV parameters ``params``, each
    text read as its field's type; a dotted name sets a field of a nested parameter set
    (``trigger.delta_x``: δ_X, ``camera.radius``: R_a), and settings of one set add up.
    ValueError (one line) for a name ``params`` lacks, a nested set named without a field,
    or a text that is not its type. The fields' own checks (a switch's two settings, a
    positive speed) run when the changes are made."""
    changed = params
    names = []
    for name, text in settings:
        changed = _with_setting(changed, name.split("."), name, text)
        names.append(name.split(".")[0])
    return {name: getattr(changed, name) for name in dict.fromkeys(names)}


def _with_setting(params, path: list[str], name: str, text: str):
    """``params`` (a frozen dataclass) with the field at ``path`` set from ``text``."""
    fields = [f.name for f in dataclasses.fields(params) if f.init]
    head = path[0]
    if head not in fields:
        within = name[: -len(".".join(path))]
        choices = ", ".join(within + f for f in fields)
        raise ValueError(f"unknown UAV parameter {name!r} (choose from {choices})")
    current = getattr(params, head)
    if len(path) > 1:
        if not dataclasses.is_dataclass(current):
            raise ValueError(f"UAV parameter {name!r}: {head!r} has no fields")
        value = _with_setting(current, path[1:], name, text)
    elif dataclasses.is_dataclass(current):
        first = f"{name}.{dataclasses.fields(current)[0].name}"
        raise ValueError(f"UAV parameter {name!r} is a set: name one of its fields ({first})")
    else:
        value = _scalar(typing.get_type_hints(type(params))[head], name, text)
    try:
        return dataclasses.replace(params, **{head: value})
    except ValueError as err:  # the set's own check of the new value
        raise ValueError(f"UAV parameter {name!r}: {err}") from None


def _scalar(kind, name: str, text: str):
    """``text`` as a value of the type ``kind`` (bool, int, float or str); ValueError (one
    line) otherwise."""
    if kind is bool:
        if text.lower() not in ("true", "false"):
            raise ValueError(f"UAV parameter {name!r} is true or false, got {text!r}")
        return text.lower() == "true"
    if kind in (int, float):
        try:
            value = kind(text)
        except ValueError:
            raise ValueError(f"UAV parameter {name!r} is a number, got {text!r}") from None
        if not math.isfinite(value):
            raise ValueError(f"UAV parameter {name!r} must be finite, got {text!r}")
        return value
    if kind is str:
        return text
    raise ValueError(f"UAV parameter {name!r} is not a number, a flag or a word: it cannot be set")


def _apply_profile(profile: str, base: Method) -> Method:
    if profile == "paper":
        return _paper(base)
    if profile == "lab":
        return _lab(_paper(base))
    return base


def rebuild(config: dict) -> tuple[MissionConfig, Strategy]:
    """The MissionConfig and the strategy a mission JSON's ``config`` records."""
    method = Method(mission=_from_json(MissionConfig, config["mission"]))
    name = config["strategy"]
    field = _PARAMS_FIELD.get(name)
    if field is not None:
        params = _from_json(type(getattr(method, field)), config.get("strategy_params") or {})
        method = dataclasses.replace(method, **{field: params})
    return method.mission, method.strategy(name)


def _from_json(kind, values):
    """``values`` (JSON: dicts and lists) as the type ``kind`` (a dataclass, tuple, ...)."""
    if dataclasses.is_dataclass(kind):
        hints = typing.get_type_hints(kind)
        known = {f.name for f in dataclasses.fields(kind) if f.init}
        return kind(**{k: _from_json(hints[k], v) for k, v in values.items() if k in known})
    origin = typing.get_origin(kind)
    if origin is tuple:
        inner = typing.get_args(kind)
        if len(inner) == 2 and inner[1] is Ellipsis:
            return tuple(_from_json(inner[0], v) for v in values)
        return tuple(_from_json(t, v) for t, v in zip(inner, values, strict=True))
    if origin in (typing.Union, types.UnionType):
        options = [t for t in typing.get_args(kind) if t is not type(None)]
        return None if values is None else _from_json(options[0], values)
    return values


def switch_table() -> str:
    """The README's table of the switches (Markdown), one row each: name, paper, ours, why."""
    lines = ["| switch | the paper | ours (default) | why |", "|---|---|---|---|"]
    lines += [f"| `{s.name}` | {s.paper} | {s.ours} | {s.why} |" for s in SWITCHES]
    return "\n".join(lines)
