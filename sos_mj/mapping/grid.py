"""Occupancy and terrain map built from what the robots' sensors see.

One :class:`OccupancyMap` holds four layers over a :class:`GridSpec`, each an
array of shape ``(ny, nx)`` indexed ``[iy, ix]``:

``occupancy`` int8
    ``UNKNOWN`` (-1), ``FREE`` (0) or ``OCCUPIED`` (1).
``ct`` float
    Terrain efficiency C_t in (0, 1]; 1.0 on unknown cells and on plain floor.
``water`` bool
    Cells the camera classified as water. Water is *free* for occupancy: the
    UGV's LiDAR cannot see it and drives into it, so only the water layer marks
    it. Planners that must keep the UGV safe treat it as impassable
    (:meth:`OccupancyMap.cost_map`).
``observed`` bool
    Cells any sensor has seen.

The LiDAR (:meth:`OccupancyMap.integrate_scan`) updates occupancy only; the
downward camera (:meth:`OccupancyMap.integrate_classes`) writes all layers.
"""

from __future__ import annotations

import dataclasses
import enum
import logging

import numpy as np
from scipy import ndimage

from sos_mj.distinct import distinct
from sos_mj.planning.grid import NEIGHBOUR_STEPS, GridSpec, padded_window

log = logging.getLogger(__name__)

UNKNOWN = -1
FREE = 0
OCCUPIED = 1

# Segments shorter than this (in cells) are floating-point artefacts of a beam
# passing through a grid corner, not a real crossing of the cell between.
_MIN_CHORD = 1e-9
# Hit points lie on an obstacle's surface, often exactly on a cell edge; nudging
# them this far (in cells) along the beam puts them in the cell behind the surface.
_HIT_NUDGE = 1e-6


class Terrain(enum.IntEnum):
    """Ground classes the UAV's camera reports, and the classes of a map cell."""

    FREE = 0
    OBSTACLE = 1
    MUD = 2
    WATER = 3


# Majority-vote ties go to the more dangerous class, so a cell split evenly
# between water and floor is kept out of the UGV's way.
_TIE_ORDER = np.array([Terrain.WATER, Terrain.OBSTACLE, Terrain.MUD, Terrain.FREE])


@dataclasses.dataclass(frozen=True)
class ScanModel:
    """Hit/miss counter that turns LiDAR evidence into occupancy.

    Every cell keeps an integer score, 0 before any scan. A scan that ends a
    beam in the cell adds ``hit_gain``; a scan whose beams only pass through it
    subtracts ``miss_loss``. The score is clamped to ``[score_min, score_max]``
    and the cell is OCCUPIED while the score is positive, FREE otherwise. With
    the defaults a wall seen once needs three clear scans to be erased and one
    seen many times needs six, while a new obstacle shows up on its first hit
    (the floor of -2 is always beaten by one hit).
    """

    hit_gain: int = 3
    miss_loss: int = 1
    score_min: int = -2
    score_max: int = 6

    def __post_init__(self) -> None:
        if self.hit_gain <= -self.score_min:
            raise ValueError("one hit must make any cell occupied: need hit_gain > -score_min")
        if min(self.hit_gain, self.miss_loss, self.score_max, -self.score_min) <= 0:
            raise ValueError("gains and score bounds must be positive (score_min negative)")


def spec_for_bounds(bounds: tuple[float, float, float, float], res: float = 0.1) -> GridSpec:
    """Smallest grid on the ``res`` lattice that covers ``(x_min, x_max, y_min, y_max)`` m.

    Cell edges fall on multiples of ``res`` (the bounds are snapped outward), so
    maps built for the same arena at the same resolution line up cell for cell.
    """
    x0, x1, y0, y1 = bounds
    # The tolerance keeps bounds that are multiples of res, up to rounding, unsnapped.
    lo = np.floor(np.array([x0, y0]) / res + 1e-9)
    hi = np.ceil(np.array([x1, y1]) / res - 1e-9)
    nx, ny = (int(v) for v in np.maximum(hi - lo, 1))
    return GridSpec(origin=(float(lo[0] * res), float(lo[1] * res)), res=res, shape=(ny, nx))


class OccupancyMap:
    """Occupancy, C_t, water and observed layers over ``spec`` (see module docstring)."""

    def __init__(self, spec: GridSpec, scan_model: ScanModel | None = None) -> None:
        self.spec = spec
        self.scan_model = scan_model or ScanModel()
        self.occupancy = np.full(spec.shape, UNKNOWN, dtype=np.int8)
        self.ct = np.ones(spec.shape)
        self.water = np.zeros(spec.shape, dtype=bool)
        self.observed = np.zeros(spec.shape, dtype=bool)
        self._score = np.zeros(spec.shape, dtype=np.int16)
        # derived layers (inflated obstacles and water, worst terrain within a reach), each
        # kept with the layer it came from and made again only when that layer has changed:
        # the planners ask for them every cycle, while obstacles and terrain change rarely
        self._derived: dict[tuple[str, float], tuple[np.ndarray, np.ndarray]] = {}

    def copy(self) -> OccupancyMap:
        other = OccupancyMap(self.spec, self.scan_model)
        for name in ("occupancy", "ct", "water", "observed", "_score"):
            setattr(other, name, getattr(self, name).copy())
        return other

    # ------------------------------------------------------------------ updates

    def integrate_scan(
        self,
        origin_xy: np.ndarray,
        angles: np.ndarray,
        ranges: np.ndarray,
        hit: np.ndarray,
        max_range: float,
    ) -> np.ndarray:
        """Fold one planar LiDAR scan into the occupancy layer.

        origin_xy: (2,) m, sensor position. angles: (n,) rad, world-frame beam
        directions. ranges: (n,) m. hit: (n,) bool, whether the beam ended on an
        obstacle at ``ranges``. max_range: m. Beams without a hit, or with a hit
        beyond ``max_range``, clear every cell up to ``max_range``; a hit beam
        clears the cells it crosses before the hit cell and scores a hit there.
        A cell hit by any beam of the scan is never also counted as a miss.

        Returns the cells (k, 2) ``[iy, ix]`` that this scan turned OCCUPIED.
        """
        origin_xy = np.asarray(origin_xy, dtype=float)
        angles = np.asarray(angles, dtype=float)
        dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
        ranges = np.asarray(ranges, dtype=float)
        hit = np.asarray(hit, dtype=bool) & (ranges <= max_range)
        lengths = np.where(hit, ranges, max_range)

        crossed = self._flat(beam_cells(self.spec, origin_xy, dirs, lengths)[1])
        tips = origin_xy + dirs[hit] * (ranges[hit] + _HIT_NUDGE * self.spec.res)[:, None]
        hits = self._flat(self.spec.world_to_cell(tips))
        # Beams cross the cell another beam ends in; the hit is the stronger evidence.
        misses = np.setdiff1d(crossed, hits, assume_unique=True)  # both sorted, distinct

        h, s = self._index(hits), self._index(misses)
        before = self.occupancy[h] == OCCUPIED
        m = self.scan_model
        self._score[h] = np.minimum(self._score[h] + m.hit_gain, m.score_max)
        self._score[s] = np.maximum(self._score[s] - m.miss_loss, m.score_min)
        self._refresh(h)
        self._refresh(s)
        new = ~before & (self.occupancy[h] == OCCUPIED)
        return np.stack([h[0][new], h[1][new]], axis=-1)

    def integrate_classes(
        self,
        cells_or_xy: np.ndarray,
        classes: np.ndarray,
        ct: np.ndarray | float | None = None,
    ) -> None:
        """Fold camera classifications of ground samples into every layer.

        cells_or_xy: (m, 2) samples, read as cells ``[iy, ix]`` if the array has
        an integer dtype, else as world points ``[x, y]`` m. classes: (m,)
        :class:`Terrain` codes. ct: (m,) or scalar C_t of the samples, read only
        for MUD samples (default 1.0). Samples off the grid are dropped.

        Each cell touched takes the majority class of its samples (ties go to
        the more dangerous class); a MUD cell takes the mean C_t of its MUD
        samples. The camera's top-down view is taken as decisive for the cell:
        OBSTACLE makes it occupied at once, any other class makes it free at
        once, and it replaces the cell's C_t and water flag.
        """
        samples = np.asarray(cells_or_xy)
        cells = samples if samples.dtype.kind in "iu" else self.spec.world_to_cell(samples)
        classes = np.asarray(classes, dtype=np.intp).reshape(-1)
        ct_s = np.broadcast_to(np.asarray(1.0 if ct is None else ct, dtype=float), classes.shape)
        keep = self.spec.in_bounds(cells)
        if not keep.all():
            log.debug("dropping %d camera samples off the grid", int((~keep).sum()))
        cells = cells[keep]
        flat, inverse = np.unique(self._ravel(cells), return_inverse=True)
        classes, ct_s = classes[keep], ct_s[keep]

        votes = np.zeros((flat.size, len(Terrain)), dtype=np.intp)
        np.add.at(votes, (inverse, classes), 1)
        winner = _TIE_ORDER[np.argmax(votes[:, _TIE_ORDER], axis=1)]
        is_mud = classes == Terrain.MUD
        mud_ct = np.bincount(inverse[is_mud], weights=ct_s[is_mud], minlength=flat.size)
        mud_ct = mud_ct / np.maximum(votes[:, Terrain.MUD], 1)

        m, idx = self.scan_model, self._index(flat)
        obstacle = winner == Terrain.OBSTACLE
        self._score[idx] = np.where(obstacle, m.score_max, m.score_min)
        self.ct[idx] = np.where(winner == Terrain.MUD, mud_ct, 1.0)
        self.water[idx] = winner == Terrain.WATER
        self._refresh(idx)

    # ------------------------------------------------------------------ queries

    def terrain(self) -> np.ndarray:
        """Class of every cell (ny, nx) int8: a :class:`Terrain` code, -1 where unobserved."""
        out = np.full(self.spec.shape, -1, dtype=np.int8)
        free = self.occupancy == FREE
        out[free] = Terrain.FREE
        out[free & (self.ct < 1.0)] = Terrain.MUD
        out[free & self.water] = Terrain.WATER
        out[self.occupancy == OCCUPIED] = Terrain.OBSTACLE
        return out

    def obstacle_mask(self, inflate: float = 0.0) -> np.ndarray:
        """Cells (ny, nx) bool with centres within ``inflate`` m of an occupied cell's centre.

        Read-only: it may be the one made for an earlier call with the same obstacles.
        """
        return self._inflated(("obstacles", inflate), self.occupancy == OCCUPIED, inflate)

    def hazard_mask(self, inflate: float = 0.0) -> np.ndarray:
        """Cells (ny, nx) bool whose centre lies within ``inflate`` m of a water cell's centre.

        Read-only, like :meth:`obstacle_mask`.
        """
        return self._inflated(("water", inflate), self.water, inflate)

    def _inflated(self, key: tuple[str, float], layer: np.ndarray, radius: float) -> np.ndarray:
        """``_inflate(layer, radius)``, remembered; when ``layer`` only gained cells since
        the last call, the last mask grown by the new cells' discs alone (the same cells:
        a cell is in the mask when some layer cell's centre lies within ``radius``); when
        it lost some (the UGV's LiDAR clears a noisy hit), the last mask worked out again
        round the changed cells alone (:func:`_inflate_mended`)."""
        res = self.spec.res
        return self._remembered(
            key,
            layer,
            lambda mask: _inflate(mask, radius, res),
            grow=lambda added: _inflate_added(added, radius, res),
            mend=lambda before, out, now: _inflate_mended(before, out, now, radius, res),
        )

    def _remembered(self, key: tuple, layer: np.ndarray, make, grow=None, mend=None):
        """``make(layer)``, made again only when ``layer`` differs from the last one's; with
        ``grow``, when ``layer`` only gained cells, the last result or ``grow(added)``; with
        ``grow`` and ``mend``, when it lost some, ``mend(last layer, last result, layer)``."""
        kept = self._derived.get(key)
        if kept is not None and np.array_equal(kept[0], layer):
            return kept[1]
        if kept is None or grow is None:
            out = make(layer)
        elif not (kept[0] & ~layer).any():
            out = kept[1] | grow(layer & ~kept[0])
        elif mend is not None:
            out = mend(kept[0], kept[1], layer)
        else:
            out = make(layer)
        out.flags.writeable = False
        self._derived[key] = (layer.copy(), out)
        return out

    def cost_map(
        self,
        inflate: float = 0.0,
        unknown_cost: float = 1.0,
        water_impassable: bool = True,
        water_inflate: float = 0.0,
        terrain_reach: float = 0.0,
        unknown_terrain_reach: float | None = None,
        unknown_wall: tuple[float, float] | None = None,
        beyond: np.ndarray | None = None,
        wall_faces: str = "any",
    ) -> np.ndarray:
        """Cost per metre travelled (ny, nx) float, in metres of plain floor per metre.

        1 / C_t on known ground (1 on plain floor, more on mud), taken as the
        worst within ``terrain_reach`` m of the cell (the robot is as slow as
        its slowest wheel, so a route along a mud edge pays for the mud under
        its outer wheel); ``unknown_cost`` on unknown cells (1.0: plan
        optimistically through the unknown); inf on obstacles grown by
        ``inflate`` m and, if ``water_impassable``, on water grown by
        ``water_inflate`` m. Travel time over a cell is its cost times the
        distance over the UGV's top speed. With ``unknown_terrain_reach`` an
        unknown cell costs at least the worst known 1/C_t within that many m:
        ground next to mapped mud is likely the same mud. With ``unknown_wall``
        ``(reach, cost)`` an unknown cell within ``inflate`` m of where a mapped wall
        would run on for ``reach`` m (:meth:`wall_continuations`, with
        ``wall_faces`` as its ``faces``) costs at least ``cost``: a wall mapped
        to the edge of what was seen likely goes on. ``beyond`` (ny, nx) bool: cells
        outside the world, into which no wall is carried.
        """
        terrain = self._terrain_within(terrain_reach)
        unknown = unknown_cost
        if unknown_terrain_reach is not None:
            unknown = np.maximum(unknown_cost, self._terrain_within(unknown_terrain_reach))
        if unknown_wall is not None:
            reach, wall_cost = unknown_wall
            # made again only as the map changes (``beyond`` is fixed for a map's owner)
            near_line = self._remembered(
                ("wall_line", reach, inflate, wall_faces),
                self.occupancy,
                lambda occupancy: (
                    _inflate(
                        self.wall_continuations(reach, beyond, wall_faces),
                        inflate,
                        self.spec.res,
                    )
                    & (occupancy == UNKNOWN)
                ),
            )
            unknown = np.where(near_line, np.maximum(unknown, wall_cost), unknown)
        cost = np.where(self.occupancy == UNKNOWN, unknown, terrain)
        cost[self.obstacle_mask(inflate)] = np.inf
        if water_impassable:
            cost[self.hazard_mask(water_inflate)] = np.inf
        return cost

    def _terrain_within(self, reach: float) -> np.ndarray:
        """(ny, nx): each cell's worst 1/C_t within ``reach`` m (unknown cells count 1)."""
        return self._remembered(
            ("terrain", reach), self.ct, lambda ct: _worst_within(1.0 / ct, reach, self.spec.res)
        )

    def wall_continuations(
        self, reach: float, beyond: np.ndarray | None = None, faces: str = "any"
    ) -> np.ndarray:
        """UNKNOWN cells (ny, nx) bool where mapped walls would run on, up to ``reach`` m.

        A wall runs in one of the eight grid directions through a cell when the
        ``WALL_RUN`` m of cells behind it are all occupied; where it meets unknown ground
        (not in ``beyond``), its line is carried on over that unknown, stopping at the
        first known cell. Sideways from a wall nothing is carried: the unknown beside a
        wall seen from one side is not taken for wall. A block's rows are carried on as a
        wall's are, but not its corners diagonally: a diagonal run counts only through a
        cell that is not occupied on both its sides behind. ``faces`` (:data:`WALL_FACES`)
        asks for a wall's face: with "seen" a run counts only where floor was seen beside
        each of its last ``WALL_RUN`` m of cells, within ``WALL_SIDE`` m across it, since a
        wall's face is known only where the floor in front of it was seen. With "any",
        where the round edge of the camera's footprint cuts a block, the block's
        cross-section on that edge (its columns, all occupied) is carried on out of its
        mapped face, across the ground in front of it; and a staircase of mapped cells
        along that edge, floor seen beside its last cell alone, is carried on diagonally.
        "junctions" asks it of a diagonal run as "seen" does, but of a run along a grid
        axis only beside one of its last cells: where another wall meets a wall's mapped
        end, the cells of the junction have no floor beside them, and "seen" leaves the
        end there, though its face is seen up to it.
        """
        unknown = self.occupancy == UNKNOWN
        if beyond is not None:
            unknown &= ~beyond
        occupied = self.occupancy == OCCUPIED
        free = self.occupancy == FREE
        run = int(round(WALL_RUN / self.spec.res))
        side = max(1, int(round(WALL_SIDE / self.spec.res)))
        out = np.zeros_like(unknown)
        for dy, dx in NEIGHBOUR_STEPS:
            reach_cells = int(reach / (self.spec.res * np.hypot(dy, dx)))
            line = _runs_on(occupied, (dy, dx), run)
            if faces != "any":
                every = faces == "seen" or bool(dy and dx)
                line &= _seen_beside(free, (dy, dx), run, side, every)
            if dy and dx:  # a block's corner is no diagonal wall: its both sides behind are
                line &= ~(_shifted(occupied, dy, 0) & _shifted(occupied, 0, dx))
            for _ in range(reach_cells):
                line = _shifted(line, dy, dx) & unknown  # one cell on, away from behind
                if not line.any():
                    break
                out |= line
        return out

    def frontier_cells(self) -> np.ndarray:
        """FREE cells with an UNKNOWN 4-neighbour, (k, 2) int ``[iy, ix]`` in row-major order."""
        cross = ndimage.generate_binary_structure(2, 1)
        near_unknown = ndimage.binary_dilation(self.occupancy == UNKNOWN, structure=cross)
        return np.argwhere((self.occupancy == FREE) & near_unknown)

    def known_fraction(self) -> float:
        """Fraction of the grid's cells that some sensor has observed."""
        return float(self.observed.mean())

    # ------------------------------------------------------------------ helpers

    def _ravel(self, cells: np.ndarray) -> np.ndarray:
        """Flat indices (m,) of on-grid cells (m, 2)."""
        return np.ravel_multi_index((cells[:, 0], cells[:, 1]), self.spec.shape)

    def _flat(self, cells: np.ndarray) -> np.ndarray:
        """Unique flat indices (k,) of the cells (m, 2) that lie on the grid."""
        return distinct(self._ravel(cells[self.spec.in_bounds(cells)]))

    def _index(self, flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(iy, ix)`` index arrays of flat indices (k,), for any layer's memory layout."""
        return np.unravel_index(flat, self.spec.shape)

    def _refresh(self, idx: tuple[np.ndarray, np.ndarray]) -> None:
        """Re-derive occupancy from the score at the cells ``(iy, ix)`` just updated."""
        self.observed[idx] = True
        self.occupancy[idx] = np.where(self._score[idx] > 0, OCCUPIED, FREE)


def beam_cells(
    spec: GridSpec, origin_xy: np.ndarray, dirs: np.ndarray, lengths: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Every cell a set of beams crosses, exactly, for all beams at once.

    origin_xy: (2,) m. dirs: (n, 2) unit vectors. lengths: (n,) m. Beam i is
    the segment ``origin + t * dirs[i]``, ``0 <= t < lengths[i]``. The segment is
    cut where it crosses grid lines; the midpoint of each piece names one cell,
    so a cell is reported iff the beam passes through its interior (a beam along
    a grid line is given the cells above or to the right of it).

    Returns (beam (m,) int, cells (m, 2) int ``[iy, ix]``), cells possibly off
    the grid and repeated across beams, in order along each beam.
    """
    res = spec.res
    o = (np.asarray(origin_xy, dtype=float) - np.asarray(spec.origin)) / res  # cells
    dirs = np.asarray(dirs, dtype=float)
    span = np.asarray(lengths, dtype=float) / res  # cells
    n = span.size
    if n == 0:
        return np.zeros(0, dtype=np.intp), np.zeros((0, 2), dtype=np.intp)
    k = np.arange(1, int(np.ceil(span.max())) + 2)
    ts = [np.zeros((n, 1)), span[:, None]]
    for axis in (0, 1):
        d = dirs[:, axis, None]
        lines = np.where(d > 0, np.floor(o[axis]) + k, np.ceil(o[axis]) - k)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (lines - o[axis]) / d
        # Parallel beams never cross these lines; crossings past the end are cut off.
        ts.append(np.where(d != 0, np.minimum(t, span[:, None]), span[:, None]))
    t = np.sort(np.concatenate(ts, axis=1), axis=1)
    keep = np.diff(t, axis=1) > _MIN_CHORD
    mid = 0.5 * (t[:, 1:] + t[:, :-1])
    beam = np.broadcast_to(np.arange(n)[:, None], mid.shape)[keep]
    pts = o + mid[keep][:, None] * dirs[beam]
    cells = np.floor(pts).astype(np.intp)[:, ::-1]
    return beam, cells


# a wall must be seen to run this far (m) through a cell to be carried on past it: a
# 0.3 m-thick wall runs along its length, not across it
WALL_RUN = 0.4
# how much of a wall's face must be seen for it to be carried on (wall_continuations)
WALL_FACES = ("any", "seen", "junctions")
# m across a wall's run within which seen floor makes it a face (``faces``): two
# cells at 0.1 m, for a face mapped ragged by the camera's ray casting
WALL_SIDE = 0.2


def _runs_on(occupied: np.ndarray, step: tuple[int, int], cells: int) -> np.ndarray:
    """(ny, nx) bool: occupied cells whose next ``cells`` cells along ``step`` are occupied
    too (an erosion by that line; off the grid counts as free)."""
    dy, dx = step
    line = np.zeros((2 * cells + 1, 2 * cells + 1), dtype=bool)
    for k in range(cells + 1):
        line[cells + k * dy, cells + k * dx] = True
    return ndimage.binary_erosion(occupied, structure=line, border_value=0)


def _seen_beside(
    free: np.ndarray, step: tuple[int, int], cells: int, side: int, every: bool = True
) -> np.ndarray:
    """(ny, nx) bool: cells with a ``free`` cell within ``side`` cells across ``step``
    (either way) beside themselves and beside each of their next ``cells`` cells along
    ``step`` (``every``), or beside one of them."""
    dy, dx = step
    across = np.zeros_like(free)
    for k in range(1, side + 1):
        across |= _shifted(free, k * dx, -k * dy) | _shifted(free, -k * dx, k * dy)
    out = across.copy()
    for k in range(1, cells + 1):
        if every:
            out &= _shifted(across, k * dy, k * dx)
        else:
            out |= _shifted(across, k * dy, k * dx)
    return out


def _shifted(mask: np.ndarray, dy: int, dx: int) -> np.ndarray:
    """``mask`` (ny, nx) bool moved so that ``out[i, j] = mask[i + dy, j + dx]`` (False off it)."""
    ny, nx = mask.shape
    out = np.zeros_like(mask)
    if abs(dy) >= ny or abs(dx) >= nx:
        return out
    out[max(0, -dy) : ny - max(0, dy), max(0, -dx) : nx - max(0, dx)] = mask[
        max(0, dy) : ny - max(0, -dy), max(0, dx) : nx - max(0, -dx)
    ]
    return out


def _inflate(mask: np.ndarray, radius: float, res: float) -> np.ndarray:
    """Cells whose centre lies within ``radius`` m of a centre in ``mask``."""
    if radius <= 0.0 or not mask.any():
        return mask.copy()
    dist = ndimage.distance_transform_edt(~mask, sampling=res)
    # The slack keeps cells at exactly ``radius`` in despite rounding in the transform.
    return dist <= radius + 1e-9 * res


def _inflate_added(added: np.ndarray, radius: float, res: float) -> np.ndarray:
    """:func:`_inflate` of ``added`` (ny, nx) bool, worked out over the cells within
    ``radius`` of its bounding box only (a few new cells on a 60 × 40 m map)."""
    window = padded_window(added, int(np.ceil(radius / res)) + 1)
    out = np.zeros_like(added)
    out[window] = _inflate(added[window], radius, res)
    return out


def _inflate_mended(
    before: np.ndarray, inflated: np.ndarray, mask: np.ndarray, radius: float, res: float
) -> np.ndarray:
    """:func:`_inflate` of ``mask`` (ny, nx) bool from ``inflated``, that of ``before``:
    only cells within ``radius`` of a changed cell can change, and whether one is within
    ``radius`` of ``mask`` is decided by the cells within ``radius`` of it, so the
    transform runs over the changed cells' bounding box grown twice (the same cells)."""
    changed = before ^ mask
    reach = int(np.ceil(radius / res)) + 1
    rows, cols = padded_window(changed, reach)
    src_rows, src_cols = padded_window(changed, 2 * reach)
    local = _inflate(mask[src_rows, src_cols], radius, res)
    out = inflated.copy()
    out[rows, cols] = local[
        rows.start - src_rows.start : rows.stop - src_rows.start,
        cols.start - src_cols.start : cols.stop - src_cols.start,
    ]
    return out


def _worst_within(values: np.ndarray, radius: float, res: float) -> np.ndarray:
    """Each cell's largest value over the cells whose centres lie within ``radius`` m."""
    r = int(np.floor(radius / res + 1e-9))
    if r < 1:
        return values.copy()
    i, j = np.mgrid[-r : r + 1, -r : r + 1]
    disc = (i * i + j * j) * res * res <= radius * radius + 1e-9 * res
    return ndimage.grey_dilation(values, footprint=disc, mode="nearest")
