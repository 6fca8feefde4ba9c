"""The ROSbot model against its published specs and the unicycle interface."""

import re

import mujoco
import numpy as np
import pytest

from sos_mj.sim import paths, rosbot
from sos_mj.sim.world import World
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
    wheel_mass = (
        model.body_mass[model.body("wheel_left").id] + model.body_mass[model.body("wheel_right").id]
    )
    assert wheel_mass == pytest.approx(4 * spec["wheel_mass"])
    assert model.geom("wheel_left_collision").size[0] == pytest.approx(spec["wheel_radius"])
    left, right = model.body("wheel_left").pos, model.body("wheel_right").pos
    assert left[1] - right[1] == pytest.approx(spec["wheel_separation"])
    front = model.geom("wheel_fl_visual").pos
    rear = model.geom("wheel_rl_visual").pos
    assert front[0] - rear[0] == pytest.approx(spec["wheelbase"])
    assert 2 * front[1] == pytest.approx(spec["track"])
    box = 2 * model.geom("chassis_collision").size
    assert box == pytest.approx([spec["body_length"], spec["body_width"], spec["body_height"]])
    servo = model.actuator("wheel_left")
    assert servo.forcerange[1] == pytest.approx(spec["wheel_torque_max"])
    assert servo.ctrlrange[1] == pytest.approx(spec["wheel_speed_max"])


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
