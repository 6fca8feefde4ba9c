"""The Crazyflie model and its cascaded controller."""

import mujoco
import numpy as np
import pytest

from sos_mj.sim import paths, quadrotor
from sos_mj.sim.quadrotor import Setpoint


def fly(model, data, setpoint: Setpoint, duration: float) -> np.ndarray:
    """Fly for ``duration`` s; rows [t, x, y, z, thrust]."""
    root = model.joint("root")
    qa, va = root.qposadr[0], root.dofadr[0]
    log = []
    for _ in range(int(round(duration / model.opt.timestep))):
        q, v = data.qpos[qa : qa + 7], data.qvel[va : va + 6]
        data.ctrl[:] = quadrotor.control(q[:3], v[:3], q[3:7], v[3:6], setpoint)
        mujoco.mj_step(model, data)
        log.append([data.time, *data.qpos[qa : qa + 3], data.ctrl[0]])
    return np.array(log)


@pytest.fixture
def quad():
    model = mujoco.MjModel.from_xml_path(str(paths.CRAZYFLIE_SCENE))
    data = mujoco.MjData(model)
    data.qpos[2] = 1.0
    return model, data


def test_published_mass_and_inertia(quad):
    model, _ = quad
    body = model.body("body").id
    assert model.body_mass[body] == pytest.approx(0.027)
    assert model.body_inertia[body] == pytest.approx([2.3951e-5, 2.3951e-5, 3.2347e-5])
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.density == pytest.approx(1.225) and model.opt.viscosity == pytest.approx(
        1.8e-5
    )


def test_hover_thrust_equals_weight_within_1_percent(quad):
    log = fly(*quad, Setpoint(z=1.0, xy=(0.0, 0.0)), 3.0)
    weight = 0.027 * 9.81
    assert np.mean(log[-250:, 4]) == pytest.approx(weight, rel=0.01)
    assert abs(log[-1, 3] - 1.0) < 0.01


def test_height_held_within_5_cm_at_1_5_m_per_s(quad):
    log = fly(*quad, Setpoint(z=1.0, vxy=(1.5, 0.0)), 5.0)
    assert np.max(np.abs(log[:, 3] - 1.0)) < 0.05
    cruise = log[log[:, 0] > 2.0]
    speed = (cruise[-1, 1] - cruise[0, 1]) / (cruise[-1, 0] - cruise[0, 0])
    assert speed == pytest.approx(1.5, rel=0.05)


def test_3_m_step_reached_within_3_s_with_under_10_percent_overshoot(quad):
    log = fly(*quad, Setpoint(z=1.0, xy=(3.0, 0.0)), 5.0)
    x = log[:, 1]
    overshoot = (x.max() - 3.0) / 3.0
    settled = np.abs(x - 3.0) < 0.05
    first = log[np.argmax(settled), 0]
    assert settled[-1] and np.all(settled[log[:, 0] >= first])  # stays once there
    assert first <= 3.0
    assert overshoot < 0.10


def test_the_scalar_controller_is_the_reference_bit_for_bit():
    """Written out for speed, the controller still computes every control exactly as the
    vector form does: same operations, same order, same floats (same seed, same flight)."""
    rng = np.random.default_rng(4)
    for k in range(2000):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        pos, vel, gyro = (
            rng.normal(0.0, [3.0, 3.0, 1.0]),
            rng.normal(0.0, 2.0, 3),
            rng.normal(size=3),
        )
        kind = k % 3
        setpoint = Setpoint(
            z=float(rng.uniform(0.0, 2.0)),
            xy=tuple(rng.normal(0.0, 5.0, 2)) if kind == 0 else None,
            vxy=tuple(rng.normal(0.0, 2.0, 2)) if kind == 1 else None,
            yaw=float(rng.uniform(-np.pi, np.pi)),
        )
        args = (pos.tolist(), vel.tolist(), quat.tolist(), gyro.tolist(), setpoint)
        assert quadrotor.control(*args) == quadrotor.control_reference(*args)
