"""A* on an 8-connected cost grid (paper Sec. V-E.2, heuristic eq. 12).

The cost map ``cost`` (ny, nx) holds the traversal cost per metre of each cell:
1 on free floor, 1/C_t on rough terrain (C_t in (0, 1]), ``np.inf`` where the
UGV must not go (inflated obstacles, water). Moving between two neighbouring
cells costs the step length (res or res·√2, m) times the mean of the two cells'
costs, so a path cost is in metres of equivalent free-floor travel, i.e. travel
time × cruise speed. Diagonal moves may not cut the corner of an impassable
cell: both orthogonal neighbours they pass between must be passable.
"""

from __future__ import annotations

import dataclasses
import heapq
import logging
import math

import numba
import numpy as np

from sos_mj.planning.grid import NEIGHBOUR_STEPS, GridSpec, padded_window

logger = logging.getLogger(__name__)

SQRT2 = float(np.sqrt(2.0))
STEPS = np.array(NEIGHBOUR_STEPS, dtype=np.int64)  # the same (8, 2), as compiled code reads it


@dataclasses.dataclass(frozen=True)
class GridPath:
    """A planned path: cells, their world centres and its cost."""

    cells: np.ndarray  # (k, 2) int [iy, ix], start to goal
    xy: np.ndarray  # (k, 2) float [x, y] m, cell centres
    cost: float  # m of equivalent free-floor travel


def validate_cost(cost: np.ndarray) -> np.ndarray:
    """The cost map as a float (ny, nx) array; rejects NaN and negative entries."""
    cost = np.asarray(cost, dtype=float)
    if cost.ndim != 2:
        raise ValueError(f"cost must be 2-D (ny, nx), got shape {cost.shape}")
    if np.isnan(cost).any() or (cost < 0.0).any():
        raise ValueError("cost must be non-negative (np.inf for impassable), without NaN")
    return cost


def edge_costs(cost: np.ndarray, res: float) -> np.ndarray:
    """Cost (8, ny, nx) of the step ``NEIGHBOUR_STEPS[d]`` out of each cell.

    ``np.inf`` marks a step that leaves the grid, touches an impassable cell or
    cuts an impassable corner.
    """
    ny, nx = cost.shape
    padded = np.full((ny + 2, nx + 2), np.inf)
    padded[1:-1, 1:-1] = cost

    def shifted(diy: int, dix: int) -> np.ndarray:
        return padded[1 + diy : 1 + diy + ny, 1 + dix : 1 + dix + nx]

    out = np.empty((len(NEIGHBOUR_STEPS), ny, nx))
    for d, (diy, dix) in enumerate(NEIGHBOUR_STEPS):
        step = _step_length((diy, dix), res)
        out[d] = step * 0.5 * (cost + shifted(diy, dix))
        if diy and dix:
            corners_free = np.isfinite(shifted(diy, 0)) & np.isfinite(shifted(0, dix))
            out[d] = np.where(corners_free, out[d], np.inf)
    # Steps into or out of an impassable cell are inf already: inf + c = inf for c >= 0.
    return out


def update_edge_costs(
    edges: np.ndarray, old_cost: np.ndarray, cost: np.ndarray, res: float
) -> None:
    """Make ``edges`` (8, ny, nx), :func:`edge_costs` of ``old_cost``, those of ``cost``, in
    place: only the steps out of cells next to a changed cell can differ (a step reads
    its two cells and, on a diagonal, the two it passes between), so only those are
    worked out again, by :func:`edge_costs` itself on a window one cell wider."""
    changed = old_cost != cost
    if not changed.any():
        return
    ys, xs = padded_window(changed, 1)  # the cells whose steps change
    wys, wxs = padded_window(changed, 2)  # and every cell those steps read
    window = edge_costs(cost[wys, wxs], res)
    # the window's own edge reads as off the grid, which it is only where it meets the
    # grid's: its outer ring is left out unless so
    inner = (slice(ys.start - wys.start, ys.stop - wys.start),
             slice(xs.start - wxs.start, xs.stop - wxs.start))  # fmt: skip
    edges[:, ys, xs] = window[:, inner[0], inner[1]]


def _step_length(step: tuple[int, int], res: float) -> float:
    """m: the length of the move ``step`` (diy, dix) between cell centres."""
    return res * (SQRT2 if step[0] and step[1] else 1.0)


def heuristic(cost: np.ndarray, goal: tuple[int, int], res: float) -> np.ndarray:
    """Eq. 12 made admissible: c_min × Euclidean distance (m) to ``goal``, (ny, nx).

    The paper writes H(x) = 1/C_t ‖x − goal‖. A uniform per-metre factor stays
    a lower bound on the remaining cost only if it does not exceed the cheapest
    cell, so the factor is the minimum finite cost on the map (1 on a map of free
    floor, below 1 only if some cell is cheaper than free floor). With it, every
    step costs at least c_min × its length, which makes H consistent as well.
    """
    finite = cost[np.isfinite(cost)]
    c_min = float(finite.min()) if finite.size else 0.0
    iy, ix = np.indices(cost.shape)
    return c_min * res * np.hypot(iy - goal[0], ix - goal[1])


def astar(
    cost: np.ndarray, start: tuple[int, int], goal: tuple[int, int], res: float = 1.0
) -> tuple[np.ndarray | None, float]:
    """Least-cost 8-connected path from ``start`` to ``goal`` cells ``(iy, ix)``.

    cost: (ny, nx) cost per metre of each cell, ``np.inf`` impassable.
    res: cell side, m.
    Returns the path cells (k, 2) int ``[iy, ix]`` from start to goal and its cost
    (m of free-floor travel), or ``(None, inf)`` when the goal is unreachable or
    either end is off the grid or impassable.
    """
    cost, start, goal = _ends(cost, start, goal)
    if start is None:
        return None, np.inf
    ny, nx = cost.shape
    # The step costs and the heuristic are worked out per cell reached, as edge_costs
    # and heuristic would give them: on a 60 × 40 m map the whole-grid tables took ten
    # times as long as the search, which reaches a few per cent of the cells.
    finite = cost[np.isfinite(cost)]
    c_min = float(finite.min()) if finite.size else 0.0
    half_steps = np.array([_step_length(d, res) * 0.5 for d in NEIGHBOUR_STEPS])
    start_i, goal_i = start[0] * nx + start[1], goal[0] * nx + goal[1]
    parent, g = _search(np.ascontiguousarray(cost), c_min * res, half_steps, STEPS, start_i, goal_i)
    if not np.isfinite(g):
        return None, np.inf
    chain = [goal_i]
    while parent[chain[-1]] != -1:
        chain.append(int(parent[chain[-1]]))
    flat = np.array(chain[::-1], dtype=np.int64)
    return np.stack([flat // nx, flat % nx], axis=-1), g


def astar_reference(
    cost: np.ndarray, start: tuple[int, int], goal: tuple[int, int], res: float = 1.0
) -> tuple[np.ndarray | None, float]:
    """:func:`astar` in plain Python (heapq and dicts): the reference its compiled search
    is tested against, step for step (same heap order, same ties, same path)."""
    cost, start, goal = _ends(cost, start, goal)
    if start is None:
        return None, np.inf
    ny, nx = cost.shape
    steps = edge_costs(cost, res).reshape(len(NEIGHBOUR_STEPS), -1).T.tolist()
    h = heuristic(cost, goal, res).ravel().tolist()
    offsets = [diy * nx + dix for diy, dix in NEIGHBOUR_STEPS]
    start_i, goal_i = start[0] * nx + start[1], goal[0] * nx + goal[1]

    g_best = {start_i: 0.0}
    parent = {start_i: -1}
    heap = [(h[start_i], 0.0, start_i)]
    while heap:
        _, g, node = heapq.heappop(heap)
        if node == goal_i:
            return _unwind(parent, goal_i, nx), g
        if g > g_best[node]:
            continue  # stale entry: node was reached more cheaply later
        for step_cost, offset in zip(steps[node], offsets, strict=True):
            if step_cost == np.inf:
                continue
            nbr, g_new = node + offset, g + step_cost
            if g_new < g_best.get(nbr, np.inf):
                g_best[nbr] = g_new
                parent[nbr] = node
                heapq.heappush(heap, (g_new + h[nbr], g_new, nbr))
    return None, np.inf


@numba.njit(cache=True)
def _search(cost, h_per_m, half_steps, steps, start_i, goal_i):  # pragma: no cover - compiled
    """The search of :func:`astar_reference` over flat cell indices; (parent (N,), cost).

    Same heap entries (f, g, node), so the same pops, ties and path; cost inf when
    the goal is not reached. A step's cost and a cell's heuristic are worked out
    when reached, by the arithmetic of :func:`edge_costs` and :func:`heuristic`
    (``h_per_m``: c_min × res), so each is the same float.
    """
    ny, nx = cost.shape
    n = ny * nx
    gy, gx = goal_i // nx, goal_i % nx
    g_best = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    g_best[start_i] = 0.0
    sy, sx = start_i // nx, start_i % nx
    h0 = h_per_m * math.hypot(float(sy - gy), float(sx - gx))
    heap = [(h0, 0.0, np.int64(start_i))]
    while len(heap) > 0:
        _, g, node = heapq.heappop(heap)
        if node == goal_i:
            return parent, g
        if g > g_best[node]:
            continue
        y, x = node // nx, node % nx
        here = cost[y, x]
        for d in range(steps.shape[0]):
            dy, dx = steps[d, 0], steps[d, 1]
            ny_, nx_ = y + dy, x + dx
            if ny_ < 0 or ny_ >= ny or nx_ < 0 or nx_ >= nx:
                continue
            there = cost[ny_, nx_]
            diagonal = dy != 0 and dx != 0
            if diagonal and not (np.isfinite(cost[ny_, x]) and np.isfinite(cost[y, nx_])):
                continue  # a diagonal may not cut an impassable corner
            step_cost = half_steps[d] * (here + there)
            if step_cost == np.inf:
                continue
            nbr = ny_ * nx + nx_
            g_new = g + step_cost
            if g_new < g_best[nbr]:
                g_best[nbr] = g_new
                parent[nbr] = node
                h = h_per_m * math.hypot(float(ny_ - gy), float(nx_ - gx))
                heapq.heappush(heap, (g_new + h, g_new, nbr))
    return parent, np.inf


def plan(
    cost: np.ndarray,
    spec: GridSpec,
    start_xy: np.ndarray,
    goal_xy: np.ndarray,
    snap_radius: float = 0.5,
) -> GridPath | None:
    """A* between world points (2,) [x, y] m on a cost map placed by ``spec``.

    A start or goal that falls on an impassable or off-grid cell (the robot
    parked next to an inflated obstacle, a goal on a wall) is moved to the
    nearest passable cell centre within ``snap_radius`` m. Returns None when no
    such cell exists or the goal is unreachable. The cost counts from the
    snapped start cell to the snapped goal cell.
    """
    cost = validate_cost(cost)
    if cost.shape != tuple(spec.shape):
        raise ValueError(f"cost shape {cost.shape} does not match grid {spec.shape}")
    start = snap_to_passable(cost, spec, start_xy, snap_radius)
    goal = snap_to_passable(cost, spec, goal_xy, snap_radius)
    if start is None or goal is None:
        logger.debug("plan: no passable cell near start %s or goal %s", start_xy, goal_xy)
        return None
    cells, total = astar(cost, start, goal, spec.res)
    if cells is None:
        return None
    return GridPath(cells=cells, xy=spec.cell_to_world(cells), cost=total)


def snap_to_passable(
    cost: np.ndarray, spec: GridSpec, xy: np.ndarray, radius: float
) -> tuple[int, int] | None:
    """The passable cell whose centre is nearest ``xy`` (2,) within ``radius`` m.

    The cell holding ``xy`` wins when it is passable, even if a neighbour's centre
    happens to be nearer.
    """
    xy = np.asarray(xy, dtype=float)
    own = spec.world_to_cell(xy)
    if spec.in_bounds(own) and np.isfinite(cost[own[0], own[1]]):
        return int(own[0]), int(own[1])
    reach = int(np.ceil(radius / spec.res)) + 1
    ny, nx = spec.shape
    iy0, iy1 = max(own[0] - reach, 0), min(own[0] + reach + 1, ny)
    ix0, ix1 = max(own[1] - reach, 0), min(own[1] + reach + 1, nx)
    if iy0 >= iy1 or ix0 >= ix1:
        return None
    window = np.stack(np.mgrid[iy0:iy1, ix0:ix1], axis=-1)
    dist = np.linalg.norm(spec.cell_to_world(window) - xy, axis=-1)
    dist[~np.isfinite(cost[iy0:iy1, ix0:ix1]) | (dist > radius)] = np.inf
    best = np.unravel_index(np.argmin(dist), dist.shape)
    if not np.isfinite(dist[best]):
        return None
    return int(window[best][0]), int(window[best][1])


def _ends(cost, start, goal):
    """The validated cost map and the end cells as int tuples; (cost, None, None) when
    either end is off the grid or impassable."""
    cost = validate_cost(cost)
    start = (int(start[0]), int(start[1]))
    goal = (int(goal[0]), int(goal[1]))
    if not (_passable(cost, start) and _passable(cost, goal)):
        return cost, None, None
    return cost, start, goal


def _passable(cost: np.ndarray, cell: tuple[int, int]) -> bool:
    ny, nx = cost.shape
    on_grid = 0 <= cell[0] < ny and 0 <= cell[1] < nx
    return on_grid and bool(np.isfinite(cost[cell]))


def _unwind(parent: dict[int, int], goal_i: int, nx: int) -> np.ndarray:
    chain = [goal_i]
    while parent[chain[-1]] != -1:
        chain.append(parent[chain[-1]])
    flat = np.array(chain[::-1], dtype=np.int64)
    return np.stack([flat // nx, flat % nx], axis=-1)
