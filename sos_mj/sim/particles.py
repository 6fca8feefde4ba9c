"""Virtual particles (paper Sec. V-D, eq. 7–9): many MuJoCo copies of the UGV.

Each particle is a simulation of the ROSbot model alone in a *belief world*
built from the UAV's map, never the ground truth:

- obstacles the UAV has mapped rise from a heightfield laid just under the
  floor; :meth:`ParticleEngine.set_belief` rewrites its elevation in place
  (no recompilation);
- mud the UAV has seen acts through the floor itself: before every control
  period each particle's model gets the contact parameters of the terrain under
  that particle (the mud physics of :mod:`sos_mj.sim.mud`, which holds at any
  timestep, or plain floor), so a particle on mud slows as the real robot does;
- water is left out: the UGV cannot sense it, and the UAV checks particle
  positions against its own hazard map instead.

A particle that drove where an obstacle is mapped later stands inside the
raised heightfield: the contact would fling it out at metres per second (seen
on b16_challenge_relief with the paper's advance to R_a: 29 of 64 particles,
one off the arena and reset by MuJoCo's unstable-acceleration check). The real
UGV would have stopped at that obstacle, so a particle with the new block under
its chassis *stalls*: it keeps its pose and is no longer stepped until the next
reseed. (Within 2 cells of a raised cell's centre: at 1 cell particles were
still thrown at 9.6 m/s there, at 2 the fastest moved 0.7 m/s; a wider reach
stalled particles beside walls in the default profile and froze its prediction.)
The map's cells can also overstate a wall under the UGV itself as it drives along
one, and particles reseeded there stood inside the block (all 64 thrown 4 m up):
the mapped cells whose block would overlap the UGV's footprint at the reseed pose
are left down until the next reseed, since where the UGV stands there is no obstacle.
A simulation that MuJoCo resets all the same raises :class:`SimulationDiverged`.

All particles step together in a :class:`mujoco.batch.Batch` (C++ threads, GIL
released), each on the model of its terrain and, when model uncertainty is on, its
drawn friction and mass (``set_models``). Particles alike share one model: the threads
then read a few copies of it, heightfield included, from cache instead of one each.
The closed-loop controller is injected (the UAV's copy of the UGV's policy); the
engine adds the noise w ~ N(0, σ_g²) of eq. 8 to every command and applies the
ROSbot's limits.
"""

from __future__ import annotations

import copy
import dataclasses
import logging
from collections.abc import Callable

import mujoco
import numba
import numpy as np
from mujoco import batch as mjbatch
from scipy import ndimage, spatial

from sos_mj.scenario import compose
from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import mud, rosbot
from sos_mj.sim.world import WHEELS, SimulationDiverged

log = logging.getLogger(__name__)

OBSTACLE_HEIGHT = 0.6  # m, height of mapped obstacles in the belief world
SUNK = 0.002  # m, the heightfield's zero level lies this far under the floor
STALL_REACH = 2.0  # cells: a particle this near a newly raised cell's centre stalls

Controller = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclasses.dataclass(frozen=True)
class ParticleParams:
    """Virtual particle settings; defaults documented in the README."""

    n_particles: int = 64  # n_p
    # s; the largest step at which the particles stay within 5 cm of the 2 ms world after
    # 10 s of the same closed loop on floor and mud (tests/sim/test_particles.py)
    timestep: float = 0.02
    # kg m², each wheel's rotor inertia in the particles (the world's is 5e-4): an
    # integration aid, measured like the step. At 10-20 ms the stiff wheel servo (time
    # constant I/kv ≈ 1 ms) and the tyre contact destabilise each other (with 5e-4: 9 cm
    # off after 10 s at 10 ms, 1.8 m at 20 ms); a heavier rotor (servo 14 ms, still far
    # inside the 100 ms control period) keeps the 20 ms particles within 5 cm of the world,
    # noisy or not (tests/sim/test_particles.py). mujoco.sysid fits 7.8 ± 0.3e-3 against a
    # world run (sos_mj/sim/sysid_fit.py; the cost is flat over 7-10e-3).
    wheel_armature: float = 0.008
    # semi-implicit Euler ("euler") or the world's "implicitfast". With the heavier rotor the
    # servo's time constant (about 13 ms) lies inside explicit Euler's stability limit at
    # 20 ms (twice it), contacts are implicit in MuJoCo either way, and Euler tracks the
    # 2 ms world as closely (after 10 s: 4.9 against 5.0 cm on floor, within 2 cm on mud;
    # tests/sim/test_particles.py) for about 0.6 of the cost per step: it skips the
    # implicit integrator's velocity derivatives and their factorisation every step
    integrator: str = "euler"
    control_period: float = 0.1  # s, the UGV's control rate
    sigma_v: float = 0.05  # σ_g on v, m/s (eq. 8)
    sigma_omega: float = 0.15  # σ_g on ω, rad/s (eq. 8)
    friction_spread: float = 0.0  # relative std of each particle's tyre grip on mud
    mass_spread: float = 0.0  # relative std of each particle's chassis mass
    nthread: int = 2

    def __post_init__(self) -> None:
        if self.integrator not in INTEGRATORS:
            raise ValueError(
                f"integrator must be one of {', '.join(INTEGRATORS)}, got {self.integrator!r}"
            )


INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


@dataclasses.dataclass(frozen=True)
class Grid:
    """The map lattice the belief world follows (mirrors planning.grid.GridSpec)."""

    origin: tuple[float, float]  # m, lower-left corner of cell [0, 0]
    res: float  # m
    shape: tuple[int, int]  # (ny, nx)

    def cell_to_world(self, cells: np.ndarray) -> np.ndarray:
        """World centres (..., 2) ``[x, y]`` m of the cells (..., 2) ``[iy, ix]``."""
        ixy = np.asarray(cells)[..., ::-1].astype(float)
        return np.asarray(self.origin) + (ixy + 0.5) * self.res

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """Cells (..., 2) int ``[iy, ix]`` holding the world points (..., 2) ``[x, y]`` m
        (not clipped)."""
        ixy = np.floor((np.asarray(xy, dtype=float) - np.asarray(self.origin)) / self.res)
        return ixy.astype(np.intp)[..., ::-1]


class ParticleEngine:
    """n_p UGV simulations in a belief world, advanced one control period at a time."""

    def __init__(
        self,
        info: ScenarioInfo,
        grid: Grid,
        params: ParticleParams = ParticleParams(),
        rng: np.random.Generator | None = None,
        drop_diverged: bool = False,
    ):
        """drop_diverged: a simulation that diverges is dropped (``dropped``, stalled at its
        last sound state) rather than raising :class:`SimulationDiverged`: for sampling
        planners, to which one sample is no loss, unlike the prediction's particles."""
        self.params, self.grid = params, grid
        self.drop_diverged = drop_diverged
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.model = _belief_model(info, grid, params)
        self._substeps = int(round(params.control_period / params.timestep))
        if abs(self._substeps * params.timestep - params.control_period) > 1e-9:
            raise ValueError("the particle timestep must divide the control period")
        self._hfield = self.model.hfield("belief_obstacles")
        self._floor = self.model.geom("floor").id
        self._base = self.model.body("rosbot/base").id
        self._traction = [self.model.geom(f"rosbot/wheel_{w}_traction").id for w in WHEELS]
        self._grip, self._mass = self._draw_model_uncertainty()
        self._heights = np.zeros(self._hfield_size())
        # the models in use, by (grip, mass, C_t): particles alike step on the same one,
        # which at 64 particles on one terrain is about 6 % faster than a copy each
        self._shared: dict[tuple[float, float, float], mujoco.MjModel] = {}
        self._models = [self._model_for(i, 1.0) for i in range(params.n_particles)]
        self._ct_of = np.ones(params.n_particles)
        self._ct_map = np.ones(grid.shape)
        # persistent: each particle keeps its own MjData between control periods instead of
        # reloading its state into a shared one each call; the same steps, bit for bit
        # (tests/sim/test_particles.py), at about 1.5x the speed for 5 substeps a call
        self.batch = mjbatch.Batch(self.model, params.n_particles, params.nthread, persistent=True)
        self.batch.set_models(self._models)
        self._qpos, self._qvel = self.batch.bind("qpos"), self.batch.bind("qvel")
        self._ctrl, self._time = self.batch.bind("ctrl"), self.batch.bind("time")
        self._command = np.zeros((params.n_particles, 2))
        self._occupied = np.zeros(grid.shape, dtype=bool)
        self._stood_on = np.zeros(grid.shape, dtype=bool)  # cells under the UGV at reseed
        self._lowered = False  # whether mapped cells are left down for standing on them
        self.stalled = np.zeros(params.n_particles, dtype=bool)  # inside a mapped obstacle
        self.dropped = np.zeros(params.n_particles, dtype=bool)  # diverged (drop_diverged)
        self.time = 0.0  # s, t_p of eq. 9, since the last reseed
        self.steps_taken = 0  # MuJoCo steps stepped, summed over particles, since built

    @property
    def n(self) -> int:
        return self.params.n_particles

    # ------------------------------------------------------------------ belief

    def set_belief(self, occupied: np.ndarray, ct: np.ndarray) -> None:
        """Mapped obstacles (ny, nx) bool and terrain C_t (ny, nx) of the UAV's map."""
        occupied = np.asarray(occupied, dtype=bool)
        self._stall_inside(occupied & ~self._occupied & ~self._stood_on)
        self._occupied = occupied.copy()
        self._raise_obstacles()
        self._ct_map = np.asarray(ct, dtype=float).copy()
        self._ct_of[:] = np.nan  # force the terrain contact to be written again
        self._apply_terrain()

    def _raise_obstacles(self) -> None:
        """Raise the mapped obstacles but those on the ground the UGV stood on at reseed."""
        lowered = self._occupied & self._stood_on
        self._lowered = bool(lowered.any())
        heights = _vertex_heights(self._occupied & ~lowered).ravel()
        if not np.array_equal(heights, self._heights):
            self._heights = heights
            for model in self._shared.values():
                model.hfield_data[self._hfield_slice()] = heights

    def _stall_inside(self, raised: np.ndarray) -> None:
        """Stall the particles standing on the newly raised cells (ny, nx).

        A raised cell's block slopes down within half a cell of its outline: a particle
        whose centre lies within STALL_REACH of a raised cell's centre has the block or
        its slope under its chassis, and the contact would throw it. One merely touching
        a block with a wheel is pushed off it as by any wall, and drives on.
        """
        if not raised.any():
            return
        centres = self.grid.cell_to_world(np.argwhere(raised))
        distance, _ = spatial.cKDTree(centres).query(self.positions())
        inside = (distance <= STALL_REACH * self.grid.res) & ~self.stalled
        if inside.any():
            log.debug("particles %s stall inside newly mapped obstacles", np.flatnonzero(inside))
            self.stalled |= inside
            self._qvel[inside] = 0.0

    def _hfield_size(self) -> int:
        return int(self._hfield.nrow[0] * self._hfield.ncol[0])

    def _hfield_slice(self) -> slice:
        start = int(self._hfield.adr[0])
        return slice(start, start + self._hfield_size())

    def _model_for(self, i: int, ct: float) -> mujoco.MjModel:
        """The model particle i steps on over terrain C_t, shared with the particles alike."""
        key = (float(self._grip[i]), float(self._mass[i]), ct)
        if key not in self._shared:
            model = copy.copy(self.model)
            model.geom_solref[self._traction, 1] *= self._grip[i]  # traction damping b_t
            model.body_mass[self._base] *= self._mass[i]
            mud.apply(_ground_contact(ct), model, self._floor)
            model.hfield_data[self._hfield_slice()] = self._heights
            self._shared[key] = model
        return self._shared[key]

    def _apply_terrain(self) -> None:
        """Give each particle's floor the contact physics of the terrain under it."""
        g = self.grid
        ct = np.empty(self.n)
        if not _terrain_under(self._qpos, *g.origin, g.res, self._ct_map, self._ct_of, ct):
            return
        changed = np.flatnonzero(ct != self._ct_of)
        for i in changed:
            self._models[i] = self._model_for(i, float(ct[i]))
        self._ct_of = ct
        in_use = {id(model) for model in self._models}
        self._shared = {k: m for k, m in self._shared.items() if id(m) in in_use}
        self.batch.set_models(self._models)

    def _draw_model_uncertainty(self) -> tuple[np.ndarray, np.ndarray]:
        """Each particle's factors (n,) on its tyre grip and on its chassis mass."""
        p = self.params
        grip, mass = np.ones(p.n_particles), np.ones(p.n_particles)
        for i in range(p.n_particles):
            if p.friction_spread > 0:
                grip[i] = max(0.1, 1.0 + p.friction_spread * self.rng.standard_normal())
            if p.mass_spread > 0:
                mass[i] = max(0.5, 1.0 + p.mass_spread * self.rng.standard_normal())
        return grip, mass

    # ------------------------------------------------------------------ state

    def reseed(self, qpos: np.ndarray, qvel: np.ndarray, command: np.ndarray) -> None:
        """Put every particle at the UGV's state (its 11 qpos, 10 qvel, (v, ω) command)."""
        p = self.params
        # the map's cells overstate a wall by up to a cell, and a UGV driving along it can
        # stand inside the raised block: the contact then flings every particle metres up
        # (b60_maze, seed 2, with unknown_wall_reach 0.5 m: one came down 3.6 s later and
        # MuJoCo reset it). Where the UGV stands there is no obstacle.
        self._stood_on = _under_footprint(self.grid, qpos)
        if (self._occupied & self._stood_on).any() or self._lowered:
            self._raise_obstacles()  # a whole-map filter: only when cells are lowered
        self.batch.reset(stage=mujoco.mjtStage.mjSTAGE_NONE)
        self._qpos[:] = qpos
        self._qvel[:] = qvel
        self._command[:] = command
        self._ctrl[:] = rosbot.wheel_targets(*self._command.T)
        # the simulations' clocks start one period in: MuJoCo's reset puts a clock back
        # to 0, so a period after it the clock lags even in the first period (advance)
        self._time[:] = p.control_period
        self.batch.forward()
        self.time = 0.0
        self.stalled[:] = False
        self.dropped[:] = False
        self._ct_of[:] = np.nan
        self._apply_terrain()

    def positions(self) -> np.ndarray:
        """Particle positions x_p (n, 2), m."""
        return self._qpos[:, :2].copy()

    def poses(self) -> np.ndarray:
        """Particle poses (n, 3) [x, y, yaw]."""
        poses = np.empty((self.n, 3))
        poses[:, :2], poses[:, 2] = self._qpos[:, :2], rosbot.yaw_of(self._qpos[:, 3:7])
        return poses

    # ------------------------------------------------------------------ stepping

    def advance(self, controller: Controller) -> np.ndarray:
        """One control period of every particle's closed loop (eq. 8–9); returns positions."""
        p = self.params
        v, omega = controller(self.poses())
        noise = self.rng.standard_normal((2, self.n))  # the stream of two draws of n
        sigma = (p.sigma_v, p.sigma_omega)
        rosbot.noisy_commands_to_targets(
            v, omega, noise, sigma, self._command, p.control_period, self._ctrl
        )
        moving = np.flatnonzero(~self.stalled) if self.stalled.any() else None
        started = self._time.copy()
        sound = self._qpos.copy() if self.drop_diverged else None
        if moving is None or len(moving):
            self.batch.step(ids=moving, nstep=self._substeps)
        self.steps_taken += (self.n if moving is None else len(moving)) * self._substeps
        self.time += p.control_period
        self._check_diverged(started, sound)
        self._apply_terrain()
        return self.positions()

    def _check_diverged(self, started: np.ndarray, sound=None) -> None:
        """Raise if a particle's state is not finite or MuJoCo reset it since ``started``;
        with ``drop_diverged``, drop it instead: stalled, at rest, at its pose before the
        period (``sound``: every simulation's qpos then)."""
        p = self.params
        # a simulation MuJoCo reset (its state blew up) lags the others' clock
        due = p.control_period - 0.5 * p.timestep
        if _all_healthy(self._qpos, self._time, started, due, self.stalled):
            return
        reset = ~self.stalled & (self._time < started + due)
        bad = np.flatnonzero(reset | ~np.isfinite(self._qpos).all(axis=1))
        if sound is None:
            raise SimulationDiverged(
                f"virtual particles {bad[:5].tolist()} diverged at t_p = {self.time:.2f} s"
            )
        log.warning("dropped diverged simulations %s at t_p = %.2f s", bad[:5].tolist(), self.time)
        self._qpos[bad], self._qvel[bad] = sound[bad], 0.0
        self.dropped[bad] = self.stalled[bad] = True


@numba.njit(cache=True)
def _all_healthy(qpos, time, started, due, stalled):  # pragma: no cover - compiled
    """Whether every particle's state is finite and every moving one's clock advanced by
    at least ``due`` s since ``started`` (n,): the check of each period in one pass."""
    for i in range(qpos.shape[0]):
        if not stalled[i] and time[i] < started[i] + due:
            return False
        for j in range(qpos.shape[1]):
            if not np.isfinite(qpos[i, j]):
                return False
    return True


@numba.njit(cache=True)
def _terrain_under(qpos, x0, y0, res, ct_map, ct_of, ct):  # pragma: no cover - compiled
    """C_t of the map cell under each particle (n,) into ``ct`` (cells floored from the
    origin x0, y0 at ``res``, clipped to the map); whether any differs from ``ct_of``.
    One pass: it runs every period."""
    ny, nx = ct_map.shape
    changed = False
    for i in range(qpos.shape[0]):
        ix = min(max(int(np.floor((qpos[i, 0] - x0) / res)), 0), nx - 1)
        iy = min(max(int(np.floor((qpos[i, 1] - y0) / res)), 0), ny - 1)
        ct[i] = ct_map[iy, ix]
        changed |= ct[i] != ct_of[i]  # a NaN (a forced rewrite) differs too
    return changed


def _ground_contact(ct: float) -> mud.GroundContact:
    return mud.FLOOR if ct >= 1.0 else mud.contact_for(max(ct, mud.CT_MIN))


def _under_footprint(grid: Grid, qpos: np.ndarray) -> np.ndarray:
    """Cells (ny, nx) bool whose raised block would overlap the ROSbot at ``qpos``.

    A raised cell's block and its slope fill the square of half side one cell about the
    cell's centre (:func:`_vertex_heights`); it overlaps the robot's footprint rectangle
    unless one of the four axes of the two separates them.
    """
    half_u, half_v = rosbot.FOOTPRINT_HALF
    yaw = float(rosbot.yaw_of(qpos[3:7]))
    c, s = abs(np.cos(yaw)), abs(np.sin(yaw))
    r = grid.res
    out = np.zeros(grid.shape, dtype=bool)
    reach = int(np.ceil(rosbot.RADIUS / r)) + 2  # cells about the robot's own that can touch
    centre = grid.world_to_cell(qpos[:2])
    lo = np.clip(centre - reach, 0, grid.shape)
    hi = np.clip(centre + reach + 1, 0, grid.shape)
    cells = np.stack(np.mgrid[lo[0] : hi[0], lo[1] : hi[1]], axis=-1)
    dx, dy = np.moveaxis(grid.cell_to_world(cells) - qpos[:2], -1, 0)
    u, v = dx * np.cos(yaw) + dy * np.sin(yaw), -dx * np.sin(yaw) + dy * np.cos(yaw)
    out[lo[0] : hi[0], lo[1] : hi[1]] = (
        (np.abs(dx) <= r + half_u * c + half_v * s)
        & (np.abs(dy) <= r + half_u * s + half_v * c)
        & (np.abs(u) <= half_u + r * (c + s))
        & (np.abs(v) <= half_v + r * (c + s))
    )
    return out


def _vertex_heights(occupied: np.ndarray) -> np.ndarray:
    """Heightfield elevations (2ny+1, 2nx+1) in [0, 1] that raise every occupied cell.

    Vertices sit on cell centres, edges and corners; each takes the highest cell
    it touches, so an occupied cell is a flat-topped block whose sides slope down
    within half a cell of its outline.

    The 3 × 3 maximum filter of :func:`_vertex_heights_reference` as four slices of
    ORs (tested equal), at a fifth of its cost: the belief changes with every camera
    frame.
    """
    ny, nx = occupied.shape
    padded = np.zeros((ny + 2, nx + 2), dtype=bool)
    padded[1:-1, 1:-1] = occupied
    columns = padded[:, :-1] | padded[:, 1:]  # either cell beside a vertical grid line
    up = np.zeros((2 * ny + 1, 2 * nx + 1))
    up[1::2, 1::2] = occupied  # cell centres
    up[1::2, 0::2] = columns[1:-1]  # midpoints of vertical edges
    up[0::2, 1::2] = padded[:-1, 1:-1] | padded[1:, 1:-1]  # midpoints of horizontal edges
    up[0::2, 0::2] = columns[:-1] | columns[1:]  # corners: any of the four cells
    return up


def _vertex_heights_reference(occupied: np.ndarray) -> np.ndarray:
    """:func:`_vertex_heights` as a 3 × 3 maximum filter over the vertex grid."""
    ny, nx = occupied.shape
    up = np.zeros((2 * ny + 1, 2 * nx + 1))
    up[1::2, 1::2] = occupied
    return ndimage.maximum_filter(up, size=3, mode="constant")


def _belief_model(info: ScenarioInfo, grid: Grid, params: ParticleParams) -> mujoco.MjModel:
    """The UGV alone on the arena's floor and walls, with an empty obstacle heightfield."""
    x0, x1, y0, y1 = info.bounds
    arena = ScenarioInfo(name="belief", bounds=info.bounds, start=info.start, goal=info.goal)
    spec = mujoco.MjSpec()
    spec.modelname = "belief"
    compose.set_options(spec)
    spec.option.timestep = params.timestep
    spec.option.integrator = INTEGRATORS[params.integrator]
    compose.add_assets(spec)
    floor = spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.1],
        pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1), 0],
    )
    compose.style_floor(floor)
    compose.add_walls(spec, arena)
    ny, nx = grid.shape
    half = (0.5 * nx * grid.res, 0.5 * ny * grid.res)
    spec.add_hfield(
        name="belief_obstacles",
        nrow=2 * ny + 1,
        ncol=2 * nx + 1,
        size=[half[0], half[1], OBSTACLE_HEIGHT, 0.01],
        userdata=np.zeros((2 * ny + 1) * (2 * nx + 1)).tolist(),
    )
    belief = spec.worldbody.add_geom(
        name="belief_obstacles",
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname="belief_obstacles",
        pos=[grid.origin[0] + half[0], grid.origin[1] + half[1], -SUNK],
    )
    compose.style_obstacle(belief)
    compose.attach_rosbot(spec, arena, lift=0.0)  # reseed() puts it where the UGV is
    for w in WHEELS:
        spec.joint(f"rosbot/wheel_{w}_joint").armature = params.wheel_armature
    return spec.compile()
