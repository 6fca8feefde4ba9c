"""Ground-truth maps rasterised from a scenario's semantic description."""

from __future__ import annotations

import numpy as np

from sos_mj.mapping.grid import OccupancyMap, Terrain, spec_for_bounds
from sos_mj.planning.grid import GridSpec
from sos_mj.sim.semantics import ScenarioInfo


def grid_spec_for(info: ScenarioInfo, res: float = 0.1) -> GridSpec:
    """Grid of ``res`` m cells covering the arena bounds, snapped outward to the ``res`` lattice."""
    return spec_for_bounds(info.bounds, res)


def cell_centres(spec: GridSpec) -> np.ndarray:
    """World centres (ny, nx, 2) ``[x, y]`` m of every cell."""
    iy, ix = np.indices(spec.shape)
    return spec.cell_to_world(np.stack([iy, ix], axis=-1))


def arena_mask(info: ScenarioInfo, spec: GridSpec) -> np.ndarray:
    """Cells (ny, nx) bool whose centre lies inside the arena bounds."""
    return info.in_bounds(cell_centres(spec))


def terrain_truth(info: ScenarioInfo, spec: GridSpec) -> tuple[np.ndarray, np.ndarray]:
    """True class (ny, nx) :class:`Terrain` code and C_t (ny, nx) of every cell, by its centre.

    Obstacles, and anything outside the arena, win over water, water over mud.
    """
    xy = cell_centres(spec)
    ct = info.ct_at(xy)
    classes = np.where(ct < 1.0, Terrain.MUD, Terrain.FREE)
    classes = np.where(info.water_at(xy), Terrain.WATER, classes)
    classes = np.where(info.obstacle_at(xy) | ~info.in_bounds(xy), Terrain.OBSTACLE, classes)
    return classes, ct


def rasterise(info: ScenarioInfo, spec: GridSpec) -> OccupancyMap:
    """Fully observed map of the scenario on ``spec``: every layer set from the truth."""
    classes, ct = terrain_truth(info, spec)
    truth = OccupancyMap(spec)
    iy, ix = np.indices(spec.shape)
    cells = np.stack([iy.ravel(), ix.ravel()], axis=-1)
    truth.integrate_classes(cells, classes.ravel(), ct.ravel())
    return truth
