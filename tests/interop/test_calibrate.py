"""``sos-mj calibrate``: C_t recovered from a recorded mission, with C_t unknown to the fit."""

import contextlib
import io
import json
import re

import mujoco
import numpy as np
import pytest

from sos_mj import cli, provenance
from sos_mj.interop import messages as msg
from sos_mj.interop.bag import BagWriter, read_bag
from sos_mj.interop.calibrate import calibrate
from sos_mj.interop.record import run_with_topics
from sos_mj.scenario.load import load_scenario
from sos_mj.sim.world import WHEELS, World

# three bands across the arena, each wider than the robot drives in a window or two, and
# one small patch off the route that the log never crosses
BANDS = """<mujoco model="bands">
  <custom>
    <numeric name="ct_mud_a" data="{a}"/>
    <numeric name="ct_mud_b" data="{b}"/>
    <numeric name="ct_mud_c" data="{c}"/>
    <numeric name="ct_mud_off" data="0.3"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="5 1.5 0.1"/>
    <site name="start" pos="-4.6 0 0"/>
    <site name="goal" pos="4.6 0 0"/>
    <geom name="mud_a" type="box" pos="-2.6 0 0.003" size="0.6 1.5 0.003"/>
    <geom name="mud_b" type="box" pos="0 0 0.003" size="0.6 1.5 0.003"/>
    <geom name="mud_c" type="box" pos="2.6 0 0.003" size="0.6 1.5 0.003"/>
    <geom name="mud_off" type="box" pos="-4 1.2 0.003" size="0.2 0.2 0.003"/>
  </worldbody>
</mujoco>
"""
UNKNOWN = {"a": 0.5, "b": 0.5, "c": 0.5}  # what the fit is given: every patch at the default


def _bands(folder, name, **cts):
    path = folder / f"{name}.xml"
    path.write_text(BANDS.format(**cts))
    return path


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cal")
    truth = {"a": 0.25, "b": 0.5, "c": 0.8}
    scene = _bands(folder, "bands", **truth)
    bag = folder / "bands.mcap"
    result, _, _ = run_with_topics(scene, "ugv_alone", 0, bag=bag)
    assert result.outcome == "reached"
    return folder, bag, {f"mud_{k}": v for k, v in truth.items()}


@pytest.fixture(scope="module")
def calibrated(recorded):
    """``sos-mj calibrate`` of the recorded bag: (its output folder, calibration.json, stdout)."""
    folder, bag, _ = recorded
    unknown = _bands(folder, "unknown", **UNKNOWN)
    out = folder / "out"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = cli.main(["calibrate", str(bag), "--scenario", str(unknown), "--out", str(out)])
    assert code == 0
    return out, json.loads((out / "calibration.json").read_text()), printed.getvalue()


def test_cli_recovers_each_ct_within_5_percent(recorded, calibrated):
    _, _, truth = recorded
    out, report, printed = calibrated
    assert "not crossed in the log (kept as in the scenario): mud_off" in printed
    assert set(report["ct"]) == set(truth) and report["unobserved"] == ["mud_off"]
    assert report["code_version"] == provenance.code_version()
    for name, ct in truth.items():
        fit = report["ct"][name]
        assert fit["value"] == pytest.approx(ct, rel=0.05), name
        assert fit["low"] <= fit["value"] <= fit["high"] and fit["windows"] >= 2
    fitted = load_scenario(out / "unknown_calibrated.xml")
    cts = {p.footprint.name: p.ct for p in fitted.info.mud}
    for name, ct in truth.items():
        assert cts[name] == pytest.approx(ct, rel=0.05)
        assert abs(cts[name] - report["ct"][name]["value"]) < 1e-4
    assert cts["mud_off"] == 0.3  # not crossed: kept
    assert (out / "sysid" / "calibration_bands" / "report.html").is_file()
    assert (out / "sysid" / "calibration_bands" / "params_x_hat.yaml").is_file()


def test_a_real_robots_odom_frame_log_calibrates_the_same(recorded, calibrated, tmp_path):
    """A ROSbot 2R's bag (Husarion's names): /odometry/filtered in its ``odom`` frame (origin
    at the start), /cmd_vel, /scan."""
    folder, bag, truth = recorded
    _, report, _ = calibrated
    unknown = load_scenario(_bands(tmp_path, "unknown", **UNKNOWN))
    sx, sy, syaw = unknown.info.start
    real = tmp_path / "rosbot.mcap"
    writer = BagWriter(real)
    writer.add_channel("/odometry/filtered", "nav_msgs/msg/Odometry")
    writer.add_channel("/cmd_vel", "geometry_msgs/msg/Twist")
    writer.add_channel("/scan", "sensor_msgs/msg/LaserScan")  # present, not used
    c, s = np.cos(-syaw), np.sin(-syaw)
    for topic, t, m in read_bag(bag, ["/ugv/odom", "/ugv/cmd_vel"]):
        if topic == "/ugv/odom":
            p = m.pose.pose.position
            x, y = p.x - sx, p.y - sy
            q = m.pose.pose.orientation
            yaw = 2 * np.arctan2(q.z, q.w) - syaw
            odom = msg.odometry(
                t,
                "odom",
                "base_link",
                np.array(
                    [c * x - s * y, s * x + c * y, 0.0, np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]
                ),
                (m.twist.twist.linear.x, m.twist.twist.linear.y, 0.0),
                (0.0, 0.0, m.twist.twist.angular.z),
            )
            writer.write("/odometry/filtered", t, msg.serialize(odom))
        else:
            writer.write("/cmd_vel", t, msg.serialize(m))
    writer.close()
    cal = calibrate(real, unknown)
    assert {p.name: round(p.value, 3) for p in cal.patches} == pytest.approx(
        {name: round(fit["value"], 3) for name, fit in report["ct"].items()}, abs=2e-3
    )
    for p in cal.patches:
        assert p.value == pytest.approx(truth[p.name], rel=0.05)


def test_a_bag_without_odometry_is_one_error_line(tmp_path, capsys):
    bag = tmp_path / "empty.mcap"
    writer = BagWriter(bag)
    writer.add_channel("/events", msg.EVENT_TYPE)
    writer.close()
    scene = _bands(tmp_path, "s", **UNKNOWN)
    code = cli.main(["calibrate", str(bag), "--scenario", str(scene), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert re.match(rf"error: {re.escape(str(bag))}: needs nav_msgs/Odometry on /ugv/odom", err[0])
    assert not (tmp_path / "o").exists()


def test_a_missing_bag_is_one_error_line(tmp_path, capsys):
    scene = _bands(tmp_path, "s", **UNKNOWN)
    assert cli.main(["calibrate", str(tmp_path / "no.mcap"), "--scenario", str(scene)]) == 2
    assert capsys.readouterr().err.strip() == f"error: {tmp_path / 'no.mcap'}: no such file"


@pytest.mark.slow
@pytest.mark.parametrize(
    "strategy, cts, seed",
    [
        ("ugv_alone", {"a": 0.3, "b": 0.45, "c": 0.6}, 1),
        ("proposed", {"a": 0.35, "b": 0.7, "c": 0.4}, 2),
        ("ugv_alone", {"a": 0.8, "b": 0.55, "c": 0.25}, 3),
    ],
)
def test_round_trips_over_the_range(tmp_path, strategy, cts, seed):
    scene = _bands(tmp_path, "truth", **cts)
    bag = tmp_path / "run.mcap"
    run_with_topics(scene, strategy, seed, bag=bag)
    cal = calibrate(bag, load_scenario(_bands(tmp_path, "unknown", **UNKNOWN)))
    assert {p.name for p in cal.patches} == {"mud_a", "mud_b", "mud_c"}
    for p in cal.patches:
        assert p.value == pytest.approx(cts[p.name[-1]], rel=0.05), p


# open floor and one patch: the drive is fitted on the floor, C_t on the patch
FIELD = """<mujoco model="field">
  <custom><numeric name="ct_mud_a" data="{a}"/></custom>
  <worldbody>
    <geom name="floor" type="plane" size="6 6 0.1"/>
    <site name="start" pos="-3 -3 0"/>
    <site name="goal" pos="5 5 0"/>
    <geom name="mud_a" type="box" pos="3.5 -3 0.003" size="1.5 1.5 0.003"/>
  </worldbody>
</mujoco>
"""
# (v m/s, ω rad/s, seconds): curves both ways, a turn in place, straights, then across the
# patch at the end; the floor windows turn enough to tell the yaw response
DRIVE = [(0.5, 0.0, 2.0), (0.4, 0.8, 3.0), (0.4, -0.8, 3.0), (0.0, 1.0, 2.0),
         (0.5, 0.3, 3.0), (0.3, -1.0, 2.5), (0.6, 0.0, 2.0)]  # fmt: skip


def _drive_bag(path, scen, speed_response, floor_friction):
    """A scripted drive of a robot whose wheels deliver ``speed_response`` of the command on
    a floor of friction ``floor_friction``, logged as /ugv/odom and /ugv/cmd_vel."""
    world = World(scen, with_uav=False)
    model = world.model
    for w in WHEELS:
        model.actuator_gear[model.actuator(f"rosbot/wheel_{w}").id, 0] = 1.0 / speed_response
    model.geom_friction[model.geom("floor").id, 0] = floor_friction
    writer = BagWriter(path)
    writer.add_channel("/ugv/odom", "nav_msgs/msg/Odometry")
    writer.add_channel("/ugv/cmd_vel", "geometry_msgs/msg/Twist")
    qadr = int(model.joint("rosbot/root").qposadr[0])
    vadr = int(model.joint("rosbot/root").dofadr[0])
    for v, omega, seconds in DRIVE:
        for _ in range(int(round(seconds * 10))):
            t = world.time
            q, dq = world.data.qpos[qadr : qadr + 7], world.data.qvel[vadr : vadr + 6]
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, q[3:7])
            lin = rot.reshape(3, 3).T @ dq[:3]
            odom = msg.odometry(t, "map", "ugv/base_link", q.copy(), lin, dq[3:6].copy())
            writer.write("/ugv/odom", t, msg.serialize(odom))
            world.command_ugv(v, omega)
            cmd = world.command
            writer.write(
                "/ugv/cmd_vel", t, msg.serialize(msg.twist((cmd[0], 0, 0), (0, 0, cmd[1])))
            )
            world.step()
    writer.close()


def test_the_drives_speed_and_yaw_response_are_recovered_within_5_percent(tmp_path):
    path = tmp_path / "field.xml"
    path.write_text(FIELD.format(a=0.5))
    scen = load_scenario(path)
    bag = tmp_path / "drive.mcap"
    _drive_bag(bag, scen, speed_response=0.9, floor_friction=0.8)
    cal = calibrate(bag, scen)
    drive = {p.name: p for p in cal.drive}
    assert set(drive) == {"speed_response", "floor_friction"}
    assert drive["speed_response"].value == pytest.approx(0.9, rel=0.05)
    assert drive["floor_friction"].value == pytest.approx(0.8, rel=0.05)
    # the nominal drive reads as nominal
    nominal = tmp_path / "nominal.mcap"
    _drive_bag(nominal, scen, speed_response=1.0, floor_friction=0.6)
    drive = {p.name: p.value for p in calibrate(nominal, scen).drive}
    assert drive == pytest.approx({"speed_response": 1.0, "floor_friction": 0.6}, rel=0.05)
