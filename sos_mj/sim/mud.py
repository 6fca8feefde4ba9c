"""Mud contact physics: from a terrain efficiency C_t to MuJoCo contact parameters.

Mud geoms outrank the wheels (``priority``) and use condim 6, so the wheel-mud
contact has rolling friction. The soft rolling constraint resists the wheels'
rolling roughly in proportion to their rolling speed, so under the ROSbot's
velocity servos the robot settles at a fixed fraction of its commanded speed,
nearly independent of that speed and of the timestep. The fraction depends on
the rolling coefficient alone; :data:`CALIBRATION` maps one to the other and was
measured with :func:`measure_ratio` at cruise speed on the world's timestep
(``python -m sos_mj.sim.mud`` prints a fresh table). The casters outrank mud, so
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
MUD_SLIDING = 1.0  # tangential friction coefficient of wheel on mud
MUD_TORSION = 0.005  # torsional friction, m

# (rolling friction coefficient m, measured speed ratio) at 0.5 m/s, dt = 2 ms.
CALIBRATION: tuple[tuple[float, float], ...] = (
    (0.001000, 0.9998),
    (0.001127, 0.9997),
    (0.001270, 0.9996),
    (0.001432, 0.9995),
    (0.001614, 0.9993),
    (0.001819, 0.9990),
    (0.002051, 0.9986),
    (0.002311, 0.9930),
    (0.002605, 0.9909),
    (0.002936, 0.9860),
    (0.003310, 0.9832),
    (0.003731, 0.9758),
    (0.004205, 0.9678),
    (0.004740, 0.9583),
    (0.005342, 0.9474),
    (0.006021, 0.9342),
    (0.006787, 0.9316),
    (0.007650, 0.9003),
    (0.008622, 0.8773),
    (0.009719, 0.8486),
    (0.010954, 0.8272),
    (0.012347, 0.7959),
    (0.013917, 0.7335),
    (0.015687, 0.7041),
    (0.017681, 0.6486),
    (0.019929, 0.5924),
    (0.022463, 0.5443),
    (0.025319, 0.4776),
    (0.028538, 0.4606),
    (0.032167, 0.4208),
    (0.036257, 0.3584),
    (0.040866, 0.3067),
    (0.046062, 0.2643),
    (0.051919, 0.2075),
    (0.058520, 0.1644),
    (0.065960, 0.1284),
    (0.074347, 0.0883),
    (0.083800, 0.0677),
    (0.094454, 0.0453),
    (0.106464, 0.0262),
    (0.120000, 0.0125),
)


def rolling_friction_for(ct: float) -> float:
    """Rolling friction coefficient (m) that slows the ROSbot to C_t of its floor speed."""
    if not 0.0 < ct <= 1.0:
        raise ValueError(f"C_t must lie in (0, 1], got {ct}")
    if ct == 1.0:
        return 0.0
    mu, ratio = np.array(CALIBRATION).T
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
    settle, measure = 2.0, 2.0
    mujoco.mj_step(model, data, nstep=int(round(settle / timestep)))
    x0 = data.qpos[0]
    mujoco.mj_step(model, data, nstep=int(round(measure / timestep)))
    return float((data.qpos[0] - x0) / measure)


def calibrate(mus: np.ndarray | None = None) -> tuple[tuple[float, float], ...]:
    """Measure the speed ratio for a range of rolling coefficients."""
    mus = np.geomspace(0.001, 0.12, 41) if mus is None else mus
    return tuple((float(mu), round(measure_ratio(float(mu)), 4)) for mu in mus)


if __name__ == "__main__":
    for mu, ratio in calibrate():
        print(f"    ({mu:.6f}, {ratio:.4f}),")
