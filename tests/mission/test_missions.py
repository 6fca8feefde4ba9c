"""Whole missions in MuJoCo: each scenario runs once per module and the tests read the results."""

import dataclasses
import json

import numpy as np
import pytest

from sos_mj.experiments.run import RunError, run_mission, write_json
from sos_mj.mapping.truth import grid_spec_for
from sos_mj.mission.runner import OUTCOMES, MissionConfig, run
from sos_mj.mission.strategies import FixedRoute, Ideal, IdealParams, UgvAlone
from sos_mj.scenario.load import load_scenario
from sos_mj.sensing.lidar import LidarParams
from sos_mj.sim import paths

CRUISE = MissionConfig().ugv.cruise_speed
SHIPPED = sorted(paths.SCENARIOS.glob("*.xml"))
SUITE = sorted((paths.SCENARIOS / "suite").glob("*.xml"))
JSON_KEYS = {
    "scenario", "strategy", "seed", "outcome", "mission_time_s", "path_length_m",
    "hazard_entries", "reroutes", "sim_steps", "wall_time_s", "realtime_factor", "events",
    "radio_loss", "uav_fail_at", "radio", "dropped_deliveries", "replays", "config",
    "ugv_trajectory", "code_version", "library_versions",
}  # fmt: skip

OPEN_FIELD = """<mujoco model="open_field"><worldbody>
  <geom name="floor" type="plane" size="5 2 0.1"/>
  <site name="start" pos="-4 0 0"/><site name="goal" pos="4 0 0"/>
</worldbody></mujoco>"""

# The goal stands in a closed square pen; the UGV can only explore round it.
WALLED_GOAL = """<mujoco model="walled_goal"><worldbody>
  <geom name="floor" type="plane" size="3 2 0.1"/>
  <site name="start" pos="-2.3 0 0"/><site name="goal" pos="1.5 0 0"/>
  <geom name="obstacle_n" type="box" pos="1.5 0.8 0.3" size="0.8 0.1 0.3"/>
  <geom name="obstacle_s" type="box" pos="1.5 -0.8 0.3" size="0.8 0.1 0.3"/>
  <geom name="obstacle_e" type="box" pos="2.2 0 0.3" size="0.1 0.7 0.3"/>
  <geom name="obstacle_w" type="box" pos="0.8 0 0.3" size="0.1 0.7 0.3"/>
</worldbody></mujoco>"""


@pytest.fixture(scope="module")
def inline(tmp_path_factory):
    folder = tmp_path_factory.mktemp("scenarios")

    def write(name: str, xml: str):
        path = folder / f"{name}.xml"
        path.write_text(xml)
        return path

    return write


@pytest.fixture(scope="module")
def open_field(inline):
    return inline("open_field", OPEN_FIELD)


@pytest.fixture(scope="module")
def open_field_run(open_field):
    return run_mission(open_field, "ugv_alone", seed=3)


@pytest.fixture(scope="module")
def fig1():
    path = paths.SCENARIOS / "fig1_blocked.xml"
    return {s: run_mission(path, s, seed=0) for s in ("ugv_alone", "ideal")}


@pytest.fixture(scope="module")
def fig10():
    path = paths.SCENARIOS / "fig10_hazard.xml"
    return {s: run_mission(path, s, seed=0) for s in ("ugv_alone", "ideal")}


@pytest.fixture(scope="module")
def ideal_runs(fig1, fig10):
    """ideal on every shipped scenario, reusing the runs above."""
    runs = {"fig1_blocked.xml": fig1["ideal"], "fig10_hazard.xml": fig10["ideal"]}
    for path in SHIPPED:
        if path.name not in runs:
            runs[path.name] = run_mission(path, "ideal", seed=0)
    return runs


def test_open_field_run_has_no_warning(open_field_run):
    assert not [e for e in open_field_run.events if e.kind == "warning"]


def test_a_mission_warns_of_a_wall_thinner_than_a_map_cell(inline, caplog):
    """A 5 cm sheet across the way is in the physics and the LiDAR but not the truth raster."""
    sheet = OPEN_FIELD.replace(
        "</worldbody>",
        '<geom name="obstacle_sheet" type="box" pos="0.1 1.2 0.3" size="0.025 0.6 0.3"/>'
        "</worldbody>",
    )
    config = dataclasses.replace(MissionConfig(), timeout_s=2.0)
    with caplog.at_level("WARNING", logger="sos_mj.mission.runner"):
        result = run_mission(inline("sheet", sheet), "ugv_alone", seed=0, config=config)
    warnings = [e.detail for e in result.events if e.kind == "warning"]
    assert warnings == [
        "obstacle_sheet holds no centre of the 0.1 m map cells: the ground truth leaves it out"
    ]
    assert "obstacle_sheet" in caplog.text


def test_open_field_goes_straight_within_115_percent_of_cruise_time(open_field_run):
    r = open_field_run
    straight = 8.0 / CRUISE
    assert r.outcome == "reached"
    assert r.mission_time_s <= 1.15 * straight, r.summary()
    assert np.abs(r.trajectory[:, 2]).max() < 0.1  # never strays from the line y = 0


def test_fig1_ugv_alone_enters_the_pocket_turns_back_and_is_slower_than_ideal(fig1):
    alone, ideal = fig1["ugv_alone"], fig1["ideal"]
    assert alone.outcome == "reached" and ideal.outcome == "reached"
    x, y = alone.trajectory[:, 1], alone.trajectory[:, 2]
    # the pocket: walls at x = 1.5 (back) and y = -1.4, 3.4 (sides), open towards x < -2.6
    in_pocket = (x > -2.4) & (x < 1.4) & (y > -1.3) & (y < 3.3)
    deepest = int(np.argmax(np.where(in_pocket, x, -np.inf)))
    assert in_pocket.any() and x[deepest] > 0.0
    assert x[deepest:].min() < -2.6  # came back out of the open end before going round
    assert alone.mission_time_s >= 1.3 * ideal.mission_time_s, (alone.summary(), ideal.summary())


def test_fig10_ugv_alone_drives_into_the_water_and_ideal_goes_round(fig10):
    assert fig10["ugv_alone"].outcome == "hazard"
    assert fig10["ugv_alone"].hazard_entries == 1
    assert fig10["ideal"].outcome == "reached"
    assert fig10["ideal"].hazard_entries == 0


@pytest.mark.parametrize("name", [p.name for p in SHIPPED])
def test_ideal_reaches_every_shipped_scenario_dry(ideal_runs, name):
    r = ideal_runs[name]
    assert r.outcome == "reached" and r.hazard_entries == 0, r.summary()
    assert r.reroutes == 1


def test_ideal_delivers_the_plan_whose_rehearsal_is_fastest_and_repeats_it_exactly(fig1):
    """T*_f is the fastest of the rehearsed plans, and the mission is that rehearsal again."""
    path = paths.SCENARIOS / "fig1_blocked.xml"
    scen, config = load_scenario(path), MissionConfig()
    spec = grid_spec_for(scen.info, config.map_res)
    plans = Ideal().plans_on_truth(scen.info, spec, config)
    assert len(plans) >= 2  # the cautious plan and a closer one differ on fig1
    times = [run(scen, FixedRoute(w), 0, config).mission_time_s for w in plans]
    assert fig1["ideal"].mission_time_s == pytest.approx(min(times), abs=1e-9)
    cautious = run(scen, Ideal(IdealParams(alternatives=())), 0, config)
    assert cautious.mission_time_s == pytest.approx(times[0], abs=1e-9)
    assert fig1["ideal"].mission_time_s <= cautious.mission_time_s


class _Watching:
    """An observer: its presence makes the runner drive the mission itself."""

    def start(self, run) -> None:
        self.steps = 0

    def __call__(self, world) -> None:
        self.steps += 1


def test_the_ideal_mission_taken_from_its_best_rehearsal_is_the_mission_driven_again(fig1):
    """Without an observer the runner hands back the winning rehearsal instead of driving
    it again: the same record, the same events (the mission's own timeout, the note of the
    rehearsals on its plan) and the same trajectory as the mission driven in full."""
    watched = _Watching()
    driven = run_mission(paths.SCENARIOS / "fig1_blocked.xml", "ideal", 0, observer=watched)
    driven = driven.to_json_dict()
    taken = fig1["ideal"].to_json_dict()
    assert watched.steps > 0
    for record in (driven, taken):
        record.pop("wall_time_s"), record.pop("realtime_factor")
    assert taken == driven
    assert "rehearsed" in next(e["detail"] for e in taken["events"] if e["kind"] == "plan")


def test_an_ideal_mission_no_rehearsal_of_which_arrives_is_the_first_plan_driven_again():
    """With no plan reaching x_d in time the mission hands over the first plan; its
    rehearsal, run under the mission's own timeout, is that mission."""
    path, config = paths.SCENARIOS / "fig1_blocked.xml", MissionConfig(timeout_s=5.0)
    driven = run_mission(path, "ideal", 0, config=config, observer=_Watching()).to_json_dict()
    taken = run_mission(path, "ideal", 0, config=config).to_json_dict()
    for record in (driven, taken):
        record.pop("wall_time_s"), record.pop("realtime_factor")
    assert taken == driven and taken["outcome"] == "timeout"
    plan = next(e["detail"] for e in taken["events"] if e["kind"] == "plan")
    assert "no rehearsal reached" in plan


def test_a_rehearsal_cut_off_early_is_the_same_run_until_then(fig1):
    """The cut-off rehearsal drives exactly as the full one: only its end moves."""
    path = paths.SCENARIOS / "fig1_blocked.xml"
    scen, config = load_scenario(path), MissionConfig()
    full = run(scen, UgvAlone(), 0, config)
    cut = run(scen, UgvAlone(), 0, dataclasses.replace(config, timeout_s=10.0))
    assert cut.outcome == "timeout" and cut.mission_time_s == pytest.approx(10.0)
    n = len(cut.trajectory)
    np.testing.assert_array_equal(cut.trajectory, full.trajectory[:n])


@pytest.mark.slow
@pytest.mark.parametrize("path", SUITE, ids=[p.name for p in SUITE])
def test_ideal_reaches_every_suite_scenario_dry(path):
    r = run_mission(path, "ideal", seed=0)
    assert r.outcome == "reached" and r.hazard_entries == 0, r.summary()


def test_walled_in_goal_ends_unreachable_quickly(inline):
    r = run_mission(inline("walled_goal", WALLED_GOAL), "ugv_alone", seed=0)
    assert r.outcome == "unreachable", r.summary()
    assert r.wall_time_s < 20.0
    # the ground-truth planner knows at once
    r = run_mission(inline("walled_goal", WALLED_GOAL), "ideal", seed=0)
    assert r.outcome == "unreachable" and r.mission_time_s == 0.0


def test_same_seed_same_json_apart_from_wall_time(open_field, open_field_run):
    again = run_mission(open_field, "ugv_alone", seed=3)
    a, b = open_field_run.to_json_dict(), again.to_json_dict()
    for d in (a, b):
        del d["wall_time_s"], d["realtime_factor"]
    assert a == b


def test_json_has_the_documented_keys(open_field_run, tmp_path):
    out = write_json(open_field_run, tmp_path / "run.json")
    data = json.loads(out.read_text())
    assert set(data) == JSON_KEYS
    assert data["outcome"] in OUTCOMES and data["strategy"] == "ugv_alone" and data["seed"] == 3
    assert data["sim_steps"] == round(data["mission_time_s"] / 0.002)
    assert data["events"][0]["kind"] == "start" and data["events"][-1]["kind"] == "end"
    assert {"t", "kind", "detail"} == set(data["events"][0])
    assert open_field_run.realtime_factor > 1.0
    assert "reached" in open_field_run.summary()


def test_the_json_ugv_trajectory_is_the_path_driven_once_per_control_cycle(
    open_field_run, tmp_path
):
    data = json.loads(write_json(open_field_run, tmp_path / "run.json").read_text())
    rows = np.array(data["ugv_trajectory"])  # [t s, x m, y m, yaw rad]
    assert rows.shape[1] == 4
    np.testing.assert_allclose(np.diff(rows[:, 0]), 0.1, atol=1e-9)  # the 10 Hz control cycle
    np.testing.assert_allclose(rows[0, 1:3], [-4.0, 0.0], atol=0.05)  # the start site
    assert np.linalg.norm(rows[-1, 1:3] - [4.0, 0.0]) <= 0.2  # reached: within the tolerance
    driven = np.linalg.norm(np.diff(rows[:, 1:3], axis=0), axis=1).sum()
    assert driven == pytest.approx(data["path_length_m"], abs=1e-2)


def test_the_json_config_reruns_the_mission_exactly(open_field):
    """`config` holds every parameter: a MissionConfig rebuilt from it gives the same run."""
    config = MissionConfig(radio_loss=0.25, timeout_s=30.0, lidar=LidarParams(noise_std=0.02))
    first = run_mission(open_field, "ideal", seed=5, config=config).to_json_dict()
    saved = json.loads(json.dumps(first["config"], allow_nan=False))  # strict JSON
    assert saved["profile"] == "default" and saved["strategy"] == "ideal"
    assert saved["strategy_params"]["clearance"] == 0.25
    mission = saved["mission"]
    rebuilt = MissionConfig(
        **{
            **mission,
            "lidar": LidarParams(**mission["lidar"]),
            "ugv": dataclasses.replace(MissionConfig().ugv, **mission["ugv"]),
        }
    )
    assert rebuilt == config
    again = run_mission(open_field, "ideal", seed=5, config=rebuilt).to_json_dict()
    for key in ("wall_time_s", "realtime_factor"):
        first.pop(key), again.pop(key)
    assert again == first


def test_timeout_ends_the_mission(open_field):
    r = run_mission(open_field, "ugv_alone", 0, MissionConfig(timeout_s=2.0))
    assert r.outcome == "timeout" and r.mission_time_s == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("strategy", "seed", "match"),
    [("nope", 0, "unknown strategy"), ("ideal", -1, "seed"), ("ideal", 1.5, "seed"),
     ("ideal", "x", "seed"), ("ideal", True, "seed")],
)  # fmt: skip
def test_bad_requests_raise_one_line_run_errors(open_field, strategy, seed, match):
    with pytest.raises(RunError, match=match) as err:
        run_mission(open_field, strategy, seed)
    assert "\n" not in str(err.value)


def test_unreadable_scenarios_raise_run_errors(tmp_path):
    with pytest.raises(RunError, match="no such file"):
        run_mission(tmp_path / "missing.xml", "ideal", 0)
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody>")
    with pytest.raises(RunError, match="bad.xml") as err:
        run_mission(bad, "ideal", 0)
    assert "\n" not in str(err.value)


def test_rates_must_divide():
    with pytest.raises(ValueError, match="divide"):
        MissionConfig(control_rate=15.0)  # the 10 Hz LiDAR
    with pytest.raises(ValueError, match="divide"):
        # 1/30 s is no whole number of 2 ms physics steps
        config = MissionConfig(control_rate=30.0, lidar=LidarParams(rate=30.0))
        run_mission(paths.SCENARIOS / "fig1_blocked.xml", "ideal", 0, config)


def test_shipped_scenarios_load():
    assert SHIPPED and all(load_scenario(p) for p in SHIPPED)


def test_in_the_world_a_pool_inside_mud_is_water():
    # UGV Alone drives at the goal: into the mud, then on into the pool inside it
    r = run_mission(paths.SCENARIOS / "water_in_mud.xml", "ugv_alone", seed=0)
    assert r.outcome == "hazard" and r.hazard_entries == 1, r.summary()
    assert any(e.kind == "hazard" and "water_inner" in e.detail for e in r.events)
