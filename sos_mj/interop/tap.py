"""A mission as ROS 2 topics: a :class:`~sos_mj.mission.runner.MissionObserver`.

:class:`MissionTap` watches a mission the way the video recorder does (it is passed to
``mission.runner.run`` as its observer, and only reads) and turns what it sees into
ROS 2 messages with simulated time stamps, handed as CDR bytes to its sinks (an MCAP
bag, :mod:`sos_mj.interop.bag`; a Foxglove server, :mod:`sos_mj.interop.live`).

Topics (frames: ``map``, ``ugv/base_link``, ``ugv/laser``, ``uav/base_link``):

=================  ============================  ==========================================
topic              type                          what, when
=================  ============================  ==========================================
/ugv/scan          sensor_msgs/LaserScan         each LiDAR scan the UGV took, stamped when
                                                 taken (the LiDAR's rate); no return: +inf
/ugv/odom          nav_msgs/Odometry             UGV base pose in ``map``, twist in the base
                                                 frame; control rate
/ugv/cmd_vel       geometry_msgs/Twist           (v, ω) in force over each control period
                                                 (after the drive limits), at its start
/tf                tf2_msgs/TFMessage            map → ugv/base_link, map → uav/base_link;
                                                 control rate
/tf_static         tf2_msgs/TFMessage            ugv/base_link → ugv/laser, once at t = 0
/ugv/map           nav_msgs/OccupancyGrid        the UGV's LiDAR map: -1 unknown, 0 free,
                                                 100 occupied; map rate (1 Hz)
/uav/map           nav_msgs/OccupancyGrid        the UAV's terrain classes as values:
                                                 -1 unknown, 0 free, 40 mud, 70 water,
                                                 100 obstacle; map rate
/ugv/path          nav_msgs/Path                 the route the UGV follows (its planner's
                                                 route, then the delivered waypoints);
                                                 control rate
/uav/route         nav_msgs/Path                 the route the UAV holds for the UGV (MPPI-
                                                 refined X' once it has one, else X*)
/uav/particles     geometry_msgs/PoseArray       the virtual particles; control rate
/radio             sos_mj_msgs/RadioMessage      every message the radio carried or lost
/events            sos_mj_msgs/MissionEvent      every event of the mission JSON
=================  ============================  ==========================================

The periodic topics (odom, cmd_vel, tf, maps, paths, particles) and the scans cover the
mission's time as ``[0, T)``, the video's convention: a mission of T seconds gives
``ceil(T × rate)`` messages of a topic (T × rate for the 10 Hz ones), sample k at the
first physics state with t ≥ k / rate. The final state at t = T is the JSON's last
trajectory row; ``/radio`` and ``/events`` keep everything, the ``end`` event at T
included. The UAV's topics exist only in missions with a UAV.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable, Sequence
from typing import Protocol

import mujoco
import numpy as np

from sos_mj.interop import messages as msg
from sos_mj.interop.messages import RadioRecord
from sos_mj.mission.runner import MissionRun
from sos_mj.sensing.lidar import SITE as LIDAR_SITE

log = logging.getLogger(__name__)

MAP_FRAME = "map"
UGV_FRAME = "ugv/base_link"
LASER_FRAME = "ugv/laser"
UAV_FRAME = "uav/base_link"

UGV_TOPICS = {
    "/ugv/scan": "sensor_msgs/msg/LaserScan",
    "/ugv/odom": "nav_msgs/msg/Odometry",
    "/ugv/cmd_vel": "geometry_msgs/msg/Twist",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/ugv/map": "nav_msgs/msg/OccupancyGrid",
    "/ugv/path": "nav_msgs/msg/Path",
    "/radio": msg.RADIO_TYPE,
    "/events": msg.EVENT_TYPE,
}
UAV_TOPICS = {
    "/uav/map": "nav_msgs/msg/OccupancyGrid",
    "/uav/route": "nav_msgs/msg/Path",
    "/uav/particles": "geometry_msgs/msg/PoseArray",
}
_EPS = 1e-9


class Sink(Protocol):
    """Where a tap's messages go: topics are announced first, then messages in time order."""

    def add_channel(self, topic: str, typename: str) -> None: ...

    def write(self, topic: str, t: float, data: bytes) -> None: ...


@dataclasses.dataclass(frozen=True)
class TapRates:
    """Rates (Hz of simulated time) of the periodic topics; None: the control rate."""

    state: float | None = None  # odom, tf, paths, particles
    maps: float = 1.0  # /ugv/map, /uav/map

    def __post_init__(self) -> None:
        if (self.state is not None and not self.state > 0) or not self.maps > 0:
            raise ValueError("rates must be positive")


def topics_for(with_uav: bool) -> dict[str, str]:
    """topic → message type of a mission's topics (the UAV's only with a UAV)."""
    return dict(UGV_TOPICS) | (dict(UAV_TOPICS) if with_uav else {})


def radio_record(entry) -> RadioRecord:
    """``/radio``'s record of one :class:`~sos_mj.mission.radio.Transmission`: its type,
    sender, send time, encoded size and whether it arrived (lost and out of range: not)."""
    return RadioRecord(entry.type, entry.sender, entry.time, entry.size, entry.fate == "delivered")


@dataclasses.dataclass
class _Periodic:
    rate: float
    topics: tuple[str, ...]
    take: Callable[[float], list[tuple[str, object]]]
    k: int = 0

    def due(self, now: float) -> bool:
        return now >= self.k / self.rate - _EPS


class MissionTap:
    """Observes a mission and writes its topics to ``sinks``; call :meth:`finish` after."""

    def __init__(self, sinks: Sequence[Sink], rates: TapRates = TapRates()):
        self.sinks = list(sinks)
        self.rates = rates
        self.counts: dict[str, int] = {}
        self._pending: list[tuple[float, int, str, bytes, bool]] = []
        self._seq = 0
        self._run: MissionRun | None = None
        self._events = 0
        self._radio = 0
        self._scan = None
        self._cmd_k = -1

    # ------------------------------------------------------------------ observer

    def start(self, run: MissionRun) -> None:
        self._run = run
        ctx, world = run.ctx, run.world
        self.topics = topics_for(world.with_uav)
        for topic, typename in self.topics.items():
            self.counts[topic] = 0
            for sink in self.sinks:
                sink.add_channel(topic, typename)
        model = world.model
        self._ugv_q = int(model.joint("rosbot/root").qposadr[0])
        self._ugv_v = int(model.joint("rosbot/root").dofadr[0])
        self._uav_q = int(model.joint("crazyflie/root").qposadr[0]) if world.with_uav else None
        self._control_rate = ctx.config.control_rate
        state_rate = self.rates.state or ctx.config.control_rate
        self._periodic = [
            _Periodic(state_rate, ("/ugv/odom", "/tf", "/ugv/path"), self._take_state)
        ]
        if world.with_uav:
            self._periodic.append(
                _Periodic(state_rate, ("/uav/route", "/uav/particles"), self._take_uav)
            )
        self._periodic.append(_Periodic(self.rates.maps, ("/ugv/map",), self._take_maps))
        self._emit(0.0, "/tf_static", msg.tf_message([self._laser_mount(model)]), window=True)
        self(world)

    def __call__(self, world) -> None:
        now = world.time
        self._flush(now)
        self._poll(now)
        for p in self._periodic:
            while p.due(now):
                t = p.k / p.rate
                for topic, message in p.take(t):
                    self._emit(t, topic, message, window=True)
                p.k += 1

    def _poll(self, now: float) -> None:
        """The scan, command, events and radio messages that appeared since the last call."""
        run = self._run
        ctx = run.ctx
        last = ctx.last_scan
        if last is not None and last is not self._scan:
            self._scan = last
            t, scan = last
            lidar = ctx.config.lidar
            self._emit(
                t,
                "/ugv/scan",
                msg.laser_scan(t, LASER_FRAME, scan.ranges, scan.hit, lidar.max_range, lidar.rate),
                window=True,
            )
        k = math.floor((now - _EPS) * self._control_rate)  # the period now under way
        if k > self._cmd_k and now > _EPS:
            self._cmd_k = k
            v, omega = run.world.command
            self._emit(
                k / self._control_rate,
                "/ugv/cmd_vel",
                msg.twist((v, 0.0, 0.0), (0.0, 0.0, omega)),
                window=True,
            )
        for e in ctx.events[self._events :]:
            self._emit(e.t, "/events", msg.event(e.t, e.kind, e.detail), window=False)
        self._events = len(ctx.events)
        if "/radio" in self.topics:
            sent = run.radio.log if run.radio is not None else []
            for r in map(radio_record, sent[self._radio :]):  # only what is new since
                self._emit(r.t, "/radio", msg.radio(r), window=False)
            self._radio = len(sent)

    # ------------------------------------------------------------------ samples

    def _take_state(self, t: float) -> list[tuple[str, object]]:
        run = self._run
        data = run.world.data
        q = data.qpos[self._ugv_q : self._ugv_q + 7]
        v = data.qvel[self._ugv_v : self._ugv_v + 6]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, q[3:7])
        lin_body = rot.reshape(3, 3).T @ v[:3]  # free joint: linear velocity in world axes
        odom = msg.odometry(t, MAP_FRAME, UGV_FRAME, q, lin_body, v[3:6])  # angular: body
        tfs = [msg.transform(t, MAP_FRAME, UGV_FRAME, q[:3], q[3:7])]
        if self._uav_q is not None:
            u = data.qpos[self._uav_q : self._uav_q + 7]
            tfs.append(msg.transform(t, MAP_FRAME, UAV_FRAME, u[:3], u[3:7]))
        return [
            ("/ugv/odom", odom),
            ("/tf", msg.tf_message(tfs)),
            ("/ugv/path", msg.path(t, MAP_FRAME, ugv_route(run.ugv))),
        ]

    def _take_uav(self, t: float) -> list[tuple[str, object]]:
        overlay = self._run.overlay
        route = particles = None
        if overlay is not None:
            route = overlay.mppi if overlay.mppi is not None else overlay.astar
            particles = overlay.particles
        return [
            ("/uav/route", msg.path(t, MAP_FRAME, route)),
            ("/uav/particles", msg.pose_array(t, MAP_FRAME, particles)),
        ]

    def _take_maps(self, t: float) -> list[tuple[str, object]]:
        run = self._run
        ugv_map = run.ugv.map
        out = [
            (
                "/ugv/map",
                msg.occupancy_grid(
                    t, MAP_FRAME, ugv_map.occupancy, msg.UGV_MAP_VALUES, ugv_map.spec
                ),
            )
        ]
        if self._uav_q is not None:
            overlay = run.overlay
            if overlay is not None and overlay.known_map is not None:
                cells, spec = overlay.known_map, overlay.map_spec or ugv_map.spec
            else:  # nothing seen yet
                cells, spec = np.full(ugv_map.spec.shape, -1, dtype=np.int8), ugv_map.spec
            out.append(
                ("/uav/map", msg.occupancy_grid(t, MAP_FRAME, cells, msg.UAV_MAP_VALUES, spec))
            )
        return out

    def _laser_mount(self, model):
        """ugv/base_link → ugv/laser, from the model at its reference pose."""
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        site = model.site(LIDAR_SITE).id
        body = int(model.joint("rosbot/root").bodyid[0])
        rot_b = data.xmat[body].reshape(3, 3)
        offset = rot_b.T @ (data.site_xpos[site] - data.xpos[body])
        rel = rot_b.T @ data.site_xmat[site].reshape(3, 3)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rel.ravel())
        return msg.transform(0.0, UGV_FRAME, LASER_FRAME, offset, quat)

    # ------------------------------------------------------------------ output

    def _emit(self, t: float, topic: str, message, window: bool) -> None:
        self._pending.append((t, self._seq, topic, msg.serialize(message), window))
        self._seq += 1

    def _flush(self, now: float, final: bool = False) -> None:
        """Hand on what is stamped before ``now`` (a later state exists, so t < T)."""

        def is_ready(p) -> bool:
            return p[0] < now - _EPS or (final and not p[4])

        ready = [p for p in self._pending if is_ready(p)]
        if not ready:
            return
        self._pending = [p for p in self._pending if not is_ready(p)]
        for t, _, topic, data, _ in sorted(ready):
            self.counts[topic] += 1
            for sink in self.sinks:
                sink.write(topic, t, data)

    def finish(self, duration: float) -> dict[str, int]:
        """Hand on the rest: everything before ``duration`` (T), and all events and radio
        messages; the samples at T are left out. Returns the message count per topic."""
        self._poll(duration)
        self._flush(duration, final=True)
        self._pending = []
        return dict(self.counts)


def ugv_route(ugv) -> np.ndarray | None:
    """The route the UGV follows: its planner's route, then the waypoints beyond it."""
    route = ugv.route
    waypoints = np.asarray(ugv.waypoints, dtype=float).reshape(-1, 2)
    if route is None:
        return waypoints if len(waypoints) else None
    return np.vstack([route, waypoints[1:]]) if len(waypoints) > 1 else np.asarray(route)
