"""Rendezvous triggers (paper Sec. V-E.2, eq. 13–15, and the event trigger).

Self trigger: Δ_X = S_X(X̂) − S_X(X*) (eq. 13) is how much the UAV's best path
beats the path the UGV would drive alone. The UAV keeps exploring while Δ_X
grows and flies back once it has fallen clearly below its peak, i.e. the UGV
has started to waste the improvement (eq. 15), provided the improvement is
still worth the trip (eq. 14).

Event trigger: fly back when the rendezvous point x_r has come within δ_t of
the rerouting checkpoint x_c, so the UAV meets the UGV before it gets there.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class TriggerParams:
    """Thresholds of the triggers; the paper gives no values, these are ours.

    delta_x and delta_m are in the units of S_X: seconds of travel at the UGV's
    cruise speed (:func:`sos_mj.agents.uav_decisions.delta_x`).
    """

    delta_x: float = 2.0  # s, δ_X, least improvement of travel time worth a rendezvous (eq. 14)
    delta_m: float = 0.5  # s, δ_m, noise margin below the peak Δ_max (eq. 15)
    delta_t: float = 2.0  # m, δ_t, checkpoint-to-rendezvous distance of the event trigger

    def __post_init__(self) -> None:
        if self.delta_m < 0.0 or self.delta_t < 0.0:
            raise ValueError("delta_m and delta_t must be non-negative")


class SelfTrigger:
    """Eq. 14–15 over a stream of Δ_X values.

    ``update`` returns True on the one update at which the trigger fires:
    Δ_X > δ_X and Δ_X < Δ_max − δ_m, with Δ_max the largest Δ_X seen since the
    last reset, this update included. After firing it stays latched (``fired``)
    and returns False until :meth:`reset`, which the mission calls once the new
    waypoints are delivered, so one rendezvous is asked for once.
    """

    def __init__(self, params: TriggerParams) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        """Forget the peak and re-arm."""
        self.delta_max = -math.inf  # Δ_max
        self.fired = False

    def update(self, delta_x: float) -> bool:
        """Feed one Δ_X (eq. 13); True if the trigger fires now.

        A NaN (no comparison possible this cycle) is ignored. ``inf`` (the UGV's
        own path is blocked) raises Δ_max to inf, after which any finite Δ_X
        above δ_X fires.
        """
        delta_x = float(delta_x)
        if math.isnan(delta_x):
            return False
        self.delta_max = max(self.delta_max, delta_x)
        if self.fired:
            return False
        worth_it = delta_x > self.params.delta_x  # eq. 14
        past_peak = delta_x < self.delta_max - self.params.delta_m  # eq. 15
        self.fired = worth_it and past_peak
        return self.fired


def event_trigger(
    checkpoint_xy: np.ndarray, rendezvous_xy: np.ndarray, delta_t: float
) -> bool | np.ndarray:
    """‖x_c − x_r‖ < δ_t for points (..., 2) m; a bool for single points."""
    gap = np.linalg.norm(
        np.asarray(checkpoint_xy, dtype=float) - np.asarray(rendezvous_xy, dtype=float), axis=-1
    )
    close = gap < delta_t
    return bool(close) if np.ndim(close) == 0 else close
