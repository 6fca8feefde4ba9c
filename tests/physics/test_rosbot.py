"""The ROSbot model against its published specs and the unicycle interface."""

import re

import mujoco
import numpy as np
import pytest

from sos_mj.sim import paths, rosbot
from sos_mj.sim.world import WHEELS, World, wheel_collision_geoms
from tests.physics.helpers import drive, speed_over, yaw_rate_over

OPEN_FIELD = """
<geom name="floor" type="plane" size="8 8 0.1"/>
<site name="start" pos="-6 0 0"/>
<site name="goal" pos="6 0 0"/>
"""


def readme_spec() -> dict[str, float]:
    """The numbers of the spec table in models/rosbot/README.md, by their key column."""
    rows = re.findall(
        r"^\| `(\w+)` \| [^|]* \| ([-0-9.e]+) \|",
        (paths.MODELS / "rosbot" / "README.md").read_text(),
        re.M,
    )
    return {key: float(value) for key, value in rows}


@pytest.fixture
def field(make_scenario):
    return World(make_scenario(OPEN_FIELD), with_uav=False)


def test_mass_and_dimensions_match_the_readme_spec_table():
    spec = readme_spec()
    model = mujoco.MjModel.from_xml_path(str(paths.ROSBOT_SCENE))
    base = model.body("base").id
    assert mujoco.mj_getTotalmass(model) == pytest.approx(spec["total_mass"], abs=1e-9)
    assert model.body_mass[base] == pytest.approx(spec["body_mass"], abs=1e-9)
    assert model.body_subtreemass[model.body("lidar_mount").id] == pytest.approx(spec["lidar_mass"])
    for w in WHEELS:
        assert model.body(f"wheel_{w}").mass[0] == pytest.approx(spec["wheel_mass"])
        assert model.geom(f"wheel_{w}_collision").size[0] == pytest.approx(spec["wheel_radius"])
    front, rear = model.body("wheel_fl").pos, model.body("wheel_rl").pos
    right = model.body("wheel_fr").pos
    assert front[0] - rear[0] == pytest.approx(spec["wheelbase"])
    assert front[1] - right[1] == pytest.approx(spec["track"])
    assert pytest.approx(spec["wheel_separation"]) == rosbot.WHEEL_SEPARATION_NOMINAL
    assert pytest.approx(spec["icr_coefficient"]) == rosbot.ICR_COEFFICIENT
    box = 2 * model.geom("chassis_collision").size
    assert box == pytest.approx([spec["body_length"], spec["body_width"], spec["body_height"]])
    for w in WHEELS:
        servo = model.actuator(f"wheel_{w}")
        assert servo.forcerange[1] == pytest.approx(spec["wheel_torque_max"])
        assert servo.ctrlrange[1] == pytest.approx(spec["wheel_speed_max"])
    limits = rosbot.DriveLimits()
    assert (limits.v_max, limits.omega_max) == (spec["v_max"], spec["omega_max"])
    assert (limits.a_max, limits.alpha_max) == (spec["a_max"], spec["alpha_max"])


def test_the_driven_wheels_carry_the_whole_weight(field):
    drive(field, 0.0, 0.0, 1.0)
    model, data = field.model, field.data
    wheels = set(wheel_collision_geoms(model).tolist())
    force, on_wheels, total = np.zeros(6), 0.0, 0.0
    for i, c in enumerate(data.contact[: data.ncon]):
        mujoco.mj_contactForce(model, data, i, force)
        total += force[0]
        on_wheels += force[0] if wheels & {int(c.geom1), int(c.geom2)} else 0.0
    weight = mujoco.mj_getTotalmass(model) * -model.opt.gravity[2]
    assert total == pytest.approx(weight, rel=0.01)
    assert on_wheels / total >= 0.90


def test_yaw_inertia_is_that_of_the_real_four_wheel_layout():
    """The body's inertia plus four wheels where the real ones are (parallel axes), within 5 %."""
    spec = readme_spec()
    model = mujoco.MjModel.from_xml_path(str(paths.ROSBOT_SCENE))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    inertia = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, inertia)
    yaw_dof = 5  # free joint: angular z, body frame
    chassis = model.body("base").inertia[2] + model.body("lidar_mount").inertia[2]
    half_track, half_base = 0.5 * spec["track"], 0.5 * spec["wheelbase"]
    wheel_izz = spec["wheel_mass"] * (3 * spec["wheel_radius"] ** 2 + 0.034**2) / 12
    real = chassis + 4 * (wheel_izz + spec["wheel_mass"] * (half_track**2 + half_base**2))
    assert inertia[yaw_dof, yaw_dof] == pytest.approx(real, rel=0.05)


def test_straight_speed_within_5_percent_after_1_s(field):
    poses = drive(field, 0.5, 0.0, 3.0)
    assert speed_over(poses, 1.0, 3.0) == pytest.approx(0.5, rel=0.05)


def test_in_place_yaw_rate_within_10_percent(field):
    poses = drive(field, 0.0, 1.0, 4.0)
    assert yaw_rate_over(poses, 1.5, 4.0) == pytest.approx(1.0, rel=0.10)
    assert np.ptp(poses[:, 1]) < 0.02 and np.ptp(poses[:, 2]) < 0.02  # it turns on the spot


def test_speed_never_exceeds_the_spec(field):
    top = 0.0
    for _ in range(40):
        field.command_ugv(5.0, 0.0)  # far beyond the limit: the interface must clip it
        field.step()
        top = max(top, abs(field.ugv_speed()[0]))
    assert top <= rosbot.DriveLimits().v_max * 1.005
    assert top > 0.9  # and it does reach it


def test_acceleration_respects_the_limit(field):
    poses = drive(field, 1.0, 0.0, 0.5)
    speeds = np.linalg.norm(np.diff(poses[:, 1:3], axis=0), axis=1) / field.control_period
    assert np.max(np.diff(speeds)) / field.control_period <= rosbot.DriveLimits().a_max * 1.1


def track_circle(
    world: World, radius: float = 1.0, speed: float = 0.5, laps: float = 1.0
) -> np.ndarray:
    """Closed-loop circle tracking: feed-forward curvature plus radial and heading feedback."""
    cx, cy = world.ugv_pose()[0], world.ugv_pose()[1] + radius
    errors = []
    steps = int(laps * 2 * np.pi * radius / speed / world.control_period)
    for _ in range(steps):
        x, y, yaw = world.ugv_pose()
        dx, dy = x - cx, y - cy
        dist = np.hypot(dx, dy)
        tangent = np.arctan2(dy, dx) + np.pi / 2
        heading_err = np.angle(np.exp(1j * (tangent - yaw)))
        omega = speed / radius + 2.0 * heading_err + 2.0 * (dist - radius)
        world.command_ugv(speed, omega)
        world.step()
        x, y, _ = world.ugv_pose()
        errors.append(np.hypot(x - cx, y - cy) - radius)
    return np.array(errors)


def test_circle_of_radius_1_m_tracked_within_5_cm_rms(field):
    errors = track_circle(field)
    assert np.sqrt(np.mean(errors**2)) < 0.05


@pytest.mark.parametrize("fine", [0.001, 0.0005])
def test_closed_loop_converges_in_the_timestep(make_scenario, fine):
    """The 2 ms world agrees with finer steps to within 2 cm after 5 s of one closed loop."""
    scen = make_scenario(OPEN_FIELD)

    def end_point(timestep: float) -> np.ndarray:
        world = World(scen, with_uav=False)
        world.model.opt.timestep = timestep
        world.substeps = int(round(world.control_period / timestep))
        track_circle(world, laps=5.0 * 0.5 / (2 * np.pi))
        return world.ugv_pose()[:2]

    assert np.linalg.norm(end_point(0.002) - end_point(fine)) < 0.02
