"""Mission figures light up with the data a record carries; the Fig. 8 bars mark failures."""

import logging
from types import SimpleNamespace

import numpy as np
import pytest

from sos_mj.experiments import plots
from sos_mj.mission.runner import Event
from sos_mj.sim.scenario import load_scenario

PNG = b"\x89PNG\r\n\x1a\n"

SCENE = """<mujoco model="plots"><custom><numeric name="ct_mud_a" data="0.5"/></custom><worldbody>
  <geom name="floor" type="plane" size="3 1.5 0.1"/>
  <site name="start" pos="-2.3 0 0"/><site name="goal" pos="2.3 0 0"/>
  <geom name="obstacle_a" type="box" pos="0 0.2 0.3" size="0.2 0.6 0.3"/>
  <geom name="water_a" type="box" pos="1.2 -1.0 0.003" size="0.5 0.3 0.003"/>
  <geom name="mud_a" type="box" pos="-1.2 -0.9 0.003" size="0.5 0.4 0.003"/>
</worldbody></mujoco>"""


@pytest.fixture(scope="module")
def info(tmp_path_factory):
    path = tmp_path_factory.mktemp("plots") / "plots.xml"
    path.write_text(SCENE)
    return load_scenario(path).info


def fake_result(**extra):
    t = np.linspace(0, 10, 101)
    trajectory = np.stack([t, -2.3 + 0.46 * t, -0.8 * np.sin(t / 3), np.zeros_like(t)], axis=1)
    events = [Event(0.0, "start", ""), Event(4.0, "waypoints", "3 waypoints received")]
    events += extra.pop("events", [])
    return SimpleNamespace(
        scenario="plots", strategy="proposed", seed=0, outcome="reached", mission_time_s=10.0,
        trajectory=trajectory, events=tuple(events), **extra,
    )  # fmt: skip


def test_without_delta_x_only_the_path_plot_is_written(info, tmp_path, caplog):
    with caplog.at_level(logging.INFO, logger="sos_mj.experiments.plots"):
        written = plots.mission_plots(fake_result(), info, tmp_path)
    assert [p.name for p in written] == ["plots_proposed_s0_paths.png"]
    assert written[0].read_bytes()[:8] == PNG
    assert "delta_x plot skipped" in caplog.text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plots_proposed_s0_paths.png"]


def test_delta_x_and_uav_data_light_up(info, tmp_path):
    t = np.linspace(0, 10, 101)
    delta = np.stack([t, np.clip(t - 3, 0, None) * 2.0], axis=1)
    uav = np.stack([t, -2.3 + 0.5 * t, 0.5 * np.cos(t), np.full_like(t, 1.5)], axis=1)
    events = [
        Event(3.0, "uav_state", "explore"),
        Event(6.5, "self_trigger", "ΔX = 7.0"),
        Event(6.5, "uav_state", "rendezvous"),
        Event(5.0, "hazard_predicted", "water_a"),
    ]
    result = fake_result(delta_x=delta, uav_trajectory=uav, events=events)
    written = plots.mission_plots(result, info, tmp_path)
    names = [p.name for p in written]
    assert names == ["plots_proposed_s0_paths.png", "plots_proposed_s0_delta_x.png"]
    assert all(p.read_bytes()[:8] == PNG for p in written)
    assert plots.event_times(result, plots.TRIGGER_EVENTS) == {"self_trigger": [6.5]}


def test_series_are_found_on_the_result_its_series_or_its_json():
    values = [[0.0, 1.0], [1.0, 3.0]]
    as_attribute = SimpleNamespace(delta_x=values)
    in_series = SimpleNamespace(series={"delta_x": values})
    as_json = {"events": [], "series": {"delta_x": values}}
    for record in (as_attribute, in_series, as_json):
        np.testing.assert_array_equal(plots.record_series(record, "delta_x"), values)
    assert plots.record_series({"events": []}, "delta_x") is None
    assert plots.record_series(SimpleNamespace(delta_x=[]), "delta_x") is None


def test_fig8_marks_failures(tmp_path):
    rows = [
        {"scenario": f"env{i:02d}_x", "strategy": s, "seed": 0, "mission_time_s": 20.0 + i,
         "outcome": "hazard" if (i, s) == (2, "ugv_alone") else "reached"}
        for i in range(1, 4) for s in ("ugv_alone", "ideal")
    ]  # fmt: skip
    out = plots.plot_fig8(rows, ("ugv_alone", "ideal"), tmp_path / "fig8.png")
    assert out.read_bytes()[:8] == PNG
    assert [p.name for p in tmp_path.iterdir()] == ["fig8.png"]  # no temp file left
