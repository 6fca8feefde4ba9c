"""Terrain codes and the geom → class / C_t lookup of the camera."""

from __future__ import annotations

import numpy as np

from sos_mj.mapping.grid import Terrain as MapTerrain
from sos_mj.scenario.compose import compile_world
from sos_mj.sensing.rate import Throttle
from sos_mj.sensing.terrain import UNSEEN, GeomClasses, Terrain
from sos_mj.sim import groups

from .conftest import load


def test_terrain_codes_equal_the_mapping_codes():
    assert {t.name: int(t) for t in Terrain} == {t.name: int(t) for t in MapTerrain}


def test_geom_lookup_classifies_by_group_and_scenario_names(hazard_path):
    scen = load(hazard_path)
    model = compile_world(scen)
    lookup = GeomClasses.build(model, scen.info)
    by_name = {
        model.geom(g).name: (int(lookup.classes[g]), lookup.ct[g]) for g in range(model.ngeom)
    }
    assert by_name["floor"] == (Terrain.FREE, 1.0)
    assert by_name["obstacle_post"] == (Terrain.OBSTACLE, 1.0)
    assert by_name["boundary_north"] == (Terrain.OBSTACLE, 1.0)
    assert by_name["mud_bog"] == (Terrain.MUD, 0.4)
    assert by_name["mud_round"] == (Terrain.MUD, 0.7)
    assert by_name["water_pond"] == (Terrain.WATER, 1.0)
    robot_groups = [groups.ROBOT_VISUAL, groups.ROBOT_COLLISION, groups.UAV_COLLISION]
    robot = np.isin(model.geom_group, robot_groups)
    assert robot.sum() > 10
    assert np.all(lookup.classes[robot] == UNSEEN)


def test_throttle_fires_once_per_period_on_control_ticks():
    throttle = Throttle(rate=2.0)
    ticks = [k * 0.1 for k in range(31)]  # float accumulation of 0.1 s periods
    fired = [t for t in ticks if throttle.ready(t)]
    assert len(fired) == 7
    np.testing.assert_allclose(np.diff(fired), 0.5, atol=1e-9)
