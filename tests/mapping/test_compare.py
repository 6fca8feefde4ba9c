"""Facts about scoring a map against the truth."""

from __future__ import annotations

import json

import numpy as np
import pytest

from sos_mj.mapping.compare import compare, survey
from sos_mj.mapping.grid import OccupancyMap, Terrain
from sos_mj.mapping.truth import arena_mask, grid_spec_for, rasterise
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.semantics import Footprint, MudPatch, ScenarioInfo


def _info() -> ScenarioInfo:
    return ScenarioInfo(
        name="sample",
        bounds=(0.0, 3.0, 0.0, 2.0),
        start=(0.2, 0.2, 0.0),
        goal=(2.8, 1.8),
        obstacles=(Footprint("rock", "box", (2.0, 1.0), 0.3, (0.3, 0.2)),),
        mud=(MudPatch(Footprint("bog", "ellipse", (0.8, 1.2), 0.0, (0.4, 0.3)), ct=0.5),),
        water=(Footprint("pool", "capsule", (1.5, 0.4), 0.0, (0.3, 0.2)),),
    )


def test_truth_scores_perfectly_against_itself():
    info = _info()
    spec = grid_spec_for(info)
    truth = rasterise(info, spec)
    score = survey(truth, info)
    assert score.coverage == 1.0
    for name in ("free", "obstacle", "mud", "water"):
        s = score.classes[name]
        assert s.precision == 1.0 and s.recall == 1.0 and s.support > 0
    # the survey scores the arena; the grid's wall margin lies outside it
    assert (
        sum(s.support for s in score.classes.values())
        == truth.observed[arena_mask(info, spec)].sum()
    )


def _row(classes):
    return np.array([[0, i] for i in range(len(classes))]), list(classes)


def test_hand_made_confusion_gives_the_right_numbers():
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(1, 10))
    F, X, M, W = Terrain.FREE, Terrain.OBSTACLE, Terrain.MUD, Terrain.WATER
    truth, estimate = OccupancyMap(spec), OccupancyMap(spec)
    cells, true = _row([F, F, F, F, X, X, M, M, W, W])
    truth.integrate_classes(cells, true, ct=0.5)
    # Cell 9 stays unobserved: it counts against coverage, not against the classes.
    guess = [F, F, F, X, X, F, F, M, F]
    estimate.integrate_classes(cells[:9], guess, ct=0.5)

    score = compare(estimate, truth)
    assert score.coverage == pytest.approx(0.9)
    expected_confusion = np.array([[3, 1, 0, 0], [1, 1, 0, 0], [1, 0, 1, 0], [1, 0, 0, 0]])
    np.testing.assert_array_equal(score.confusion, expected_confusion)
    c = score.classes
    assert (c["free"].precision, c["free"].recall, c["free"].support) == (0.5, 0.75, 4)
    assert (c["obstacle"].precision, c["obstacle"].recall, c["obstacle"].support) == (0.5, 0.5, 2)
    assert (c["mud"].precision, c["mud"].recall, c["mud"].support) == (1.0, 0.5, 2)
    assert np.isnan(c["water"].precision)  # the map calls nothing water
    assert (c["water"].recall, c["water"].support) == (0.0, 1)

    report = json.loads(json.dumps(score.as_dict(), allow_nan=False))
    assert report["coverage"] == pytest.approx(0.9)
    assert report["classes"]["water"] == {"precision": None, "recall": 0.0, "support": 1}
    assert set(report["classes"]) == {"free", "obstacle", "mud", "water"}


def test_region_limits_the_cells_scored():
    spec = GridSpec(origin=(0.0, 0.0), res=0.1, shape=(1, 4))
    truth, estimate = OccupancyMap(spec), OccupancyMap(spec)
    cells, _ = _row(range(4))
    truth.integrate_classes(cells, [Terrain.FREE] * 4)
    estimate.integrate_classes(cells[:1], [Terrain.OBSTACLE])
    region = np.array([[False, True, True, True]])
    score = compare(estimate, truth, region)
    assert score.coverage == 0.0
    assert score.confusion.sum() == 0


def test_compare_rejects_mismatched_grids():
    a = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=0.1, shape=(2, 2)))
    b = OccupancyMap(GridSpec(origin=(0.0, 0.0), res=0.1, shape=(2, 3)))
    with pytest.raises(ValueError):
        compare(a, b)
