"""What the robots say to each other: typed radio messages, encoded to bytes.

Every message has a type, a sender, a time (s of mission time when it was
sent) and a size: the length of its encoding, which is what the radio
carries. The receiver gets :func:`decode` of those bytes, never the sender's
objects, so nothing crosses that the encoding does not hold.

``StateReport`` (UGV → UAV) is what the UGV knows of itself: its own state
estimate (base pose, wheel angles, twist and wheel rates, and the drive's
command in force), the waypoints it still holds and the obstacle cells of its
LiDAR map, which the UAV needs to simulate the UGV's own planner in its
particles (Sec. V-D: each particle is the UGV navigating alone, so it must
start from what the UGV knows). The map travels as packed bits, compressed.
A UGV navigating by the frontier (``UgvParams.navigation == "frontier"``) adds
its known (observed) cells, a second such layer after the first: its particles
must know which cells it may plan through. A report without it encodes to
exactly the bytes it did before the layer existed.

``Waypoints`` (UAV → UGV) carries at most K waypoints (Sec. III: a small
number of waypoint coordinates).
"""

from __future__ import annotations

import dataclasses
import struct
import zlib

import numpy as np

MAX_WAYPOINTS = 32  # K, the most waypoints one message may carry (paper Sec. III)

_HEADER = struct.Struct("<BBd")  # type, sender, time
_SENDERS = ("ugv", "uav")


@dataclasses.dataclass(frozen=True, eq=False)
class StateReport:
    """UGV → UAV: the UGV's own estimate of its state, its waypoints and its obstacle map."""

    sender: str
    time: float  # s
    qpos: np.ndarray  # (11,) base position, orientation quaternion, four wheel angles
    qvel: np.ndarray  # (10,) base twist (body rates as a gyro reads them), four wheel rates
    command: np.ndarray  # (2,) (v m/s, ω rad/s) the drive is executing
    waypoints: np.ndarray  # (k, 2) m the UGV still tracks; (0, 2) in Final Goal
    obstacles: np.ndarray  # (ny, nx) bool, occupied cells of the UGV's map
    known: np.ndarray | None = None  # (ny, nx) bool, its observed cells (frontier navigation)

    type = "state_report"

    @property
    def xy(self) -> np.ndarray:
        """The position (2,) m the UGV believes it is at."""
        return self.qpos[:2]


@dataclasses.dataclass(frozen=True, eq=False)
class Waypoints:
    """UAV → UGV: an ordered waypoint list X_g (k <= K, 2) m ending at x_d."""

    sender: str
    time: float  # s
    waypoints: np.ndarray

    type = "waypoints"

    def __post_init__(self) -> None:
        if len(self.waypoints) > MAX_WAYPOINTS:
            raise ValueError(
                f"one message carries at most {MAX_WAYPOINTS} waypoints, got {len(self.waypoints)}"
            )


Message = StateReport | Waypoints
_TYPES = (StateReport, Waypoints)


def encode(message: Message) -> bytes:
    """The bytes the radio carries for ``message``."""
    head = _HEADER.pack(_TYPES.index(type(message)), _SENDERS.index(message.sender), message.time)
    if isinstance(message, Waypoints):
        return head + _array(message.waypoints)
    parts = [
        head,
        _array(message.qpos),
        _array(message.qvel),
        _array(message.command),
        _array(message.waypoints),
        _mask(message.obstacles),
    ]
    if message.known is not None:
        parts.append(_mask(message.known))  # trailing: its absence keeps the old bytes
    return b"".join(parts)


def decode(data: bytes) -> Message:
    """The message whose encoding is ``data``."""
    kind, sender, time = _HEADER.unpack_from(data)
    at = _HEADER.size
    if _TYPES[kind] is Waypoints:
        waypoints, at = _read_array(data, at)
        return Waypoints(_SENDERS[sender], time, waypoints.reshape(-1, 2))
    qpos, at = _read_array(data, at)
    qvel, at = _read_array(data, at)
    command, at = _read_array(data, at)
    waypoints, at = _read_array(data, at)
    obstacles, at = _read_mask(data, at)
    known = _read_mask(data, at)[0] if at < len(data) else None
    return StateReport(
        _SENDERS[sender], time, qpos, qvel, command, waypoints.reshape(-1, 2), obstacles, known
    )


def _mask(mask) -> bytes:
    """A bool layer (ny, nx) as its shape, then its packed bits compressed."""
    mask = np.asarray(mask, dtype=bool)
    bits = zlib.compress(np.packbits(mask).tobytes(), 6)
    return struct.pack("<IIi", *mask.shape, len(bits)) + bits


def _read_mask(data: bytes, at: int) -> tuple[np.ndarray, int]:
    ny, nx, n = struct.unpack_from("<IIi", data, at)
    at += 12
    bits = np.frombuffer(zlib.decompress(data[at : at + n]), dtype=np.uint8)
    return np.unpackbits(bits, count=ny * nx).astype(bool).reshape(ny, nx), at + n


def _array(values) -> bytes:
    values = np.ascontiguousarray(values, dtype="<f8").ravel()
    return struct.pack("<I", len(values)) + values.tobytes()


def _read_array(data: bytes, at: int) -> tuple[np.ndarray, int]:
    (n,) = struct.unpack_from("<I", data, at)
    at += 4
    values = np.frombuffer(data, dtype="<f8", count=n, offset=at).copy()
    return values, at + 8 * n
