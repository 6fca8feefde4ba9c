"""How well a map built from sensors agrees with the ground truth.

Scores are computed per :class:`Terrain` class over the cells the map has
observed (inside an optional region, normally the arena): precision is the
share of cells the map calls class c that truly are c, recall the share of
observed cells truly c that the map calls c, support the number of observed
cells truly c. Coverage is the share of the region the map has observed, so a
map that saw little can score well on the cells it saw but not on coverage.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sos_mj.mapping.grid import OccupancyMap, Terrain
from sos_mj.mapping.truth import arena_mask, rasterise
from sos_mj.scenario.semantics import ScenarioInfo


@dataclasses.dataclass(frozen=True)
class ClassScore:
    precision: float  # nan when the map calls no cell this class
    recall: float  # nan when no observed cell truly is this class
    support: int  # observed cells truly of this class


@dataclasses.dataclass(frozen=True, eq=False)
class MapScore:
    coverage: float  # fraction of region cells observed
    classes: dict[str, ClassScore]  # keyed by lower-case Terrain name
    confusion: np.ndarray  # (4, 4) int, [true class, map class] over observed region cells

    def as_dict(self) -> dict:
        """JSON-ready ``{coverage, classes: {name: {precision, recall, support}}}``.

        Undefined (nan) scores become None, since JSON has no nan.
        """
        return {
            "coverage": self.coverage,
            "classes": {
                name: {k: _json_number(v) for k, v in dataclasses.asdict(s).items()}
                for name, s in self.classes.items()
            },
        }


def compare(
    estimate: OccupancyMap, truth: OccupancyMap, region: np.ndarray | None = None
) -> MapScore:
    """Score ``estimate`` against a fully observed ``truth`` on the same grid.

    region: (ny, nx) bool, the cells that count (default: all).
    """
    if estimate.spec != truth.spec:
        raise ValueError("estimate and truth must share a GridSpec")
    region = np.ones(estimate.spec.shape, dtype=bool) if region is None else region
    seen = region & estimate.observed
    if not truth.observed[seen].all():
        raise ValueError("truth must be observed wherever the estimate is scored")
    n = len(Terrain)
    pairs = truth.terrain()[seen].astype(np.intp) * n + estimate.terrain()[seen]
    confusion = np.bincount(pairs, minlength=n * n).reshape(n, n)

    hits = np.diag(confusion).astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        precision = hits / confusion.sum(axis=0)
        recall = hits / confusion.sum(axis=1)
    classes = {
        t.name.lower(): ClassScore(float(precision[t]), float(recall[t]), int(confusion[t].sum()))
        for t in Terrain
    }
    coverage = float(seen.sum() / max(int(region.sum()), 1))
    return MapScore(coverage=coverage, classes=classes, confusion=confusion)


def survey(estimate: OccupancyMap, info: ScenarioInfo) -> MapScore:
    """Score ``estimate`` against the scenario's truth over the arena cells."""
    return compare(estimate, rasterise(info, estimate.spec), arena_mask(info, estimate.spec))


def _json_number(v: float | int) -> float | int | None:
    return None if isinstance(v, float) and math.isnan(v) else v
