"""The only channel between the robots: typed messages within r_c, lossy, optionally late.

The runner owns the :class:`Radio`: it alone knows where both robots truly
are. A message travels as its encoding (:mod:`sos_mj.agents.messages`); the
receiver gets a decoded copy in its inbox. Nothing travels farther than r_c;
within r_c each message is lost with probability ``loss``, drawn from the
mission's faults generator (a perfect radio draws nothing). ``send`` returns
whether the message arrives, as a link-layer acknowledgement tells its sender;
a delivered message reaches the inbox ``latency`` s after it was sent.
"""

from __future__ import annotations

import collections
import dataclasses

import numpy as np

from sos_mj.agents.messages import Message, decode, encode


@dataclasses.dataclass(frozen=True)
class RadioParams:
    comm_radius: float = 1.0  # m, r_c
    loss: float = 0.0  # probability that a message within r_c is lost
    latency: float = 0.0  # s from sending to the receiver's inbox

    def __post_init__(self) -> None:
        if not 0.0 <= self.loss <= 1.0:
            raise ValueError(f"radio_loss must lie in [0, 1], got {self.loss}")
        if not (self.comm_radius > 0 and 0.0 <= self.latency < float("inf")):
            raise ValueError("need comm_radius > 0 and a finite latency >= 0")


@dataclasses.dataclass(frozen=True)
class Transmission:
    """One message's fate: (t, type, sender, bytes, distance m, fate)."""

    time: float
    type: str
    sender: str
    size: int
    distance: float
    fate: str  # delivered, lost, out_of_range


class Radio:
    """Messages between the UGV and the UAV, subject to range, loss and latency."""

    def __init__(self, params: RadioParams, rng: np.random.Generator | None = None):
        if params.loss > 0.0 and rng is None:
            raise ValueError("a lossy radio needs a random generator")
        self.params, self.rng = params, rng
        self.log: list[Transmission] = []
        self._queues: dict[str, collections.deque] = {
            "ugv": collections.deque(),
            "uav": collections.deque(),
        }

    def send(self, message: Message, to: str, tx_xy, rx_xy) -> bool:
        """Transmit ``message`` to ``to`` from the sender at ``tx_xy`` to the receiver at
        ``rx_xy`` (true positions, m); True when it will arrive."""
        data = encode(message)
        distance = float(np.linalg.norm(np.asarray(tx_xy)[:2] - np.asarray(rx_xy)[:2]))
        if distance > self.params.comm_radius:
            fate = "out_of_range"
        elif self.params.loss > 0.0 and self.rng.random() < self.params.loss:
            fate = "lost"
        else:
            fate = "delivered"
            self._queues[to].append((message.time + self.params.latency, data))
        self.log.append(
            Transmission(message.time, message.type, message.sender, len(data), distance, fate)
        )
        return fate == "delivered"

    def receive(self, who: str, now: float) -> list[Message]:
        """The messages that have reached ``who``'s inbox by ``now``, oldest first."""
        queue, out = self._queues[who], []
        while queue and queue[0][0] <= now + 1e-9:
            out.append(decode(queue.popleft()[1]))
        return out

    def stats(self) -> dict:
        """The mission JSON's ``radio``: counts and bytes, in all and per message type."""

        def count(entries) -> dict:
            fates = collections.Counter(e.fate for e in entries)
            return {
                "sent": len(entries),
                "delivered": fates["delivered"],
                "lost": fates["lost"],
                "out_of_range": fates["out_of_range"],
                "bytes": sum(e.size for e in entries if e.fate == "delivered"),
                "bytes_sent": sum(e.size for e in entries),
            }

        types = sorted({e.type for e in self.log})
        return {
            **count(self.log),
            "by_type": {t: count([e for e in self.log if e.type == t]) for t in types},
        }
