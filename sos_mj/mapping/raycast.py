"""Planar beams cast through an occupancy grid, for many sensors at once.

The virtual particles' LiDARs sense the UAV's belief, which is a grid: casting
their beams through that grid finds exactly the mapped cells a real scan of the
belief world would hit (to within the sampling step), at a small fraction of
the cost of ray casting its heightfield in MuJoCo (0.8 s against a few ms for
64 particles × 90 beams here).
"""

from __future__ import annotations

import numba
import numpy as np
from scipy.spatial import cKDTree

from sos_mj.distinct import distinct
from sos_mj.planning.grid import GridSpec


def first_hits(
    occupied: np.ndarray,
    spec: GridSpec,
    origins: np.ndarray,
    angles: np.ndarray,
    max_range: float,
    step: float | None = None,
) -> np.ndarray:
    """World points (k, 2) m where beams first meet an occupied cell.

    occupied: (ny, nx) bool; origins: (n, 2) m sensor positions; angles: (n, b)
    or (b,) world-frame beam angles, rad; max_range: m. Beams are sampled every
    ``step`` m (default a quarter cell); cells off the grid count as free. The
    compiled march of :func:`first_hits_reference` (tested equal, point for
    point): each beam stops at its first hit instead of sampling its whole range.
    """
    return sweep(occupied, spec, origins, angles, max_range, step)[0]


def sweep(
    occupied: np.ndarray,
    spec: GridSpec,
    origins: np.ndarray,
    angles: np.ndarray,
    max_range: float,
    step: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`first_hits`, and the cells (ny, nx) bool the beams saw on the way.

    A beam sees every cell it samples up to and including the one it stops in
    (its hit, or the last within ``max_range``), as a scan folded into an
    :class:`~sos_mj.mapping.grid.OccupancyMap` makes them known. For the
    particles of a UGV that plans over known cells only.
    """
    step = spec.res / 4 if step is None else step
    origins = np.asarray(origins, dtype=float)
    angles = np.broadcast_to(np.asarray(angles, dtype=float), (len(origins), np.shape(angles)[-1]))
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (n, b, 2)
    seen = np.zeros(spec.shape, dtype=np.bool_)
    hits = _sweep(
        np.ascontiguousarray(occupied, dtype=np.bool_),
        float(spec.origin[0]),
        float(spec.origin[1]),
        float(spec.res),
        np.ascontiguousarray(origins),
        np.ascontiguousarray(dirs),
        int(np.ceil(max_range / step)),
        float(step),
        seen,
    )
    return hits, seen


@numba.njit(cache=True)
def _sweep(occupied, ox, oy, res, origins, dirs, samples, step, seen):  # pragma: no cover
    ny, nx = occupied.shape
    n, b = dirs.shape[0], dirs.shape[1]
    out = np.empty((n * b, 2))
    k = 0
    for i in range(n):
        for j in range(b):
            for s in range(0, samples + 1):
                dist = s * step
                px = origins[i, 0] + dist * dirs[i, j, 0]
                py = origins[i, 1] + dist * dirs[i, j, 1]
                ix, iy = np.floor((px - ox) / res), np.floor((py - oy) / res)
                if not (0 <= ix < nx and 0 <= iy < ny):
                    continue
                seen[int(iy), int(ix)] = True
                if s > 0 and occupied[int(iy), int(ix)]:
                    out[k, 0], out[k, 1] = px, py
                    k += 1
                    break
    return out[:k]


def first_hits_reference(
    occupied: np.ndarray,
    spec: GridSpec,
    origins: np.ndarray,
    angles: np.ndarray,
    max_range: float,
    step: float | None = None,
) -> np.ndarray:
    """:func:`first_hits` with numpy, every sample of every beam at once (the reference)."""
    step = spec.res / 4 if step is None else step
    origins = np.asarray(origins, dtype=float)
    angles = np.broadcast_to(np.asarray(angles, dtype=float), (len(origins), np.shape(angles)[-1]))
    dist = np.arange(1, int(np.ceil(max_range / step)) + 1) * step  # (J,)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (n, b, 2)
    points = origins[:, None, None, :] + dist[None, None, :, None] * dirs[:, :, None, :]
    cells = spec.world_to_cell(points)  # (n, b, J, 2)
    inside = spec.in_bounds(cells)
    ny, nx = spec.shape
    iy, ix = np.clip(cells[..., 0], 0, ny - 1), np.clip(cells[..., 1], 0, nx - 1)
    blocked = occupied[iy, ix] & inside  # (n, b, J)
    hit = blocked.any(axis=-1)
    first = np.argmax(blocked, axis=-1)
    return points[hit, first[hit]]


def beams_facing(
    origins: np.ndarray,
    beam_angles: np.ndarray,
    targets: np.ndarray,
    target_radius: float,
    max_range: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The (sensor, beam) pairs whose beam can pass within ``target_radius`` of a target.

    origins: (n, 2) m; beam_angles: (n, b) world-frame angles of b evenly spaced
    beams (beam j at ``beam_angles[:, 0] + 2πj/b``), rad; targets: (m, 2) m,
    e.g. cell centres with ``target_radius`` their circumradius. A beam that
    reaches a target's disc within ``max_range`` lies inside the disc's angular
    extent as seen from the sensor, so casting only these pairs finds every hit
    on a target. Returns sensor indices (k,) and beam indices (k,), sorted.

    Compiled: one pass over the (sensor, target) pairs marks each sensor's beams, where
    :func:`beams_facing_reference` gathers the pairs from a k-d tree into arrays and
    sorts their beams. The particles all stand within a metre of each other, so the
    tree prunes few pairs; the pass costs a fraction of building and querying it.
    """
    origins = np.asarray(origins, dtype=float)
    n, b = np.shape(beam_angles)
    if len(targets) == 0 or n == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    marked = _mark_facing(
        np.ascontiguousarray(origins),
        np.ascontiguousarray(np.asarray(beam_angles, dtype=float)[:, 0]),
        b,
        np.ascontiguousarray(np.asarray(targets, dtype=float)),
        float(target_radius),
        float(max_range),
    )
    key = np.flatnonzero(marked)
    return key // b, key % b


@numba.njit(cache=True)
def _mark_facing(origins, first_angle, b, targets, radius, max_range):  # pragma: no cover
    n, m = origins.shape[0], targets.shape[0]
    marked = np.zeros(n * b, dtype=np.bool_)
    reach = max_range + radius
    outer = reach * reach * (1.0 + 1e-9)
    spacing = 2.0 * np.pi / b
    for i in range(n):
        for t in range(m):
            dx, dy = targets[t, 0] - origins[i, 0], targets[t, 1] - origins[i, 1]
            if dx * dx + dy * dy > outer:  # clearly out of reach: skip the hypot
                continue
            dist = np.hypot(dx, dy)
            if dist > reach:
                continue
            # half the disc's angular extent, plus a beam spacing against rounding
            if dist <= radius:
                half = np.pi
            else:
                half = np.arcsin(min(max(radius / max(dist, 1e-12), 0.0), 1.0)) + 1e-9
            rel = (np.arctan2(dy, dx) - first_angle[i]) / spacing
            lo = int(np.ceil(rel - half / spacing))
            hi = min(int(np.floor(rel + half / spacing)), lo + b - 1)
            for j in range(lo, hi + 1):
                marked[i * b + j % b] = True
    return marked


def beams_facing_reference(
    origins: np.ndarray,
    beam_angles: np.ndarray,
    targets: np.ndarray,
    target_radius: float,
    max_range: float,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`beams_facing` with a k-d tree and numpy (the reference): the same arguments,
    the same pairs."""
    origins = np.asarray(origins, dtype=float)
    n, b = np.shape(beam_angles)
    if len(targets) == 0 or n == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    tree = cKDTree(targets)
    pairs = tree.query_ball_point(origins, max_range + target_radius)
    sensor = np.repeat(np.arange(n), [len(p) for p in pairs])
    if len(sensor) == 0:
        return sensor, sensor.copy()
    target = np.concatenate([np.asarray(p, dtype=int) for p in pairs])
    offset = np.asarray(targets)[target] - origins[sensor]
    dist = np.hypot(offset[:, 0], offset[:, 1])
    spacing = 2.0 * np.pi / b
    # half the disc's angular extent, plus a beam spacing against rounding
    half = np.arcsin(np.clip(target_radius / np.maximum(dist, 1e-12), 0.0, 1.0)) + 1e-9
    half = np.where(dist <= target_radius, np.pi, half)
    rel = (np.arctan2(offset[:, 1], offset[:, 0]) - np.asarray(beam_angles)[sensor, 0]) / spacing
    lo = np.ceil(rel - half / spacing).astype(int)
    hi = np.floor(rel + half / spacing).astype(int)
    hi = np.minimum(hi, lo + b - 1)  # a disc around the sensor covers every beam once
    width = hi - lo + 1
    keep = width > 0
    sensor, lo, width = sensor[keep], lo[keep], width[keep]
    start = np.repeat(np.cumsum(width) - width, width)
    beam = np.repeat(lo, width) + (np.arange(width.sum()) - start)
    key = distinct(np.repeat(sensor, width) * b + np.mod(beam, b))
    return key // b, key % b
