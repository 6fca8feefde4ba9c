"""The stateful simulator: one MuJoCo world with the UGV and the UAV in it.

:class:`World` owns the MjModel and MjData, turns unicycle commands into wheel
servo targets, flies the Crazyflie with the cascaded controller every physics
step, watches the UGV's footprint for water, and raises
:class:`SimulationDiverged` when MuJoCo warns or the state turns non-finite.
Planners never see this class; the mission layer reads poses from it.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np

from sos_mj.scenario.compose import WorldOptions, compile_world
from sos_mj.scenario.load import Scenario, load_scenario
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import quadrotor, rosbot

log = logging.getLogger(__name__)

CONTROL_PERIOD = 0.1  # s, planning and control rate 10 Hz
WHEELS = ("fl", "fr", "rl", "rr")  # the ROSbot's driven wheels, in actuator order


def wheel_collision_geoms(model: mujoco.MjModel) -> np.ndarray:
    """(4,) int: the ids of the driven wheels' collision geoms in a world, in ``WHEELS`` order."""
    return np.array([model.geom(f"rosbot/wheel_{w}_collision").id for w in WHEELS])


def touching(data: mujoco.MjData, geoms: np.ndarray, other: int) -> np.ndarray:
    """(len(geoms),) bool: which of ``geoms`` has a contact with geom ``other`` in ``data``.

    Reads the contacts' geom pairs as one array: a Python loop over the ``MjContact``
    structs costs more than the physics step it watches.
    """
    pairs = data.contact.geom  # (ncon, 2)
    first, second = pairs[:, :1], pairs[:, 1:]
    geoms = np.asarray(geoms)
    return (((first == other) & (second == geoms)) | ((second == other) & (first == geoms))).any(
        axis=0
    )


class SimulationDiverged(RuntimeError):
    """MuJoCo raised a warning or the state is no longer finite."""


@dataclasses.dataclass(frozen=True)
class HazardEvent:
    time: float  # s, simulated time the entry was detected
    water: str  # name of the water geom entered


class World:
    """A scenario's world, stepped one control period at a time."""

    def __init__(
        self,
        scen: Scenario,
        with_uav: bool = True,
        control_period: float = CONTROL_PERIOD,
        limits: rosbot.DriveLimits = rosbot.DriveLimits(),
    ):
        self.scenario = scen
        self.info: ScenarioInfo = scen.info
        self.model = compile_world(scen, WorldOptions(with_uav=with_uav))
        self.data = mujoco.MjData(self.model)
        self.substeps = _substeps(control_period, self.model.opt.timestep)
        self.control_period = control_period
        self.limits = limits
        self.with_uav = with_uav
        self._ugv = _Ugv(self.model)
        self._uav = _Uav(self.model) if with_uav else None
        self._water_ids = [self.model.geom(w.name).id for w in self.info.water]
        self._command = np.zeros(2)  # (v, ω) after limits
        self.uav_setpoint: quadrotor.Setpoint | None = None
        self.hazards: list[HazardEvent] = []
        mujoco.mj_forward(self.model, self.data)

    @classmethod
    def from_file(cls, path: str | Path, **kwargs) -> World:
        return cls(load_scenario(path), **kwargs)

    # --- state --------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return float(self.data.time)

    def ugv_pose(self) -> np.ndarray:
        """(x, y, yaw) of the UGV base, m and rad."""
        q = self.data.qpos[self._ugv.qadr : self._ugv.qadr + 7]
        return np.array([q[0], q[1], float(rosbot.yaw_of(q[3:7]))])

    def ugv_speed(self) -> tuple[float, float]:
        """Forward speed (m/s) and yaw rate (rad/s) of the UGV, in its body frame."""
        v = self.data.qvel[self._ugv.vadr : self._ugv.vadr + 6]
        yaw = self.ugv_pose()[2]
        return float(np.cos(yaw) * v[0] + np.sin(yaw) * v[1]), float(v[5])

    def ugv_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Copies of the UGV's joint state: qpos (11,) [free joint, 4 wheels], qvel (10,)."""
        q, v = self._ugv.qadr, self._ugv.vadr
        return self.data.qpos[q : q + 11].copy(), self.data.qvel[v : v + 10].copy()

    def uav_position(self) -> np.ndarray:
        if self._uav is None:
            raise RuntimeError("this world has no UAV")
        return self.data.qpos[self._uav.qadr : self._uav.qadr + 3].copy()

    @property
    def command(self) -> np.ndarray:
        """The (v, ω) command in force after the drive limits."""
        return self._command.copy()

    # --- inputs ---------------------------------------------------------------------------

    def command_ugv(self, v: float, omega: float) -> None:
        """Set the UGV's unicycle command for the next control period (limited)."""
        v, omega = rosbot.limit_command(v, omega, *self._command, self.control_period, self.limits)
        self._command = np.array([float(v), float(omega)])
        self.data.ctrl[self._ugv.act] = rosbot.wheel_targets(v, omega)

    def command_uav(self, setpoint: quadrotor.Setpoint | None) -> None:
        """Fly the UAV to a setpoint; None keeps it on the ground with rotors off."""
        self.uav_setpoint = setpoint

    # --- stepping -------------------------------------------------------------------------

    def step(self, observer: Callable[[World], None] | None = None) -> None:
        """Advance one control period; record water entries; raise on divergence.

        ``observer(world)`` runs after every physics substep (a video recorder
        samples frames on simulated time this way); it must not change the state.
        """
        flying = self._uav is not None and self.uav_setpoint is not None
        if self._uav is not None and not flying:
            self.data.ctrl[self._uav.act] = 0.0
        if not flying and observer is None:
            mujoco.mj_step(self.model, self.data, nstep=self.substeps)
        else:
            for _ in range(self.substeps):
                if flying:
                    self.data.ctrl[self._uav.act] = self._uav.control(self.data, self.uav_setpoint)
                mujoco.mj_step(self.model, self.data)
                if observer is not None:
                    observer(self)
        self._check_health()
        self._check_water()

    def _check_health(self) -> None:
        warnings = self.data.warning.number
        finite = bool(np.isfinite(self.data.qpos).all())
        if warnings.any() or not finite:
            names = [mujoco.mjtWarning(i).name for i in np.flatnonzero(warnings)]
            raise SimulationDiverged(
                f"simulation diverged at t = {self.time:.3f} s (MuJoCo warnings: {names or 'none'};"
                f" state finite: {finite})"
            )

    def _check_water(self) -> None:
        if not self._water_ids:
            return
        fromto = np.zeros(6)
        for wid in self._water_ids:
            dist = mujoco.mj_geomDistance(
                self.model, self.data, self._ugv.footprint, wid, 0.05, fromto
            )
            if dist < 0.0:
                name = self.model.geom(wid).name
                if not self.hazards or self.hazards[-1].water != name:
                    self.hazards.append(HazardEvent(self.time, name))
                    log.info("UGV entered water %s at t=%.2f s", name, self.time)
                return

    def in_water(self) -> bool:
        return bool(self.hazards)


class _Ugv:
    """Addresses of the UGV in the world's arrays."""

    def __init__(self, model: mujoco.MjModel):
        root = model.joint("rosbot/root")
        self.qadr, self.vadr = int(root.qposadr[0]), int(root.dofadr[0])
        self.act = np.array([model.actuator(f"rosbot/wheel_{w}").id for w in WHEELS])
        self.footprint = model.geom("rosbot/footprint").id


class _Uav:
    """Addresses of the UAV in the world's arrays, and its flight controller call."""

    def __init__(self, model: mujoco.MjModel):
        root = model.joint("crazyflie/root")
        self.qadr, self.vadr = int(root.qposadr[0]), int(root.dofadr[0])
        names = ("thrust", "roll", "pitch", "yaw")
        self.act = np.array([model.actuator(f"crazyflie/{n}").id for n in names])

    def control(self, data: mujoco.MjData, setpoint: quadrotor.Setpoint) -> np.ndarray:
        # Python floats: the controller's scalar arithmetic is the same on them as on numpy
        # scalars, and several times faster
        q = data.qpos[self.qadr : self.qadr + 7].tolist()
        v = data.qvel[self.vadr : self.vadr + 6].tolist()
        # free-joint angular velocity is in the body frame, as a gyro reads it
        return quadrotor.control(q[:3], v[:3], q[3:7], v[3:6], setpoint)


def _substeps(period: float, timestep: float) -> int:
    n = int(round(period / timestep))
    if n < 1 or abs(n * timestep - period) > 1e-9:
        raise ValueError(
            f"the physics timestep {timestep} s must divide the control period {period} s"
        )
    return n
