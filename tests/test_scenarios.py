"""Every shipped scenario loads, composes a world and has a safe route; the paper's figures
show what they are meant to show."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from sos_mj.experiments.safe_route import safe_cost_map, safe_path
from sos_mj.planning.astar import plan
from sos_mj.scenario.compose import WorldOptions, compile_world
from sos_mj.scenario.generate import CLEARANCE
from sos_mj.scenario.load import load_scenario
from sos_mj.sim import rosbot

ROOT = Path(__file__).resolve().parents[1] / "scenarios"
SHIPPED = sorted(ROOT.glob("*.xml")) + sorted((ROOT / "suite").glob("*.xml"))
IDS = [str(p.relative_to(ROOT)) for p in SHIPPED]
GENERATED = [p for p in SHIPPED if "generate_scenario(seed=" in p.read_text()]


def _info(name: str):
    return load_scenario(ROOT / name).info


def _line(a, b, n: int = 1000) -> np.ndarray:
    return np.linspace(np.asarray(a, dtype=float), np.asarray(b, dtype=float), n)


def _plan_on(info, cost, spec):
    return plan(cost, spec, np.asarray(info.start[:2]), np.asarray(info.goal), snap_radius=0.15)


def test_the_paper_scenarios_and_twenty_suite_environments_are_shipped():
    names = {p.name for p in ROOT.glob("*.xml")}
    assert {"fig1_blocked.xml", "fig9_hazard_mud.xml", "fig10_hazard.xml", "fork.xml"} <= names
    suite = sorted(p.name for p in (ROOT / "suite").glob("*.xml"))
    assert len(suite) == 20
    assert [name[:5] for name in suite] == [f"env{i:02d}" for i in range(1, 21)]


@pytest.mark.parametrize("path", SHIPPED, ids=IDS)
def test_shipped_scenario_loads_and_composes_a_world(path):
    scenario = load_scenario(path)
    assert scenario.info.name == path.stem
    assert "<!--" in scenario.xml.split("<mujoco")[0], "explain the scenario in a leading comment"
    model = compile_world(scenario)
    assert model.nbody > 1
    compile_world(scenario, WorldOptions(with_uav=False))


def assert_safe_route(path: Path, info) -> None:
    """A route start -> goal with the robot's radius of room, clear of obstacles and water."""
    route = safe_path(info, clearance=rosbot.RADIUS)
    assert route is not None, f"{path.name}: no route start -> goal clear of obstacles and water"
    assert not info.water_at(route.xy, pad=rosbot.RADIUS - 0.1).any()
    assert not info.obstacle_at(route.xy, pad=rosbot.RADIUS - 0.1).any()
    assert np.linalg.norm(route.xy[0] - info.start[:2]) < 0.2
    assert np.linalg.norm(route.xy[-1] - np.asarray(info.goal)) < 0.2


@pytest.mark.parametrize("path", SHIPPED, ids=IDS)
def test_shipped_scenario_has_a_safe_path(path):
    assert_safe_route(path, load_scenario(path).info)


def test_suite_mixes_hand_made_and_generated_environments_with_water_and_mud():
    infos = [load_scenario(p).info for p in sorted((ROOT / "suite").glob("*.xml"))]
    texts = [p.read_text() for p in sorted((ROOT / "suite").glob("*.xml"))]
    generated = [t for t in texts if "generate_scenario(seed=" in t]
    assert 5 <= len(generated) <= 15
    assert len(GENERATED) == len(generated)
    assert sum(bool(i.water) for i in infos) >= 6
    assert sum(bool(i.mud) for i in infos) >= 6
    assert sum(bool(i.water and i.mud) for i in infos) >= 4
    assert sum(bool(i.water_at(_line(i.start[:2], i.goal)).any()) for i in infos) >= 5


@pytest.mark.parametrize("path", GENERATED, ids=[p.stem for p in GENERATED])
def test_generated_suite_files_keep_the_generators_wide_route(path):
    # Their header names the call that wrote them; the generator guaranteed a 0.8 m corridor.
    text = path.read_text()
    call = re.search(r"generate_scenario\(seed=\d+.*name='(\w+)'\)", text)
    assert call and call.group(1) == path.stem
    assert safe_path(load_scenario(path).info, clearance=CLEARANCE) is not None


# ---------------------------------------------------------------------------------------------
# Fig. 10: water straight ahead


def test_fig10_water_lies_across_the_straight_line():
    info = _info("fig10_hazard.xml")
    start, goal = np.asarray(info.start[:2]), np.asarray(info.goal)
    assert info.start[2] == pytest.approx(np.arctan2(*(goal - start)[::-1]))  # facing the goal
    assert info.water_at(_line(start, goal)).any()
    assert not info.obstacle_at(_line(start, goal), pad=rosbot.RADIUS).any()
    # wide enough that drifting half a metre either side still ends in the water
    normal = np.array([-(goal - start)[1], (goal - start)[0]]) / np.linalg.norm(goal - start)
    for offset in (-0.5, 0.5):
        assert info.water_at(_line(start + offset * normal, goal + offset * normal)).any()


def test_fig10_safe_path_goes_round_the_water():
    info = _info("fig10_hazard.xml")
    route = safe_path(info)
    assert route is not None
    assert not info.water_at(route.xy, pad=0.1).any()
    assert route.cost > np.linalg.norm(np.asarray(info.goal) - info.start[:2])


# ---------------------------------------------------------------------------------------------
# Fig. 9: two pools, their gap blocked, a mud shortcut


def test_fig9_has_two_pools_a_mud_patch_and_an_obstacle_in_their_gap():
    info = _info("fig9_hazard_mud.xml")
    assert len(info.water) == 2
    assert len(info.mud) >= 1
    north, south = sorted(info.water, key=lambda w: -w.center[1])
    gap = next(o for o in info.obstacles if o.name == "obstacle_gap")
    # the obstacle sits on the straight line and, with the pools, closes the gap between them
    assert gap.contains(_line(info.start[:2], info.goal)).any()
    across = _line(south.center, north.center, 400)
    assert (info.water_at(across) | info.obstacle_at(across)).all()


def test_fig9_best_safe_path_takes_the_mud_shortcut():
    info = _info("fig9_hazard_mud.xml")
    spec, cost = safe_cost_map(info)
    best = _plan_on(info, cost, spec)
    assert best is not None
    assert (info.ct_at(best.xy) < 1.0).any(), "the best route should cross the mud"
    assert not info.water_at(best.xy).any()
    # a route that avoids the mud altogether exists, and costs clearly more
    dry = cost.copy()
    dry[cost > 1.0] = np.inf
    mud_free = _plan_on(info, dry, spec)
    assert mud_free is not None
    assert mud_free.cost > 1.04 * best.cost


# ---------------------------------------------------------------------------------------------
# The fork


def test_fork_splits_the_straight_line_into_two_usable_branches():
    info = _info("fork.xml")
    split = next(o for o in info.obstacles if o.name == "obstacle_split")
    assert split.contains(_line(info.start[:2], info.goal)).any()
    spec, cost = safe_cost_map(info)
    xy = spec.cell_to_world(np.indices(spec.shape).transpose(1, 2, 0))
    x0, x1 = split.center[0] - split.half_size[0], split.center[0] + split.half_size[0]
    beside = (xy[..., 0] > x0) & (xy[..., 0] < x1)
    branches = {}
    for side, closed in (
        ("north", xy[..., 1] < split.center[1]),
        ("south", xy[..., 1] > split.center[1]),
    ):
        only = cost.copy()
        only[beside & closed] = np.inf  # close the other branch
        branches[side] = _plan_on(info, only, spec)
        assert branches[side] is not None, f"the {side} branch should lead to the goal"
    # the branches are the same length, and they differ in mud
    length = {s: np.linalg.norm(np.diff(p.xy, axis=0), axis=1).sum() for s, p in branches.items()}
    assert length["north"] == pytest.approx(length["south"], rel=0.02)
    mud = {s: bool((info.ct_at(p.xy) < 1.0).any()) for s, p in branches.items()}
    assert mud["north"] != mud["south"]
    best = _plan_on(info, cost, spec)
    dry = "north" if not mud["north"] else "south"
    assert best.cost == pytest.approx(branches[dry].cost)
    assert branches[next(s for s in branches if s != dry)].cost > 1.1 * best.cost


# ---------------------------------------------------------------------------------------------
# The benchmark: informative environments in three sizes (issue #16, item 2)

BENCHMARK_DIR = ROOT / "benchmark"
BENCHMARK = sorted(BENCHMARK_DIR.glob("*.xml"))
BENCHMARK_SIZES = {(16.0, 10.0), (30.0, 20.0), (60.0, 40.0)}


def _size(info) -> tuple[float, float]:
    x0, x1, y0, y1 = info.bounds
    return round(x1 - x0, 3), round(y1 - y0, 3)


def test_benchmark_has_twenty_environments_in_three_sizes():
    sizes = [_size(load_scenario(p).info) for p in BENCHMARK]
    assert len(BENCHMARK) >= 20
    assert set(sizes) == BENCHMARK_SIZES
    assert min(sizes.count(s) for s in BENCHMARK_SIZES) >= 4


@pytest.mark.parametrize("path", BENCHMARK, ids=[p.stem for p in BENCHMARK])
def test_benchmark_environment_loads_steps_without_warnings_and_has_a_safe_route(path):
    from sos_mj.sim.world import World

    scenario = load_scenario(path)
    assert scenario.info.name == path.stem  # bench rows are keyed by it
    assert "<!--" in scenario.xml.split("<mujoco")[0], "explain the scenario in a leading comment"
    world = World(scenario)
    for _ in range(10):  # 1 s at rest: the robots settle on the floor
        world.step()
    assert not world.data.warning.number.any()
    assert_safe_route(path, scenario.info)


def test_benchmark_covers_its_categories():
    infos = {p.stem: load_scenario(p).info for p in BENCHMARK}
    texts = {p.stem: p.read_text() for p in BENCHMARK}

    def on_line(info, at) -> bool:
        return bool(at(_line(info.start[:2], info.goal)).any())

    assert sum(on_line(i, i.water_at) for i in infos.values()) >= 5  # water on the straight route
    assert sum(on_line(i, lambda xy, i=i: i.ct_at(xy) < 1.0) for i in infos.values()) >= 3
    assert sum('type="hfield"' in t for t in texts.values()) >= 2  # relief floors
    assert sum("generate_challenge" in t for t in texts.values()) >= 4  # --challenge files
    assert sum(len(i.obstacles) >= 20 for i in infos.values()) >= 3  # clutter
    for word in ("dead_end", "fork", "mud_trap", "mud_shortcut", "clutter"):
        assert any(word in name for name in infos), word


def test_benchmark_readme_lists_every_file_and_the_current_version():
    from sos_mj.experiments.bench import plan_tasks, suite_version

    readme = (BENCHMARK_DIR / "README.md").read_text()
    listed = set(re.findall(r"^\| `(\w+\.xml)` \|", readme, flags=re.M))
    assert listed == {p.name for p in BENCHMARK}
    tasks, failed = plan_tasks(BENCHMARK, ["ugv_alone"], 1)
    assert not failed
    assert f"version `{suite_version(BENCHMARK, tasks)}`" in readme


@pytest.mark.slow
@pytest.mark.parametrize("path", BENCHMARK, ids=[p.stem for p in BENCHMARK])
def test_benchmark_environment_is_informative(path):
    """UGV Alone fails, or takes at least MIN_RATIO times Ideal's time (mission seed 0)."""
    from sos_mj.experiments.challenge import judge

    verdict = judge(path.read_text(), path.name)
    assert verdict.informative, f"{path.name}: {verdict.describe()}"
