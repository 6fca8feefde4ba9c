"""``--bag``: the mission as a ROS 2 MCAP bag, read back topic by topic."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from sos_mj import cli
from sos_mj.experiments.record import run_recorded
from sos_mj.files import OutputError
from sos_mj.interop import messages as msg
from sos_mj.interop import record as interop_record
from sos_mj.interop.bag import BagWriter, read_bag, topic_types
from sos_mj.interop.tap import UAV_TOPICS, UGV_TOPICS, MissionTap
from sos_mj.mapping.grid import Terrain
from sos_mj.mission.runner import MissionConfig
from sos_mj.mission.uav_explore import UavExplore
from sos_mj.scenario.load import load_scenario
from sos_mj.sensing.lidar import Lidar, LidarParams
from sos_mj.sim import rosbot
from sos_mj.sim.world import World

# the UAV maps a route round the wall while the UGV waits, then hands it over; over a lossy
# radio some messages are lost (seed 0)
SMALL = """<mujoco model="small">
  <custom><numeric name="ct_mud_a" data="0.5"/></custom>
  <worldbody>
    <geom name="floor" type="plane" size="2 1.2 0.1"/>
    <site name="start" pos="-1.5 0 0"/>
    <site name="goal" pos="1.5 0 0"/>
    <geom name="obstacle_a" type="box" pos="0 0.4 0.3" size="0.15 0.5 0.3"/>
    <geom name="mud_a" type="box" pos="0.8 -0.6 0.003" size="0.3 0.3 0.003"/>
  </worldbody>
</mujoco>
"""


class _Spy:
    """Keeps every scan the runner took (t, scan) and the mission run."""

    def __init__(self):
        self.scans = {}

    def start(self, run):
        self.run = run

    def __call__(self, world):
        if self.run.ctx.last_scan is not None:
            t, scan = self.run.ctx.last_scan
            self.scans[round(t, 6)] = scan


class _Both:
    def __init__(self, *obs):
        self.obs = obs

    def start(self, run):
        for o in self.obs:
            o.start(run)

    def __call__(self, world):
        for o in self.obs:
            o(world)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("bag") / "small.xml"
    path.write_text(SMALL)
    return path


@pytest.fixture(scope="module")
def explore(small):
    """UAV Explore over a lossy radio, recorded into a bag, with a spy beside the tap."""
    out = small.parent / "explore.mcap"
    strategy, spy = UavExplore(), _Spy()
    writer = BagWriter(out)
    tap = MissionTap([writer])
    result, _ = run_recorded(
        small, strategy, 0, MissionConfig(radio_loss=0.6), observer=_Both(spy, tap)
    )
    counts = tap.finish(result.mission_time_s)
    writer.close()
    by_topic = {}
    for topic, t, m in read_bag(out):
        by_topic.setdefault(topic, []).append((t, m))
    return {
        "path": out,
        "result": result,
        "strategy": strategy,
        "spy": spy,
        "counts": counts,
        "msgs": by_topic,
    }


def test_every_topic_is_there_with_its_standard_type(explore):
    assert topic_types(explore["path"]) == UGV_TOPICS | UAV_TOPICS
    assert set(explore["msgs"]) == set(UGV_TOPICS | UAV_TOPICS) - set()  # none is empty
    assert {t: len(m) for t, m in explore["msgs"].items()} == explore["counts"]


def test_message_counts_are_duration_times_rate(explore):
    duration = explore["result"].mission_time_s
    msgs = explore["msgs"]
    for topic in (
        "/ugv/scan",
        "/ugv/odom",
        "/ugv/cmd_vel",
        "/tf",
        "/ugv/path",
        "/uav/route",
        "/uav/particles",
    ):
        assert len(msgs[topic]) == round(duration * 10.0), topic
    for topic in ("/ugv/map", "/uav/map"):
        assert len(msgs[topic]) == math.ceil(duration * 1.0 - 1e-9), topic
    assert len(msgs["/tf_static"]) == 1
    for topic, rate in (("/ugv/odom", 10.0), ("/ugv/scan", 10.0), ("/ugv/map", 1.0)):
        stamps = np.array([t for t, _ in msgs[topic]])
        assert np.allclose(stamps, np.arange(len(stamps)) / rate, atol=1e-9), topic
        header = np.array(
            [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for _, m in msgs[topic]]
        )
        assert np.allclose(header, stamps, atol=1e-9)


def test_odometry_is_the_mission_trajectory(explore):
    traj = explore["result"].trajectory  # [t, x, y, yaw] per control cycle, t = 0 … T
    odom = explore["msgs"]["/ugv/odom"]
    assert len(odom) == len(traj) - 1 and traj[-1, 0] == pytest.approx(
        explore["result"].mission_time_s
    )
    for (t, m), row in zip(odom, traj[:-1], strict=True):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        assert t == pytest.approx(row[0], abs=1e-9)
        assert (p.x, p.y) == (row[1], row[2])
        assert float(rosbot.yaw_of([q.w, q.x, q.y, q.z])) == pytest.approx(row[3], abs=1e-12)
        assert m.header.frame_id == "map" and m.child_frame_id == "ugv/base_link"
    tf = explore["msgs"]["/tf"]
    for (_, o), (_, f) in zip(odom, tf, strict=True):
        ugv, uav = f.transforms
        assert (ugv.child_frame_id, uav.child_frame_id) == ("ugv/base_link", "uav/base_link")
        assert ugv.transform.translation.x == o.pose.pose.position.x
    moving = [m.twist.twist.linear.x for _, m in odom if abs(m.twist.twist.linear.x) > 0.2]
    assert moving and max(moving) < 0.6  # forward speed in the base frame (cruise 0.5 m/s)


def test_scans_are_the_lidar_scans_of_their_steps(explore):
    scans = explore["msgs"]["/ugv/scan"]
    spy = explore["spy"].scans
    # the spy sees what an observer sees: every scan before T (one at T ends no period)
    assert sorted(spy) == [round(t, 6) for t, _ in scans]
    for t, m in scans:
        taken = spy[round(t, 6)]
        expected = np.where(taken.hit, taken.ranges, np.inf).astype(np.float32)
        assert np.array_equal(m.ranges, expected)
        assert m.header.frame_id == "ugv/laser" and len(m.ranges) == 360
        assert m.angle_increment == pytest.approx(2 * np.pi / 360)
        assert m.range_max == pytest.approx(2.0)


def test_commands_hold_the_ugv_until_the_handover(explore):
    delivered = next(e.t for e in explore["result"].events if e.kind == "delivery")
    cmds = explore["msgs"]["/ugv/cmd_vel"]
    before = [m for t, m in cmds if t <= delivered]
    after = [m for t, m in cmds if t > delivered + 0.5]
    assert before and all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in before)
    assert any(m.linear.x > 0.1 for m in after)


def test_radio_and_events_are_all_there(explore):
    radio = explore["msgs"]["/radio"]
    log = explore["spy"].run.radio.log  # every transmission, in the order sent
    assert [(m.type, m.sender, m.bytes, m.delivered) for _, m in radio] == [
        (e.type, e.sender, e.size, e.fate == "delivered") for e in log
    ]
    assert [t for t, _ in radio] == pytest.approx([e.time for e in log])
    assert all(m.bytes > 0 for _, m in radio)
    assert any(not m.delivered for _, m in radio)  # a radio losing 60 % lost some
    reports = [m for _, m in radio if m.type == "state_report"]
    assert reports and all(m.sender == "ugv" for m in reports)
    (ok,) = [(t, m) for t, m in radio if m.delivered and m.type == "waypoints"]
    delivery = next(e for e in explore["result"].events if e.kind == "delivery")
    assert ok[0] == pytest.approx(delivery.t, abs=1e-9)
    events = explore["msgs"]["/events"]
    assert [(m.kind, m.detail) for _, m in events] == [
        (e.kind, e.detail) for e in explore["result"].events
    ]
    assert [t for t, _ in events] == pytest.approx([e.t for e in explore["result"].events])
    assert events[-1][1].kind == "end"


def test_maps_hold_the_robots_maps(explore):
    run = explore["spy"].run
    _, last = explore["msgs"]["/ugv/map"][-1]
    ny, nx = run.ugv.map.spec.shape
    assert (last.info.height, last.info.width) == (ny, nx)
    assert last.info.resolution == pytest.approx(0.1)
    grid = np.asarray(last.data).reshape(ny, nx)
    assert set(np.unique(grid)) <= {-1, 0, 100} and (grid == 100).any()
    _, uav = explore["msgs"]["/uav/map"][-1]
    cells = np.asarray(uav.data).reshape(uav.info.height, uav.info.width)
    assert set(np.unique(cells)) <= set(msg.UAV_MAP_VALUES.values())
    # the mud patch at (0.8, -0.6) is mapped as mud, the wall at (0, 0.4) as obstacle
    terrain = run.overlay.known_map
    spec = run.overlay.map_spec
    iy, ix = spec.world_to_cell(np.array([0.8, -0.6]))
    assert terrain[iy, ix] == Terrain.MUD and cells[iy, ix] == 40
    iy, ix = spec.world_to_cell(np.array([0.0, 0.4]))
    assert cells[iy, ix] == 100
    route = explore["msgs"]["/ugv/path"][-1][1]
    assert len(route.poses) >= 2


def test_a_noise_free_scan_equals_a_fresh_lidar_cast_from_the_logged_pose(small, tmp_path):
    out = tmp_path / "alone.mcap"
    config = MissionConfig(lidar=LidarParams(noise_std=0.0))
    result, written, _ = interop_record.run_with_topics(small, "ugv_alone", 0, config, bag=out)
    assert written == [out] and result.outcome == "reached"
    odom = {round(t, 6): m for _, t, m in read_bag(out, ["/ugv/odom"])}
    world = World(load_scenario(small), with_uav=False)
    lidar = Lidar(world.model, LidarParams())
    checked = 0
    for _, t, m in read_bag(out, ["/ugv/scan"]):
        p = odom[round(t, 6)].pose.pose
        world.data.qpos[:7] = [
            p.position.x,
            p.position.y,
            p.position.z,
            p.orientation.w,
            p.orientation.x,
            p.orientation.y,
            p.orientation.z,
        ]
        mujoco.mj_forward(world.model, world.data)
        scan = lidar.scan(world.data)
        assert np.array_equal(m.ranges, np.where(scan.hit, scan.ranges, np.inf).astype(np.float32))
        checked += scan.hit.any()
    assert checked > 10  # the wall was in range for many of them


def test_the_bag_changes_nothing_in_the_mission(small, tmp_path):
    plain, _ = run_recorded(small, "ugv_alone", 3)
    tapped, _, _ = interop_record.run_with_topics(small, "ugv_alone", 3, bag=tmp_path / "a.mcap")
    assert np.array_equal(plain.trajectory, tapped.trajectory)
    assert plain.events == tapped.events


def test_cli_writes_the_bag_and_nothing_else(small, tmp_path, capsys):
    out = tmp_path / "run.mcap"
    assert cli.main(["run", str(small), "--strategy", "ugv_alone", "--bag", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]
    assert "/ugv/scan" in topic_types(out)


@pytest.mark.parametrize(
    "target, reason",
    [
        ("missing/run.mcap", "directory .* does not exist"),
        ("run.bag", "the file name must end in .mcap"),
        ("adir.mcap", "is a directory"),
    ],
)
def test_cli_refuses_a_bad_bag_path_in_one_line(small, tmp_path, capsys, target, reason):
    (tmp_path / "adir.mcap").mkdir()
    out = tmp_path / target
    code = cli.main(["run", str(small), "--strategy", "ugv_alone", "--bag", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith(f"error: {out}")
    assert __import__("re").search(reason, err[0])


def test_port_without_foxglove_is_a_usage_error(small, capsys):
    assert cli.main(["run", str(small), "--strategy", "ugv_alone", "--port", "9000"]) == 2
    assert capsys.readouterr().err.strip() == "error: --port needs --foxglove"


def test_a_failed_mission_leaves_no_partial_bag(small, tmp_path, monkeypatch):
    out = tmp_path / "run.mcap"
    out.write_bytes(b"the previous bag")

    def explode(self, t):
        if t > 2.0:
            raise RuntimeError("boom")
        return []

    monkeypatch.setattr(MissionTap, "_take_maps", explode)
    with pytest.raises(RuntimeError, match="boom"):
        interop_record.run_with_topics(small, "ugv_alone", 0, bag=out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]
    assert out.read_bytes() == b"the previous bag"


def test_a_bag_that_cannot_be_renamed_into_place_is_an_output_error(tmp_path):
    out = tmp_path / "gone.mcap"
    writer = BagWriter(out)
    writer.add_channel("/events", msg.EVENT_TYPE)
    out.mkdir()  # a directory took the name meanwhile
    with pytest.raises(OutputError, match="is a directory"):
        writer.close()
    assert [p.name for p in tmp_path.iterdir()] == ["gone.mcap"] and out.is_dir()
    assert Path(out).is_dir()
