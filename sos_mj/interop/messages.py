"""ROS 2 messages of a mission: types, CDR bytes and schema text, without a ROS installation.

The standard types (sensor_msgs, nav_msgs, geometry_msgs, tf2_msgs) come from the
``rosbags`` type store of ROS 2 Humble; two of sos_mj's own are registered beside them:

``sos_mj_msgs/msg/RadioMessage`` (``/radio``), one message the radio between the robots
carried or lost::

    string type                    # what it carries: "state_report" (UGV → UAV) or "waypoints"
    string sender                  # "ugv" or "uav"
    builtin_interfaces/Time stamp  # simulated time it was sent
    uint32 bytes                   # the message's encoded size, what the radio carried
    bool delivered                 # false: lost on the way (MissionConfig.radio_loss)

``sos_mj_msgs/msg/MissionEvent`` (``/events``), one event of the mission JSON::

    builtin_interfaces/Time stamp  # the event's t
    string kind                    # start, state, waypoints, detection, delivery, end, ...
    string detail

:func:`serialize` gives a message's CDR bytes (the encoding of ``ros2 bag record``),
:func:`schema_text` its ``ros2msg`` schema (the definition with its dependencies, as
rosbag2's MCAP storage writes it) and :func:`deserialize` reads CDR bytes back.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

RADIO_TYPE = "sos_mj_msgs/msg/RadioMessage"
EVENT_TYPE = "sos_mj_msgs/msg/MissionEvent"

_RADIO_MSG = """\
string type
string sender
builtin_interfaces/Time stamp
uint32 bytes
bool delivered
"""
_EVENT_MSG = """\
builtin_interfaces/Time stamp
string kind
string detail
"""

TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)
TYPESTORE.register(
    get_types_from_msg(_RADIO_MSG, RADIO_TYPE) | get_types_from_msg(_EVENT_MSG, EVENT_TYPE)
)
T = TYPESTORE.types  # typename -> message class

# /uav/map cell values (nav_msgs/OccupancyGrid holds int8 0..100 and -1): the UAV's
# terrain classes (mapping.grid.Terrain: free 0, obstacle 1, mud 2, water 3; -1 unknown)
UAV_MAP_VALUES = {-1: -1, 0: 0, 1: 100, 2: 40, 3: 70}
# /ugv/map cell values: the UGV's occupancy (mapping.grid: -1 unknown, 0 free, 1 occupied)
UGV_MAP_VALUES = {-1: -1, 0: 0, 1: 100}


@dataclasses.dataclass(frozen=True)
class RadioRecord:
    """One message on the radio, as ``/radio`` carries it (see the module docstring)."""

    type: str
    sender: str
    t: float  # s, simulated time
    bytes: int
    delivered: bool


def serialize(msg) -> bytes:
    return bytes(TYPESTORE.serialize_cdr(msg, msg.__msgtype__))


def deserialize(data: bytes, typename: str):
    return TYPESTORE.deserialize_cdr(data, typename)


def schema_text(typename: str) -> str:
    return TYPESTORE.generate_msgdef(typename, ros_version=2)[0]


# ----------------------------------------------------------------------------- builders


def stamp(t: float):
    """builtin_interfaces/Time of ``t`` s (rounded to the nanosecond)."""
    ns = to_ns(t)
    return T["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def to_ns(t: float) -> int:
    return int(round(t * 1e9))


def header(t: float, frame: str):
    return T["std_msgs/msg/Header"](stamp=stamp(t), frame_id=frame)


def quaternion(w: float, x: float, y: float, z: float):
    return T["geometry_msgs/msg/Quaternion"](x=float(x), y=float(y), z=float(z), w=float(w))


def yaw_quaternion(yaw: float):
    return quaternion(np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))


def point(x: float, y: float, z: float = 0.0):
    return T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=float(z))


def vector3(x: float, y: float, z: float):
    return T["geometry_msgs/msg/Vector3"](x=float(x), y=float(y), z=float(z))


def pose(position, quat):
    """geometry_msgs/Pose of a position (3,) and a MuJoCo quaternion (4,) [w, x, y, z]."""
    return T["geometry_msgs/msg/Pose"](position=point(*position), orientation=quaternion(*quat))


def laser_scan(
    t: float, frame: str, ranges: np.ndarray, hit: np.ndarray, max_range: float, rate: float
):
    """A 360° scan in its sensor frame: beam i at i · 2π / n from the sensor's x axis.

    Beams without a return within ``max_range`` read +inf (REP 117).
    """
    n = len(ranges)
    values = np.where(hit, ranges, np.inf).astype(np.float32)
    return T["sensor_msgs/msg/LaserScan"](
        header=header(t, frame),
        angle_min=0.0,
        angle_max=float(2 * np.pi * (n - 1) / n),
        angle_increment=float(2 * np.pi / n),
        time_increment=0.0,  # every beam of a scan is cast at one instant
        scan_time=float(1.0 / rate),
        range_min=0.0,
        range_max=float(max_range),
        ranges=values,
        intensities=np.zeros(0, dtype=np.float32),
    )


def odometry(t: float, frame: str, child: str, qpos7: np.ndarray, lin_body, ang_body):
    """nav_msgs/Odometry: the free joint's pose in ``frame``, twist in the body frame."""
    zeros = np.zeros(36)
    return T["nav_msgs/msg/Odometry"](
        header=header(t, frame),
        child_frame_id=child,
        pose=T["geometry_msgs/msg/PoseWithCovariance"](
            pose=pose(qpos7[:3], qpos7[3:7]), covariance=zeros
        ),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](
            twist=twist(lin_body, ang_body), covariance=zeros
        ),
    )


def twist(linear, angular):
    return T["geometry_msgs/msg/Twist"](linear=vector3(*linear), angular=vector3(*angular))


def transform(t: float, parent: str, child: str, position, quat):
    return T["geometry_msgs/msg/TransformStamped"](
        header=header(t, parent),
        child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](
            translation=vector3(*position), rotation=quaternion(*quat)
        ),
    )


def tf_message(transforms):
    return T["tf2_msgs/msg/TFMessage"](transforms=list(transforms))


def occupancy_grid(t: float, frame: str, cells: np.ndarray, values: dict[int, int], spec):
    """nav_msgs/OccupancyGrid of a map (ny, nx) on GridSpec ``spec``, codes → ``values``."""
    lut = np.full(256, -1, dtype=np.int8)
    for code, value in values.items():
        lut[code & 0xFF] = value
    data = lut[np.asarray(cells, dtype=np.int8).view(np.uint8)]
    ny, nx = spec.shape
    info = T["nav_msgs/msg/MapMetaData"](
        map_load_time=stamp(t),
        resolution=float(spec.res),
        width=nx,
        height=ny,
        origin=pose((spec.origin[0], spec.origin[1], 0.0), (1.0, 0.0, 0.0, 0.0)),
    )
    return T["nav_msgs/msg/OccupancyGrid"](
        header=header(t, frame), info=info, data=data.ravel().astype(np.int8)
    )


def path(t: float, frame: str, xy: np.ndarray | None):
    """nav_msgs/Path through the points (k, 2) m (empty for None)."""
    points = np.zeros((0, 2)) if xy is None else np.asarray(xy, dtype=float).reshape(-1, 2)
    poses = [
        T["geometry_msgs/msg/PoseStamped"](
            header=header(t, frame), pose=pose((x, y, 0.0), (1.0, 0.0, 0.0, 0.0))
        )
        for x, y in points
    ]
    return T["nav_msgs/msg/Path"](header=header(t, frame), poses=poses)


def pose_array(t: float, frame: str, xy: np.ndarray | None):
    points = np.zeros((0, 2)) if xy is None else np.asarray(xy, dtype=float).reshape(-1, 2)
    return T["geometry_msgs/msg/PoseArray"](
        header=header(t, frame),
        poses=[pose((x, y, 0.0), (1.0, 0.0, 0.0, 0.0)) for x, y in points],
    )


def radio(record: RadioRecord):
    return T[RADIO_TYPE](
        type=record.type,
        sender=record.sender,
        stamp=stamp(record.t),
        bytes=int(record.bytes),
        delivered=bool(record.delivered),
    )


def event(t: float, kind: str, detail: str):
    return T[EVENT_TYPE](stamp=stamp(t), kind=kind, detail=detail)
