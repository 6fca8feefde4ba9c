"""Mud contact physics: from a terrain efficiency C_t to MuJoCo contact parameters.

Mud geoms outrank the wheels (``priority``) and use condim 6, so the wheel-mud
contact has rolling friction. The soft rolling constraint resists the wheels'
rolling roughly in proportion to their rolling speed, so under the ROSbot's
velocity servos the robot settles at a fixed fraction of its commanded speed,
nearly independent of that speed and of the timestep. The tangential coefficient
is high on purpose: MuJoCo's elliptic cone couples sliding and rolling, and with
a rubber-like 1.0 the traction force used up enough of the cone that the rolling
resistance depended on the heading the robot entered the mud with (0.51 straight
along x, 0.61 at 1°, 0.70 at 10° for C_t 0.5). At 6.0 traction stays well inside
the cone and every entry gives C_t within a few percent
(tests/physics/test_terrain.py). The fraction depends on
the rolling coefficient alone; :data:`CALIBRATION` maps one to the other and was
measured with :func:`measure_ratio` at cruise speed on the world's timestep
(``python -m sos_mj.sim.mud [TIMESTEP]`` prints a fresh table). The casters outrank mud, so
they stay frictionless on it.
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np

from sos_mj.sim import paths, rosbot

log = logging.getLogger(__name__)

MUD_PRIORITY = 2  # above the wheels (0), below the casters (3)
MUD_CONDIM = 6
MUD_SLIDING = 6.0  # tangential friction coefficient of wheel on mud (see module docstring)
MUD_TORSION = 0.005  # torsional friction, m

# (rolling friction coefficient m, measured speed ratio) at 0.5 m/s, dt = 2 ms.
CALIBRATION: tuple[tuple[float, float], ...] = (
    (0.002000, 0.9998),
    (0.002759, 0.9997),
    (0.003241, 0.9996),
    (0.003807, 0.9994),
    (0.004472, 0.9992),
    (0.005253, 0.9989),
    (0.006170, 0.9985),
    (0.007248, 0.9979),
    (0.008513, 0.9971),
    (0.010000, 0.9960),
    (0.011746, 0.9945),
    (0.013797, 0.9926),
    (0.016207, 0.9900),
    (0.019037, 0.9863),
    (0.022361, 0.9814),
    (0.026265, 0.9747),
    (0.030852, 0.9508),
    (0.036239, 0.8993),
    (0.042567, 0.8429),
    (0.050000, 0.7777),
    (0.058731, 0.7226),
    (0.068986, 0.6345),
    (0.081033, 0.5091),
    (0.095183, 0.3678),
    (0.111803, 0.2828),
    (0.131326, 0.2108),
    (0.154258, 0.1305),
    (0.181195, 0.1024),
    (0.212835, 0.0586),
    (0.250000, 0.0386),
)

# The same at dt = 5 ms, the virtual particles' timestep.
CALIBRATION_5MS: tuple[tuple[float, float], ...] = (
    (0.002000, 0.9998),
    (0.002759, 0.9997),
    (0.003241, 0.9996),
    (0.003807, 0.9994),
    (0.004472, 0.9992),
    (0.005253, 0.9989),
    (0.006170, 0.9985),
    (0.007248, 0.9979),
    (0.008513, 0.9971),
    (0.010000, 0.9960),
    (0.011746, 0.9945),
    (0.013797, 0.9926),
    (0.016207, 0.9900),
    (0.019037, 0.9863),
    (0.022361, 0.9814),
    (0.026265, 0.9747),
    (0.030852, 0.9227),
    (0.036239, 0.8610),
    (0.042567, 0.8010),
    (0.050000, 0.7213),
    (0.058731, 0.6578),
    (0.068986, 0.5663),
    (0.081033, 0.3640),
    (0.095183, 0.3382),
    (0.111803, 0.2423),
    (0.131326, 0.2093),
    (0.154258, 0.1316),
    (0.181195, 0.1193),
    (0.212835, 0.0587),
    (0.250000, 0.0204),
)


# by physics timestep (s): the soft rolling constraint's effect depends on it
CALIBRATIONS = {0.002: CALIBRATION, 0.005: CALIBRATION_5MS}


def rolling_friction_for(ct: float, timestep: float = 0.002) -> float:
    """Rolling friction coefficient (m) that slows the ROSbot to C_t of its floor speed.

    timestep: the physics step (s) of the simulation the mud is in; each has its
    own measured table (:data:`CALIBRATIONS`).
    """
    if not 0.0 < ct <= 1.0:
        raise ValueError(f"C_t must lie in (0, 1], got {ct}")
    table = next((t for dt, t in CALIBRATIONS.items() if abs(dt - timestep) < 1e-12), None)
    if table is None:
        raise ValueError(
            f"no mud calibration for timestep {timestep} s (have {sorted(CALIBRATIONS)})"
        )
    if ct == 1.0:
        return 0.0
    mu, ratio = np.array(table).T
    # ratio falls as mu grows; np.interp needs increasing abscissae
    return float(np.interp(ct, ratio[::-1], mu[::-1]))


def measure_ratio(mu_roll: float, speed: float = 0.5, timestep: float = 0.002) -> float:
    """Steady speed on mud of rolling coefficient ``mu_roll`` over the floor speed."""
    return _steady_speed(mu_roll, speed, timestep) / _steady_speed(None, speed, timestep)


def _steady_speed(mu_roll: float | None, speed: float, timestep: float) -> float:
    spec = mujoco.MjSpec.from_file(str(paths.ROSBOT_SCENE))
    spec.option.timestep = timestep
    lift = 0.0
    if mu_roll is not None:
        lift = 2 * 0.0005
        spec.worldbody.add_geom(
            name="mud_calibration",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[20, 20, 0.0005],
            pos=[0, 0, 0.0005],
            priority=MUD_PRIORITY,
            condim=MUD_CONDIM,
            friction=[MUD_SLIDING, MUD_TORSION, mu_roll],
        )
    spec.body("base").pos = [-10, 0, rosbot.WHEEL_RADIUS + lift]
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = rosbot.unicycle_to_wheels(speed, 0.0)
    settle, measure = 2.0, 6.0  # long enough to average out the wheels' stick-slip on mud
    mujoco.mj_step(model, data, nstep=int(round(settle / timestep)))
    x0 = data.qpos[0]
    mujoco.mj_step(model, data, nstep=int(round(measure / timestep)))
    return float((data.qpos[0] - x0) / measure)


def calibrate(
    mus: np.ndarray | None = None, timestep: float = 0.002
) -> tuple[tuple[float, float], ...]:
    """Measure the speed ratio for a range of rolling coefficients."""
    mus = np.geomspace(0.002, 0.25, 31) if mus is None else mus
    rows = [(float(mu), round(measure_ratio(float(mu), timestep=timestep), 4)) for mu in mus]
    # Near C_t = 1 the wheels' stick-slip makes neighbouring ratios cross by a few 0.001;
    # keep the strictly falling envelope so the table inverts, dropping (not moving) points.
    kept = [rows[0]]
    for mu, ratio in rows[1:]:
        if ratio < kept[-1][1]:
            kept.append((mu, ratio))
    return tuple(kept)


if __name__ == "__main__":
    import sys

    for mu, ratio in calibrate(timestep=float(sys.argv[1]) if len(sys.argv) > 1 else 0.002):
        print(f"    ({mu:.6f}, {ratio:.4f}),")
