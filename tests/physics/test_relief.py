"""Heightfield floors: generated relief steps cleanly, the robots start on it, driving, mud and
water behave as on the plane, and patches on uneven floor are refused."""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np
import pytest

from sos_mj.experiments.generate import generate_scenario
from sos_mj.experiments.safe_route import safe_path
from sos_mj.scenario.compose import SLAB, WorldOptions, compile_world
from sos_mj.scenario.format import ScenarioError
from sos_mj.scenario.generate import MAX_SLOPE_DEG
from sos_mj.scenario.load import Ground, Scenario, load_scenario
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import SimulationDiverged, World, touching, wheel_collision_geoms
from tests.physics.helpers import drive, speed_over

RELIEF = 0.05  # m


@functools.cache
def _generated(seed: int, **options) -> str:
    return generate_scenario(seed, relief=RELIEF, **options)


def _load(tmp_path, text: str, name: str = "relief") -> Scenario:
    path = tmp_path / f"{name}.xml"
    path.write_text(text)
    return load_scenario(path)


def _hfield_scene(height, half=(8.0, 3.0), cell=0.1, features: str = "", custom: str = "") -> str:
    """An arena of half sizes ``half`` (m) whose floor is the heightfield ``height(x, y)`` (m),
    start and goal 1 m from its west and east ends, with features."""
    hx, hy = half
    x = np.linspace(-hx, hx, round(2 * hx / cell) + 1)
    y = np.linspace(hy, -hy, round(2 * hy / cell) + 1)  # MJCF rows run north to south
    z = height(*np.meshgrid(x, y))
    low, span = float(z.min()), float(np.ptp(z))  # MuJoCo rescales elevation to [0, 1]
    rows = "\n".join(" ".join(f"{(v - low) / span:.6f}" for v in row) for row in z)
    return f"""<!-- test arena -->
<mujoco model="relief">
  <custom>{custom}</custom>
  <asset><hfield name="terrain" nrow="{len(y)}" ncol="{len(x)}" size="{hx} {hy} {span} 0.1"
    elevation="{rows}"/></asset>
  <worldbody>
    <geom name="floor" type="hfield" hfield="terrain" pos="0 0 {low}"/>
    <site name="start" pos="{-hx + 1} 0 0"/>
    <site name="goal" pos="{hx - 1} 0 0"/>
    {features}
  </worldbody>
</mujoco>
"""


def _ramp_to_plateau(west: float, rise: float = 2.4, level=0.03, width=2.4):
    """Floor height: rises smoothly from 5 mm at the west edge to ``level`` ``rise`` m further
    east, level beyond; bumps north and south of the band |y| < ``width``."""

    def height(x, y):
        t = np.clip((x - west) / rise, 0.0, 1.0)
        bumps = 0.01 * (1 + np.sin(1.3 * x)) * np.clip(np.abs(y) - width, 0.0, 0.1) / 0.1
        return 0.005 + level * t * t * (3 - 2 * t) + bumps

    return height


def _mud_ratio(world: World) -> float:
    """Speed on the mud strip over the floor speed, driving at 0.5 m/s (as test_terrain)."""
    poses = drive(world, 0.5, 0.0, 1.6)  # floor: x from -7 to about -6.2
    floor_speed = speed_over(poses, 0.8, 1.6)
    poses = drive(world, 0.5, 0.0, 14.0)  # onto the mud at x = -5
    on_mud = poses[poses[:, 1] > -4.5]
    assert len(on_mud) > 20 and on_mud[-1, 1] < 6.5  # the robot stayed on the strip
    return speed_over(on_mud, on_mud[10, 0], on_mud[-1, 0]) / floor_speed


MUD_STRIP = '<geom name="mud_strip" type="box" pos="1 0 0.04" size="6 2 0.004"/>'


def _floor_z(world: World, x: float, y: float) -> float:
    """Floor height under (x, y) in the composed world."""
    floor = world.model.geom("floor").id
    dist = mujoco.mj_rayHfield(
        world.model, world.data, floor, np.array([x, y, 5.0]), np.array([0.0, 0.0, -1.0])
    )
    return 5.0 - dist


# ---------------------------------------------------------------------------------------------
# Generated relief


def test_generated_relief_world_steps_10_s_of_random_controls_without_warnings(tmp_path):
    world = World(_load(tmp_path, _generated(4)))
    assert world.model.geom("floor").type[0] == mujoco.mjtGeom.mjGEOM_HFIELD
    rng = np.random.default_rng(2)
    x0, x1, y0, y1 = world.info.bounds
    for k in range(100):
        world.command_ugv(rng.uniform(-1, 1), rng.uniform(-3, 3))
        if k % 20 == 0:
            world.command_uav(
                Setpoint(z=rng.uniform(0.5, 2.0), xy=(rng.uniform(x0, x1), rng.uniform(y0, y1)))
            )
        world.step()  # raises SimulationDiverged on any MuJoCo warning
    assert world.time == pytest.approx(10.0)
    assert not world.data.warning.number.any()


def test_ugv_and_uav_start_resting_on_the_terrain(tmp_path):
    scen = _load(tmp_path, _generated(1))
    x, y, _ = scen.info.start
    world = World(scen)
    assert scen.ground.start > 0.01  # this seed starts well above the floor's lowest point
    wheels = wheel_collision_geoms(world.model)
    floor = world.model.geom("floor").id
    ugv_z0, uav_z0 = world.data.qpos[2], world.uav_position()[2]
    for _ in range(5):  # 0.5 s
        world.step()
    assert touching(world.data, wheels, floor).all(), "all four wheels rest on the heightfield"
    fall_ugv = ugv_z0 - world.data.qpos[2]
    fall_uav = uav_z0 - world.uav_position()[2]
    assert abs(fall_ugv) < 0.01 and abs(fall_uav) < 0.01
    # the axle sits one wheel radius above the floor under the robot
    assert world.data.qpos[2] - _floor_z(world, x, y) == pytest.approx(0.0425, abs=0.006)


def test_straight_drive_on_relief_keeps_the_flat_floor_speed_within_10_percent(tmp_path):
    options = {"n_obstacles": 0, "n_mud": 0, "n_water": 0}
    speeds = {}
    for label, text in (
        ("flat", generate_scenario(3, **options)),
        ("relief", _generated(3, **options)),
    ):
        world = World(_load(tmp_path, text, label), with_uav=False)
        poses = drive(world, 0.5, 0.0, 10.0)
        speeds[label] = speed_over(poses, 2.0, 10.0)
    assert speeds["relief"] / speeds["flat"] == pytest.approx(1.0, rel=0.10)
    assert speeds["flat"] == pytest.approx(0.5, rel=0.05)


@pytest.mark.parametrize("seed", range(20))
def test_generated_relief_is_deterministic_gentle_and_valid(tmp_path, seed):
    text = _generated(seed)
    assert generate_scenario(seed, relief=RELIEF) == text
    assert f"relief={RELIEF:g})" in text and 'type="hfield"' in text
    scen = _load(tmp_path, text)
    flat = _load(tmp_path, generate_scenario(seed), "flat")
    assert scen.info == flat.info  # the same layout; only the floor changed
    assert safe_path(scen.info) is not None
    model = mujoco.MjModel.from_xml_string(text)
    nrow, ncol = model.hfield_nrow[0], model.hfield_ncol[0]
    hx, hy, top, _ = model.hfield_size[0]
    z = model.hfield_data.reshape(nrow, ncol) * top
    assert top == pytest.approx(RELIEF) and np.ptp(z) == pytest.approx(RELIEF)
    gy, gx = np.gradient(z, 2 * hy / (nrow - 1), 2 * hx / (ncol - 1))
    assert math.degrees(math.atan(np.hypot(gx, gy).max())) <= MAX_SLOPE_DEG
    for name, base in scen.ground.slabs.items():  # every mud and water patch lies on a plateau
        assert 0.0 <= base <= RELIEF, name


# ---------------------------------------------------------------------------------------------
# Mud and water on relief


@pytest.fixture(scope="module")
def relief_mud(tmp_path_factory) -> tuple[float, Scenario, World]:
    """(speed ratio, scenario, world after the drive) of a C_t 0.5 strip on a raised plateau."""
    custom = '<numeric name="ct_mud_strip" data="0.5"/>'
    text = _hfield_scene(_ramp_to_plateau(-8.0), features=MUD_STRIP, custom=custom)
    scen = _load(tmp_path_factory.mktemp("mud"), text)
    world = World(scen, with_uav=False)
    return _mud_ratio(world), scen, world


def test_mud_on_relief_is_a_slab_on_its_plateau_and_slows_as_on_the_plane(
    relief_mud, make_scenario
):
    ratio, scen, world = relief_mud
    assert scen.ground.slabs["mud_strip"] == pytest.approx(0.035, abs=1e-4)
    slab = world.model.geom("mud_strip")
    assert slab.pos[2] - slab.size[2] == pytest.approx(scen.ground.slabs["mud_strip"])
    assert world.data.qpos[2] - 0.0425 > 0.035  # the robot ended on the raised mud
    # The same strip on a plane, the robot starting 1 degree off the x axis: on relief the
    # robot is never exactly aligned either (see the C_t test below).
    yawed = World(
        make_scenario(
            '<geom name="floor" type="plane" size="8 3 0.1"/>'
            '<site name="start" pos="-7 0 0" euler="0 0 1"/><site name="goal" pos="7 0 0"/>'
            + MUD_STRIP,
            '<numeric name="ct_mud_strip" data="0.5"/>',
        ),
        with_uav=False,
    )
    assert ratio == pytest.approx(_mud_ratio(yawed), rel=0.05)
    assert ratio < 0.7


def test_mud_on_relief_slows_the_robot_to_ct_within_10_percent(relief_mud):
    ratio, _, _ = relief_mud
    assert ratio == pytest.approx(0.5, rel=0.10)


def test_water_on_relief_makes_no_force_and_the_hazard_fires_within_one_period(tmp_path):
    text = _hfield_scene(
        _ramp_to_plateau(-6.0),
        half=(6.0, 3.0),
        features='<geom name="water_pool" type="box" pos="0 0 0.003" size="1 1.5 0.003"/>',
    )
    world = World(_load(tmp_path, text), with_uav=False)
    water = world.model.geom("water_pool").id
    assert world.model.geom_pos[water][2] == pytest.approx(0.035 + SLAB, abs=1e-4)
    front_half, edge = 0.0985, -1.0
    first_entry = None
    while world.time < 16.0:
        world.command_ugv(0.5, 0.0)

        def watch(w: World) -> None:
            nonlocal first_entry
            contacts = w.data.contact
            assert not np.any((contacts.geom1 == water) | (contacts.geom2 == water))
            if first_entry is None and w.ugv_pose()[0] + front_half > edge:
                first_entry = w.time

        world.step(observer=watch)
    assert world.ugv_pose()[0] > 2.0, "the robot crossed the pool unhindered"
    assert first_entry is not None and world.hazards
    assert 0.0 <= world.hazards[0].time - first_entry <= world.control_period + 1e-9
    assert [h.water for h in world.hazards] == ["water_pool"]


def test_mud_on_uneven_floor_is_refused_in_one_line(tmp_path):
    text = _hfield_scene(
        lambda x, y: 0.02 * (1 + np.sin(x)),
        features='<geom name="mud_hill" type="cylinder" pos="0 0 0.003" size="1 0.003"/>',
    )
    with pytest.raises(ScenarioError) as err:
        _load(tmp_path, text)
    message = str(err.value)
    assert "\n" not in message and message.startswith(str(tmp_path))
    assert "'mud_hill'" in message and "varies by" in message


def test_plane_floor_keeps_its_slabs_and_start_height(make_scenario):
    scen = make_scenario(
        '<geom name="floor" type="plane" size="3 3 0.1"/><site name="start" pos="0 0 0"/>'
        '<site name="goal" pos="2 0 0"/>'
        '<geom name="mud_a" type="box" pos="0 0 0.004" size="0.5 0.5 0.004"/>'
    )
    assert scen.ground == Ground(slabs={"mud_a": 0.0})
    model = compile_world(scen, WorldOptions(with_uav=False))
    assert model.geom("mud_a").pos[2] == SLAB
    assert model.body("rosbot/base").pos[2] == pytest.approx(0.0425 + 2 * SLAB)


def test_diverged_relief_world_still_raises(tmp_path):
    world = World(_load(tmp_path, _generated(0)), with_uav=False)
    world.data.qvel[:] = np.nan
    with pytest.raises(SimulationDiverged):
        world.step()


def test_shipped_relief_demo_is_the_generators_text_under_its_own_comment():
    from sos_mj.sim import paths

    shipped = (paths.SCENARIOS / "relief_demo.xml").read_text()
    text = generate_scenario(7, relief=0.05, name="relief_demo")
    assert shipped.split("-->\n", 1)[1] == text.split("-->\n", 1)[1]
    scen = load_scenario(paths.SCENARIOS / "relief_demo.xml")
    assert scen.info.mud and scen.info.water
