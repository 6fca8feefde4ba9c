"""The UAV agent's state bookkeeping, with stand-ins for its body and its particles."""

import numpy as np
import pytest

from sos_mj.agents.messages import StateReport
from sos_mj.agents.uav import Fork, MissionBrief, Phase, UavAgent, UavMap, UavParams
from sos_mj.agents.uav_decisions import particles_in_hazard, water_near_route
from sos_mj.agents.ugv import UgvParams
from sos_mj.mapping.grid import OCCUPIED, Terrain
from sos_mj.planning.clusters import cluster_particles
from sos_mj.planning.grid import GridSpec
from sos_mj.planning.rendezvous import Rendezvous
from sos_mj.planning.triggers import TriggerParams
from sos_mj.scenario.semantics import ScenarioInfo

SPEC = GridSpec(origin=(-2.0, -1.0), res=0.1, shape=(20, 40))


class Particles:
    """Four particles standing still at the start; counts the replays asked of it."""

    waypoints = handed = None
    supposes_dropped = False

    def __init__(self):
        self.history, self.times, self.replays = [np.zeros((4, 2))], [0.0], 0
        self.stalled = False  # every particle stands in a newly mapped obstacle

    def set_belief(self, occupied, ct):
        return np.zeros(occupied.shape, dtype=bool)

    def reseed(self, *args, **kwargs):
        pass

    def replay(self, until):
        self.replays += 1
        self.stalled = False

    def all_stalled(self):
        return self.stalled

    def stacked_history(self):
        return np.stack(self.history)

    def trajectory(self):
        """V_g (T, 2) m and its times (T,) s: the particles' mean, period by period."""
        return self.stacked_history().mean(axis=1), np.asarray(self.times)


def brief() -> MissionBrief:
    info = ScenarioInfo(name="a", bounds=(-2.0, 2.0, -1.0, 1.0), start=(-1.5, 0, 0), goal=(1.5, 0))
    return MissionBrief(info, SPEC, UgvParams(), 10.0, 0.2, 1.0)


def agent(params: UavParams | None = None) -> UavAgent:
    report = StateReport("ugv", 0.0, np.zeros(11), np.zeros(10), np.zeros(2), np.zeros((0, 2)),
                         np.zeros(SPEC.shape, dtype=bool))  # fmt: skip
    params = params or UavParams()
    return UavAgent(brief(), params, None, Particles(), None, None, lambda *a: None, {}, report)


def test_a_replay_forgets_the_hazard_and_the_fork_of_the_prediction_it_replaced():
    """Their x_c belonged to the old prediction: the new one is checked afresh."""
    uav = agent()
    uav.phase, uav.fork, uav.checkpoint = Phase.CHECK_ROUTE, Fork.SPLIT, np.array([0.5, 0.5])
    uav._forget_trouble()
    assert uav.phase is Phase.FOLLOW and uav.fork is Fork.NONE


def test_a_prediction_whose_every_particle_stalled_is_made_again_at_once():
    """No stalled particle moves again before a reseed: left alone, the UAV would follow a
    prediction that stands still while the UGV drives on."""
    uav = agent()
    uav._predict_again_if_due()
    assert uav.predictor.replays == 0
    uav.predictor.stalled = True
    uav._predict_again_if_due()
    assert uav.predictor.replays == 1
    uav._predict_again_if_due()
    assert uav.predictor.replays == 1  # the replay moved them on


def test_a_replay_leaves_a_meeting_under_way_alone():
    uav = agent()
    uav.phase = Phase.RENDEZVOUS
    uav._forget_trouble()
    assert uav.phase is Phase.RENDEZVOUS


class Driving(Particles):
    """Four particles driving east 0.1 m a period from x = -1.5."""

    def __init__(self):
        super().__init__()
        self.history = [np.full((4, 2), [-1.5, 0.0])]

    @property
    def front(self):
        return self.history[-1].mean(axis=0)

    def poses(self):
        return np.column_stack([self.history[-1], np.zeros(4)])

    def step(self):
        self.history.append(self.history[-1] + [0.1, 0.0])
        self.times.append(self.times[-1] + 0.1)


class Hovering:
    def position(self):
        return np.array([-1.5, 0.0, 1.0])


def advanced_to(particle_advance: str) -> float:
    """x of the particles' front after one cycle, the UAV having seen only x < -1.0."""
    uav = agent()
    uav.p = UavParams(particle_advance=particle_advance)
    uav.body, uav.predictor = Hovering(), Driving()
    xs = SPEC.cell_to_world(np.argwhere(np.ones(SPEC.shape, bool)))[:, 0]
    uav.map.observed[:] = (xs < -1.0).reshape(SPEC.shape)
    uav._extend()
    return float(uav.predictor.front[0])


def test_particles_advance_only_over_seen_ground_unless_the_papers_rule_is_chosen():
    """ "seen": stop while the next half metre is unmapped; "range" (paper): on to R_a."""
    assert advanced_to("seen") < -1.0 - 0.5 + 1e-9
    assert advanced_to("range") > -1.5 + 0.3  # periods_per_cycle periods, R_a not reached


def turn_off_asks(parts_at: float, reroute_trigger: str = "parting") -> list:
    """The meetings asked when X* parts from a prediction running east from x_r = (-1.5, 0)
    ``parts_at`` m past x_r (δ_t = 2 m, δ_c = 1 m: parted when 0.5 m off)."""
    uav = agent()
    uav.p = UavParams(reroute_trigger=reroute_trigger)
    uav.rendezvous = Rendezvous(np.array([-1.5, 0.0]), 0, 1.0, 1.0, True)
    asked = []
    uav._prepare = lambda why, meet_at=None: asked.append((why, meet_at))
    predicted = np.array([[-1.5, 0.0], [1.5, 0.0]])
    bend = -1.5 + parts_at - 0.5  # X* bends north 45° here, so it is 0.5 m off at parts_at
    optimal = np.array([[-1.5, 0.0], [bend, 0.0], [bend + 1.0, 1.0]])
    uav._at_turn_off(predicted, optimal)
    return asked


def test_a_reroute_meeting_is_asked_before_the_ugv_passes_the_turn_off():
    """x_r within δ_t of where X* leaves X̂: meet now, ahead of the turn-off, not at Δ_X's
    peak (env06: met in the deep mud past the turn-off onto the firm band)."""
    ((why, meet_at),) = turn_off_asks(1.5)
    assert why == "event trigger (turn-off)"
    assert np.linalg.norm(meet_at - [-1.5, 0.0]) < 2.0 and meet_at[1] > 0.5 - 0.05
    assert turn_off_asks(2.5) == []  # the turn-off is more than δ_t ahead: wait
    assert turn_off_asks(1.5, "none") == []  # the paper: the self trigger alone


def test_ground_behind_a_mapped_wall_does_not_hold_the_particles_back():
    """The camera above the particles may never see the ground just behind a wall's top:
    a cell ahead past a mapped obstacle is not waited for (arena30x20_pond seed 1)."""
    uav = agent()
    uav.body, uav.predictor = Hovering(), Driving()
    xs = SPEC.cell_to_world(np.argwhere(np.ones(SPEC.shape, bool)))[:, 0].reshape(SPEC.shape)
    uav.map.observed[:] = xs < -1.2  # seen up to the wall, not behind it
    assert not uav._ahead_is_seen()  # particles at x = -1.5, 0.5 m ahead unseen
    wall = (xs > -1.3) & (xs < -1.2)
    uav.map.observed[wall] = True
    uav.map.occupancy[wall] = OCCUPIED  # a wall 0.2 m ahead, mapped
    assert uav._ahead_is_seen()


def hazard_at(y: float, hazard_check: str) -> bool:
    """Whether a particle at (-0.75, y) is in water by the UAV's map: a pool over
    y ∈ [0.1, 0.5], x ∈ [-1, -0.5] (its cells' centres at y = 0.15 … 0.45)."""
    uav = agent()
    uav.p = UavParams(hazard_check=hazard_check)
    centres = SPEC.cell_to_world(np.argwhere(np.ones(SPEC.shape, bool))).reshape(*SPEC.shape, 2)
    x, yy = centres[..., 0], centres[..., 1]
    uav.map.water[:] = (x > -1.0) & (x < -0.5) & (yy > 0.1) & (yy < 0.5)
    return bool(particles_in_hazard(np.array([[-0.75, y]]), uav._hazard(), SPEC)[0])


def test_a_particle_whose_side_would_be_in_the_water_is_in_a_hazard():
    """The UGV enters water with its body (0.113 m half-width): a particle 0.08 m from a
    pool's edge is in it; eq. 3's position test ("point", the paper's) says it is not
    (b16_challenge_relief: the particles passed a pool's corner, the UGV drove into it)."""
    assert hazard_at(0.02, "body") and not hazard_at(0.02, "point")
    assert not hazard_at(-0.3, "body")  # 0.4 m off: dry either way
    assert hazard_at(0.2, "point") and hazard_at(0.2, "body")  # in the pool


def predicted_y(predicted_path: str) -> float:
    """y of V_g's end after four particles part round a block: three north, one south."""
    uav = agent()
    uav.p = UavParams(predicted_path=predicted_path)
    parted = np.array([[0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [0.0, -1.0]])
    uav.predictor.history = [np.zeros((4, 2)), parted]
    uav.predictor.times = [0.0, 0.1]
    uav.predictor.trajectory = lambda: (np.array([h.mean(axis=0) for h in uav.predictor.history]),
                                        np.array(uav.predictor.times))  # fmt: skip
    labels = cluster_particles(parted, uav.p.delta_c)
    xy, t = uav._predicted_path(labels)
    assert xy.shape == (2, 2) and t.shape == (2,)
    return float(xy[-1, 1])


def test_after_a_split_the_predicted_path_is_the_largest_branch_not_the_mean():
    """The mean of two branches lies between them, inside what they part round (b16_fork);
    the paper's V_g ("mean") is that mean."""
    assert predicted_y("branch") == 1.0
    assert predicted_y("mean") == 0.5


def meetings_for_water_at(y: float, water_on_route: str = "meet", seen: bool = False) -> list:
    """The meetings asked when the camera maps a pool's edge at y (x ∈ [0.5, 0.8]) while the
    UGV, at x = -1.5, holds waypoints due east along y = 0 (its margin: 0.25 + 0.05 m)."""
    uav = agent()
    uav.p = UavParams(water_on_route=water_on_route)
    uav.predictor.waypoints = np.array([[1.5, 0.0]])
    uav.predictor.history = [np.full((4, 2), [-1.5, 0.0])]
    uav.predictor.trajectory = lambda: (np.array([[-1.5, 0.0]]), np.array([0.0]))
    asked = []
    uav._prepare = lambda why, check=True, meet_at=None: asked.append((why, check))
    centres = SPEC.cell_to_world(np.argwhere(np.ones(SPEC.shape, bool))).reshape(*SPEC.shape, 2)
    x, yy = centres[..., 0], centres[..., 1]
    uav.map.water[:] = (x > 0.5) & (x < 0.8) & (np.abs(yy - y) < 0.01)
    if seen:
        uav._check_route_for_water()  # mapped before: weighed already
        asked.clear()
    uav._check_route_for_water()
    return asked


def test_water_mapped_by_the_waypoints_calls_a_meeting_at_once():
    """A route handed over before a pool's corner was mapped may pass it nearer than any
    planner keeps (env20: 0.21 m); the particles can pass it dry where the UGV does not."""
    assert meetings_for_water_at(0.25) == [("event trigger (water by the route)", False)]
    assert meetings_for_water_at(-0.25) == [("event trigger (water by the route)", False)]
    assert meetings_for_water_at(0.35) == []  # outside the margin: the particles judge it
    assert meetings_for_water_at(0.25, seen=True) == []  # only newly mapped water counts
    assert meetings_for_water_at(0.25, "particles") == []  # the paper: particles alone


def test_water_behind_the_ugv_calls_no_meeting():
    uav = agent()
    uav.predictor.waypoints = np.array([[1.5, 0.0]])
    uav.predictor.history = [np.full((4, 2), [-1.5, 0.0])]
    uav.predictor.trajectory = lambda: (np.array([[1.0, 0.0]]), np.array([0.0]))  # at x = 1
    asked = []
    uav._prepare = lambda why, check=True, meet_at=None: asked.append(why)
    centres = SPEC.cell_to_world(np.argwhere(np.ones(SPEC.shape, bool))).reshape(*SPEC.shape, 2)
    uav.map.water[:] = (np.abs(centres[..., 0]) < 0.2) & (np.abs(centres[..., 1] - 0.15) < 0.01)
    uav._check_route_for_water()
    assert asked == []


class Predicted(Particles):
    """V_g: x from -1.5 to 1.5 m along y = 0 over 3 s, 0.1 s a point."""

    def trajectory(self):
        t = np.arange(31) * 0.1
        return np.column_stack([-1.5 + t, np.zeros_like(t)]), t


class Searching:
    """A body that reaches every point it is sent to; sees the UGV when it is within 1 m."""

    def __init__(self, at, ugv):
        self.at, self.ugv, self.sent = np.asarray(at, float), np.asarray(ugv, float), []

    def position(self):
        return np.array([*self.at, 3.0])

    def sight_ugv(self):
        return self.ugv if np.linalg.norm(self.ugv - self.at) <= 1.0 else None

    def fly(self, xy):
        self.sent.append(np.asarray(xy, float))
        self.at = self.sent[-1]


def test_a_ugv_not_where_it_is_predicted_is_searched_for_back_along_its_predicted_path():
    """The UGV crawls in mud behind its prediction: the UAV goes back along V_g until it
    sees it, then flies at it, and never searches past V_g's start."""
    uav = agent()
    uav.predictor, uav.time, uav.phase = Predicted(), 5.0, Phase.RENDEZVOUS
    uav.body = Searching(at=(1.5, 0.0), ugv=(-0.6, 0.05))
    for _ in range(8):
        uav._fly_to_meet(None)
    xs = [xy[0] for xy in uav.body.sent]
    assert xs[0] < 1.5 and np.all(np.diff(xs[: xs.index(min(xs)) + 1]) < 0)  # back along V_g
    np.testing.assert_allclose(uav.body.sent[-1], (-0.6, 0.05))  # then at the UGV it saw
    lost = agent()
    lost.predictor, lost.time, lost.phase = Predicted(), 5.0, Phase.RENDEZVOUS
    lost.body = Searching(at=(1.5, 0.0), ugv=(5.0, 5.0))
    for _ in range(20):
        lost._fly_to_meet(None)
    np.testing.assert_allclose(lost.body.sent[-1], (-1.5, 0.0))  # V_g's start at most


def test_a_ugv_seen_where_it_is_predicted_is_met_there():
    uav = agent()
    uav.predictor, uav.time, uav.phase = Predicted(), 5.0, Phase.RENDEZVOUS
    uav.body = Searching(at=(0.0, 0.0), ugv=(5.0, 5.0))
    uav._fly_to_meet(None)
    np.testing.assert_allclose(uav.body.sent[-1], (1.5, 0.0))  # V_g now: its last point
    assert uav._lag == 0.0


SOUTH_OF_THE_WALL, NORTH_OF_THE_WALL = (-1.0, -0.6), (-1.0, 0.6)


def map_a_wall_into_the_unknown(uav_map: UavMap) -> None:
    """A wall mapped along y = 0 from x = -1.5 up to x = 0, where the mapped ground (x < 0)
    ends."""
    cells = np.argwhere(np.ones(SPEC.shape, bool))
    xy = SPEC.cell_to_world(cells)
    seen = xy[:, 0] < 0.0
    wall = seen & (np.abs(xy[:, 1] - 0.05) < 0.01) & (xy[:, 0] > -1.5)
    uav_map.map.integrate_classes(cells[seen & ~wall], [Terrain.FREE] * (seen & ~wall).sum())
    uav_map.map.integrate_classes(cells[wall], [Terrain.OBSTACLE] * wall.sum())


def route_past_a_wall_end(unknown_wall: str) -> tuple[np.ndarray, float]:
    """The UAV's route from south of the wall of :func:`map_a_wall_into_the_unknown` to
    north of it."""
    uav_map = UavMap(brief(), UavParams(unknown_wall=unknown_wall, unknown_wall_reach=1.0))
    map_a_wall_into_the_unknown(uav_map)
    route = uav_map.route(SOUTH_OF_THE_WALL, NORTH_OF_THE_WALL)
    assert route is not None
    return route


def test_a_wall_mapped_into_the_unknown_is_planned_round_as_if_it_went_on():
    """The paper's plan turns round a wall's mapped end; with "continues" the route keeps
    clear of the wall's line carried on for the reach (1 m) into the unknown."""
    floor, floor_cost = route_past_a_wall_end("floor")
    on, on_cost = route_past_a_wall_end("continues")

    def crossing(route):  # where the route crosses the wall's line y = 0.05
        i = np.flatnonzero(np.diff(np.sign(route[:, 1] - 0.05)))[0]
        a, b = route[i], route[i + 1]
        return a[0] + (b[0] - a[0]) * (0.05 - a[1]) / (b[1] - a[1])

    assert 0.0 < crossing(floor) < 1.0 <= crossing(on)
    assert on_cost > floor_cost


@pytest.mark.parametrize("scope", ["all", "handover", "fork"])
def test_the_walls_carried_on_price_the_triggers_unless_the_scope_is_handover(scope):
    """Δ_X (to the front, eq. 13) of a prediction that costs 4 m from south of the wall to
    north of it: X* round the wall's end is priced with the walls carried on ("all",
    "fork") or through the unknown as floor ("handover"); the route handed over keeps them
    either way."""
    params = UavParams(
        unknown_wall="continues", unknown_wall_reach=1.0, delta_x_to="front",
        unknown_wall_scope=scope,
    )  # fmt: skip
    uav = agent(params)
    map_a_wall_into_the_unknown(uav.world_map)
    dx = uav._delta_x(4.0, 0.0, 0.0, SOUTH_OF_THE_WALL, NORTH_OF_THE_WALL)
    judged = route_past_a_wall_end("floor" if scope == "handover" else "continues")[1]
    assert dx == pytest.approx((4.0 - judged) / UgvParams().cruise_speed)
    handed = uav.world_map.route(SOUTH_OF_THE_WALL, NORTH_OF_THE_WALL)
    np.testing.assert_array_equal(handed[0], route_past_a_wall_end("continues")[0])


def weighed_gain(scope: str) -> float:
    """ΔX (s) a fork's weighing finds for two particles that part at x_r = (-1.5, 0.6) and
    drive east past the wall's mapped end, one north of its line and one ending 0.2 m
    south of it, as its log line gives it."""
    params = UavParams(
        unknown_wall="continues", unknown_wall_reach=1.0, unknown_wall_scope=scope,
        trigger=TriggerParams(delta_x=1e9),  # weighed harmless, so the gain is logged
    )  # fmt: skip
    uav = agent(params)
    map_a_wall_into_the_unknown(uav.world_map)
    steps = np.linspace(0.0, 1.0, 6)[:, None]
    north = (-1.5, 0.6) + steps * ((0.5, 0.6) - np.array([-1.5, 0.6]))
    south = (-1.5, 0.6) + steps * ((0.5, -0.15) - np.array([-1.5, 0.6]))
    uav.predictor.history = list(np.stack([north, south], axis=1))
    uav.rendezvous = Rendezvous(np.array([-1.5, 0.6]), 0, 0.0, 0.0, True)
    logged = []
    uav._log = lambda kind, detail: logged.append(detail)
    # X* as Δ_X priced it: the weighing must price it again itself where it differs
    best = uav.world_map.route(uav.rendezvous.point, uav.goal, walls=scope != "handover")
    uav._weigh_fork(np.linspace(0.0, 0.5, 6), np.array([0, 1]), best)
    (line,) = logged
    return float(line.split("ΔX = ")[1].split(" s")[0])


def test_a_forks_weighing_prices_the_unknown_as_floor_unless_the_scope_is_all():
    """The southern branch ends within the planning inflation of the wall's line carried on
    past its mapped end: with the walls ("all") its way on to x_d starts in ground priced
    as wall; priced as floor ("fork", "handover") both branches are as good as X*."""
    gains = {scope: weighed_gain(scope) for scope in ("all", "fork", "handover")}
    assert gains["fork"] == gains["handover"]
    assert gains["all"] > gains["fork"]


def water_cell_at(y: float) -> tuple[int, int]:
    """The cell [iy, ix] holding (0.05, y) m."""
    return int(SPEC.world_to_cell(np.array([0.0, y]))[0]), 20


def report_at_start() -> StateReport:
    """The UGV's report at 1 s from the start (-1.5, 0), facing east, with no map of its own."""
    qpos = np.r_[-1.5, 0.0, 0.0, 1.0, np.zeros(7)]
    no_map = np.zeros(SPEC.shape, dtype=bool)
    return StateReport("ugv", 1.0, qpos, np.zeros(10), np.zeros(2), np.zeros((0, 2)), no_map)


def resent_after_water_at(y: float) -> tuple[np.ndarray, list]:
    """Waypoints lost on the radio, a detour north through (0, 0.6), are sent again after a
    cell of water is mapped at (0, y): what goes out, and what the UAV logged."""
    uav = agent()
    sent, logged = [], []
    uav._send = lambda message: sent.append(message.waypoints) or True
    uav._log = lambda kind, detail: logged.append(kind)
    uav._refine = lambda report, route: route  # MPPI stands aside: the plan is sent as it is
    uav.phase = Phase.RESEND
    uav._refined = np.array([[0.0, 0.6], [1.5, 0.0]])
    uav._refined_on = uav.map.water.copy()
    uav.map.water[water_cell_at(y)] = True
    uav._meet(report_at_start())
    assert len(sent) == 1 and uav.phase is Phase.FOLLOW
    return sent[0], logged


def test_waypoints_sent_again_are_planned_again_when_water_was_mapped_by_them():
    """The water check on the UGV's route waits while a meeting is under way, so waypoints
    planned before a pool was mapped are checked against it before they go out again."""
    kept, logged = resent_after_water_at(-0.6)  # far from the detour: sent as they were
    np.testing.assert_array_equal(kept, [[0.0, 0.6], [1.5, 0.0]])
    assert "event_trigger" not in logged
    planned, logged = resent_after_water_at(0.55)  # by the detour's corner: planned again
    assert "event_trigger" in logged
    np.testing.assert_allclose(planned[-1], (1.5, 0.0))
    wet = SPEC.cell_to_world(np.array([water_cell_at(0.55)]))
    route = np.vstack([[-1.5, 0.0], planned])
    assert len(water_near_route(wet, route, UgvParams().inflate + 0.05)) == 0


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("speed", 0.0, "speed must be positive"),
        ("horizon", float("inf"), "horizon must be positive"),
        ("compare_every", 0, "compare_every must be at least 1"),
        ("unknown_wall_reach", -0.1, "unknown_wall_reach must be at least 0"),
        ("clearance", float("nan"), "clearance must be at least 0"),
        ("camera_backend", "film", "camera_backend must be one of render, ray"),
    ],
)
def test_uav_params_refuse_values_that_would_fail_mid_mission(field, value, match):
    with pytest.raises(ValueError, match=match):
        UavParams(**{field: value})


class Searched(Particles):
    """V_g from the last meeting at (-1.5, 0) east to (-0.5, 0), handed waypoints or not."""

    def __init__(self, handed: bool):
        super().__init__()
        self.waypoints = np.array([[1.5, 0.0]]) if handed else None
        self.handed = self.waypoints

    def trajectory(self):
        return np.array([[-1.5, 0.0], [-1.0, 0.0], [-0.5, 0.0]]), np.array([0.0, 1.0, 2.0])

    def suppose_dropped(self, dropped):
        self.supposes_dropped = dropped and self.handed is not None
        self.waypoints = None if self.supposes_dropped else self.handed


class OverTheMeeting(Hovering):
    def __init__(self):
        self.flown_to = []

    def sight_ugv(self):
        return None  # the UGV is not in the camera's footprint

    def fly(self, xy):
        self.flown_to.append(np.asarray(xy))


def search_back_to_the_meeting(handed: bool, search_exhausted: str = "suppose") -> UavAgent:
    """The UAV over the last meeting, having searched all of V_g back, UGV not in sight."""
    uav = agent()
    uav.p = UavParams(search_exhausted=search_exhausted)
    uav.body, uav.predictor = OverTheMeeting(), Searched(handed)
    uav.phase, uav.time, uav._lag = Phase.RENDEZVOUS, 3.0, 1.0
    uav._fly_to_meet(None)
    return uav


def test_a_ugv_nowhere_along_its_prediction_is_predicted_with_its_waypoints_dropped():
    """It did not do with the handed waypoints what the particles did: the UAV predicts
    the other way and searches that, instead of hovering over the meeting for good
    (b60_fork_clutter seed 0 with walls carried on 1 m)."""
    uav = search_back_to_the_meeting(handed=True)
    assert uav.predictor.supposes_dropped and uav.predictor.replays == 1
    assert uav._lag == 0.0
    np.testing.assert_allclose(uav.body.flown_to[-1], [-0.5, 0.0])  # V_g's front, now
    uav._lag = 1.0
    uav._fly_to_meet(None)  # not there either: back to supposing it kept them
    assert not uav.predictor.supposes_dropped and uav.predictor.replays == 2


def test_without_handed_waypoints_the_uav_searches_the_same_prediction_again():
    uav = search_back_to_the_meeting(handed=False)
    assert uav.predictor.replays == 0 and not uav.predictor.supposes_dropped
    assert uav._lag == 0.0
    np.testing.assert_allclose(uav.body.flown_to[-1], [-0.5, 0.0])


def test_by_default_the_uav_hovers_over_the_meeting_once_the_search_is_exhausted():
    uav = search_back_to_the_meeting(handed=True, search_exhausted="hover")
    assert uav.predictor.replays == 0 and uav._lag == 1.5
    np.testing.assert_allclose(uav.body.flown_to[-1], [-1.5, 0.0])


class HeadingSouth(Particles):
    """V_g: from the start (-1.5, 0) south-east to (-0.5, -0.5) over 1 s."""

    def trajectory(self):
        t = np.arange(11) * 0.1
        return np.column_stack([-1.5 + t, -0.5 * t]), t


def handed_over(way: str, delta_x: float = 2.0) -> np.ndarray:
    """The waypoints the UAV hands over at a meeting at the start, the map all floor but
    for a wall across x = 0 from y = -0.3 to 0.2 m, its north end the nearer; the UGV
    predicted to head for its south end."""
    uav = agent(UavParams(handover_way=way, trigger=TriggerParams(delta_x=delta_x)))
    cells = np.argwhere(np.ones(SPEC.shape, bool))
    xy = SPEC.cell_to_world(cells)
    wall = (np.abs(xy[:, 0] - 0.05) < 0.01) & (xy[:, 1] > -0.3) & (xy[:, 1] < 0.2)
    uav.world_map.map.integrate_classes(cells[~wall], [Terrain.FREE] * (~wall).sum())
    uav.world_map.map.integrate_classes(cells[wall], [Terrain.OBSTACLE] * wall.sum())
    uav.predictor, uav.phase = HeadingSouth(), Phase.RENDEZVOUS
    sent = []
    uav._send = lambda message: sent.append(message.waypoints) or True
    uav._refine = lambda report, route: route  # MPPI stands aside: the plan is sent as it is
    uav._meet(report_at_start())
    (waypoints,) = sent
    return waypoints


def test_the_route_handed_over_keeps_the_predicted_way_round_unless_the_best_gains_delta_x():
    """Round the wall's north end is a few cm shorter than round its south end, where the
    UGV is predicted to go: "best" hands over the north way, "predicted" the UGV's own, as
    it costs less than δ_X × cruise (1 m) more; with δ_X = 0.01 s (5 mm) the best again."""
    assert handed_over("best")[0][1] > 0.2
    assert handed_over("predicted")[0][1] < -0.3
    assert handed_over("predicted", delta_x=0.01)[0][1] > 0.2
    for way in ("best", "predicted"):
        np.testing.assert_allclose(handed_over(way)[-1], (1.5, 0.0))  # on to the goal
