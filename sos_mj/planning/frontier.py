"""Frontier extraction and frontier-point selection (paper Sec. V-B, eq. 4–6).

The frontier F is the set of *free* cells of a 3-state occupancy grid that are
4-adjacent to an *unknown* cell. The robot drives towards the frontier point
minimising a weighted sum of two normalised costs: the point's distance to the
target (exploration towards the goal) and the angle the robot must turn to face
it (no dithering between distant parts of the frontier).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sos_mj.planning.grid import GridSpec

UNKNOWN, FREE, OCCUPIED = -1, 0, 1  # cell states of the int8 occupancy grid


@dataclasses.dataclass(frozen=True)
class FrontierParams:
    """Weights of eq. 4.

    The paper tunes them experimentally without giving values. Distance to the
    target dominates by default so the robot makes progress; the heading term at
    half weight breaks near-ties in favour of points already ahead.
    """

    w_d: float = 1.0  # w_d, weight of the normalised distance cost
    w_theta: float = 0.5  # w_θ, weight of the normalised heading cost


def frontier_mask(occupancy: np.ndarray) -> np.ndarray:
    """Boolean (ny, nx): free cells with an unknown 4-neighbour.

    occupancy: (ny, nx) int8, -1 unknown, 0 free, 1 occupied. Cells beyond
    the grid edge count as known, so the border itself is no frontier.
    """
    occupancy = np.asarray(occupancy)
    unknown = occupancy == UNKNOWN
    # the 4-connected dilation of the unknown cells, as four shifted ORs: the same cells as
    # ndimage.binary_dilation with its border known (tested against a brute force), several
    # times faster on a 60 × 40 m map, where the frontier particles ask for it at every
    # snapshot of their map
    near_unknown = unknown.copy()
    near_unknown[1:] |= unknown[:-1]
    near_unknown[:-1] |= unknown[1:]
    near_unknown[:, 1:] |= unknown[:, :-1]
    near_unknown[:, :-1] |= unknown[:, 1:]
    return near_unknown & (occupancy == FREE)


def frontier_cells(occupancy: np.ndarray) -> np.ndarray:
    """Frontier cells (n, 2) int ``[iy, ix]``, in row-major order."""
    return np.argwhere(frontier_mask(occupancy))


def frontier_points(occupancy: np.ndarray, spec: GridSpec) -> np.ndarray:
    """World centres (n, 2) m of the frontier cells."""
    return spec.cell_to_world(frontier_cells(occupancy))


def frontier_costs(
    frontier_xy: np.ndarray,
    robot_xy: np.ndarray,
    robot_yaw: float,
    target_xy: np.ndarray,
    w_d: float,
    w_theta: float,
) -> np.ndarray:
    """Eq. 4's objective w_d‖C_d‖ + w_θ‖C_θ‖ for each frontier point, (n,).

    frontier_xy: (n, 2) m; robot_xy, target_xy: (2,) m; robot_yaw: rad.
    """
    frontier_xy = np.asarray(frontier_xy, dtype=float)
    distance = np.linalg.norm(frontier_xy - np.asarray(target_xy, dtype=float), axis=-1)
    return w_d * min_max_normalise(distance) + w_theta * min_max_normalise(
        heading_angles(frontier_xy, robot_xy, robot_yaw)
    )


def select_frontier(
    frontier_xy: np.ndarray,
    robot_xy: np.ndarray,
    robot_yaw: float,
    target_xy: np.ndarray,
    w_d: float = FrontierParams.w_d,
    w_theta: float = FrontierParams.w_theta,
) -> int:
    """Index into ``frontier_xy`` (n, 2) of x_f* (eq. 4); the first one on ties."""
    if len(frontier_xy) == 0:
        raise ValueError("empty frontier: nothing to select")
    costs = frontier_costs(frontier_xy, robot_xy, robot_yaw, target_xy, w_d, w_theta)
    return int(np.argmin(costs))


def heading_angles(points_xy: np.ndarray, robot_xy: np.ndarray, robot_yaw: float) -> np.ndarray:
    """θ(x_f) in [0, π] (n,): angle between the heading and the robot→point line.

    A point at the robot's own position needs no turn and gets 0.
    """
    offset = np.asarray(points_xy, dtype=float) - np.asarray(robot_xy, dtype=float)
    bearing = np.arctan2(offset[..., 1], offset[..., 0])
    angle = np.abs(np.angle(np.exp(1j * (bearing - robot_yaw))))
    return np.where(np.hypot(offset[..., 0], offset[..., 1]) > 0.0, angle, 0.0)


def min_max_normalise(values: np.ndarray) -> np.ndarray:
    """Eq. 5–6: (v − v_min) / (v_max − v_min); all zeros when the range is zero."""
    values = np.asarray(values, dtype=float)
    span = values.max() - values.min()
    if span == 0.0:
        return np.zeros_like(values)
    return (values - values.min()) / span
