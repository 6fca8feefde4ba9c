"""Mud contact physics: from a terrain efficiency C_t to MuJoCo contact parameters.

Mud geoms outrank the wheels (``priority``) and use condim 6, so the wheel-mud
contact has rolling friction. The soft rolling constraint resists the wheels'
rolling roughly in proportion to their rolling speed, so under the ROSbot's
velocity servos the robot settles at a fixed fraction of its commanded speed,
nearly independent of that speed and of the timestep. The fraction depends on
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
MUD_SLIDING = 1.0  # tangential friction coefficient of wheel on mud
MUD_TORSION = 0.005  # torsional friction, m

# (rolling friction coefficient m, measured speed ratio) at 0.5 m/s, dt = 2 ms.
CALIBRATION: tuple[tuple[float, float], ...] = (
    (0.001000, 0.9998),
    (0.001166, 0.9997),
    (0.001359, 0.9995),
    (0.001585, 0.9993),
    (0.001848, 0.9990),
    (0.002154, 0.9952),
    (0.002512, 0.9902),
    (0.002929, 0.9857),
    (0.003415, 0.9794),
    (0.003981, 0.9716),
    (0.004642, 0.9594),
    (0.005412, 0.9463),
    (0.006310, 0.9302),
    (0.007356, 0.9042),
    (0.008577, 0.8798),
    (0.010000, 0.8466),
    (0.011659, 0.8006),
    (0.013594, 0.7567),
    (0.015849, 0.6886),
    (0.018478, 0.6349),
    (0.021544, 0.5531),
    (0.025119, 0.4892),
    (0.029286, 0.4349),
    (0.034145, 0.4037),
    (0.039811, 0.3735),
    (0.046416, 0.2611),
    (0.054117, 0.1946),
    (0.063096, 0.1395),
    (0.073564, 0.0952),
    (0.085770, 0.0590),
    (0.100000, 0.0324),
)

# The same at dt = 5 ms, the virtual particles' timestep.
CALIBRATION_5MS: tuple[tuple[float, float], ...] = (
    (0.001000, 0.9998),
    (0.001166, 0.9997),
    (0.001359, 0.9995),
    (0.001585, 0.9993),
    (0.001848, 0.9990),
    (0.002154, 0.9909),
    (0.002512, 0.9852),
    (0.003415, 0.9785),
    (0.003981, 0.9669),
    (0.004642, 0.9524),
    (0.005412, 0.9440),
    (0.006310, 0.9222),
    (0.007356, 0.8973),
    (0.008577, 0.8647),
    (0.010000, 0.8298),
    (0.011659, 0.7756),
    (0.013594, 0.7161),
    (0.015849, 0.6455),
    (0.018478, 0.5988),
    (0.021544, 0.5303),
    (0.025119, 0.4501),
    (0.029286, 0.4108),
    (0.034145, 0.2926),
    (0.039811, 0.2714),
    (0.046416, 0.2109),
    (0.054117, 0.1538),
    (0.063096, 0.1090),
    (0.073564, 0.0738),
    (0.085770, 0.0356),
    (0.100000, 0.0203),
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
    mus = np.geomspace(0.001, 0.1, 31) if mus is None else mus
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
