"""Rendezvous point x_r (paper Sec. V-E.1, Algorithm 1).

The UAV steps along the predicted UGV trajectory V_g and picks the first point
it can reach, flying straight at constant speed v_a from where it is now, no
later than the UGV gets there.

Algorithm 1 as printed compares the absolute test time t_i with the flight
*duration* t_a and never tests the point at t_now. Here like is compared with
like: point k qualifies when t_now + ‖x_a − x̂_g(k)‖ / v_a ≤ t̂(k), and every
point of the trajectory is tested, so a UAV already over the UGV meets it at
the first point. Points whose time is before t_now can never qualify.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class Rendezvous:
    """Where and when the UAV meets the UGV."""

    point: np.ndarray  # (2,) m, x_r
    index: int  # into the predicted trajectory
    time: float  # s, the UGV's predicted time at x_r
    uav_arrival: float  # s, t_now + flight time to x_r
    reachable: bool  # False: no point qualified and x_r is the trajectory's last point


def rendezvous_point(
    uav_xy: np.ndarray,
    uav_speed: float,
    traj_xy: np.ndarray,
    traj_t: np.ndarray,
    t_now: float,
) -> Rendezvous:
    """First predicted UGV point the UAV reaches no later than the UGV.

    uav_xy: (2,) m, x_a. uav_speed: m/s, v_a > 0. traj_xy: (N, 2) m and
    traj_t: (N,) s, the predicted trajectory V_g with absolute times.
    t_now: s. Falls back to the last point (``reachable=False``) if none
    qualifies, as Algorithm 1 does when it runs off the end of V_g.
    """
    traj_xy = np.asarray(traj_xy, dtype=float)
    traj_t = np.asarray(traj_t, dtype=float)
    if len(traj_xy) == 0 or traj_xy.shape != (len(traj_t), 2):
        raise ValueError(
            f"need a non-empty (N, 2) trajectory with (N,) times, got "
            f"{traj_xy.shape} and {traj_t.shape}"
        )
    if not uav_speed > 0.0:
        raise ValueError(f"uav_speed must be positive, got {uav_speed}")
    arrival = t_now + np.linalg.norm(traj_xy - np.asarray(uav_xy, dtype=float), axis=1) / uav_speed
    in_time = arrival <= traj_t
    reachable = bool(in_time.any())
    k = int(np.argmax(in_time)) if reachable else len(traj_xy) - 1
    return Rendezvous(
        point=traj_xy[k].copy(),
        index=k,
        time=float(traj_t[k]),
        uav_arrival=float(arrival[k]),
        reachable=reachable,
    )
