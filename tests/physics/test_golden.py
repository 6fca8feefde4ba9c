"""A stored trajectory of both robots under a fixed control sequence.

If a deliberate model change moves it, regenerate with
``python -m tests.physics.test_golden`` and commit tests/data/golden_trajectory.npz.
"""

from pathlib import Path

import numpy as np

from sos_mj.sim import paths
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import World

GOLDEN = Path(__file__).resolve().parents[1] / "data" / "golden_trajectory.npz"
TOLERANCE = 1e-3  # m


def trajectory() -> np.ndarray:
    """Rows [t, ugv x, y, yaw, uav x, y, z] every control period for 6 s."""
    world = World.from_file(paths.SCENARIOS / "fig1_blocked.xml")
    rows = []
    for k in range(60):
        t = k * world.control_period
        world.command_ugv(0.5 + 0.3 * np.sin(t), 0.8 * np.sin(0.7 * t))
        world.command_uav(Setpoint(z=1.5, xy=(-6.5 + 0.4 * t, 0.3 * t)))
        world.step()
        rows.append([world.time, *world.ugv_pose(), *world.uav_position()])
    return np.array(rows)


def test_trajectory_matches_the_golden_one_within_1_mm():
    golden = np.load(GOLDEN)["trajectory"]
    now = trajectory()
    assert now.shape == golden.shape
    positions = [1, 2, 4, 5, 6]
    assert np.max(np.abs(now[:, positions] - golden[:, positions])) < TOLERANCE
    assert np.max(np.abs(now[:, 3] - golden[:, 3])) < TOLERANCE / 0.1  # yaw: 1 mm at 10 cm


if __name__ == "__main__":
    np.savez_compressed(GOLDEN, trajectory=trajectory())
    print(f"wrote {GOLDEN}")
