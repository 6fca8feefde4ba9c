"""Grid geometry shared by the maps and the planners.

A grid covers the ground plane with square cells of side ``res`` m. Arrays over
the grid are indexed ``[iy, ix]`` with shape ``(ny, nx)``; ``origin`` is the
world position (m) of the lower-left corner of cell ``[0, 0]``, so cell
``[iy, ix]`` spans ``[x0 + ix * res, x0 + (ix + 1) * res)`` along x and likewise
along y.
"""

from __future__ import annotations

import dataclasses

import numpy as np

# (diy, dix) of the 8 neighbours; the first four are the orthogonal ones.
NEIGHBOUR_STEPS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


@dataclasses.dataclass(frozen=True)
class GridSpec:
    """Placement and size of a 2-D grid.

    origin: (x0, y0), m, lower-left corner of cell [0, 0].
    res: cell side, m.
    shape: (ny, nx), cells.
    """

    origin: tuple[float, float]
    res: float
    shape: tuple[int, int]

    def __post_init__(self) -> None:
        if not self.res > 0.0:
            raise ValueError(f"res must be positive, got {self.res}")
        if len(self.shape) != 2 or min(self.shape) < 1:
            raise ValueError(f"shape must be (ny, nx) with both >= 1, got {self.shape}")

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """Cells (..., 2) int ``[iy, ix]`` holding the world points (..., 2) ``[x, y]`` m.

        Not clipped: points off the grid give indices outside ``[0, shape)``.
        """
        xy = np.asarray(xy, dtype=float)
        ixy = np.floor((xy - np.asarray(self.origin)) / self.res).astype(np.intp)
        return ixy[..., ::-1]

    def cell_to_world(self, cells: np.ndarray) -> np.ndarray:
        """World centres (..., 2) ``[x, y]`` m of the cells (..., 2) ``[iy, ix]``."""
        cells = np.asarray(cells)
        ixy = cells[..., ::-1].astype(float)
        return np.asarray(self.origin) + (ixy + 0.5) * self.res

    def flat_index(self, cells: np.ndarray) -> np.ndarray:
        """Row-major flat indices (...) int of the cells (..., 2) ``[iy, ix]`` on the grid."""
        cells = np.asarray(cells)
        return cells[..., 0] * self.shape[1] + cells[..., 1]

    def in_bounds(self, cells: np.ndarray) -> np.ndarray:
        """Boolean mask (...) of the cells (..., 2) ``[iy, ix]`` that lie on the grid."""
        cells = np.asarray(cells)
        ny, nx = self.shape
        iy, ix = cells[..., 0], cells[..., 1]
        return (iy >= 0) & (iy < ny) & (ix >= 0) & (ix < nx)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """World extent ``(x_min, x_max, y_min, y_max)`` of the grid, m."""
        x0, y0 = self.origin
        ny, nx = self.shape
        return x0, x0 + nx * self.res, y0, y0 + ny * self.res


def padded_window(mask: np.ndarray, pad: int) -> tuple[slice, slice]:
    """(rows, cols) slices of the bounding box of ``mask`` (ny, nx) bool's True cells,
    grown by ``pad`` cells and clipped to the grid; ``mask`` must hold a True cell."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    ny, nx = mask.shape
    return (
        slice(max(rows[0] - pad, 0), min(rows[-1] + pad + 1, ny)),
        slice(max(cols[0] - pad, 0), min(cols[-1] + pad + 1, nx)),
    )
