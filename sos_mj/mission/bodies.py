"""The UAV's body as the runner drives it: its sensors and its flight command.

A UAV agent never holds the :class:`~sos_mj.sim.world.World`. The runner
builds a :class:`UavBody` over it, and the agent reads only what the
Crazyflie's own sensors give (its position, the downward camera's frame, the
UGV when it lies within the camera's footprint) and sets the flight setpoint.
"""

from __future__ import annotations

import numpy as np

from sos_mj.agents.uav import UavParams
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sensing.camera import DownCamera, GroundView
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import World


class UavBody:
    """The Crazyflie's sensors and flight command over the world (the runner's side)."""

    def __init__(self, world: World, info: ScenarioInfo, params: UavParams):
        self._world, self.params = world, params
        self._camera = DownCamera(world.model, info, params.camera, backend=params.camera_backend)

    def position(self) -> np.ndarray:
        """The UAV's own position estimate (3,) m (exact: GNSS/odometry error is not modelled)."""
        return self._world.uav_position()

    def camera_frame(self) -> GroundView:
        """One frame of the downward camera: classified ground points."""
        return self._camera.capture(self._world.data)

    def sight_ugv(self) -> np.ndarray | None:
        """The UGV's position (2,) m when the camera's footprint (R_a) holds it, else None."""
        ugv = self._world.ugv_pose()[:2]
        if np.linalg.norm(ugv - self._world.uav_position()[:2]) <= self.params.sensor_range:
            return ugv
        return None

    def fly(self, xy) -> None:
        """Hold the working altitude over ``xy`` (2,) m."""
        self._world.command_uav(Setpoint(z=self.params.altitude, xy=(float(xy[0]), float(xy[1]))))
