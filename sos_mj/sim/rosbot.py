"""The ROSbot's unicycle interface: (v, ω) commands to wheel velocity servos.

Numbers are Husarion's (rosbot_ros description and diff_drive_controller
configuration); models/rosbot/README.md lists them with their sources.
"""

from __future__ import annotations

import dataclasses

import numba
import numpy as np

WHEEL_RADIUS = 0.0425  # m
WHEEL_SEPARATION_NOMINAL = 0.186  # m, rosbot_ros diff_drive_controller wheel_separation
# Skid steer: the controller multiplies the separation by an ICR coefficient. Husarion set
# 1.36 by eye on their office floor and note it varies with the ground; ours is measured on
# the model's own floor contact (rubber mu 0.6) so that turning in place and a 1 m circle
# both reach the commanded yaw rate (tests/physics/test_rosbot.py, `sos-mj fidelity`).
ICR_COEFFICIENT = 1.48
WHEEL_SEPARATION = WHEEL_SEPARATION_NOMINAL * ICR_COEFFICIENT  # m, effective
ACTUATOR_SIDES = (0, 1, 0, 1)  # actuators fl, fr, rl, rr take the left (0) or right (1) speed
WHEEL_SPEED_MAX = 24.0  # rad/s, wheel joint velocity limit
FOOTPRINT_HALF = (0.0985, 0.113)  # m, half length and half width incl. the wheels
RADIUS = float(np.hypot(*FOOTPRINT_HALF))  # m, circumscribed radius for inflation


@dataclasses.dataclass(frozen=True)
class DriveLimits:
    """Command limits of the ROSbot's controller."""

    v_max: float = 1.0  # m/s
    omega_max: float = 3.14  # rad/s
    a_max: float = 1.0  # m/s², linear acceleration
    alpha_max: float = 4.0  # rad/s², angular acceleration (rosbot_ros controller config)


def unicycle_to_wheels(v, omega) -> np.ndarray:
    """Wheel speeds (..., 2) [left, right] in rad/s for v (m/s) and ω (rad/s).

    Both wheels scale down together when one would pass the joint limit, so the
    path curvature v/ω is kept.
    """
    v = np.asarray(v, dtype=float)
    omega = np.asarray(omega, dtype=float)
    half = 0.5 * WHEEL_SEPARATION * omega
    left, right = (v - half) / WHEEL_RADIUS, (v + half) / WHEEL_RADIUS
    peak = np.maximum(np.abs(left), np.abs(right))
    scale = np.minimum(1.0, WHEEL_SPEED_MAX / np.maximum(peak, 1e-12))
    # ufuncs rather than np.stack / np.max: the particles call this every control period
    wheels = np.empty((*left.shape, 2))
    wheels[..., 0], wheels[..., 1] = left * scale, right * scale
    return wheels


def wheel_targets(v, omega) -> np.ndarray:
    """Servo targets (..., 4) in actuator order [fl, fr, rl, rr], rad/s, for v and ω."""
    return unicycle_to_wheels(v, omega)[..., ACTUATOR_SIDES]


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
    dv = limits.a_max * dt
    dw = limits.alpha_max * dt
    # np.minimum / np.maximum, the same numbers as np.clip at a tenth of its call overhead
    v = np.minimum(np.maximum(v, -limits.v_max), limits.v_max)
    omega = np.minimum(np.maximum(omega, -limits.omega_max), limits.omega_max)
    v = np.minimum(np.maximum(v, np.asarray(v_prev) - dv), np.asarray(v_prev) + dv)
    omega = np.minimum(np.maximum(omega, np.asarray(omega_prev) - dw), np.asarray(omega_prev) + dw)
    return v, omega


def yaw_of(quat) -> np.ndarray:
    """Heading (rad) of MuJoCo quaternions (..., 4) [w, x, y, z]."""
    q = np.asarray(quat, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def noisy_commands_to_targets(
    v: np.ndarray,
    omega: np.ndarray,
    noise: np.ndarray,
    sigma: tuple[float, float],
    command: np.ndarray,
    dt: float,
    targets: np.ndarray,
    limits: DriveLimits = DriveLimits(),
) -> None:
    """A robot batch's control period in one compiled pass, in place.

    Adds ``sigma`` (σ_v m/s, σ_ω rad/s) times ``noise`` (2, n) to the commands v, ω
    (n,), limits them as :func:`limit_command` does from ``command`` (n, 2), the
    commands of the period before, which it overwrites with the limited ones, and
    writes their :func:`wheel_targets` into ``targets`` (n, 4): the same numbers, bit
    for bit, for a tenth of the numpy calls' overhead (the particles run it every
    period).
    """
    _noisy_commands_to_targets(
        np.asarray(v, dtype=float),
        np.asarray(omega, dtype=float),
        noise,
        float(sigma[0]),
        float(sigma[1]),
        command,
        limits.a_max * dt,
        limits.alpha_max * dt,
        limits.v_max,
        limits.omega_max,
        targets,
    )


@numba.njit(cache=True)
def _noisy_commands_to_targets(
    v, omega, noise, sigma_v, sigma_omega, command, dv, dw, v_max, omega_max, targets
):  # pragma: no cover - compiled
    sides = ACTUATOR_SIDES
    for i in range(len(v)):
        vi = _clip(v[i] + sigma_v * noise[0, i], -v_max, v_max)
        wi = _clip(omega[i] + sigma_omega * noise[1, i], -omega_max, omega_max)
        vi = _clip(vi, command[i, 0] - dv, command[i, 0] + dv)
        wi = _clip(wi, command[i, 1] - dw, command[i, 1] + dw)
        command[i, 0], command[i, 1] = vi, wi
        half = 0.5 * WHEEL_SEPARATION * wi
        left, right = (vi - half) / WHEEL_RADIUS, (vi + half) / WHEEL_RADIUS
        peak = _maximum(abs(left), abs(right))
        scale = _minimum(1.0, WHEEL_SPEED_MAX / _maximum(peak, 1e-12))
        for j in range(len(sides)):
            targets[i, j] = (right if sides[j] else left) * scale


@numba.njit(cache=True, inline="always")
def _maximum(a, b):  # pragma: no cover - compiled
    """np.maximum on scalars: NaN wins, so a NaN command still reaches the divergence check."""
    return a if a >= b or a != a else b


@numba.njit(cache=True, inline="always")
def _minimum(a, b):  # pragma: no cover - compiled
    """np.minimum on scalars, NaN winning likewise."""
    return a if a <= b or a != a else b


@numba.njit(cache=True, inline="always")
def _clip(x, lo, hi):  # pragma: no cover - compiled
    """np.minimum(np.maximum(x, lo), hi) on scalars."""
    return _minimum(_maximum(x, lo), hi)
