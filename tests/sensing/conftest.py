"""Fixtures of the sensing tests: inline scenario files and EGL detection."""

from __future__ import annotations

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

import mujoco  # noqa: E402
import pytest  # noqa: E402

from sos_mj.scenario.load import Scenario, load_scenario  # noqa: E402

# Water, two mud patches of different C_t, a yawed wall and a post, in a 16 x 10 m arena.
HAZARD_WORLDBODY = """
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <geom name="obstacle_wall" type="box" pos="0 2.5 0.3" size="0.15 2.0 0.3" euler="0 0 25"/>
    <geom name="obstacle_post" type="cylinder" pos="3.3 -3.1 0.3" size="0.45 0.3"/>
    <geom name="mud_bog" type="box" pos="-2.3 -1.7 0" size="1.3 0.9 0.01"/>
    <geom name="mud_round" type="cylinder" pos="4.3 2.2 0" size="1.1 0.01"/>
    <geom name="water_pond" type="cylinder" pos="1.7 -0.4 0" size="1.2 0.01"/>
    <geom name="water_ditch" type="box" pos="-4.5 3.0 0" size="0.4 1.5 0.01" euler="0 0 -20"/>
"""
HAZARD_CUSTOM = '<numeric name="ct_mud_bog" data="0.4"/><numeric name="ct_mud_round" data="0.7"/>'


def scenario_text(worldbody: str, custom: str = "", name: str = "fixture") -> str:
    custom = f"<custom>{custom}</custom>" if custom else ""
    return f'<mujoco model="{name}">{custom}<worldbody>{worldbody}</worldbody></mujoco>'


@pytest.fixture
def write_scenario(tmp_path):
    """Write an inline scenario (its <worldbody> text) to tmp_path; return the path."""

    def write(worldbody: str, custom: str = "", name: str = "fixture"):
        path = tmp_path / f"{name}.xml"
        path.write_text(scenario_text(worldbody, custom, name))
        return path

    return write


@pytest.fixture
def hazard_path(write_scenario):
    """A scenario with water and mud (stands in for a shipped hazard scenario)."""
    return write_scenario(HAZARD_WORLDBODY, HAZARD_CUSTOM, name="hazard_mud")


def egl_reason() -> str | None:
    """Why offscreen rendering cannot run here, or None when it can."""
    try:
        model = mujoco.MjModel.from_xml_string("<mujoco/>")
        mujoco.Renderer(model, 8, 8).close()
    except Exception as err:  # GL failures surface as several exception types
        return f"EGL offscreen rendering is unavailable: {' '.join(str(err).split())}"
    return None


@pytest.fixture(scope="session")
def backend() -> str:
    """The camera backend the tests use: render where EGL works, else ray."""
    return "ray" if egl_reason() else "render"


def load(path) -> Scenario:
    return load_scenario(path)
