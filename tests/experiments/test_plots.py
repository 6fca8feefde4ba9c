"""Mission figures light up with the data a record carries; Fig. 8 marks failures as crosses,
not bars; every figure is written as PNG and PDF."""

import logging
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
from scipy import stats as scipy_stats

from sos_mj.experiments import plots
from sos_mj.mission.runner import Event
from sos_mj.scenario.load import load_scenario

PNG = b"\x89PNG\r\n\x1a\n"
PDF = b"%PDF"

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
    names = ["plots_proposed_s0_paths.png", "plots_proposed_s0_paths.pdf"]
    assert [p.name for p in written] == names
    assert written[0].read_bytes()[:8] == PNG and written[1].read_bytes()[:4] == PDF
    assert "delta_x plot skipped" in caplog.text
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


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
    assert names == [
        "plots_proposed_s0_paths.png",
        "plots_proposed_s0_paths.pdf",
        "plots_proposed_s0_delta_x.png",
        "plots_proposed_s0_delta_x.pdf",
    ]
    assert all(p.read_bytes()[:4] == (PNG[:4] if p.suffix == ".png" else PDF) for p in written)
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


def fig8_rows(seeds: int = 1):
    return [
        {"scenario": f"env{i:02d}_x", "strategy": s, "seed": k,
         "mission_time_s": (8.0 if (i, s) == (2, "ugv_alone") else 20.0 + i + 2 * k),
         "outcome": "hazard" if (i, s) == (2, "ugv_alone") else "reached"}
        for i in range(1, 4) for s in ("ugv_alone", "ideal") for k in range(seeds)
    ]  # fmt: skip


def test_fig8_marks_failures_as_crosses_not_bars(tmp_path):
    out = plots.plot_fig8(fig8_rows(), ("ugv_alone", "ideal"), tmp_path / "fig8.png")
    assert out.read_bytes()[:8] == PNG
    assert (tmp_path / "fig8.pdf").read_bytes()[:4] == PDF
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig8.pdf", "fig8.png"]  # no temp
    fig = plots.fig8_figure(fig8_rows(), ("ugv_alone", "ideal"))
    width, height = fig.get_size_inches()
    assert 1.8 <= width / height <= 2.2
    ax = fig.axes[0]
    heights = sorted(round(p.get_height(), 6) for p in ax.patches if np.isfinite(p.get_height()))
    assert 8.0 not in heights and len(heights) == 5  # the hazard run has no bar
    assert ax.get_xlabel() == "environment" and ax.get_ylabel() == "mission time (s)"
    crosses = [c for c in ax.collections if len(c.get_offsets())]
    assert len(crosses) == 1
    x, _ = crosses[0].get_offsets()[0]
    assert 1 - 0.4 < x < 1  # env02, ugv_alone's slot (the left half)
    labels = ax.get_legend().get_texts()
    assert any(t.get_text() == "failed (H hazard)" for t in labels)


def test_fig8_failure_labels_of_neighbouring_slots_do_not_overlap():
    # 20 environments × 4 strategies, every run in water on ten seeds: each slot is about
    # 14 px wide at 150 dpi, narrower than its "10H" label (the paper suite's figure)
    strategies = ("proposed", "ugv_alone", "ideal", "uav_explore")
    rows = [
        {"scenario": f"env{i:02d}_x", "strategy": s, "seed": k, "mission_time_s": 30.0,
         "outcome": "hazard"}
        for i in range(1, 21) for s in strategies for k in range(10)
    ]  # fmt: skip
    fig = plots.fig8_figure(rows, strategies)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in ax.texts]
    assert len(boxes) == 80
    overlaps = [(a, b) for a in range(80) for b in range(a + 1, 80) if boxes[a].overlaps(boxes[b])]
    assert overlaps == []
    top = ax.transData.transform((0.0, ax.get_ylim()[1]))[1]
    assert all(box.y1 < top for box in boxes)  # inside the axes


def test_fig8_has_error_bars_once_seeds_exist():
    from matplotlib.container import ErrorbarContainer

    def error_bars(ax):
        return [c for c in ax.containers if isinstance(c, ErrorbarContainer)]

    assert error_bars(plots.fig8_figure(fig8_rows(1), ("ugv_alone", "ideal")).axes[0]) == []
    bars = error_bars(plots.fig8_figure(fig8_rows(3), ("ugv_alone", "ideal")).axes[0])
    assert len(bars) == 5  # every successful slot; the hazard slot has none
    # 20, 22, 24 s: std 2 s, so the 95 % t interval of the mean is ± t(0.975, 2) · 2/√3 s
    half = scipy_stats.t.ppf(0.975, 2) * 2.0 / np.sqrt(3.0)
    for bar in bars:
        (segment,) = bar.lines[2][0].get_segments()
        assert segment[1, 1] - segment[0, 1] == pytest.approx(2 * half)


def test_delta_x_plot_spans_the_mission_with_units_and_the_legend_outside():
    t = np.linspace(0, 4, 9)  # ΔX stops at 4 s of a 10 s mission
    result = fake_result(delta_x=np.stack([t, t], axis=1), events=[Event(2.0, "uav_state", "a: b")])
    fig = plots.delta_x_figure(result)
    ax = fig.axes[0]
    assert ax.get_xlim()[1] >= result.mission_time_s
    assert ax.get_ylabel().endswith("(s)") and ax.get_xlabel().endswith("(s)")
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= ax.get_window_extent().x1  # beside the data, never on it
    assert "a" in [t.get_text() for t in ax.get_legend().get_texts()]  # the state, not its reason


def test_a_mission_over_at_its_start_plots_its_delta_x_on_a_real_time_axis():
    """A goal within tolerance of the start ends the mission at 0 s with one ΔX sample
    (the slow CLI fuzz test's ``run --plot`` case): no singular axis, no warning."""
    result = fake_result(delta_x=np.array([[0.0, 0.0]]))
    result.mission_time_s = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = plots.delta_x_figure(result)
        fig.canvas.draw()
    low, high = fig.axes[0].get_xlim()
    assert low == 0.0 and high >= 1.0


def test_path_plot_legend_names_the_terrain(info):
    fig = plots.paths_figure(fake_result(), info)
    labels = {t.get_text() for t in fig.axes[0].get_legend().get_texts()}
    assert {"free", "obstacle", "mud", "water", "UGV", "start", "goal"} <= labels
