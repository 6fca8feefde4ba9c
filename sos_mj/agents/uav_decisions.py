"""The UAV's decisions (paper Sec. V-C to V-F), as pure functions over arrays.

The mission layer (:mod:`sos_mj.mission.uav`) flies the Crazyflie, runs its
camera and the virtual particles, and asks these functions what to do.
"""

from __future__ import annotations

import dataclasses
import enum

import numpy as np

from sos_mj.agents.ugv import distance_to_polyline
from sos_mj.planning.grid import GridSpec


class UavState(enum.Enum):
    """Fig. 4."""

    PARTICLE_FOLLOW = "particle_follow"
    FRONTIER_EXPLORATION = "frontier_exploration"
    OPTIMAL_PATH_CHECK = "optimal_path_check"
    RENDEZVOUS = "rendezvous"
    PATH_REFINEMENT = "path_refinement"
    DONE = "done"  # the UGV is on a safe, efficient path: hold position


@dataclasses.dataclass(frozen=True)
class UavParams:
    """The UAV's behaviour; the paper gives no values, these defaults are ours."""

    altitude: float = 3.0  # m, working height (camera footprint R_a = 3 m there)
    speed: float = 1.5  # m/s, v_a: 3 × the UGV's cruise (paper Sec. VI)
    sensor_range: float = 3.0  # m, R_a
    comm_radius: float = 1.0  # m, r_c
    delta_c: float = 1.0  # m, δ_c, cluster diameter (eq. 11)
    delta_x: float = 2.0  # s, δ_X, least worthwhile improvement of travel time (eq. 14)
    delta_m: float = 0.5  # s, δ_m, noise margin below the peak Δ_max (eq. 15)
    delta_t: float = 2.0  # m, δ_t, event trigger distance ‖x_c − x_r‖ (Sec. V-E)
    periods_per_cycle: int = 4  # particle control periods advanced per UAV cycle at most
    compare_every: int = 5  # cycles between evaluations of X* and Δ_X (A* is the costly step)
    horizon: float = 60.0  # s, longest prediction ahead of the UGV
    max_waypoints: int = 32  # what one message may carry
    clearance: float = 0.1  # m, extra margin of delivered routes from obstacles and water
    # Optimal Path Check before a rendezvous: fly over the unmapped cells within the
    # first path_check_reach m of the route about to be handed over, for path_check_s at most
    path_check_reach: float = 6.0  # m, two camera footprints
    path_check_s: float = 4.0  # s
    # s: at a fork the check ends this long before the UAV could no longer reach x_c
    # ahead of the UGV (speeding up, turning, finding it by sight)
    meet_margin_s: float = 2.0
    # s between predictions replayed from the last meeting (a replay costs every period
    # since then; the camera maps a wall across the waypoints over several frames)
    replay_every: float = 2.0


def travel_time(path_cost: float, cruise: float) -> float:
    """S_X of a route: its cost (m of free floor; 1/C_t per metre on mud) at cruise speed."""
    return path_cost / cruise


def delta_x(predicted_cost: float, optimal_cost: float, cruise: float) -> float:
    """Δ_X = S_X(X̂) − S_X(X*) (eq. 13), in seconds, from both routes' costs (m of floor).

    Both routes are scored by the same utility, their terrain-weighted length at
    cruise speed: the predicted route's simulated *time* would also count the
    turns and accelerations that X*'s length leaves out, and that bias alone
    would trigger reroutes onto routes no better than the UGV's own.
    """
    return travel_time(predicted_cost, cruise) - travel_time(optimal_cost, cruise)


def polyline_cost(xy: np.ndarray, ct: np.ndarray, spec: GridSpec) -> float:
    """Terrain-weighted length (m of plain floor) of a densely sampled polyline (k, 2) m.

    Each piece costs its length over the C_t (ny, nx) of the cell under its
    midpoint (1 off the grid); meant for the predicted mean path V_g, whose
    points lie a few centimetres apart.
    """
    xy = np.asarray(xy, dtype=float)
    if len(xy) < 2:
        return 0.0
    lengths = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    cells = spec.world_to_cell(0.5 * (xy[1:] + xy[:-1]))
    inside = spec.in_bounds(cells)
    c = np.ones(len(cells))
    c[inside] = ct[cells[inside, 0], cells[inside, 1]]
    return float((lengths / c).sum())


def particles_in_hazard(positions: np.ndarray, hazard: np.ndarray, spec: GridSpec) -> np.ndarray:
    """(n,) bool: which particle positions (n, 2) lie in a mapped hazard cell (eq. 3)."""
    cells = spec.world_to_cell(np.asarray(positions, dtype=float))
    inside = spec.in_bounds(cells)
    out = np.zeros(len(cells), dtype=bool)
    out[inside] = hazard[cells[inside, 0], cells[inside, 1]]
    return out


def first_unknown(
    path_xy: np.ndarray, known: np.ndarray, spec: GridSpec, within: float = np.inf
) -> np.ndarray | None:
    """The first point (2,) of a polyline (k, 2) over an unobserved cell, or None.

    Only the first ``within`` m along the polyline are searched.
    """
    path_xy = np.asarray(path_xy, dtype=float)
    if len(path_xy) < 2:
        return None
    seg = np.diff(path_xy, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    steps = np.maximum(1, np.ceil(lengths / (spec.res / 2)).astype(int))
    points = np.concatenate(
        [
            a + np.outer(np.arange(n) / n, d)
            for a, d, n in zip(path_xy[:-1], seg, steps, strict=True)
        ]
        + [path_xy[-1:]]
    )
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    points = points[along <= within]
    cells = spec.world_to_cell(points)
    inside = spec.in_bounds(cells)
    unknown = np.zeros(len(points), dtype=bool)
    unknown[inside] = ~known[cells[inside, 0], cells[inside, 1]]
    return points[np.argmax(unknown)] if unknown.any() else None


def keeps_clearance(
    obstacles: np.ndarray, candidate: np.ndarray, reference: np.ndarray, need: float
) -> bool:
    """Whether a polyline (k, 2) m stays ``need`` m from obstacle points (n, 2) m.

    Where the ``reference`` polyline already runs closer, matching its
    clearance is enough: a refinement may not make a route tighter.
    """
    if len(obstacles) == 0:
        return True
    need = min(need, float(distance_to_polyline(obstacles, reference).min()))
    return bool(distance_to_polyline(obstacles, candidate).min() >= need)


def cap_waypoints(waypoints: np.ndarray, limit: int) -> np.ndarray:
    """At most ``limit`` waypoints: a longer list keeps its last point and is thinned evenly."""
    waypoints = np.asarray(waypoints, dtype=float)
    if len(waypoints) <= limit:
        return waypoints
    keep = np.unique(np.round(np.linspace(0, len(waypoints) - 1, limit)).astype(int))
    return waypoints[keep]
