"""Scenario loading: files resolve beside the scenario, maps fit a budget, numbers are finite."""

import shutil
from pathlib import Path

import pytest

from sos_mj.scenario import load
from sos_mj.scenario.compose import compile_world
from sos_mj.scenario.format import MAP_RES, MAX_MAP_CELLS, ScenarioError, check_map_budget
from sos_mj.scenario.load import load_scenario, load_scenario_text
from tests.test_cli import BAD

INCLUDE = BAD.parent / "include"


def test_includes_and_assets_resolve_beside_the_scenario_from_any_folder(tmp_path, monkeypatch):
    for cwd in (tmp_path, INCLUDE.parent, INCLUDE / "parts"):
        monkeypatch.chdir(cwd)
        scen = load_scenario(INCLUDE / "crates_on_hfield.xml")
        assert [o.name for o in scen.info.obstacles] == ["obstacle_crate"]
        assert set(scen.include) == {"parts/crates.xml"}
        assert set(scen.assets) == {"parts/flat.bin"}
        # the composed world takes the files from memory, not from the working directory
        assert compile_world(scen).ngeom > 1


def test_a_moved_scenario_takes_its_files_from_its_new_folder(tmp_path, monkeypatch):
    shutil.copytree(INCLUDE, tmp_path / "copy")
    (tmp_path / "copy" / "parts" / "crates.xml").write_text(
        '<mujoco><worldbody><geom name="obstacle_other" type="box" pos="0 -2 0.3" '
        'size="0.2 0.2 0.3"/></worldbody></mujoco>'
    )
    monkeypatch.chdir(INCLUDE)  # the original parts lie here: they must not be used
    scen = load_scenario(tmp_path / "copy" / "crates_on_hfield.xml")
    assert [o.name for o in scen.info.obstacles] == ["obstacle_other"]


def test_a_missing_include_is_one_line(tmp_path):
    path = tmp_path / "s.xml"
    path.write_text((INCLUDE / "crates_on_hfield.xml").read_text())
    with pytest.raises(ScenarioError, match=r"s.xml: .*file 'parts/.*': not found beside"):
        load_scenario(path)


def test_a_symlink_out_of_the_folder_is_refused(tmp_path):
    shutil.copy(INCLUDE / "crates_on_hfield.xml", tmp_path / "s.xml")
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "crates.xml").symlink_to(INCLUDE / "parts" / "crates.xml")
    (tmp_path / "parts" / "flat.bin").write_bytes((INCLUDE / "parts" / "flat.bin").read_bytes())
    with pytest.raises(ScenarioError, match="leaves the scenario's folder"):
        load_scenario(tmp_path / "s.xml")


def test_the_map_budget_is_a_stated_limit():
    side = (MAX_MAP_CELLS**0.5) * MAP_RES
    check_map_budget(side, side)  # exactly at the limit
    with pytest.raises(ScenarioError, match=f"limit of {MAX_MAP_CELLS:,} cells"):
        check_map_budget(side * 1.01, side)
    for absurd in (float("inf"), float("nan"), 1e308):
        with pytest.raises(ScenarioError, match="map cells"):
            check_map_budget(absurd, 10.0)


def test_a_floor_just_inside_the_budget_loads(make_scenario):
    half = 0.5 * (MAX_MAP_CELLS**0.5) * MAP_RES
    scen = make_scenario(
        f'<geom name="floor" type="plane" size="{half:g} {half:g} 0.1"/>'
        '<site name="start" pos="-6 0 0"/><site name="goal" pos="6 0 0"/>'
    )
    assert scen.info.size == pytest.approx((2 * half, 2 * half))


@pytest.mark.parametrize(
    ("geom", "message"),
    [
        ('<geom name="obstacle_p" type="plane" size="1 1 0.1" pos="0 2 0"/>', "type plane"),
        (
            '<geom name="mud_m" type="mesh" mesh="tetra" pos="0 2 0"/>',
            "geom 'mud_m': type mesh is not supported",
        ),
        (
            '<geom name="obstacle_x" type="box" pos="0 2 0.3" size=".3 .3 .3" rgba="1 1 nan 1"/>',
            r"rgba holds a non-finite number \(nan\)",
        ),
        ('<site name="marker" pos="0 0 0" size="inf"/>', "site 'marker': size holds"),
    ],
)
def test_unsupported_types_and_non_finite_numbers_name_the_culprit(make_scenario, geom, message):
    with pytest.raises(ScenarioError, match=message):
        make_scenario(
            '<geom name="floor" type="plane" size="8 5 0.1"/>'
            '<site name="start" pos="-6 0 0"/><site name="goal" pos="6 0 0"/>' + geom,
            asset='<mesh name="tetra" vertex="0 0 0  1 0 0  0 1 0  0 0 1"/>',
        )


def test_names_that_read_as_numbers_are_still_names(make_scenario):
    scen = make_scenario(
        '<geom name="floor" type="plane" size="8 5 0.1"/>'
        '<site name="start" pos="-6 0 0"/><site name="goal" pos="6 0 0"/>'
        '<geom name="inf" type="box" pos="0 2 0.3" size="0.3 0.3 0.3"/>'
    )
    assert [o.name for o in scen.info.obstacles] == ["inf"]


def test_an_oversized_file_is_refused_before_it_is_read(tmp_path, monkeypatch):
    monkeypatch.setattr(load, "MAX_FILE_BYTES", 100)
    path = tmp_path / "big.xml"
    path.write_text("<mujoco>" + " " * 200 + "</mujoco>")
    with pytest.raises(ScenarioError, match="more than the limit"):
        load_scenario(path)


def _model_bytes(model) -> bytes:
    import mujoco
    import numpy as np

    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return buf.tobytes()


SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@pytest.mark.parametrize(
    "path",
    [
        INCLUDE / "crates_on_hfield.xml",
        SCENARIOS / "fig10_hazard.xml",
        SCENARIOS / "relief_demo.xml",
    ],
    ids=lambda p: p.name,
)
def test_text_with_its_files_loads_as_the_file_does(path):
    scen = load_scenario(path)
    again = load_scenario_text(scen.xml, path.name, include=scen.include, assets=scen.assets)
    assert again.info == scen.info and again.ground == scen.ground
    assert dict(again.include) == dict(scen.include) and dict(again.assets) == dict(scen.assets)
    assert _model_bytes(compile_world(again)) == _model_bytes(compile_world(scen))


def test_text_names_missing_and_escaping_files_and_its_own_label():
    scen = load_scenario(INCLUDE / "crates_on_hfield.xml")
    with pytest.raises(ScenarioError, match=r"^mine\.xml: include file 'parts/crates.xml': not"):
        load_scenario_text(scen.xml, "mine.xml", assets=scen.assets)
    with pytest.raises(ScenarioError, match=r"hfield file 'parts/flat.bin': not among the asset"):
        load_scenario_text(scen.xml, "mine.xml", include=scen.include)
    escaping = scen.xml.replace('file="parts/crates.xml"', 'file="../crates.xml"')
    with pytest.raises(ScenarioError, match="leaves the scenario's folder"):
        load_scenario_text(escaping, "mine.xml", include={"../crates.xml": b"<mujoco/>"})
    with pytest.raises(ScenarioError, match=r"^x: malformed XML"):
        load_scenario_text("<mujoco>", "x")
    with pytest.raises(ScenarioError, match="NUL"):
        load_scenario_text("<mujoco/>\0", "x")
