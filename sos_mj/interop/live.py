"""``sos-mj run … --foxglove [--port P]``: a mission's topics live in Foxglove.

:class:`LiveServer` is a :class:`~sos_mj.interop.tap.Sink` that serves the topics on a
Foxglove WebSocket server (the Foxglove SDK; protocol ``foxglove.sdk.v1``, the successor
of ``foxglove.websocket.v1``) bound to 127.0.0.1 only. Messages go out as the bag holds
them (CDR with ``ros2msg`` schemas) and the server broadcasts the simulated time, so
Foxglove's clock is the mission's. The mission is held to real time (``pace`` simulated
seconds per second), so it can be watched as it runs: connect Foxglove to
``ws://127.0.0.1:P``.
"""

from __future__ import annotations

import logging
import time

import foxglove

from sos_mj.interop import messages as msg

log = logging.getLogger(__name__)

HOST = "127.0.0.1"  # this machine only
DEFAULT_PORT = 8765  # Foxglove's


class LiveServer:
    """A Foxglove WebSocket server on 127.0.0.1:``port`` (0: any free port); :meth:`close`
    stops it."""

    def __init__(self, topics: dict[str, str], port: int = DEFAULT_PORT, pace: float | None = 1.0):
        """``topics``: topic → message type of every channel (``tap.topics_for``); the
        channels exist before the server starts, so a client never sees one half made."""
        if pace is not None and not pace > 0:
            raise ValueError(f"pace must be positive, got {pace}")
        self.pace = pace
        self.context = foxglove.Context()
        self._channels: dict[str, foxglove.Channel] = {}
        for topic, typename in topics.items():
            schema = foxglove.Schema(
                name=typename, encoding="ros2msg", data=msg.schema_text(typename).encode()
            )
            self._channels[topic] = foxglove.Channel(
                topic, schema=schema, message_encoding="cdr", context=self.context
            )
        try:
            self.server = foxglove.start_server(
                name="sos_mj",
                host=HOST,
                port=port,
                context=self.context,
                capabilities=[foxglove.Capability.Time],
            )
        except Exception as err:  # the SDK raises its own error for a port in use
            raise OSError(f"cannot serve on {HOST}:{port}: {err}") from None
        self._wall0: float | None = None
        self._time = -1
        log.info("Foxglove server on ws://%s:%d", HOST, self.port)

    @property
    def port(self) -> int:
        return int(self.server.port)

    @property
    def url(self) -> str:
        return f"ws://{HOST}:{self.port}"

    def add_channel(self, topic: str, typename: str) -> None:
        if topic not in self._channels:
            raise ValueError(f"{topic} was not among the server's topics")

    def write(self, topic: str, t: float, data: bytes) -> None:
        if self.pace is not None:
            now = time.monotonic()
            if self._wall0 is None:
                self._wall0 = now - t / self.pace
            wait = self._wall0 + t / self.pace - now
            if wait > 0:
                time.sleep(wait)
        ns = msg.to_ns(t)
        if ns > self._time:  # Foxglove's clock follows the mission's
            self._time = ns
            self.server.broadcast_time(ns)
        self._channels[topic].log(data, log_time=ns)

    def close(self) -> None:
        for channel in self._channels.values():
            channel.close()
        self.server.stop()
