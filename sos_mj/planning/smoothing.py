"""Line-of-sight smoothing of a grid path into few waypoints (paper Sec. V-E.2).

The A* path is a chain of cell centres; the UGV gets only a handful of
waypoints (limited bandwidth, Sec. III), so the chain is shortened greedily:
from each kept point, jump to the farthest later point whose straight segment
is *visible* and no costlier than the stretch of path it replaces.

Segments are integrated exactly against the piecewise-constant cost map: the
segment is split where it crosses grid lines and each piece is charged its
length times its cell's cost (m of free-floor travel, as in :mod:`astar`).
A segment that touches an impassable or off-grid cell, even only at a corner,
costs ``inf``; this matches A*'s ban on cutting corners, so an A* path
integrates to its A* cost (up to rounding) and smoothing can never raise the cost or
cross water or obstacles.
"""

from __future__ import annotations

import numba
import numpy as np

from sos_mj.distinct import distinct_cells
from sos_mj.planning.grid import GridSpec

# Candidate shortcuts evaluated in one vectorised batch; bounds the memory of
# the padded crossing arrays (batch × crossings × 4 × 2 ints).
SHORTCUT_BATCH = 128

# Breakpoints closer than this (fraction of the segment) are one crossing: a
# segment through a grid vertex must not leave a sliver piece in a corner cell.
T_MERGE = 1e-9
# Offset (cells) used to find every cell whose closed square holds a point.
TOUCH_EPS = 1e-9
# Relative slack when comparing a shortcut's cost with the piece it replaces,
# so a collinear shortcut is not refused over float rounding.
COST_RTOL = 1e-9


def segment_costs(
    cost: np.ndarray, spec: GridSpec, starts: np.ndarray, ends: np.ndarray
) -> np.ndarray:
    """Integral of ``cost`` (ny, nx, per metre) along each segment, (n,).

    starts, ends: (n, 2) or broadcastable to it, world m. A segment that
    touches an impassable or off-grid cell costs ``inf``. Compiled: the same
    figures, bit for bit, as :func:`segment_costs_reference` (tested equal), at a
    fraction of its time on long segments (the UGV's and UAV's path smoothing asks
    for hundreds of shortcuts across a 60 × 40 m map at each plan).
    """
    charges, blocked = _segment_charges(*_compiled_args(cost, spec, starts, ends))
    # numpy sums the padded rows as the reference does, so the totals round alike
    return np.where(blocked, np.inf, charges.sum(axis=1))


def segment_costs_reference(
    cost: np.ndarray, spec: GridSpec, starts: np.ndarray, ends: np.ndarray
) -> np.ndarray:
    """:func:`segment_costs` in numpy, all segments at once over a padded traversal."""
    starts, ends = np.broadcast_arrays(np.atleast_2d(starts), np.atleast_2d(ends))
    trav = _Traversal(spec, starts.astype(float), ends.astype(float))
    padded = _padded_cost(cost)
    blocked = np.zeros(len(starts), dtype=bool)
    checks = ((trav.touch_cells, trav.touch_valid), (trav.piece_cells, trav.piece_valid))
    for cells, valid in checks:
        impassable = ~np.isfinite(_lookup(padded, cells)) & valid
        blocked |= impassable.reshape(len(starts), -1).any(axis=1)
    # Zero the padding and blocked rows before multiplying: 0 · inf would be NaN.
    charge = trav.piece_valid & ~blocked[:, None]
    piece_cost = np.where(charge, _lookup(padded, trav.piece_cells), 0.0)
    total = (trav.piece_lengths * piece_cost).sum(axis=1)
    return np.where(blocked, np.inf, total)


def segments_clear(
    cost: np.ndarray, spec: GridSpec, starts: np.ndarray, ends: np.ndarray
) -> np.ndarray:
    """Whether each segment touches only passable cells, (n,) bool.

    The same as ``np.isfinite(segment_costs_reference(...))`` (tested equal),
    compiled: the particles' policy asks it of thousands of segments every control
    period and needs no cost integral.
    """
    return ~_segments_blocked(*_compiled_args(cost, spec, starts, ends))


def farthest_clear(
    cost: np.ndarray, spec: GridSpec, starts: np.ndarray, points: np.ndarray
) -> np.ndarray:
    """Per start, the index of the farthest point in straight sight of it, (n,) int.

    starts: (n, 2) m; points: (n, K, 2) m, each row a path from its start. Index j is
    in sight when the segment start → points[i, j] touches only passable cells
    (:func:`segments_clear`); index 0 counts as in sight whatever it touches. The same
    as taking the last True of ``segments_clear`` over all K points (tested equal), but
    each row is searched from its far end and stops at the first segment in sight: a
    particle's carrot needs only the farthest, and in the open that is the first tried.
    """
    starts = np.ascontiguousarray(np.atleast_2d(starts), dtype=float)
    points = np.ascontiguousarray(points, dtype=float)
    return _farthest_clear(*_grid_args(cost, spec), starts, points)


@numba.njit(cache=True)
def _farthest_clear(cost, ox, oy, res, starts, points):  # pragma: no cover - compiled
    n, k = points.shape[0], points.shape[1]
    out = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for j in range(k - 1, 0, -1):
            uax, uay, dx, dy = _grid_segment(ox, oy, res, starts[i], points[i, j])
            ts = _merged_breakpoints(uax, uay, dx, dy)
            if not _any_impassable(cost, uax, uay, dx, dy, ts):
                out[i] = j
                break
    return out


def _compiled_args(cost, spec: GridSpec, starts, ends) -> tuple:
    """The compiled kernels' arguments: the cost map, the grid's origin and cell side, and
    the segments' starts and ends broadcast to (n, 2), all contiguous floats."""
    starts, ends = np.broadcast_arrays(np.atleast_2d(starts), np.atleast_2d(ends))
    return (
        *_grid_args(cost, spec),
        np.ascontiguousarray(starts, dtype=float),
        np.ascontiguousarray(ends, dtype=float),
    )


def _grid_args(cost, spec: GridSpec) -> tuple:
    """The cost map as contiguous floats, the grid's origin x, y and its cell side, m."""
    ox, oy = (float(v) for v in spec.origin)
    return np.ascontiguousarray(cost, dtype=float), ox, oy, float(spec.res)


def segment_cost(cost: np.ndarray, spec: GridSpec, a: np.ndarray, b: np.ndarray) -> float:
    """Integral of ``cost`` along one segment ``a``→``b`` (2,) m; see :func:`segment_costs`."""
    return float(segment_costs(cost, spec, a, b)[0])


def segment_pieces(spec: GridSpec, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split the segment ``a``→``b`` (2,) m at grid lines.

    Returns the cell (p, 2) int ``[iy, ix]`` under each piece and the piece
    lengths (p,) m, in order from ``a``; lengths sum to ‖b − a‖.
    """
    trav = _Traversal(spec, np.atleast_2d(a).astype(float), np.atleast_2d(b).astype(float))
    valid = trav.piece_valid[0]
    return trav.piece_cells[0][valid], trav.piece_lengths[0][valid]


def touched_cells(spec: GridSpec, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cells (q, 2) ``[iy, ix]`` whose closed square the segment ``a``→``b`` meets.

    This is the supercover: the cells the segment runs through plus those it
    only grazes at a grid vertex.
    """
    trav = _Traversal(spec, np.atleast_2d(a).astype(float), np.atleast_2d(b).astype(float))
    cells = np.concatenate(
        [trav.piece_cells[0][trav.piece_valid[0]], trav.touch_cells[0][trav.touch_valid[0]]]
    )
    return distinct_cells(cells)


def path_cost_world(cost: np.ndarray, spec: GridSpec, waypoints_xy: np.ndarray) -> float:
    """Integral of ``cost`` along the polyline ``waypoints_xy`` (k, 2) m.

    Returns m of equivalent free-floor travel; ``inf`` if any segment touches
    an impassable or off-grid cell; 0 for a single point on a passable cell.
    """
    points = np.asarray(waypoints_xy, dtype=float)
    if len(points) == 1:
        points = np.concatenate([points, points])
    return float(segment_costs(cost, spec, points[:-1], points[1:]).sum())


def smooth_path(cost: np.ndarray, spec: GridSpec, path_xy: np.ndarray) -> np.ndarray:
    """Greedy farthest-visible shortening of ``path_xy`` (k, 2) m to (m, 2), m ≤ k.

    The result is a subsequence of ``path_xy`` keeping both ends. Each kept
    segment touches no impassable cell and costs no more (up to float
    rounding) than the stretch of path it replaces, so the smoothed cost never
    exceeds :func:`path_cost_world` of the input.
    """
    points = np.asarray(path_xy, dtype=float)
    if len(points) <= 2:
        return points.copy()
    step_costs = segment_costs(cost, spec, points[:-1], points[1:])
    cumulative = np.concatenate([[0.0], np.cumsum(step_costs)])
    kept = [0]
    while kept[-1] < len(points) - 1:
        kept.append(_farthest_acceptable(cost, spec, points, cumulative, kept[-1]))
    return points[kept]


def _farthest_acceptable(
    cost: np.ndarray, spec: GridSpec, points: np.ndarray, cumulative: np.ndarray, i: int
) -> int:
    """Largest j > i whose shortcut i→j is visible and no costlier than the path i..j."""
    for hi in range(len(points) - 1, i + 1, -SHORTCUT_BATCH):
        js = np.arange(hi, max(hi - SHORTCUT_BATCH, i + 1), -1)
        # the compiled sight test first: most far shortcuts are blocked, and only the
        # visible ones need their cost integrated (segments_clear is isfinite of it)
        js = js[segments_clear(cost, spec, points[i], points[js])]
        if len(js) == 0:
            continue
        shortcut = segment_costs(cost, spec, points[i], points[js])
        replaced = cumulative[js] - cumulative[i]
        ok = np.isfinite(shortcut) & (shortcut <= replaced + COST_RTOL * np.maximum(1.0, replaced))
        if ok.any():
            return int(js[np.argmax(ok)])
    # The next point is always kept: the input path itself is the fallback.
    return i + 1


class _Traversal:
    """Exact grid traversal of n segments at once, padded to the longest one.

    Attributes (P = most breakpoints of any segment):
    piece_cells (n, P-1, 2) ``[iy, ix]``, piece_lengths (n, P-1) m and
    piece_valid (n, P-1) for the pieces between consecutive breakpoints;
    touch_cells (n, 4P, 2) and touch_valid (n, 4P) for the cells around each
    breakpoint, which catch vertex grazes.
    """

    def __init__(self, spec: GridSpec, starts: np.ndarray, ends: np.ndarray) -> None:
        origin = np.asarray(spec.origin, dtype=float)
        ua = (starts - origin) / spec.res
        d = (ends - origin) / spec.res - ua
        ts = _breakpoints(ua, d)
        t_valid = np.isfinite(ts)
        t_safe = np.where(t_valid, ts, 1.0)

        self.piece_valid = t_valid[:, 1:]
        t_mid = 0.5 * (t_safe[:, :-1] + t_safe[:, 1:])
        self.piece_cells = _cells_at(ua[:, None, :] + d[:, None, :] * t_mid[..., None])
        seg_len = spec.res * np.hypot(d[:, 0], d[:, 1])
        self.piece_lengths = np.diff(t_safe, axis=1) * seg_len[:, None]

        points = ua[:, None, :] + d[:, None, :] * t_safe[..., None]
        offsets = TOUCH_EPS * np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
        near = points[:, :, None, :] + offsets
        self.touch_cells = _cells_at(near).reshape(len(ua), -1, 2)
        self.touch_valid = np.repeat(t_valid, 4, axis=1)


def _breakpoints(ua: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Sorted parameters (n, P) in [0, 1] where segments ua + t·d cross grid lines.

    Each row starts at 0 and ends at 1, then ``inf`` padding. Crossings within
    ``T_MERGE`` of each other (a segment through a grid vertex) are merged.
    """
    lo, hi = np.minimum(ua, ua + d), np.maximum(ua, ua + d)
    first_line = np.floor(lo) + 1.0
    n_lines = np.maximum(np.ceil(hi) - first_line, 0).astype(np.int64)
    crossings = [np.zeros((len(ua), 1))]
    for axis in range(2):
        k = np.arange(n_lines[:, axis].max(initial=0))
        lines = first_line[:, axis, None] + k
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (lines - ua[:, axis, None]) / d[:, axis, None]
        crossings.append(np.where(k < n_lines[:, axis, None], t, np.inf))
    crossings.append(np.ones((len(ua), 1)))
    ts = np.sort(np.concatenate(crossings, axis=1), axis=1)
    with np.errstate(invalid="ignore"):  # inf - inf in the padding
        merged = np.diff(ts, axis=1) <= T_MERGE
    ts[:, 1:][merged] = np.inf
    return np.sort(ts, axis=1)


@numba.njit(cache=True)
def _segments_blocked(cost, ox, oy, res, starts, ends):  # pragma: no cover - compiled
    """Per segment, whether a piece or a breakpoint neighbourhood meets an impassable cell.

    Mirrors :class:`_Traversal` and :func:`_breakpoints` operation for operation
    (same breakpoints, merges, midpoints and vertex offsets), one segment at a time.
    """
    n = starts.shape[0]
    blocked = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        uax, uay, dx, dy = _grid_segment(ox, oy, res, starts[i], ends[i])
        ts = _merged_breakpoints(uax, uay, dx, dy)
        blocked[i] = _any_impassable(cost, uax, uay, dx, dy, ts)
    return blocked


@numba.njit(cache=True)
def _segment_charges(cost, ox, oy, res, starts, ends):  # pragma: no cover - compiled
    """Per segment, its pieces' length × cost (n, P − 1) and whether it is blocked (n,).

    The rows are padded with zeros to the reference's width (P from the most grid
    lines any segment crosses along x plus along y), a blocked segment's row stays
    zero, and each charge is computed as the reference does, ``(t₁ − t₀) · length ·
    cost``, so their numpy sums are its totals bit for bit.
    """
    n = starts.shape[0]
    most_x, most_y = 0, 0
    for i in range(n):
        uax, uay, dx, dy = _grid_segment(ox, oy, res, starts[i], ends[i])
        _, _, cx, cy = _grid_lines(uax, uay, dx, dy)
        most_x, most_y = max(most_x, cx), max(most_y, cy)
    charges = np.zeros((n, most_x + most_y + 1))
    blocked = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        uax, uay, dx, dy = _grid_segment(ox, oy, res, starts[i], ends[i])
        ts = _merged_breakpoints(uax, uay, dx, dy)
        blocked[i] = _any_impassable(cost, uax, uay, dx, dy, ts)
        if blocked[i]:
            continue
        length = res * np.hypot(dx, dy)
        for j in range(len(ts) - 1):
            mid = 0.5 * (ts[j] + ts[j + 1])
            ix, iy = int(np.floor(uax + dx * mid)), int(np.floor(uay + dy * mid))
            charges[i, j] = (ts[j + 1] - ts[j]) * length * cost[iy, ix]
    return charges, blocked


@numba.njit(cache=True)
def _grid_segment(ox, oy, res, start, end):  # pragma: no cover - compiled
    """A segment's start and extent in grid units, as :class:`_Traversal` computes them."""
    uax, uay = (start[0] - ox) / res, (start[1] - oy) / res
    return uax, uay, (end[0] - ox) / res - uax, (end[1] - oy) / res - uay


@numba.njit(cache=True)
def _grid_lines(uax, uay, dx, dy):  # pragma: no cover - compiled
    """The first grid line the segment crosses along x and along y, and how many it
    crosses along each (:func:`_breakpoints`)."""
    fx = np.floor(min(uax, uax + dx)) + 1.0
    fy = np.floor(min(uay, uay + dy)) + 1.0
    cx = max(np.int64(np.ceil(max(uax, uax + dx)) - fx), 0)
    cy = max(np.int64(np.ceil(max(uay, uay + dy)) - fy), 0)
    return fx, fy, cx, cy


@numba.njit(cache=True)
def _merged_breakpoints(uax, uay, dx, dy):  # pragma: no cover - compiled
    """:func:`_breakpoints` of one segment, without its padding."""
    fx, fy, cx, cy = _grid_lines(uax, uay, dx, dy)
    ts = np.empty(2 + cx + cy)
    ts[0], ts[1] = 0.0, 1.0
    for k in range(cx):
        ts[2 + k] = (fx + k - uax) / dx
    for k in range(cy):
        ts[2 + cx + k] = (fy + k - uay) / dy
    ts.sort()
    previous = ts[0]
    kept = 1
    for j in range(1, len(ts)):
        # a breakpoint within T_MERGE of the one before it (sorted order) is dropped
        if ts[j] - previous > T_MERGE:
            ts[kept] = ts[j]
            kept += 1
        previous = ts[j]
    return ts[:kept]


@numba.njit(cache=True)
def _any_impassable(cost, uax, uay, dx, dy, ts):  # pragma: no cover - compiled
    """Pieces between breakpoints ``ts`` and the cells round each breakpoint, checked."""
    for j in range(len(ts)):
        if j + 1 < len(ts):
            mid = 0.5 * (ts[j] + ts[j + 1])
            if not _passable_at(cost, uax + dx * mid, uay + dy * mid):
                return True
        px, py = uax + dx * ts[j], uay + dy * ts[j]
        for sx in (-TOUCH_EPS, TOUCH_EPS):
            for sy in (-TOUCH_EPS, TOUCH_EPS):
                if not _passable_at(cost, px + sx, py + sy):
                    return True
    return False


@numba.njit(cache=True)
def _passable_at(cost, gx, gy):  # pragma: no cover - compiled
    """Whether the cell under grid point (gx, gy) is on the grid and of finite cost."""
    ix, iy = np.floor(gx), np.floor(gy)
    ny, nx = cost.shape
    if ix < 0 or iy < 0 or ix >= nx or iy >= ny:
        return False
    return np.isfinite(cost[int(iy), int(ix)])


def _cells_at(grid_xy: np.ndarray) -> np.ndarray:
    """Cells (..., 2) ``[iy, ix]`` under points (..., 2) in grid units, x then y."""
    return np.floor(grid_xy).astype(np.int64)[..., ::-1]


def _padded_cost(cost: np.ndarray) -> np.ndarray:
    """``cost`` with a one-cell ``inf`` border standing for everything off the grid."""
    return np.pad(np.asarray(cost, dtype=float), 1, constant_values=np.inf)


def _lookup(padded: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Values of the padded map at cells (..., 2); off-grid cells read the inf border."""
    iy = np.clip(cells[..., 0] + 1, 0, padded.shape[0] - 1)
    ix = np.clip(cells[..., 1] + 1, 0, padded.shape[1] - 1)
    return padded[iy, ix]
