"""The ROSbot's unicycle interface: (v, ω) commands to wheel velocity servos.

Numbers are Husarion's (rosbot_ros description and diff_drive_controller
configuration); models/rosbot/README.md lists them with their sources.
"""

from __future__ import annotations

import dataclasses

import numpy as np

WHEEL_RADIUS = 0.0425  # m
WHEEL_SEPARATION = 0.186  # m, effective (controller config)
WHEEL_SPEED_MAX = 24.0  # rad/s, wheel joint velocity limit
FOOTPRINT_HALF = (0.0985, 0.113)  # m, half length and half width incl. the wheels
RADIUS = float(np.hypot(*FOOTPRINT_HALF))  # m, circumscribed radius for inflation


@dataclasses.dataclass(frozen=True)
class DriveLimits:
    """Command limits of the ROSbot's controller."""

    v_max: float = 1.0  # m/s
    omega_max: float = 3.14  # rad/s
    a_max: float = 1.0  # m/s², linear acceleration
    # rad/s²: the same wheel-rim acceleration as a_max, applied to turning
    alpha_max: float = 2 * 1.0 / WHEEL_SEPARATION


def unicycle_to_wheels(v, omega) -> np.ndarray:
    """Wheel speeds (..., 2) [left, right] in rad/s for v (m/s) and ω (rad/s).

    Both wheels scale down together when one would pass the joint limit, so the
    path curvature v/ω is kept.
    """
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    half = 0.5 * WHEEL_SEPARATION * omega
    wheels = np.stack([(v - half) / WHEEL_RADIUS, (v + half) / WHEEL_RADIUS], axis=-1)
    peak = np.max(np.abs(wheels), axis=-1, keepdims=True)
    scale = np.minimum(1.0, WHEEL_SPEED_MAX / np.maximum(peak, 1e-12))
    return wheels * scale


def wheels_to_unicycle(wheels) -> tuple[np.ndarray, np.ndarray]:
    """(v, ω) of wheel speeds (..., 2) [left, right] in rad/s."""
    wheels = np.asarray(wheels, dtype=float)
    v = 0.5 * WHEEL_RADIUS * (wheels[..., 0] + wheels[..., 1])
    omega = WHEEL_RADIUS * (wheels[..., 1] - wheels[..., 0]) / WHEEL_SEPARATION
    return v, omega


def limit_command(v, omega, v_prev, omega_prev, dt: float, limits: DriveLimits = DriveLimits()):
    """Clip (v, ω) to the speed limits and the acceleration limits over a period dt (s).

    Works elementwise on arrays, so a batch of robots is limited in one call.
    """
    v = np.clip(v, -limits.v_max, limits.v_max)
    omega = np.clip(omega, -limits.omega_max, limits.omega_max)
    dv = limits.a_max * dt
    dw = limits.alpha_max * dt
    v = np.clip(v, np.asarray(v_prev) - dv, np.asarray(v_prev) + dv)
    omega = np.clip(omega, np.asarray(omega_prev) - dw, np.asarray(omega_prev) + dw)
    return v, omega


def yaw_of(quat) -> np.ndarray:
    """Heading (rad) of MuJoCo quaternions (..., 4) [w, x, y, z]."""
    q = np.asarray(quat, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
