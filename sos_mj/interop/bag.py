"""``sos-mj run … --bag OUT.mcap``: a mission's topics as a ROS 2 bag in MCAP storage.

:class:`BagWriter` is a :class:`~sos_mj.interop.tap.Sink`: an MCAP file of the ``ros2``
profile, each topic a channel of CDR messages with its ``ros2msg`` schema, log and
publish times the simulated stamps, and rosbag2's ``offered_qos_profiles`` channel
metadata (``/tf_static`` and the maps latched, as ROS publishes them), so Foxglove,
``ros2 bag info`` / ``ros2 bag play`` and the ``mcap`` tools open it. The file is
written beside the target under a temporary name and renamed on :meth:`close`; a
failure or :meth:`abort` leaves no partial bag and any previous file untouched.
:func:`read_bag` reads a bag back (any ROS 2 MCAP bag, a real robot's included).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path

from mcap.reader import make_reader
from mcap.writer import Writer

from sos_mj.files import OutputError, check_output
from sos_mj.interop import messages as msg

LATCHED = ("/tf_static", "/ugv/map", "/uav/map")


def _qos(latched: bool) -> str:
    """rosbag2's offered_qos_profiles (YAML) of one reliable publisher."""
    forever = "\n    sec: 2147483647\n    nsec: 4294967295"
    return (
        f"- history: 1\n  depth: {1 if latched else 10}\n  reliability: 1\n"
        f"  durability: {1 if latched else 2}\n  deadline:{forever}\n  lifespan:{forever}\n"
        f"  liveliness: 1\n  liveliness_lease_duration:{forever}\n"
        "  avoid_ros_namespace_conventions: false"
    )


class BagWriter:
    """An MCAP ROS 2 bag written to ``path`` whole on :meth:`close`, or not at all."""

    def __init__(self, path: str | os.PathLike):
        self.path = check_output(path, ".mcap")
        try:
            fd, tmp = tempfile.mkstemp(
                dir=self.path.parent, prefix=f".{self.path.name}.", suffix=".tmp"
            )
        except OSError as err:
            raise OutputError(f"{self.path}: cannot write: {err.strerror or err}") from None
        self._tmp = Path(tmp)
        self._file = os.fdopen(fd, "wb")
        self._writer = Writer(self._file)
        self._writer.start(profile="ros2", library="sos_mj")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._seq: dict[str, int] = {}

    def add_channel(self, topic: str, typename: str) -> None:
        if typename not in self._schemas:
            self._schemas[typename] = self._writer.register_schema(
                name=typename, encoding="ros2msg", data=msg.schema_text(typename).encode()
            )
        self._channels[topic] = self._writer.register_channel(
            topic=topic,
            message_encoding="cdr",
            schema_id=self._schemas[typename],
            metadata={"offered_qos_profiles": _qos(topic in LATCHED)},
        )
        self._seq[topic] = 0

    def write(self, topic: str, t: float, data: bytes) -> None:
        ns = msg.to_ns(t)
        self._writer.add_message(
            self._channels[topic],
            log_time=ns,
            data=data,
            publish_time=ns,
            sequence=self._seq[topic],
        )
        self._seq[topic] += 1

    def close(self) -> Path:
        """Finish the file and rename it onto the target; OutputError if that fails."""
        try:
            self._writer.finish()
            self._file.flush()
            os.fsync(self._file.fileno())
            self._file.close()
            os.chmod(self._tmp, 0o644)
            check_output(self.path, ".mcap")  # still a regular file or nothing: replace it
            os.replace(self._tmp, self.path)
        except OSError as err:
            self.abort()
            raise OutputError(f"{self.path}: cannot write: {err.strerror or err}") from None
        except BaseException:
            self.abort()
            raise
        return self.path

    def abort(self) -> None:
        """Throw the partial bag away."""
        with contextlib.suppress(OSError):
            self._file.close()
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self._tmp)


def read_bag(path: str | os.PathLike, topics: Iterable[str] | None = None) -> Iterator[tuple]:
    """(topic, t s, message) of each message of a ROS 2 MCAP bag, in log-time order.

    Messages are decoded with the type store of :mod:`sos_mj.interop.messages` (ROS 2
    Humble's standard types and sos_mj's own); topics of other types are skipped.
    """
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(
            topics=None if topics is None else list(topics), log_time_order=True
        ):
            if schema is None or schema.name not in msg.T:
                continue
            yield channel.topic, message.log_time * 1e-9, msg.deserialize(message.data, schema.name)


def topic_types(path: str | os.PathLike) -> dict[str, str]:
    """topic → message type of every channel of a bag."""
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None:
        return {}
    return {
        c.topic: summary.schemas[c.schema_id].name
        for c in summary.channels.values()
        if c.schema_id in summary.schemas
    }
