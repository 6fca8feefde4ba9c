"""Every model and shipped scenario steps cleanly; runs are reproducible; divergence is loud."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from sos_mj.scenario.load import Scenario, load_scenario
from sos_mj.sim import paths
from sos_mj.sim.quadrotor import Setpoint
from sos_mj.sim.world import SimulationDiverged, World

SHIPPED = sorted(paths.SCENARIOS.glob("*.xml")) + sorted(paths.SCENARIOS.glob("*/*.xml"))


def random_controls(model: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    low, high = model.actuator_ctrlrange.T
    return rng.uniform(low, high)


@pytest.mark.parametrize(
    "path", [paths.ROSBOT_SCENE, paths.CRAZYFLIE_SCENE], ids=lambda p: p.parent.name
)
def test_model_steps_10_s_of_random_controls_without_warnings(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    for _ in range(100):
        data.ctrl[:] = random_controls(model, rng)
        mujoco.mj_step(model, data, nstep=int(round(0.1 / model.opt.timestep)))
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.all(np.isfinite(data.qpos))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_scenario_world_steps_10_s_of_random_controls_without_warnings(path: Path):
    world = World.from_file(path)
    rng = np.random.default_rng(1)
    x0, x1, y0, y1 = world.info.bounds
    for k in range(100):
        world.command_ugv(rng.uniform(-1, 1), rng.uniform(-3, 3))
        if k % 20 == 0:  # the UAV flies to random points of the arena
            world.command_uav(
                Setpoint(z=rng.uniform(0.5, 2.0), xy=(rng.uniform(x0, x1), rng.uniform(y0, y1)))
            )
        world.step()  # raises SimulationDiverged on any warning
    assert world.time == pytest.approx(10.0)


def run_seeded(scen: Scenario, seed: int) -> np.ndarray:
    world = World(scen)
    rng = np.random.default_rng(seed)
    world.command_uav(Setpoint(z=1.5, xy=(0.0, 0.0)))
    for _ in range(100):
        world.command_ugv(rng.uniform(0, 1), rng.uniform(-2, 2))
        world.step()
    return np.concatenate([world.data.qpos, world.data.qvel, world.data.act])


def test_same_seed_and_controls_give_bit_identical_state_after_10_s():
    scen = load_scenario(paths.SCENARIOS / "fig1_blocked.xml")
    first, second = run_seeded(scen, 7), run_seeded(scen, 7)
    assert first.tobytes() == second.tobytes()
    assert run_seeded(scen, 8).tobytes() != first.tobytes()


def test_divergence_raises_a_clear_error(make_scenario):
    world = World(
        make_scenario(
            '<geom name="floor" type="plane" size="3 3 0.1"/><site name="start" pos="0 0 0"/>'
            '<site name="goal" pos="2 0 0"/>'
        ),
        with_uav=False,
    )
    world.data.qvel[:] = np.nan
    with pytest.raises(SimulationDiverged, match=r"diverged at t = "):
        world.step()
