"""The safe route of a scenario on its ground truth: what every scenario must offer the UGV.

:func:`safe_path` plans start → goal with A* on the scenario's truth raster (obstacles
and water grown by the room the UGV needs, the arena's walls kept at the same distance)
and :func:`safe_cost_map` is the cost map it plans on. The generator accepts a random
draw only when :func:`safe_path` finds such a route (:mod:`sos_mj.experiments.generate`
gives it to :func:`sos_mj.scenario.generate.generate_scenario`), and the tests hold every
shipped scenario to it. It reads the ground truth, so it sits with the experiments'
scoring, above the planners it uses.
"""

from __future__ import annotations

import numpy as np

from sos_mj.mapping.truth import cell_centres, grid_spec_for, rasterise
from sos_mj.planning.astar import GridPath, plan
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import rosbot

SAFE_RES = 0.1  # m, truth raster resolution of the safe-route check


def safe_cost_map(info: ScenarioInfo, clearance: float = rosbot.RADIUS, res: float = SAFE_RES):
    """Truth raster of ``info`` and its cost map for a UGV that needs ``clearance`` m of room.

    Returns ``(spec, cost)``: cost per metre (ny, nx), inf on obstacles and
    water grown by ``clearance`` and on the cells within ``clearance`` of the
    arena's edge (its walls); 1/C_t elsewhere.
    """
    spec = grid_spec_for(info, res)
    truth = rasterise(info, spec)
    cost = truth.cost_map(inflate=clearance, water_impassable=True, water_inflate=clearance)
    cost[~info.in_bounds(cell_centres(spec), pad=clearance)] = np.inf
    return spec, cost


def safe_path(
    info: ScenarioInfo, clearance: float = rosbot.RADIUS, res: float = SAFE_RES
) -> GridPath | None:
    """Least-cost route start→goal on the truth that keeps ``clearance`` m from obstacles,
    water and walls, or None when there is none.

    The ends may snap to a passable cell up to one cell diagonal away (a start
    exactly ``clearance`` from an obstacle sits on an inflated cell).
    """
    spec, cost = safe_cost_map(info, clearance, res)
    return plan(
        cost, spec, np.asarray(info.start[:2]), np.asarray(info.goal), snap_radius=res * 1.5
    )
