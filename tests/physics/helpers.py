"""Small measuring helpers shared by the physics tests."""

import numpy as np

from sos_mj.sim.world import World


def drive(world: World, v: float, omega: float, duration: float) -> np.ndarray:
    """Hold a (v, ω) command for ``duration`` s; return poses (k, 4) [t, x, y, yaw] per period."""
    poses = []
    for _ in range(int(round(duration / world.control_period))):
        world.command_ugv(v, omega)
        world.step()
        poses.append([world.time, *world.ugv_pose()])
    return np.array(poses)


def speed_over(poses: np.ndarray, t0: float, t1: float) -> float:
    """Mean planar speed (m/s) between simulated times t0 and t1."""
    seg = poses[(poses[:, 0] >= t0 - 1e-9) & (poses[:, 0] <= t1 + 1e-9)]
    path = np.sum(np.linalg.norm(np.diff(seg[:, 1:3], axis=0), axis=1))
    return float(path / (seg[-1, 0] - seg[0, 0]))


def yaw_rate_over(poses: np.ndarray, t0: float, t1: float) -> float:
    seg = poses[(poses[:, 0] >= t0 - 1e-9) & (poses[:, 0] <= t1 + 1e-9)]
    yaw = np.unwrap(seg[:, 3])
    return float((yaw[-1] - yaw[0]) / (seg[-1, 0] - seg[0, 0]))
