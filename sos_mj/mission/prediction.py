"""The UAV's prediction of the UGV: particles, their LiDARs and the UGV's policy, wired.

:class:`ParticlePredictor` owns the particle engine (a MuJoCo batch in the
belief world), a batched copy of the UGV's LiDAR and the vectorised UGV policy.
Each period it advances every particle one control period (eq. 8–9) and, at the
LiDAR's rate, lets the particles sense the belief world so that their policy
replans around what they see. Their beams are cast through the belief grid
(:func:`sos_mj.mapping.raycast.first_hits`), which is what the belief world's
obstacles are made of, rather than through its heightfield in MuJoCo, which
costs about 0.8 s per scan of 64 particles. The mean positions over time are the predicted
trajectory V_g = {(x̂_g(k), t_p(k))}. For a UGV that navigates by the frontier
(``UgvParams.navigation == "frontier"``) the particles start from the UGV's
reported known cells and every beam also marks the cells it sweeps.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from sos_mj.agents.particle_policy import ParticlePolicy
from sos_mj.agents.ugv import UgvParams
from sos_mj.mapping.raycast import beams_facing, first_hits, sweep
from sos_mj.planning.grid import GridSpec
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sensing.lidar import LidarParams
from sos_mj.sim.particles import ParticleEngine, ParticleParams


@dataclasses.dataclass(frozen=True)
class PredictionParams:
    particles: ParticleParams = ParticleParams()
    # the particles' LiDAR: the UGV's range; 90 beams suffice to see walls at 2 m
    # (7 cm between beams there) and cost a quarter of 360
    lidar: LidarParams = LidarParams(beams=90)


class _Seed(NamedTuple):
    """What a reseed starts the particles from; a replay starts from it again."""

    time: float
    qpos: np.ndarray
    qvel: np.ndarray
    command: np.ndarray
    ugv_obstacles: np.ndarray
    waypoints: np.ndarray | None
    ugv_known: np.ndarray | None


class ParticlePredictor:
    """V_g from n_p virtual particles; reseeded from the UGV whenever the UAV meets it."""

    def __init__(
        self,
        info: ScenarioInfo,
        spec: GridSpec,
        params: PredictionParams = PredictionParams(),
        ugv_params: UgvParams = UgvParams(),
        rng: np.random.Generator | None = None,
        pass_at_route_end: bool = False,
    ):
        """pass_at_route_end: :class:`ParticlePolicy`'s, how particles pass waypoints."""
        self.spec, self.params, self.ugv_params = spec, params, ugv_params
        self.pass_at_route_end = pass_at_route_end
        rng = rng if rng is not None else np.random.default_rng(0)
        self.engine = ParticleEngine(info, spec, params.particles, rng)
        self._belief = np.zeros(spec.shape, dtype=bool)
        self.goal = np.asarray(info.goal, dtype=float)
        self.policy: ParticlePolicy | None = None
        self._scan_every = max(1, int(round(params.lidar.period / params.particles.control_period)))
        self.t0 = 0.0
        self.times: list[float] = []
        self.history: list[np.ndarray] = []  # positions (n, 2) per period
        self._means: list[np.ndarray] = []  # their means (2,), V_g
        self._stacked: np.ndarray | None = None  # history's first _filled periods, stacked
        self._filled = 0

    def set_belief(self, occupied: np.ndarray, ct: np.ndarray) -> np.ndarray:
        """The UAV's mapped obstacles (ny, nx) and terrain C_t (ny, nx).

        Returns the cells (ny, nx) bool that are obstacles now and were not before.
        """
        occupied = np.asarray(occupied, dtype=bool).copy()
        fresh = occupied & ~self._belief
        self._belief = occupied
        self.engine.set_belief(occupied, ct)
        return fresh

    def reseed(
        self,
        time: float,
        qpos: np.ndarray,
        qvel: np.ndarray,
        command: np.ndarray,
        ugv_obstacles: np.ndarray,
        waypoints: np.ndarray | None = None,
        ugv_known: np.ndarray | None = None,
    ) -> None:
        """Restart from the UGV's reported state, map and waypoints at simulated ``time``.

        ugv_known: the report's known cells (``StateReport.known``), which particles of a
        frontier-navigating UGV plan over; without it they know only its obstacles and
        what their own first scan sweeps.
        """
        self._seed = _Seed(
            time, qpos.copy(), qvel.copy(), np.array(command), ugv_obstacles, waypoints, ugv_known
        )
        self.supposes_dropped = False
        self._start(*self._seed)

    def _start(self, time, qpos, qvel, command, ugv_obstacles, waypoints, ugv_known) -> None:
        self.waypoints = None if waypoints is None else np.asarray(waypoints, dtype=float)
        self.engine.reseed(qpos, qvel, command)
        self.policy = ParticlePolicy(
            self.spec,
            ugv_obstacles,
            self.goal,
            waypoints,
            self.ugv_params,
            ugv_known,
            pass_at_route_end=self.pass_at_route_end,
        )
        self.t0 = time
        self.times = [time]
        self.history = [self.engine.positions()]
        self._means = [self.history[0].mean(axis=0)]
        self._filled = 0
        self._sense()

    def replay(self, until: float) -> None:
        """Predict again from the last reseed, in today's belief, up to simulated ``until``.

        For when the belief has gained something the particles drove past
        before it was mapped (an obstacle across the waypoints they track).
        """
        seed = self._seed
        if self.supposes_dropped:
            seed = seed._replace(waypoints=None)
        self._start(*seed)
        while self.times[-1] < until - 1e-9:
            self.step()

    @property
    def handed(self) -> np.ndarray | None:
        """The waypoints the UGV held at the last reseed (k, 2) m, or None."""
        return self._seed.waypoints

    def suppose_dropped(self, dropped: bool) -> None:
        """From the next replay until the next reseed: predict the UGV as having dropped
        (True) or kept (False) the waypoints handed to it at the last reseed.

        For a UGV that is nowhere along the prediction: the UGV drops a route that its
        own LiDAR finds blocked, and what it sees of the true world can tell it to drop a
        route that the particles, seeing the belief, keep (``b60_fork_clutter`` seed 0
        with walls carried on 1 m: the UGV dropped the route at 52.8 s and took the
        northern corridor while the particles kept it into the southern one).
        """
        self.supposes_dropped = bool(dropped) and self.handed is not None

    def all_stalled(self) -> bool:
        """Whether every particle stands in an obstacle mapped after it drove there: none
        moves again until the next reseed or replay (:class:`ParticleEngine`)."""
        return bool(self.engine.stalled.all())

    def step(self) -> np.ndarray:
        """Advance one control period; positions (n, 2)."""
        positions = self.engine.advance(self.policy)
        self.times.append(self.t0 + self.engine.time)
        self.history.append(positions)
        self._means.append(positions.mean(axis=0))
        if (len(self.history) - 1) % self._scan_every == 0:
            self._sense()
        return positions

    def _sense(self) -> None:
        """Scan the belief with every particle's LiDAR, casting only beams that matter.

        A hit on a cell the policy already holds changes nothing, so only beams
        that point at a mapped obstacle cell the policy lacks are cast
        (:func:`beams_facing`): the same map as casting all of them, for a
        fraction of the work. Particles of a frontier-navigating UGV also need the free
        cells every beam sweeps, so there every beam is cast (:func:`sweep`).
        """
        if self.policy.frontier:
            self._sweep()
            return
        poses = self.engine.poses()
        lidar = self.params.lidar
        # only cells within the beams' reach of some particle can be hit: on a 60 × 40 m
        # map the window round the particles is a few per cent of the grid
        reach = lidar.max_range + 2.0 * self.spec.res
        lo = np.maximum(self.spec.world_to_cell(poses[:, :2].min(axis=0) - reach), 0)
        hi = np.minimum(
            self.spec.world_to_cell(poses[:, :2].max(axis=0) + reach) + 1, self.spec.shape
        )
        window = (slice(lo[0], hi[0]), slice(lo[1], hi[1]))
        unseen = self._belief[window] & ~self.policy.obstacles[window]
        if not unseen.any():
            return
        angles = poses[:, 2:3] + lidar.local_angles()[None]
        targets = self.spec.cell_to_world(np.argwhere(unseen) + lo)
        sensor, beam = beams_facing(
            poses[:, :2],
            angles,
            targets,
            self.spec.res / np.sqrt(2.0),
            lidar.max_range + self.spec.res,
        )
        if len(sensor) == 0:
            return
        hits = first_hits(
            self._belief,
            self.spec,
            poses[sensor, :2],
            angles[sensor, beam][:, None],
            lidar.max_range,
        )
        if len(hits):
            self.policy.sense(hits, self.engine.positions())

    def _sweep(self) -> None:
        """Every particle's full scan of the belief: its hits and the cells it swept."""
        poses = self.engine.poses()
        lidar = self.params.lidar
        angles = poses[:, 2:3] + lidar.local_angles()[None]
        hits, seen = sweep(self._belief, self.spec, poses[:, :2], angles, lidar.max_range)
        if len(hits):
            self.policy.sense(hits, self.engine.positions())
        self.policy.see(seen)

    def stacked_history(self) -> np.ndarray:
        """``history`` as one read-only array (k, n, 2) m: ``np.stack(history)``, grown in
        place as periods are added. The UAV follows a branch's mean path every cycle once
        the particles split: stacking the whole history afresh for it took a few per cent
        of a Proposed mission's wall time on a 30 × 20 m arena."""
        k = len(self.history)
        if self._stacked is None or len(self._stacked) < k:
            old, self._stacked = self._stacked, np.empty((max(2 * k, 64), *self.history[0].shape))
            if self._filled:
                self._stacked[: self._filled] = old[: self._filled]
        if self._filled < k:
            self._stacked[self._filled : k] = self.history[self._filled : k]
            self._filled = k
        view = self._stacked[:k]
        view.flags.writeable = False
        return view

    def poses(self) -> np.ndarray:
        """The particles' poses (n, 3) [x, y, yaw] now."""
        return self.engine.poses()

    @property
    def front(self) -> np.ndarray:
        """x̂_g(N_k): the mean position of the newest period (2,) m."""
        return self._means[-1]

    def trajectory(self) -> tuple[np.ndarray, np.ndarray]:
        """V_g: mean positions (k, 2) m and their times t_p (k,) s."""
        return np.array(self._means), np.array(self.times)
