"""The ROSbot's command interface: the compiled batch pass against its numpy reference."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sos_mj.sim import rosbot

LIMITS = rosbot.DriveLimits()
# commands inside and well past the drive's limits, and exactly on them
speed = st.one_of(
    st.floats(-3.0, 3.0, allow_nan=False),
    st.sampled_from([0.0, LIMITS.v_max, -LIMITS.v_max, LIMITS.omega_max, -LIMITS.omega_max]),
)


def reference(v, omega, noise, sigma, command, dt):
    """The numpy pass the particles made before: noise, limit_command, wheel_targets."""
    v, omega = v + sigma[0] * noise[0], omega + sigma[1] * noise[1]
    v, omega = rosbot.limit_command(v, omega, *command.T, dt, LIMITS)
    return np.column_stack([v, omega]), rosbot.wheel_targets(v, omega)


@settings(max_examples=200, deadline=None, database=None)
@given(
    n=st.integers(1, 12),
    data=st.data(),
    sigma=st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0)),
)
def test_the_compiled_control_period_is_the_numpy_reference_bit_for_bit(n, data, sigma):
    v, omega = (data.draw(hnp.arrays(float, n, elements=speed)) for _ in range(2))
    noise = data.draw(hnp.arrays(float, (2, n), elements=st.floats(-4.0, 4.0)))
    previous = np.clip(data.draw(hnp.arrays(float, (n, 2), elements=speed)), -1.0, 1.0)
    expected_command, expected_targets = reference(v, omega, noise, sigma, previous, 0.1)
    command, targets = previous.copy(), np.full((n, 4), np.nan)
    rosbot.noisy_commands_to_targets(v, omega, noise, sigma, command, 0.1, targets)
    assert command.tobytes() == expected_command.tobytes()
    assert targets.tobytes() == expected_targets.tobytes()


def test_a_nan_command_reaches_the_wheel_targets_as_nan():
    """A controller's NaN must not be clipped into a plausible command."""
    command, targets = np.zeros((2, 2)), np.zeros((2, 4))
    v, omega = np.array([np.nan, 0.5]), np.array([0.0, np.nan])
    rosbot.noisy_commands_to_targets(v, omega, np.zeros((2, 2)), (0.0, 0.0), command, 0.1, targets)
    assert np.isnan(targets).all()
    assert np.isnan(
        reference(v, omega, np.zeros((2, 2)), (0.0, 0.0), np.zeros((2, 2)), 0.1)[1]
    ).all()


def test_the_compiled_pass_writes_into_a_strided_view():
    """The particles' targets are a view into the batch's state rows, not a packed array."""
    rows = np.zeros((3, 10))
    targets = rows[:, 2:6]
    command = np.zeros((3, 2))
    rosbot.noisy_commands_to_targets(
        np.full(3, 0.05), np.zeros(3), np.zeros((2, 3)), (0.0, 0.0), command, 0.1, targets
    )
    np.testing.assert_array_equal(rows[:, 2:6], np.full((3, 4), 0.05 / rosbot.WHEEL_RADIUS))
    assert not rows[:, :2].any() and not rows[:, 6:].any()
