"""Ground-truth maps rasterised from a scenario's semantic description."""

from __future__ import annotations

import numpy as np

from sos_mj.mapping.grid import OccupancyMap, Terrain, spec_for_bounds
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.semantics import ScenarioInfo

WALL_MARGIN = 0.2  # m of grid kept outside the arena, where its boundary walls stand


def grid_spec_for(info: ScenarioInfo, res: float = 0.1, margin: float = WALL_MARGIN) -> GridSpec:
    """Grid of ``res`` m cells covering the arena bounds grown by ``margin``, snapped outward.

    The margin holds the arena's walls as occupied cells (the truth marks everything
    outside the bounds occupied, and the LiDAR sees the walls there), so planners that
    inflate obstacles keep the robot clear of the walls too.
    """
    x0, x1, y0, y1 = info.bounds
    return spec_for_bounds((x0 - margin, x1 + margin, y0 - margin, y1 + margin), res)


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


def missed_features(info: ScenarioInfo, spec: GridSpec) -> list[str]:
    """Names of the obstacles, pools and mud patches that hold no cell centre of ``spec``.

    The ground truth classifies a cell by its centre, so a feature thinner than a cell
    (a 5 cm wall between two rows of centres) is missing from it, and with it from the
    ideal plan and the map scores, while the physics, the LiDAR and the UAV's camera
    (whose pixels land on its top) still meet it. A scenario author needs to hear of it.
    """
    xy = cell_centres(spec)
    features = [*info.obstacles, *info.water, *(patch.footprint for patch in info.mud)]
    return [f.name for f in features if not f.contains(xy).any()]


def missed_feature_warnings(info: ScenarioInfo, spec: GridSpec) -> list[str]:
    """One line for each of :func:`missed_features`, for ``validate`` and the mission log."""
    return [
        f"{name} holds no centre of the {spec.res:g} m map cells: the ground truth leaves it out"
        for name in missed_features(info, spec)
    ]


def rasterise(info: ScenarioInfo, spec: GridSpec) -> OccupancyMap:
    """Fully observed map of the scenario on ``spec``: every layer set from the truth."""
    classes, ct = terrain_truth(info, spec)
    truth = OccupancyMap(spec)
    iy, ix = np.indices(spec.shape)
    cells = np.stack([iy.ravel(), ix.ravel()], axis=-1)
    truth.integrate_classes(cells, classes.ravel(), ct.ravel())
    return truth
