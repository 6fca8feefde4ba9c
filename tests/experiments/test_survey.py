"""`sos-mj survey`: a lawnmower flight maps shipped scenarios to the targets."""

from __future__ import annotations

import json

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from sos_mj.experiments.survey import ambiguous_cells, lawnmower, run_survey, save_png  # noqa: E402
from sos_mj.mapping.truth import grid_spec_for  # noqa: E402
from sos_mj.scenario.load import load_scenario  # noqa: E402
from sos_mj.sim import paths  # noqa: E402

SHIPPED = ["fig1_blocked.xml", "fig9_hazard_mud.xml", "water_in_mud.xml"]


def _backend() -> str:
    """render where EGL works, else ray (printing why)."""
    try:
        mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco/>"), 8, 8).close()
    except Exception as err:  # GL failures surface as several exception types
        print(f"EGL unavailable ({' '.join(str(err).split())}): surveying with the ray backend")
        return "ray"
    return "render"


@pytest.mark.parametrize("name", SHIPPED)
def test_survey_of_a_shipped_scenario_meets_the_targets(name, tmp_path):
    path = paths.SCENARIOS / name
    report, estimate, truth = run_survey(path, backend=_backend())
    json.dumps(report)  # JSON-ready: no nan, no numpy scalars
    classes = report["classes"]
    print(name, json.dumps(report))
    assert report["scenario"] == name.removesuffix(".xml")
    assert set(classes) == {"free", "obstacle", "mud", "water"}
    assert report["coverage"] >= 0.9
    assert classes["free"]["precision"] >= 0.98
    for kind in ("obstacle", "mud", "water"):
        if classes[kind]["support"] > 0:
            assert classes[kind]["recall"] >= 0.95, kind
            assert classes[kind]["precision"] >= 0.90, kind
    if name == "fig9_hazard_mud.xml":
        assert min(classes[k]["support"] for k in ("obstacle", "mud", "water")) > 100
    if name == "water_in_mud.xml":  # water wins over the mud it lies in, in the map too
        assert classes["water"]["support"] > 300
        assert classes["water"]["recall"] >= 0.95 and classes["water"]["precision"] >= 0.95
        assert classes["mud"]["precision"] >= 0.95
    assert estimate.spec == truth.spec
    png = tmp_path / "survey.png"
    save_png(estimate, truth, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("bounds", [(-8, 8, -5, 5), (-3, 3, -9, 9), (0, 4, 0, 3), (-8, 8, -5.5, 7)])
def test_lawnmower_lanes_are_closer_than_the_footprint_and_reach_every_point(bounds):
    radius = 3.0
    start = (bounds[0] + 1.0, bounds[2] + 1.5)
    route = lawnmower(bounds, radius, start)
    np.testing.assert_allclose(route[0], start)
    x0, x1, y0, y1 = bounds
    along_x = x1 - x0 >= y1 - y0
    lanes = np.unique(np.round(route[1:, 1 if along_x else 0], 9))
    if len(lanes) > 1:
        assert np.diff(lanes).max() < 2 * radius
    # Every point of the arena lies within R_a of the route.
    gx, gy = np.meshgrid(np.linspace(x0, x1, 60), np.linspace(y0, y1, 60))
    points = np.stack([gx.ravel(), gy.ravel()], axis=1)
    a, b = route[:-1], route[1:]
    ab = b - a
    t = np.einsum("pkj,kj->pk", points[:, None] - a, ab) / np.sum(ab**2, axis=1)
    t = np.clip(t, 0, 1)
    nearest = a + t[..., None] * ab
    assert np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1).max() < radius


def test_cells_whose_centre_lies_on_an_outline_are_ambiguous(tmp_path):
    path = tmp_path / "wall.xml"
    # A 0.3 m wall centred on the 0.1 m lattice: both its faces run through cell centres.
    path.write_text(
        '<mujoco model="wall"><worldbody><geom name="floor" type="plane" size="3 3 0.1"/>'
        '<site name="start" pos="-2 0 0"/><site name="goal" pos="2 0 0"/>'
        '<geom name="obstacle_wall" type="box" pos="0 0 0.3" size="0.15 1.0 0.3"/>'
        "</worldbody></mujoco>"
    )
    info = load_scenario(path).info
    spec = grid_spec_for(info)
    ambiguous = ambiguous_cells(info, spec)
    xy = spec.cell_to_world(np.argwhere(ambiguous))
    np.testing.assert_allclose(np.unique(np.round(np.abs(xy[:, 0]), 6)), [0.15])
    assert len(xy) == 2 * 20  # both faces; its ends at y = ±1.0 are on cell edges
