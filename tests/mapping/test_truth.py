"""Facts about the ground-truth raster of a ScenarioInfo."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from sos_mj.mapping.grid import FREE, OCCUPIED, Terrain
from sos_mj.mapping.truth import arena_mask, grid_spec_for, missed_features, rasterise
from sos_mj.scenario.semantics import Footprint, MudPatch, ScenarioInfo


def _info() -> ScenarioInfo:
    box = Footprint("rock", "box", (1.0, 0.5), np.pi / 6, (0.4, 0.2), height=0.5)
    pool = Footprint("pool", "ellipse", (-1.0, 1.0), 0.0, (0.5, 0.5))
    mud = MudPatch(Footprint("bog", "box", (-1.0, -1.0), 0.0, (0.6, 0.3)), ct=0.4)
    return ScenarioInfo(
        name="sample",
        bounds=(-2.03, 2.0, -1.5, 1.96),
        start=(0.0, 0.0, 0.0),
        goal=(1.8, 1.8),
        obstacles=(box,),
        mud=(mud,),
        water=(pool,),
    )


def test_grid_spec_covers_the_arena_snapped_outward():
    info = _info()
    spec = grid_spec_for(info, res=0.1, margin=0.0)
    x0, x1, y0, y1 = spec.bounds
    assert (x0, y0) == pytest.approx((-2.1, -1.5))
    assert (x1, y1) == pytest.approx((2.0, 2.0))
    assert spec.shape == (35, 41)


def test_grid_spec_keeps_a_margin_of_occupied_cells_for_the_walls():
    info = _info()
    spec = grid_spec_for(info, res=0.1)  # default margin 0.2 m
    x0, x1, y0, y1 = spec.bounds
    assert (x0, y0) == pytest.approx((-2.3, -1.7))
    assert (x1, y1) == pytest.approx((2.2, 2.2))
    truth = rasterise(info, spec)
    outside = ~arena_mask(info, spec)
    assert outside.sum() > 0 and np.all(truth.occupancy[outside] == 1)


@pytest.mark.parametrize(
    ("xy", "terrain"),
    [
        ((1.0, 0.5), Terrain.OBSTACLE),  # box centre
        ((1.0 + 0.35 * np.cos(np.pi / 6), 0.5 + 0.35 * np.sin(np.pi / 6)), Terrain.OBSTACLE),
        ((1.0 - 0.3 * np.sin(np.pi / 6), 0.5 + 0.3 * np.cos(np.pi / 6)), Terrain.FREE),  # beside
        ((-1.0, 1.0), Terrain.WATER),
        ((-1.35, 1.25), Terrain.WATER),
        ((-1.45, 1.45), Terrain.FREE),  # inside the pool's bounding square, outside the circle
        ((-1.0, -1.0), Terrain.MUD),
        ((-0.45, -0.75), Terrain.MUD),
        ((-1.0, -0.65), Terrain.FREE),
        ((0.0, 0.0), Terrain.FREE),
        ((-2.07, 0.0), Terrain.OBSTACLE),  # cell centre outside the arena bounds
        ((1.95, 1.95), Terrain.FREE),
    ],
)
def test_truth_raster_classes_at_sample_points(xy, terrain):
    info = _info()
    spec = grid_spec_for(info)
    truth = rasterise(info, spec)
    cell = tuple(spec.world_to_cell(np.array(xy)))
    assert truth.terrain()[cell] == terrain
    assert truth.occupancy[cell] == (OCCUPIED if terrain == Terrain.OBSTACLE else FREE)
    assert truth.water[cell] == (terrain == Terrain.WATER)
    assert truth.ct[cell] == pytest.approx(0.4 if terrain == Terrain.MUD else 1.0)


def test_truth_raster_is_fully_observed_and_matches_cell_centre_tests():
    info = _info()
    spec = grid_spec_for(info)
    truth = rasterise(info, spec)
    assert truth.observed.all() and truth.known_fraction() == 1.0
    iy, ix = np.indices(spec.shape)
    centres = spec.cell_to_world(np.stack([iy, ix], axis=-1))
    np.testing.assert_array_equal(truth.water, info.water_at(centres))
    blocked = info.obstacle_at(centres) | ~info.in_bounds(centres)
    np.testing.assert_array_equal(truth.occupancy == OCCUPIED, blocked)
    np.testing.assert_array_equal(arena_mask(info, spec), info.in_bounds(centres))
    assert not arena_mask(info, spec)[:, 0].any()  # the snapped-out column


def test_water_wins_over_mud_in_the_truth():
    from sos_mj.mapping.truth import cell_centres, terrain_truth
    from sos_mj.scenario.load import load_scenario
    from sos_mj.sim import paths

    info = load_scenario(paths.SCENARIOS / "water_in_mud.xml").info
    spec = grid_spec_for(info)
    classes, _ = terrain_truth(info, spec)
    centres = cell_centres(spec)
    wet_mud = info.water_at(centres) & (info.ct_at(centres) < 1.0)
    assert wet_mud.sum() > 300
    assert (classes[wet_mud] == Terrain.WATER).all()
    assert rasterise(info, spec).water[wet_mud].all()


def test_a_feature_thinner_than_a_cell_is_named_because_no_map_holds_it():
    """A 5 cm wall between two columns of cell centres is missing from the truth raster;
    missed_features names it, and not a wall wide enough to hold a column of centres."""
    thin = Footprint("thin_wall", "box", (0.1, 0.0), 0.0, (0.025, 0.8), height=0.5)
    wide = Footprint("wide_wall", "box", (-1.0, 0.0), 0.0, (0.06, 0.8), height=0.5)
    puddle = Footprint("puddle", "ellipse", (1.0, 1.0), 0.0, (0.04, 0.04))
    info = dataclasses.replace(_info(), obstacles=(thin, wide), water=(puddle,))
    spec = grid_spec_for(info, res=0.1)
    truth = rasterise(info, spec)
    column = spec.world_to_cell(np.array([[0.1, y] for y in np.arange(-0.75, 0.8, 0.1)]))
    assert not (truth.occupancy[column[:, 0], column[:, 1]] == OCCUPIED).any()
    assert missed_features(info, spec) == ["thin_wall", "puddle"]
    assert missed_features(_info(), spec) == []


def test_a_vanishing_pool_is_named_missed_without_a_float_overflow():
    """A cylinder 1e-260 m across (a mutated file, found by the slow fuzz test) holds no
    cell centre; testing the centres must not overflow into a warning."""
    speck = Footprint("speck", "ellipse", (1.0, 1.0), 0.0, (2.3e-260, 2.3e-260))
    info = dataclasses.replace(_info(), water=(speck,))
    spec = grid_spec_for(info, res=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert missed_features(info, spec) == ["speck"]
        # its centre is inside, a point a millimetre off is not
        assert speck.contains(np.array([[1.0, 1.0], [1.001, 1.0]])).tolist() == [True, False]
