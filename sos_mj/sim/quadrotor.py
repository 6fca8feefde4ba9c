"""Cascaded flight controller of the Crazyflie: position → velocity → attitude → moments.

The outer loops turn an xy position or velocity setpoint at a fixed height into a
desired acceleration; the thrust vector m(a + g) fixes the desired body z axis
and collective thrust; a geometric attitude controller on SO(3) (Lee, Leok and
McClamroch, CDC 2010) turns the attitude error into body moments. It runs every
physics step, as the Crazyflie's own attitude loop runs at 500 Hz.
"""

from __future__ import annotations

import dataclasses
import math

MASS = 0.027  # kg
INERTIA = (2.3951e-5, 2.3951e-5, 3.2347e-5)  # kg·m²
GRAVITY = 9.81  # m/s²
THRUST_MAX = 0.58  # N, actuator range
MOMENT_MAX = (0.006, 0.006, 0.0015)  # N·m, actuator ranges


@dataclasses.dataclass(frozen=True)
class FlightGains:
    """Loop gains; defaults give a 3 m step in < 3 s with < 10 % overshoot."""

    kp_xy: float = 3.0  # 1/s, position → velocity
    kp_z: float = 4.0  # 1/s
    kv_xy: float = 6.0  # 1/s, velocity → acceleration
    kv_z: float = 8.0  # 1/s
    a_max: float = 4.0  # m/s², horizontal acceleration limit (about 22° tilt)
    v_max: float = 1.5  # m/s, horizontal speed limit (3 × the UGV's cruise, paper Sec. VI)
    vz_max: float = 1.0  # m/s
    k_att: float = 0.015  # N·m/rad: ω_n ≈ 25 rad/s on the Crazyflie's inertia
    k_rate: float = 0.0011  # N·m·s/rad: damping ratio ≈ 0.9


@dataclasses.dataclass(frozen=True)
class Setpoint:
    """Either a position (xy) or a velocity (xy) target, at height z (m)."""

    z: float
    xy: tuple[float, float] | None = None  # m
    vxy: tuple[float, float] | None = None  # m/s
    yaw: float = 0.0  # rad


def desired_velocity(pos, setpoint: Setpoint, gains: FlightGains) -> tuple[float, float, float]:
    """Velocity command (m/s) from the position (3,) m and the setpoint."""
    if setpoint.xy is not None:
        vx = gains.kp_xy * (setpoint.xy[0] - pos[0])
        vy = gains.kp_xy * (setpoint.xy[1] - pos[1])
    elif setpoint.vxy is not None:
        vx, vy = float(setpoint.vxy[0]), float(setpoint.vxy[1])
    else:
        vx = vy = 0.0
    speed = math.hypot(vx, vy)
    if speed > gains.v_max:
        vx, vy = vx * gains.v_max / speed, vy * gains.v_max / speed
    vz = _clip(gains.kp_z * (setpoint.z - pos[2]), gains.vz_max)
    return vx, vy, vz


def desired_acceleration(
    pos, vel, setpoint: Setpoint, gains: FlightGains
) -> tuple[float, float, float]:
    """Acceleration command (m/s²) from the position and velocity (3,) and the setpoint:
    the velocity loop, its horizontal part limited to ``a_max``."""
    vx, vy, vz = desired_velocity(pos, setpoint, gains)
    ax, ay = gains.kv_xy * (vx - vel[0]), gains.kv_xy * (vy - vel[1])
    a_norm = math.hypot(ax, ay)
    if a_norm > gains.a_max:
        ax, ay = ax * gains.a_max / a_norm, ay * gains.a_max / a_norm
    az = gains.kv_z * (vz - vel[2])
    return ax, ay, az


def control(
    pos, vel, quat, gyro, setpoint: Setpoint, gains: FlightGains = FlightGains()
) -> list[float]:
    """Actuator controls [thrust N, roll, pitch, yaw moments N·m].

    pos, vel: world position (3,) m and velocity (3,) m/s; quat: body orientation
    [w, x, y, z]; gyro: body angular velocity (3,) rad/s. Scalar arithmetic on
    purpose: it runs every physics step, where numpy's per-call cost dominates.
    :func:`control_reference` written out in scalars, operation for operation (tested
    equal, bit for bit): the world calls it 500 times per simulated second, where the
    helpers' calls and tuples cost more than MuJoCo's step of the whole world.
    """
    ax, ay, az = desired_acceleration(pos, vel, setpoint, gains)
    fx, fy, fz = MASS * ax, MASS * ay, MASS * (az + GRAVITY)
    # R from the quaternion (rows r0., r1., r2.), as _quat_to_mat
    w, x, y, z = float(quat[0]), float(quat[1]), float(quat[2]), float(quat[3])
    r00, r01, r02 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    r10, r11, r12 = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    thrust = min(max(fx * r02 + fy * r12 + fz * r22, 0.0), THRUST_MAX)
    # R_d's columns: the body axes b_x, b_y, b_z wanted, as _desired_rotation
    fn = max(math.sqrt(fx * fx + fy * fy + fz * fz), 1e-9)
    zx, zy, zz = fx / fn, fy / fn, fz / fn
    cx, cy = math.cos(setpoint.yaw), math.sin(setpoint.yaw)
    yx, yy, yz = zy * 0.0 - zz * cy, zz * cx - zx * 0.0, zx * cy - zy * cx
    yn = math.sqrt(yx * yx + yy * yy + yz * yz)
    yx, yy, yz = yx / yn, yy / yn, yz / yn
    xx, xy, xz = yy * zz - yz * zy, yz * zx - yx * zz, yx * zy - yy * zx
    # the off-diagonal entries m_ij of R_dᵀR, as _attitude_error
    m21 = 0.0 + zx * r01 + zy * r11 + zz * r21
    m12 = 0.0 + yx * r02 + yy * r12 + yz * r22
    m02 = 0.0 + xx * r02 + xy * r12 + xz * r22
    m20 = 0.0 + zx * r00 + zy * r10 + zz * r20
    m10 = 0.0 + yx * r00 + yy * r10 + yz * r20
    m01 = 0.0 + xx * r01 + xy * r11 + xz * r21
    e0, e1, e2 = 0.5 * (m21 - m12), 0.5 * (m02 - m20), 0.5 * (m10 - m01)
    g0, g1, g2 = gyro[0], gyro[1], gyro[2]
    j0, j1, j2 = INERTIA[0] * g0, INERTIA[1] * g1, INERTIA[2] * g2
    k_att, k_rate = gains.k_att, gains.k_rate
    return [
        thrust,
        _clip(-k_att * e0 - k_rate * g0 + (g1 * j2 - g2 * j1), MOMENT_MAX[0]),
        _clip(-k_att * e1 - k_rate * g1 + (g2 * j0 - g0 * j2), MOMENT_MAX[1]),
        _clip(-k_att * e2 - k_rate * g2 + (g0 * j1 - g1 * j0), MOMENT_MAX[2]),
    ]


def control_reference(
    pos, vel, quat, gyro, setpoint: Setpoint, gains: FlightGains = FlightGains()
) -> list[float]:
    """:func:`control` written out in vectors and small helpers (the reference)."""
    ax, ay, az = desired_acceleration(pos, vel, setpoint, gains)
    force = (MASS * ax, MASS * ay, MASS * (az + GRAVITY))
    rot = _quat_to_mat(quat)
    body_z = (rot[0][2], rot[1][2], rot[2][2])
    thrust = min(max(_dot(force, body_z), 0.0), THRUST_MAX)
    rot_des = _desired_rotation(force, setpoint.yaw)
    err = _attitude_error(rot_des, rot)
    jw = (INERTIA[0] * gyro[0], INERTIA[1] * gyro[1], INERTIA[2] * gyro[2])
    gyro_term = _cross(gyro, jw)
    moments = [
        _clip(-gains.k_att * err[i] - gains.k_rate * gyro[i] + gyro_term[i], MOMENT_MAX[i])
        for i in range(3)
    ]
    return [thrust, *moments]


def _attitude_error(rd, r) -> tuple[float, float, float]:
    """vee(R_dᵀR − RᵀR_d) / 2 for row-major 3×3 nested sequences."""
    # e = R_dᵀR − (R_dᵀR)ᵀ, so only the off-diagonal entries of m = R_dᵀR are needed

    def m(i: int, j: int) -> float:
        return 0.0 + rd[0][i] * r[0][j] + rd[1][i] * r[1][j] + rd[2][i] * r[2][j]

    return (0.5 * (m(2, 1) - m(1, 2)), 0.5 * (m(0, 2) - m(2, 0)), 0.5 * (m(1, 0) - m(0, 1)))


def _desired_rotation(force, yaw: float):
    """Rows of R_d: body z along the force, body x as close to the heading as possible."""
    fn = max(math.sqrt(_dot(force, force)), 1e-9)
    z = (force[0] / fn, force[1] / fn, force[2] / fn)
    y = _cross(z, (math.cos(yaw), math.sin(yaw), 0.0))
    yn = math.sqrt(_dot(y, y))
    y = (y[0] / yn, y[1] / yn, y[2] / yn)
    x = _cross(y, z)
    return ((x[0], y[0], z[0]), (x[1], y[1], z[1]), (x[2], y[2], z[2]))


def _quat_to_mat(q):
    w, x, y, z = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    return (
        (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
    )


def _dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _clip(value: float, bound: float) -> float:
    return min(max(value, -bound), bound)
