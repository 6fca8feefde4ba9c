"""Sensor rates on simulated time."""

from __future__ import annotations

# Simulated time advances in float steps (0.1 s control periods); without the
# slack, a 10 Hz sensor polled every 0.1 s would skip a period now and then.
_SLACK = 1e-9


class Throttle:
    """Says when a sensor of ``rate`` Hz is due, polled at arbitrary simulated times (s).

    The first poll is always due; after that a poll is due once ``1 / rate`` s
    have passed since the last due poll.
    """

    def __init__(self, rate: float) -> None:
        if not rate > 0:
            raise ValueError(f"rate must be positive, got {rate}")
        self.period = 1.0 / rate
        self._next: float | None = None

    def ready(self, time: float) -> bool:
        if self._next is not None and time + _SLACK < self._next:
            return False
        self._next = time + self.period
        return True
