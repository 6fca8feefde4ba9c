"""MPPI refinement of the UGV's waypoints (paper Sec. V-F, eq. 16–21).

The waypoints X are perturbed, X + E with E ~ N(0, σ² I) on the waypoints the
UGV heads for within the horizon T_H; each perturbed set is rolled out through
the UGV's closed-loop dynamics (injected: a MuJoCo batch rollout in the
mission, plain numpy in tests) and scored with J (eq. 17). The waypoints then
move by the importance-weighted mean perturbation, weights exp(−(c − c_min)/λ)
(the path-integral update of the paper's ref. [20]), and this repeats for
``n_iter`` iterations or until the time budget is spent, so the refinement can
be cut short when the UAV reaches the UGV.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from collections.abc import Callable

import numpy as np

logger = logging.getLogger(__name__)

# rollout_fn(perturbed waypoints (N, m, 2)) -> trajectories (N, T, 2)
RolloutFn = Callable[[np.ndarray], np.ndarray]
# cost_fn(trajectories (N, T, 2), perturbed waypoints (N, m, 2)) -> costs (N,)
CostFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
# Vectorised terrain lookups over world points (..., 2) m.
PointPredicate = Callable[[np.ndarray], np.ndarray]
PointField = Callable[[np.ndarray], np.ndarray]


@dataclasses.dataclass(frozen=True)
class MPPIParams:
    """MPPI settings; the paper gives no values, these defaults are ours.

    With the default weights a trajectory that touches an obstacle costs 10³
    and each horizon step in water 10², so λ = 1 makes the update nearly
    greedy between such samples while still averaging over samples whose costs
    differ by a metre or so of terminal error.
    """

    n_samples: int = 256  # N, perturbed waypoint sets per iteration
    lam: float = 1.0  # λ, temperature of the importance weights, units of J
    sigma: float = 0.3  # Σ = σ² I, σ in m, std of each waypoint coordinate's perturbation
    alpha_f: float = 1.0  # α_f, weight of the terminal distance (eq. 18), per m
    alpha_o: float = 1000.0  # α_o, cost of touching an obstacle (eq. 19)
    alpha_r: float = 1.0  # α_r, weight of the running terrain cost (eq. 20)
    delta_h: float = 100.0  # δ_H, running cost of one step in a hazard (eq. 21)
    n_iter: int = 10  # iterations when no time budget cuts them short

    def __post_init__(self) -> None:
        if self.n_samples < 1 or self.n_iter < 0:
            raise ValueError("n_samples must be >= 1 and n_iter >= 0")
        if not (self.lam > 0.0 and self.sigma >= 0.0):
            raise ValueError("lam must be positive and sigma non-negative")


@dataclasses.dataclass(frozen=True)
class WaypointCost:
    """J(X) = C_F + C_obs + C_r of eq. 17–21 for batches of rollouts.

    occupied, hazard: (..., 2) m -> bool (...); ct: (..., 2) m -> C_t (...)
    in (0, 1], 1 off rough terrain.
    """

    occupied: PointPredicate
    hazard: PointPredicate
    ct: PointField
    alpha_f: float = MPPIParams.alpha_f  # α_f
    alpha_o: float = MPPIParams.alpha_o  # α_o
    alpha_r: float = MPPIParams.alpha_r  # α_r
    delta_h: float = MPPIParams.delta_h  # δ_H

    @classmethod
    def from_params(
        cls, occupied: PointPredicate, hazard: PointPredicate, ct: PointField, params: MPPIParams
    ) -> WaypointCost:
        return cls(
            occupied=occupied,
            hazard=hazard,
            ct=ct,
            alpha_f=params.alpha_f,
            alpha_o=params.alpha_o,
            alpha_r=params.alpha_r,
            delta_h=params.delta_h,
        )

    def running_cost(self, xy: np.ndarray) -> np.ndarray:
        """ρ(x) of eq. 21 at points (..., 2): δ_H in a hazard, 1/C_t on rough terrain, else 0."""
        ct = np.asarray(self.ct(xy), dtype=float)
        rough = np.where(ct < 1.0, 1.0 / ct, 0.0)
        return np.where(np.asarray(self.hazard(xy), dtype=bool), self.delta_h, rough)

    def __call__(self, trajectories: np.ndarray, waypoints: np.ndarray) -> np.ndarray:
        """Costs (N,) of rollouts (N, T, 2) m of the waypoint sets (N, m, 2) m.

        The trajectory holds x(t_1) .. x(t_{T_H}); x_F is each set's last waypoint. A
        rollout that is not finite throughout (a simulation that diverged) costs inf.
        """
        sound = np.isfinite(trajectories).all(axis=(1, 2))
        costs = np.full(len(trajectories), np.inf)
        trajectories, waypoints = trajectories[sound], waypoints[sound]
        terminal = np.linalg.norm(trajectories[:, -1] - waypoints[:, -1], axis=-1)  # eq. 18
        collided = np.asarray(self.occupied(trajectories), dtype=bool).any(axis=1)  # eq. 19
        running = self.running_cost(trajectories).sum(axis=1)  # eq. 20
        costs[sound] = self.alpha_f * terminal + self.alpha_o * collided + self.alpha_r * running
        return costs


@dataclasses.dataclass(frozen=True)
class MPPIStep:
    """One MPPI iteration's outcome."""

    waypoints: np.ndarray  # (m, 2) m, updated
    costs: np.ndarray  # (N,), J of each perturbed sample
    weights: np.ndarray  # (N,), normalised importance weights


def horizon_mask(waypoints: np.ndarray, reach: float) -> np.ndarray:
    """Boolean (m,): the waypoints the UGV heads for within ``reach`` m of path.

    Waypoint i (i ≥ 1) is movable when the polyline distance from waypoint 0 to
    waypoint i − 1 is below ``reach``: the UGV is driving towards it inside the
    horizon even if it lies beyond. Waypoint 0, the UGV's position, never moves.
    """
    waypoints = np.asarray(waypoints, dtype=float)
    legs = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    reached_before = np.concatenate([[0.0], np.cumsum(legs)])[:-1]
    return np.concatenate([[False], reached_before < reach])


def mppi_step(
    waypoints: np.ndarray,
    movable: np.ndarray,
    rollout_fn: RolloutFn,
    cost_fn: CostFn,
    params: MPPIParams,
    rng: np.random.Generator,
) -> MPPIStep:
    """One path-integral update of ``waypoints`` (m, 2) m.

    movable: (m,) bool, the waypoints that may be perturbed. Samples with a
    non-finite cost get zero weight; if none is finite the waypoints are kept.
    """
    waypoints = np.asarray(waypoints, dtype=float)
    noise = rng.normal(0.0, params.sigma, size=(params.n_samples, *waypoints.shape))
    noise *= np.asarray(movable, dtype=bool)[None, :, None]
    perturbed = waypoints[None] + noise
    costs = np.asarray(cost_fn(rollout_fn(perturbed), perturbed), dtype=float)
    weights = importance_weights(costs, params.lam)
    if not weights.any():
        logger.warning("mppi_step: no finite sample cost, waypoints left unchanged")
        return MPPIStep(waypoints=waypoints.copy(), costs=costs, weights=weights)
    update = np.tensordot(weights, noise, axes=1)
    return MPPIStep(waypoints=waypoints + update, costs=costs, weights=weights)


def importance_weights(costs: np.ndarray, lam: float) -> np.ndarray:
    """exp(−(c − c_min)/λ) normalised to sum 1, (N,); zeros if no cost is finite.

    Subtracting c_min keeps the best sample's weight at 1 before normalising, so
    large costs do not underflow every weight to zero.
    """
    costs = np.asarray(costs, dtype=float)
    finite = np.isfinite(costs)
    if not finite.any():
        return np.zeros_like(costs)
    shifted = np.where(finite, costs - costs[finite].min(), np.inf)
    raw = np.exp(-shifted / lam)
    return raw / raw.sum()


def refine_waypoints(
    waypoints: np.ndarray,
    rollout_fn: RolloutFn,
    cost_fn: CostFn,
    params: MPPIParams,
    rng: np.random.Generator,
    time_budget_s: float | None = None,
    movable: np.ndarray | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> np.ndarray:
    """X' ≈ argmin E[J(X + E)] (eq. 16), starting from ``waypoints`` (m, 2) m.

    rollout_fn maps perturbed sets (N, m, 2) to trajectories (N, T, 2); cost_fn
    maps (trajectories, perturbed sets) to costs (N,), e.g. a
    :class:`WaypointCost`. movable: (m,) bool, default all but waypoint 0 (the
    UGV's current position); see :func:`horizon_mask`. Runs ``params.n_iter``
    iterations, starting none once ``time_budget_s`` (measured with ``clock``)
    has elapsed. Returns the refined waypoints (m, 2).
    """
    current = np.array(waypoints, dtype=float)
    if movable is None:
        movable = np.arange(len(current)) > 0
    started = clock()
    for iteration in range(params.n_iter):
        if time_budget_s is not None and clock() - started >= time_budget_s:
            logger.debug("refine_waypoints: time budget spent after %d iterations", iteration)
            break
        current = mppi_step(current, movable, rollout_fn, cost_fn, params, rng).waypoints
    return current
