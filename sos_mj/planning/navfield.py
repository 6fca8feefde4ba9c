"""Cost-to-go fields: A*'s optimal costs to one target from every cell at once.

The virtual particles (paper Sec. V-D) run the UGV's closed loop, which drives
the A* route to its target over its map. Planning one route per particle per
step is far too slow; one Dijkstra sweep from the target over the same
8-connected graph (:func:`sos_mj.planning.astar.edge_costs`) gives every cell
its optimal cost, and descending that field from any position retraces the
optimal route from there. Particles on either side of a ridge of the field go
different ways: that is how a fork splits them.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from sos_mj.planning.astar import NEIGHBOUR_STEPS, edge_costs
from sos_mj.planning.grid import GridSpec

_STEPS = np.array(NEIGHBOUR_STEPS)  # (8, 2) [diy, dix]


def cost_to_go(cost: np.ndarray, target: tuple[int, int], res: float) -> np.ndarray:
    """Optimal path cost (ny, nx) from every cell to ``target`` (inf where cut off).

    cost: per-metre traversal cost (ny, nx), ``np.inf`` impassable, as for A*;
    target: cell [iy, ix]; res: cell side, m. Edge costs are symmetric, so the
    sweep runs from the target.
    """
    ny, nx = cost.shape
    edges = edge_costs(cost, res)  # (8, ny, nx)
    src = np.broadcast_to(np.arange(ny * nx).reshape(ny, nx), (len(_STEPS), ny, nx))
    iy, ix = np.indices((ny, nx))
    dst_y = iy[None] + _STEPS[:, 0, None, None]
    dst_x = ix[None] + _STEPS[:, 1, None, None]
    keep = np.isfinite(edges)
    graph = csr_matrix(
        (edges[keep], (src[keep], (dst_y * nx + dst_x)[keep])), shape=(ny * nx, ny * nx)
    )
    if not np.isfinite(cost[target]):
        return np.full((ny, nx), np.inf)
    field = dijkstra(graph, directed=True, indices=target[0] * nx + target[1])
    return field.reshape(ny, nx)


def descend(field: np.ndarray, spec: GridSpec, xy: np.ndarray, steps: int) -> np.ndarray:
    """Points (n, 2) m reached by ``steps`` steepest-descent cell moves from ``xy`` (n, 2).

    Each move goes to the neighbour of lowest cost-to-go; a cell with no lower
    neighbour (the target, or a cell cut off from it) is kept. Vectorised over
    the points.
    """
    ny, nx = field.shape
    padded = np.full((ny + 2, nx + 2), np.inf)
    padded[1:-1, 1:-1] = field
    cells = np.clip(spec.world_to_cell(np.asarray(xy, dtype=float)), 0, [ny - 1, nx - 1])
    for _ in range(steps):
        around = cells[:, None, :] + _STEPS[None]  # (n, 8, 2)
        values = padded[around[..., 0] + 1, around[..., 1] + 1]
        best = np.argmin(values, axis=1)
        lower = values[np.arange(len(cells)), best] < padded[cells[:, 0] + 1, cells[:, 1] + 1]
        cells = np.where(lower[:, None], around[np.arange(len(cells)), best], cells)
    return spec.cell_to_world(cells)
