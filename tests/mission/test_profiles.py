"""Profiles and switches: what each parameter set holds, and that a JSON config reruns a row."""

import dataclasses
import json

import numpy as np
import pytest

from sos_mj.agents.uav import MissionBrief, UavMap, UavParams
from sos_mj.experiments.run import RunError, run_mission
from sos_mj.mapping.grid import FREE
from sos_mj.mapping.truth import grid_spec_for
from sos_mj.mission import profiles
from sos_mj.mission.runner import MissionConfig, resolved_config, run
from sos_mj.mission.strategies import STRATEGIES, IdealParams
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.load import load_scenario
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import paths

WALL = """<mujoco model="wall_gap"><worldbody>
  <geom name="floor" type="plane" size="2.5 1.5 0.1"/>
  <site name="start" pos="-2 0 0"/><site name="goal" pos="2 0 0"/>
  <geom name="obstacle_wall" type="box" pos="0 -0.6 0.3" size="0.1 0.9 0.3"/>
</worldbody></mujoco>"""


@pytest.fixture
def inline(tmp_path):
    def write(name: str, xml: str):
        path = tmp_path / f"{name}.xml"
        path.write_text(xml)
        return path

    return write


def test_the_default_profile_is_the_default_method_with_every_switch_ours():
    resolved = profiles.resolve("default")
    assert resolved.method == profiles.Method()
    assert resolved.label == "default"
    assert set(resolved.switches().values()) == {"ours"}


@pytest.mark.parametrize("switch", profiles.SWITCHES, ids=lambda s: s.name)
def test_every_switch_changes_the_method_and_says_what_the_paper_does(switch):
    flipped = profiles.resolve("default", (switch.name,))
    assert flipped.method != profiles.Method()
    assert flipped.switches()[switch.name] == "paper"
    assert sum(v == "paper" for v in flipped.switches().values()) == 1
    assert flipped.label == f"default+paper:{switch.name}"
    assert switch.paper and switch.ours and switch.why


def test_the_paper_profile_is_every_switch_flipped():
    method = profiles.Method()
    for switch in profiles.SWITCHES:
        method = switch.to_paper(method)
    paper = profiles.resolve("paper")
    assert paper.method == method
    assert set(paper.switches().values()) == {"paper"}
    uav = paper.method.proposed.uav
    assert (uav.delta_x_to, uav.path_check, uav.fork_trigger) == ("front", "route", "always")
    assert not uav.replay and uav.terrain_cost == "cell"
    assert not paper.method.proposed.mppi_guard
    assert paper.method.ideal.plan == "single" and paper.method.ideal.terrain_cost == "cell"
    assert paper.method.mission.ugv.navigation == "frontier"


def test_the_lab_profile_has_the_papers_lab_sensor_ranges_and_speed_ratio():
    """Sec. VI-B: LiDAR 1 m, UAV sensing 1.6 m, the UAV 4 times the UGV's speed."""
    lab = profiles.resolve("lab").method
    assert lab.mission.lidar.max_range == 1.0
    assert lab.proposed.prediction.lidar.max_range == 1.0  # the particles see as the UGV does
    assert lab.proposed.uav.sensor_range == 1.6
    assert lab.proposed.uav.speed == pytest.approx(4.0 * lab.mission.ugv.cruise_speed)
    assert lab.mission.ugv.navigation == "frontier"  # the paper's method, at the lab's scale


@pytest.mark.parametrize(
    ("profile", "switches", "match"),
    [("nope", (), "unknown profile"), ("default", ("nope",), "unknown switch")],
)
def test_unknown_profiles_and_switches_are_one_line_errors(profile, switches, match):
    with pytest.raises(ValueError, match=match) as err:
        profiles.resolve(profile, switches)
    assert "\n" not in str(err.value)
    with pytest.raises(RunError, match=match):
        run_mission(paths.SCENARIOS / "fig1_blocked.xml", "ideal", 0, None, None, profile, switches)


@pytest.mark.parametrize(
    ("params", "field"),
    [
        (UavParams, "delta_x_to"),
        (UavParams, "path_check"),
        (UavParams, "fork_trigger"),
        (UavParams, "terrain_cost"),
        (IdealParams, "plan"),
        (IdealParams, "terrain_cost"),
    ],
)
def test_a_switch_takes_only_its_two_settings(params, field):
    with pytest.raises(ValueError, match=field):
        params(**{field: "sideways"})


@pytest.mark.parametrize("profile", sorted(profiles.PROFILES))
@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_rebuild_gives_back_the_method_a_json_config_records(profile, strategy):
    method = profiles.resolve(profile).method
    made = method.strategy(strategy)
    saved = json.loads(json.dumps(resolved_config(method.mission, made, profile), allow_nan=False))
    mission, again = profiles.rebuild(saved)
    assert mission == method.mission
    assert again.name == strategy
    assert getattr(again, "params", None) == getattr(made, "params", None)


def test_the_paper_profiles_json_config_reruns_the_mission_exactly(inline):
    path = inline("wall_gap", WALL)
    first = run_mission(path, "ideal", 2, profile="paper").to_json_dict()
    assert first["outcome"] == "reached" and first["config"]["profile"] == "paper"
    assert first["config"]["switches"]["ideal_plan"] == "paper"
    mission, strategy = profiles.rebuild(json.loads(json.dumps(first["config"])))
    again = run(load_scenario(path), strategy, 2, mission, profile="paper",
                switches=first["config"]["switches"]).to_json_dict()  # fmt: skip
    for key in ("wall_time_s", "realtime_factor"):
        first.pop(key), again.pop(key)
    assert again == first


def test_the_papers_ideal_is_one_plan_at_the_uavs_clearance(inline):
    """T*_f of the paper: one A* plan on the full map, not a rehearsed choice of four."""
    scen = load_scenario(inline("wall_gap", WALL))
    config = MissionConfig()
    spec = grid_spec_for(scen.info, config.map_res)
    single = profiles.resolve("default", ("ideal_plan",)).method.strategy("ideal")
    plans = single.plans_on_truth(scen.info, spec, config)
    assert len(plans) == 1
    expected = single.plan_on_truth(scen.info, spec, config, clearance=0.2)
    np.testing.assert_allclose(plans[0], expected)
    assert pytest.approx(config.ugv.clearance + UavParams().clearance) == 0.2


def test_per_cell_terrain_cost_charges_a_cell_beside_mud_as_floor():
    """terrain_cost "cell" (the paper's): a cell costs its own 1/C_t, not its worst neighbour's."""
    info = ScenarioInfo(name="t", bounds=(-1.0, 1.0, -1.0, 1.0), start=(0, 0, 0), goal=(0.5, 0))
    spec = GridSpec(origin=(-1.0, -1.0), res=0.1, shape=(20, 20))
    brief = MissionBrief(info, spec, MissionConfig().ugv, 10.0, 0.2, 1.0)
    costs = {}
    for setting in ("reach", "cell"):
        m = UavMap(brief, UavParams(terrain_cost=setting))
        m.map.occupancy[:] = FREE
        m.map.ct[:, :10] = 0.5
        m.map.observed[:] = True
        costs[setting] = m.cost()[10, 11]  # one cell east of the mud's edge
    assert costs["cell"] == pytest.approx(1.0)
    assert costs["reach"] == pytest.approx(2.0)


def test_a_uav_parameter_set_by_name_is_read_as_its_fields_type_and_named_in_the_label():
    settings = (("unknown_wall", "continues"), ("unknown_wall_reach", "0.5"), ("replay", "false"))
    resolved = profiles.resolve("default", (), None, settings)
    expected = profiles.Method().with_uav(
        unknown_wall="continues", unknown_wall_reach=0.5, replay=False
    )
    assert resolved.method == expected
    assert (
        resolved.label == "default+uav:unknown_wall=continues,unknown_wall_reach=0.5,replay=false"
    )
    both = profiles.resolve("paper", ("replay",), None, (("compare_every", "3"),))
    assert both.method.proposed.uav.compare_every == 3
    assert not both.method.proposed.uav.replay  # set after the profile, not undone by it


def test_a_dotted_name_sets_a_field_of_a_nested_set_and_settings_of_one_set_add_up():
    settings = (("trigger.delta_x", "3"), ("camera.radius", "4.5"), ("trigger.delta_t", "1.5"))
    resolved = profiles.resolve("lab", (), None, settings)
    lab = profiles.resolve("lab").method.proposed.uav
    uav = resolved.method.proposed.uav
    assert uav.trigger == dataclasses.replace(lab.trigger, delta_x=3.0, delta_t=1.5)
    assert uav.camera == dataclasses.replace(lab.camera, radius=4.5)
    assert uav.sensor_range == 4.5  # R_a is the camera's footprint
    assert resolved.label == "lab+uav:trigger.delta_x=3,camera.radius=4.5,trigger.delta_t=1.5"
    assert uav.speed == lab.speed and uav.delta_c == lab.delta_c  # nothing else moved


@pytest.mark.parametrize(
    ("setting", "match"),
    [
        (("nope", "1"), "unknown UAV parameter 'nope'"),
        (("camera", "3"), r"'camera' is a set: name one of its fields \(camera.radius\)"),
        (("trigger.delta", "3"), r"'trigger.delta' \(choose from trigger.delta_x, trigger.delta_m"),
        (("speed.max", "3"), "'speed.max': 'speed' has no fields"),
        (("trigger.delta_t", "-1"), "'trigger.delta_t': delta_m and delta_t must be non-negative"),
        (("camera.radius", "0"), "'camera.radius': need radius > 0"),
        (("unknown_wall_reach", "far"), "'unknown_wall_reach' is a number, got 'far'"),
        (("unknown_wall_reach", "inf"), "'unknown_wall_reach' must be finite"),
        (("unknown_wall_reach", "-0.5"), "unknown_wall_reach must be at least 0"),
        (("compare_every", "0.5"), "'compare_every' is a number, got '0.5'"),
        (("replay", "yes"), "'replay' is true or false"),
        (("unknown_wall", "sideways"), "unknown_wall must be one of continues, floor"),
    ],
)
def test_bad_uav_settings_are_one_line_errors(setting, match):
    with pytest.raises(ValueError, match=match) as err:
        profiles.resolve("default", (), None, (setting,))
    assert "\n" not in str(err.value)
    with pytest.raises(RunError, match=match):
        run_mission(paths.SCENARIOS / "fig1_blocked.xml", "ideal", 0, uav_settings=(setting,))


def test_a_uav_setting_by_name_flies_the_mission_that_changing_it_in_code_does(inline):
    path = inline("wall_gap", WALL)
    settings = (("replay", "false"), ("compare_every", "3"))
    named = run_mission(path, "proposed", 1, uav_settings=settings).to_json_dict()
    method = profiles.Method().with_uav(replay=False, compare_every=3)
    switches = profiles.resolve("default").switches()
    coded = run(
        load_scenario(path), method.strategy("proposed"), 1, method.mission, switches=switches
    ).to_json_dict()
    for key in ("wall_time_s", "realtime_factor"):
        named.pop(key), coded.pop(key)
    assert named == coded
    assert named["config"]["strategy_params"]["uav"]["compare_every"] == 3


# The paper's profiles, every value recorded: a new UavParams (or UgvParams, ...) field
# inherits our default in every profile, so without this record a change of ours could move
# the paper's method silently. A deliberate change regenerates the file
# (`python -m tests.mission.test_profiles`) and is committed with it.
PINNED = paths.ROOT / "tests" / "data" / "pinned_profiles.json"
PINNED_PROFILES = ("paper", "lab")


def method_values(method: profiles.Method) -> dict:
    """Every parameter of ``method`` as JSON values (mission, Proposed, Ideal)."""
    return json.loads(json.dumps(dataclasses.asdict(method), allow_nan=False))


def profile_values(profile: str) -> dict:
    return method_values(profiles.resolve(profile).method)


def _differences(pinned, now, at: str = "") -> list[str]:
    """Where two JSON values differ, as ``path: pinned -> now`` lines."""
    if isinstance(pinned, dict) and isinstance(now, dict):
        keys = sorted(set(pinned) | set(now))
        return [d for k in keys for d in _differences(pinned.get(k), now.get(k), f"{at}.{k}")]
    return [] if pinned == now else [f"{at[1:]}: {pinned!r} -> {now!r}"]


@pytest.mark.parametrize("profile", PINNED_PROFILES)
def test_the_papers_profiles_hold_every_value_they_were_pinned_with(profile):
    pinned = json.loads(PINNED.read_text())[profile]
    changed = _differences(pinned, profile_values(profile))
    assert not changed, (
        f"the {profile} profile moved ({'; '.join(changed)}): give a new departure of ours a "
        "Switch, or regenerate with `python -m tests.mission.test_profiles` if the paper's "
        "method is meant to change"
    )


def test_a_new_field_with_our_default_is_caught_by_the_pin():
    pinned = json.loads(PINNED.read_text())["paper"]
    moved = profiles.resolve("paper").method.with_uav(replay_every=3.0)
    now = method_values(moved)
    assert _differences(pinned, now) == ["proposed.uav.replay_every: 2.0 -> 3.0"]
    now["proposed"]["uav"]["brand_new"] = "ours"
    assert "proposed.uav.brand_new: None -> 'ours'" in _differences(pinned, now)


if __name__ == "__main__":
    PINNED.write_text(json.dumps({p: profile_values(p) for p in PINNED_PROFILES}, indent=1) + "\n")
    print(f"wrote {PINNED}")
