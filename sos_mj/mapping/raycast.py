"""Planar beams cast through an occupancy grid, for many sensors at once.

The virtual particles' LiDARs sense the UAV's belief, which is a grid: casting
their beams through that grid finds exactly the mapped cells a real scan of the
belief world would hit (to within the sampling step), at a small fraction of
the cost of ray casting its heightfield in MuJoCo (0.8 s against a few ms for
64 particles × 90 beams here).
"""

from __future__ import annotations

import numpy as np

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
    ``step`` m (default a quarter cell); cells off the grid count as free.
    """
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
