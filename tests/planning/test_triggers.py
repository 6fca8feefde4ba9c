import math

import numpy as np
import pytest

from sos_mj.planning.triggers import SelfTrigger, TriggerParams, event_trigger


def fire_indices(trigger: SelfTrigger, values) -> list[int]:
    return [k for k, v in enumerate(values) if trigger.update(v)]


def test_rise_then_fall_fires_once_at_the_first_real_drop():
    params = TriggerParams(delta_x=1.0, delta_m=0.5)
    values = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 4.95, 4.9, 4.7, 4.4, 3.0, 2.0, 1.5]
    # Peak 5.0: the first value below 5.0 − 0.5 is 4.4, at index 9.
    assert fire_indices(SelfTrigger(params), values) == [9]


def test_never_fires_when_the_peak_is_not_above_delta_x():
    params = TriggerParams(delta_x=1.0, delta_m=0.1)
    values = [0.0, 0.5, 1.0, 0.6, 0.2, 0.0, -0.5]
    assert fire_indices(SelfTrigger(params), values) == []


def test_noise_smaller_than_delta_m_never_fires():
    rng = np.random.default_rng(0)
    params = TriggerParams(delta_x=1.0, delta_m=0.5)
    flat = 3.0 + rng.uniform(-0.24, 0.24, 500)
    assert fire_indices(SelfTrigger(params), flat) == []
    rising = np.linspace(2.0, 8.0, 500) + rng.uniform(-0.24, 0.24, 500)
    assert fire_indices(SelfTrigger(params), rising) == []


def test_a_drop_straight_below_delta_x_does_not_fire():
    # Eq. 14 must hold at the same time as eq. 15.
    params = TriggerParams(delta_x=1.0, delta_m=0.5)
    assert fire_indices(SelfTrigger(params), [5.0, 0.5, 0.2]) == []


def test_reset_rearms_and_forgets_the_peak():
    params = TriggerParams(delta_x=1.0, delta_m=0.5)
    trigger = SelfTrigger(params)
    assert fire_indices(trigger, [4.0, 3.0, 2.0]) == [1]
    assert trigger.fired
    trigger.reset()
    assert not trigger.fired and trigger.delta_max == -math.inf
    # The old peak of 4.0 is gone: 3.0 and 2.9 are a rise and a noise-sized dip.
    assert fire_indices(trigger, [3.0, 2.9, 2.0]) == [2]


def test_nan_is_ignored():
    trigger = SelfTrigger(TriggerParams(delta_x=1.0, delta_m=0.5))
    assert fire_indices(trigger, [4.0, math.nan, 3.0]) == [2]
    assert trigger.delta_max == 4.0


def test_event_trigger_is_a_strict_distance_threshold():
    xc = np.array([1.0, 1.0])
    assert event_trigger(xc, np.array([1.0, 1.5]), 0.6) is True
    assert event_trigger(xc, np.array([1.0, 1.5]), 0.5) is False  # distance exactly 0.5
    batch = event_trigger(xc, np.array([[1.0, 1.2], [3.0, 1.0]]), 0.5)
    np.testing.assert_array_equal(batch, [True, False])


def test_params_reject_negative_thresholds():
    with pytest.raises(ValueError):
        TriggerParams(delta_m=-0.1)
