"""The UAV's decisions (paper Sec. V-C to V-F), as pure functions over arrays.

The UAV agent (:mod:`sos_mj.agents.uav`) asks these what its routes cost, where
its map is still unknown, whether particles met water and how many waypoints
fit a message.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from sos_mj.agents.ugv import distance_to_polyline
from sos_mj.planning.grid import GridSpec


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
    points, along = _densify(path_xy, spec.res / 2)
    points = points[along <= within]
    cells = spec.world_to_cell(points)
    inside = spec.in_bounds(cells)
    unknown = np.zeros(len(points), dtype=bool)
    unknown[inside] = ~known[cells[inside, 0], cells[inside, 1]]
    return points[np.argmax(unknown)] if unknown.any() else None


def parting_point(
    route_xy: np.ndarray, path_xy: np.ndarray, tolerance: float, spacing: float
) -> np.ndarray | None:
    """Where the polyline ``route_xy`` (k, 2) m first lies farther than ``tolerance`` m
    from the polyline ``path_xy`` (m, 2) m, sampled every ``spacing`` m; None if never."""
    route_xy = np.asarray(route_xy, dtype=float)
    if len(route_xy) < 2:
        return None
    points, _ = _densify(route_xy, spacing)
    off = distance_to_polyline(points, np.asarray(path_xy, dtype=float)) > tolerance
    return points[np.argmax(off)] if off.any() else None


def _densify(path_xy: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 2) along a polyline (k ≥ 2, 2) at most ``spacing`` m apart, both ends
    included, and their distance (n,) m along it."""
    seg = np.diff(path_xy, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    steps = np.maximum(1, np.ceil(lengths / spacing).astype(int))
    points = np.concatenate(
        [
            a + np.outer(np.arange(n) / n, d)
            for a, d, n in zip(path_xy[:-1], seg, steps, strict=True)
        ]
        + [path_xy[-1:]]
    )
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    return points, along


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


def route_ahead(route_xy: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """The polyline ``route_xy`` (k, 2) m from the point on it nearest ``xy`` (2,) m on.

    What of a delivered route the UGV still has to drive, from where it is now.
    """
    route_xy = np.asarray(route_xy, dtype=float).reshape(-1, 2)
    if len(route_xy) < 2:
        return route_xy
    a, d = route_xy[:-1], np.diff(route_xy, axis=0)
    length2 = np.maximum((d * d).sum(axis=1), 1e-12)
    t = np.clip(((np.asarray(xy, dtype=float) - a) * d).sum(axis=1) / length2, 0.0, 1.0)
    feet = a + t[:, None] * d
    i = int(np.argmin(np.linalg.norm(feet - xy, axis=1)))
    return np.vstack([feet[i][None], route_xy[i + 1 :]])


def water_near_route(water_xy: np.ndarray, route_xy: np.ndarray, reach: float) -> np.ndarray:
    """Water cell centres (n, 2) m within ``reach`` m of the polyline ``route_xy`` (k, 2) m,
    as (m, 2) m (empty when the route keeps clear)."""
    water_xy = np.asarray(water_xy, dtype=float).reshape(-1, 2)
    if len(water_xy) == 0 or len(route_xy) == 0:
        return water_xy[:0]
    return water_xy[distance_to_polyline(water_xy, np.asarray(route_xy, dtype=float)) < reach]


def cap_waypoints(waypoints: np.ndarray, limit: int) -> np.ndarray:
    """At most ``limit`` waypoints: a longer list keeps its last point and is thinned evenly."""
    waypoints = np.asarray(waypoints, dtype=float)
    if len(waypoints) <= limit:
        return waypoints
    keep = np.unique(np.round(np.linspace(0, len(waypoints) - 1, limit)).astype(int))
    return waypoints[keep]


CHECKPOINTS = ("first", "latest")  # UavParams.checkpoint's values


def last_safe_mean(
    history: Sequence[np.ndarray], unsafe: Callable[[np.ndarray], bool], before: str = "first"
) -> np.ndarray:
    """x_c (2,) m: the particles' mean in the last period before an ``unsafe`` one.

    history: particle positions (n, 2) per period since the last meeting, in order;
    unsafe(positions): the particles split or met water. ``before="first"`` (ours): the
    period before the *first* trouble, not the latest calm: particles are not stopped by
    water they do not know of, so after driving through a pool they are dry again, and a
    checkpoint taken there, or at a fork found later, would lie past the hazard.
    ``"latest"`` (the paper's "last known safe position", Sec. V-D): the period before the
    latest unsafe one. With no trouble, the newest mean.
    """
    if before not in CHECKPOINTS:
        raise ValueError(f"before must be one of {', '.join(CHECKPOINTS)}, got {before!r}")
    order = range(len(history)) if before == "first" else range(len(history) - 1, -1, -1)
    for k in order:
        if unsafe(history[k]):
            return np.asarray(history[max(k - 1, 0)]).mean(axis=0)
    return np.asarray(history[-1]).mean(axis=0)
