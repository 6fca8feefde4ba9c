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

import numba
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from sos_mj.planning.astar import STEPS, edge_costs
from sos_mj.planning.grid import GridSpec

_NO_WAIT = np.zeros((1, 1), dtype=np.bool_)  # a sweep that waits for no cell: to the end
TIE_BREAK = 1e-7  # cost units; far below any real cost difference (0.1 m × 4e-6)


def cost_to_go(
    cost: np.ndarray, target: tuple[int, int], res: float, edges: np.ndarray | None = None
) -> np.ndarray:
    """Optimal path cost (ny, nx) from every cell to ``target`` (inf where cut off).

    cost: per-metre traversal cost (ny, nx), ``np.inf`` impassable, as for A*;
    target: cell [iy, ix]; res: cell side, m. Edge costs are symmetric, so the
    sweep runs from the target. Compiled Dijkstra on the grid itself; equal, cell
    for cell, to scipy's on the same graph (:func:`cost_to_go_reference`).
    edges: ``edge_costs(cost, res)`` when the caller keeps it (many fields, one map).
    """
    ny, nx = cost.shape
    if not np.isfinite(cost[target]):
        return np.full((ny, nx), np.inf)
    edges = np.ascontiguousarray(edge_costs(cost, res) if edges is None else edges)  # (8, ny, nx)
    return _dijkstra(edges, int(target[0]), int(target[1]), STEPS, _NO_WAIT, -1)[0]


class Field:
    """A cost-to-go field kept across a growing obstacle map: made again only where
    the new obstacles cut the optimal routes.

    ``values`` (ny, nx) is :func:`cost_to_go` of the map last given, to ``target``.
    :meth:`update` takes the edge costs of a map on which no step got cheaper (the
    particles only ever add obstacles); the cells whose optimal route to the target
    still costs what it did keep their value, the rest are searched again from them.
    The least cost over each cell's neighbours has one solution, so the values are the
    very floats a fresh sweep gives (tested against it).
    """

    def __init__(self, cost: np.ndarray, edges: np.ndarray, target: tuple[int, int]):
        self.target = (int(target[0]), int(target[1]))
        self._cost = cost
        self.values, self._parent, _ = _dijkstra(
            np.ascontiguousarray(edges), *self.target, STEPS, _NO_WAIT, -1
        )

    def update(self, cost: np.ndarray, edges: np.ndarray) -> None:
        """Take the map's new cost (ny, nx), no cell cheaper than before, and its edge
        costs (8, ny, nx)."""
        changed = np.flatnonzero(cost != self._cost)
        self._cost = cost
        if len(changed):
            _repair(np.ascontiguousarray(edges), self.values, self._parent, changed, STEPS)


def cost_to_go_until(
    edges: np.ndarray, target: tuple[int, int], starts: np.ndarray
) -> tuple[np.ndarray, float]:
    """:func:`cost_to_go` swept only until every cell of ``starts`` (m, 2) is settled.

    edges: ``edge_costs`` (8, ny, nx) of the map; target: cell [iy, ix]. Returns the
    field (ny, nx) and its bound: a cell whose value is at most the bound holds the very
    float the whole sweep gives it (the sweep is that one's first pops), any other holds
    more than the bound (an upper estimate, or inf). A descent (:func:`descent_paths`)
    from a settled cell only ever moves to lower, settled cells, each move the one the
    whole field gives, since a step costs more than any tie-break: a particle's route to
    a frontier cell a few metres off needs the cells round it, not the whole map's.
    """
    ny, nx = edges.shape[1], edges.shape[2]
    wait = np.zeros((ny, nx), dtype=np.bool_)
    wait[starts[:, 0], starts[:, 1]] = True
    dist, _, bound = _dijkstra(
        np.ascontiguousarray(edges), int(target[0]), int(target[1]), STEPS, wait, int(wait.sum())
    )
    return dist, bound


def unsettled_around(
    field: np.ndarray, cost: np.ndarray, bound: float, cells: np.ndarray
) -> np.ndarray:
    """The cells (m, 2) among ``cells`` (k, 2) and their 8 neighbours (inside the grid)
    that a :func:`cost_to_go_until` field (ny, nx) with ``bound`` has not settled: value
    above the bound on a cell passable on its map ``cost`` (ny, nx)."""
    return _unsettled_around(
        np.ascontiguousarray(field),
        np.ascontiguousarray(cost),
        float(bound),
        np.ascontiguousarray(cells, dtype=np.int64).reshape(-1, 2),
        STEPS,
    )


def cost_to_go_reference(cost: np.ndarray, target: tuple[int, int], res: float) -> np.ndarray:
    """:func:`cost_to_go` through ``scipy.sparse.csgraph.dijkstra`` (the reference)."""
    ny, nx = cost.shape
    edges = edge_costs(cost, res)  # (8, ny, nx)
    src = np.broadcast_to(np.arange(ny * nx).reshape(ny, nx), (len(STEPS), ny, nx))
    iy, ix = np.indices((ny, nx))
    dst_y = iy[None] + STEPS[:, 0, None, None]
    dst_x = ix[None] + STEPS[:, 1, None, None]
    keep = np.isfinite(edges)
    graph = csr_matrix(
        (edges[keep], (src[keep], (dst_y * nx + dst_x)[keep])), shape=(ny * nx, ny * nx)
    )
    if not np.isfinite(cost[target]):
        return np.full((ny, nx), np.inf)
    field = dijkstra(graph, directed=True, indices=target[0] * nx + target[1])
    return field.reshape(ny, nx)


@numba.njit(cache=True)
def _dijkstra(edges, ty, tx, steps, wait, remaining):  # pragma: no cover - compiled
    """Least cost (ny, nx) from (ty, tx) along the finite ``edges`` (8, ny, nx) out of
    cells, its parents (ny·nx) and the sweep's bound (:func:`_sweep`: ``wait``, with
    ``remaining`` cells, stops it early; -1 sweeps all).

    A binary heap of (cost, cell) in two flat arrays, with stale entries skipped
    when popped. The order in which equal costs pop cannot change a cost: a cell's
    is the least of its neighbours' final costs plus the step, whichever came first.
    """
    ny, nx = edges.shape[1], edges.shape[2]
    dist = np.full((ny, nx), np.inf)
    parent = np.full(ny * nx, -1, dtype=np.int64)
    done = np.zeros((ny, nx), dtype=np.bool_)
    keys = np.empty(8 * ny * nx + 1)
    cells = np.empty(8 * ny * nx + 1, dtype=np.int64)
    dist[ty, tx] = 0.0
    keys[0], cells[0] = 0.0, ty * nx + tx
    bound = _sweep(edges, dist, parent, done, keys, cells, 1, steps, wait, remaining)
    return dist, parent, bound


@numba.njit(cache=True)
def _sweep(
    edges, dist, parent, done, keys, cells, size, steps, wait, remaining
):  # pragma: no cover - compiled
    """Dijkstra's pops from a heap of ``size`` entries over the cells not ``done``; with
    ``wait`` (ny, nx) bool holding ``remaining`` cells, only until all are done. Returns
    the last cost popped then (inf when the heap ran out)."""
    nx = edges.shape[2]
    while size > 0:
        d, node = keys[0], cells[0]
        size -= 1
        _sift_down(keys, cells, size)
        y, x = node // nx, node % nx
        if done[y, x]:
            continue
        done[y, x] = True
        if remaining > 0 and wait[y, x]:
            remaining -= 1
            if remaining == 0:
                return d
        for k in range(8):
            w = edges[k, y, x]
            if w == np.inf:
                continue
            v_y, v_x = y + steps[k, 0], x + steps[k, 1]
            new = d + w
            if new < dist[v_y, v_x]:
                dist[v_y, v_x] = new
                parent[v_y * nx + v_x] = node
                _push(keys, cells, size, new, v_y * nx + v_x)
                size += 1
    return np.inf


@numba.njit(cache=True)
def _unsettled_around(field, cost, bound, cells, steps):  # pragma: no cover - compiled
    """:func:`unsettled_around`, each cell once."""
    ny, nx = field.shape
    seen = np.zeros((ny, nx), dtype=np.bool_)
    out = np.empty((9 * cells.shape[0], 2), dtype=np.int64)
    m = 0
    for i in range(cells.shape[0]):
        for k in range(9):
            y, x = cells[i, 0], cells[i, 1]
            if k < 8:
                y, x = y + steps[k, 0], x + steps[k, 1]
            if y < 0 or y >= ny or x < 0 or x >= nx or seen[y, x]:
                continue
            seen[y, x] = True
            if field[y, x] > bound and cost[y, x] < np.inf:
                out[m, 0], out[m, 1] = y, x
                m += 1
    return out[:m]


@numba.njit(cache=True)
def _repair(edges, dist, parent, changed, steps):  # pragma: no cover - compiled
    """Make ``dist`` and ``parent`` (a sweep's, on a map whose cells ``changed`` (flat
    indices) have since got no cheaper) those of ``edges``.

    A cell keeps its value when its parent keeps its own and the step from it costs
    what it did: that route is still there, and no other got cheaper. Only steps
    within a changed cell's 3 × 3 block can cost more (a diagonal also reads the two
    cells it passes between); the cells they lead to, and every cell whose route runs
    through one, are searched again from the values of their kept neighbours.
    """
    ny, nx = edges.shape[1], edges.shape[2]
    n = ny * nx
    lost = np.zeros(n, dtype=np.bool_)
    queue = np.empty(n, dtype=np.int64)
    tail = 0
    for c in changed:
        cy, cx = c // nx, c % nx
        for vy in range(max(cy - 1, 0), min(cy + 2, ny)):
            for vx in range(max(cx - 1, 0), min(cx + 2, nx)):
                v = vy * nx + vx
                p = parent[v]
                if lost[v] or p < 0:
                    continue
                py, px = p // nx, p % nx
                k = _step_index(vy - py, vx - px, steps)
                if dist[py, px] + edges[k, py, px] != dist[vy, vx]:
                    lost[v] = True
                    queue[tail] = v
                    tail += 1
    head = 0
    while head < tail:  # every cell whose route runs through a lost one is lost
        u = queue[head]
        head += 1
        uy, ux = u // nx, u % nx
        for k in range(8):
            vy, vx = uy + steps[k, 0], ux + steps[k, 1]
            if vy < 0 or vy >= ny or vx < 0 or vx >= nx:
                continue
            v = vy * nx + vx
            if parent[v] == u and not lost[v]:
                lost[v] = True
                queue[tail] = v
                tail += 1
    done = np.ones((ny, nx), dtype=np.bool_)
    for i in range(tail):
        v = queue[i]
        dist[v // nx, v % nx] = np.inf
        parent[v] = -1
        done[v // nx, v % nx] = False
    keys = np.empty(8 * tail + 1)
    cells = np.empty(8 * tail + 1, dtype=np.int64)
    size = 0
    for i in range(tail):
        v = queue[i]
        vy, vx = v // nx, v % nx
        for k in range(8):  # from each kept neighbour u, the step k from u onto v
            uy, ux = vy - steps[k, 0], vx - steps[k, 1]
            if uy < 0 or uy >= ny or ux < 0 or ux >= nx or not done[uy, ux]:
                continue
            if dist[uy, ux] == np.inf:
                continue
            new = dist[uy, ux] + edges[k, uy, ux]
            if new < dist[vy, vx]:
                dist[vy, vx] = new
                parent[v] = uy * nx + ux
                _push(keys, cells, size, new, v)
                size += 1
    _sweep(edges, dist, parent, done, keys, cells, size, steps, _NO_WAIT, -1)


@numba.njit(cache=True)
def _step_index(dy, dx, steps):  # pragma: no cover - compiled
    """The index k of the step (dy, dx) in ``steps``."""
    for k in range(steps.shape[0]):
        if steps[k, 0] == dy and steps[k, 1] == dx:
            return k
    return -1


@numba.njit(cache=True)
def _push(keys, cells, size, key, cell):  # pragma: no cover - compiled
    """Add (key, cell) to the heap of ``size`` entries."""
    i = size
    while i > 0:
        parent = (i - 1) // 2
        if keys[parent] <= key:
            break
        keys[i], cells[i] = keys[parent], cells[parent]
        i = parent
    keys[i], cells[i] = key, cell


@numba.njit(cache=True)
def _sift_down(keys, cells, size):  # pragma: no cover - compiled
    """Remove the root of a heap that held ``size + 1`` entries: its last one goes down."""
    if size == 0:
        return
    key, cell = keys[size], cells[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and keys[child + 1] < keys[child]:
            child += 1
        if keys[child] >= key:
            break
        keys[i], cells[i] = keys[child], cells[child]
        i = child
    keys[i], cells[i] = key, cell


def descend(
    field: np.ndarray,
    cost: np.ndarray,
    spec: GridSpec,
    xy: np.ndarray,
    steps: int,
    toward: np.ndarray | None = None,
) -> np.ndarray:
    """Points (n, 2) m reached by ``steps`` optimal cell moves from ``xy`` (n, 2)."""
    return descent_paths(field, cost, spec, xy, steps, toward)[:, -1]


def descent_paths(
    field: np.ndarray,
    cost: np.ndarray,
    spec: GridSpec,
    xy: np.ndarray,
    steps: int,
    toward: np.ndarray | None = None,
    edges: np.ndarray | None = None,
) -> np.ndarray:
    """Cell centres (n, steps + 1, 2) m of the optimal routes from ``xy`` (n, 2).

    field: :func:`cost_to_go` of ``cost``. Each move goes to the neighbour that
    minimises step cost + cost-to-go — the first move of an optimal route, as
    A* would take it; a cell whose best move does not lower its cost-to-go (the
    target, or a cell cut off from it) is kept. Vectorised over the points.

    On open floor many 8-connected routes cost the same; with ``toward`` (2,) m
    (the target) ties go to the move that stays nearest the straight line from
    the start point to it, so the cells straddle that line as a
    line-of-sight-smoothed A* route does. edges: ``edge_costs(cost, spec.res)``
    when the caller keeps it. Compiled; :func:`descent_paths_reference` is the
    numpy reference it is tested equal to.
    """
    ny, nx = field.shape
    xy = np.asarray(xy, dtype=float)
    use_line = toward is not None
    line = np.zeros_like(xy)
    if use_line:
        line = np.asarray(toward, dtype=float) - xy
        line /= np.maximum(np.linalg.norm(line, axis=1, keepdims=True), 1e-12)
    cells = np.clip(spec.world_to_cell(xy), 0, [ny - 1, nx - 1]).astype(np.int64)
    visited = _descend(
        np.ascontiguousarray(field, dtype=float),
        np.ascontiguousarray(edge_costs(cost, spec.res) if edges is None else edges),
        np.ascontiguousarray(cells),
        np.ascontiguousarray(xy),
        np.ascontiguousarray(line),
        use_line,
        float(spec.origin[0]),
        float(spec.origin[1]),
        float(spec.res),
        int(steps),
    )
    return spec.cell_to_world(visited)


def descent_paths_reference(
    field: np.ndarray,
    cost: np.ndarray,
    spec: GridSpec,
    xy: np.ndarray,
    steps: int,
    toward: np.ndarray | None = None,
) -> np.ndarray:
    """:func:`descent_paths` in numpy, all points a move at a time (the reference)."""
    ny, nx = field.shape
    xy = np.asarray(xy, dtype=float)
    if toward is not None:
        line = np.asarray(toward, dtype=float) - xy
        line /= np.maximum(np.linalg.norm(line, axis=1, keepdims=True), 1e-12)
    steps_cost = edge_costs(cost, spec.res)  # (8, ny, nx)
    padded = np.full((ny + 2, nx + 2), np.inf)
    padded[1:-1, 1:-1] = field
    cells = np.clip(spec.world_to_cell(xy), 0, [ny - 1, nx - 1])
    rows = np.arange(len(cells))
    visited = [cells]
    for _ in range(steps):
        around = cells[:, None, :] + STEPS[None]  # (n, 8, 2)
        ahead = padded[around[..., 0] + 1, around[..., 1] + 1]
        values = ahead + steps_cost[:, cells[:, 0], cells[:, 1]].T
        if toward is not None:
            rel = spec.cell_to_world(around) - xy[:, None, :]  # (n, 8, 2)
            off_line = np.abs(rel[..., 0] * line[:, None, 1] - rel[..., 1] * line[:, None, 0])
            values = values + TIE_BREAK * off_line / spec.res  # only splits near-ties
        best = np.argmin(values, axis=1)
        lower = ahead[rows, best] < field[cells[:, 0], cells[:, 1]]
        cells = np.where(lower[:, None], around[rows, best], cells)
        visited.append(cells)
    return spec.cell_to_world(np.stack(visited, axis=1))


@numba.njit(cache=True)
def _descend(field, steps_cost, cells, xy, line, use_line, ox, oy, res, steps):  # pragma: no cover
    """The moves of :func:`descent_paths_reference`, one point at a time; cells (n, steps+1, 2)."""
    ny, nx = field.shape
    n = cells.shape[0]
    visited = np.empty((n, steps + 1, 2), dtype=np.int64)
    for i in range(n):
        cy, cx = cells[i, 0], cells[i, 1]
        visited[i, 0, 0], visited[i, 0, 1] = cy, cx
        for k in range(steps):
            best, best_value, best_ahead = 0, np.inf, np.inf
            for d in range(8):
                y, x = cy + STEPS[d, 0], cx + STEPS[d, 1]
                ahead = field[y, x] if 0 <= y < ny and 0 <= x < nx else np.inf
                value = ahead + steps_cost[d, cy, cx]
                if use_line:
                    rel_x = (ox + (x + 0.5) * res) - xy[i, 0]
                    rel_y = (oy + (y + 0.5) * res) - xy[i, 1]
                    off_line = abs(rel_x * line[i, 1] - rel_y * line[i, 0])
                    value = value + TIE_BREAK * off_line / res
                if d == 0 or value < best_value:
                    best, best_value, best_ahead = d, value, ahead
            if best_ahead < field[cy, cx]:
                cy, cx = cy + STEPS[best, 0], cx + STEPS[best, 1]
            visited[i, k + 1, 0], visited[i, k + 1, 1] = cy, cx
    return visited
