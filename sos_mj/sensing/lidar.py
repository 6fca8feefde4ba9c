"""The UGV's planar LiDAR, cast with MuJoCo's ray queries.

The scan plane is the horizontal plane through the LiDAR site: beams keep the
site's yaw but not its roll and pitch, since the map is 2-D and the ROSbot
tilts by well under a degree on flat ground. Rays see only geom group
``OBSTACLE`` (:mod:`sos_mj.sim.groups`), so the floor, mud, water, the UAV and
the robot itself never return.

:class:`Lidar` scans one MjData with ``mujoco.mj_multiRay``; :class:`BatchLidar`
scans many simulations of one model at once with ``mujoco.batch.Batch.ray``
(the UAV's virtual particles). Both place the sensor from the robot's free
joint in ``qpos``, so a scan matches the pose that ``World.ugv_pose`` reports
rather than the kinematics of the last physics substep.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
from mujoco import batch as mjbatch

from sos_mj.sensing.terrain import LIDAR_GROUPS, group_mask

SITE = "rosbot/lidar"


@dataclasses.dataclass(frozen=True)
class LidarParams:
    """LiDAR settings.

    beams: beams per revolution (360: one per degree), evenly spaced from the
    sensor's forward axis counter-clockwise. max_range: m (2.0; the paper's
    simulation gives the UAV 50 % more, so R_a = 3.0 m). rate: scans per second
    of simulated time (10 Hz, the control rate). noise_std: m, standard
    deviation of Gaussian noise added to ranges of beams that hit (0: exact).
    """

    beams: int = 360
    max_range: float = 2.0
    rate: float = 10.0
    noise_std: float = 0.0

    def __post_init__(self) -> None:
        if self.beams < 1 or not self.max_range > 0 or not self.rate > 0 or self.noise_std < 0:
            raise ValueError("need beams >= 1, max_range > 0, rate > 0 and noise_std >= 0")

    @property
    def period(self) -> float:
        """s between scans."""
        return 1.0 / self.rate

    def local_angles(self) -> np.ndarray:
        """Beam angles (beams,) rad in the sensor frame, 0 along its x axis."""
        return 2.0 * np.pi * np.arange(self.beams) / self.beams


@dataclasses.dataclass(frozen=True, eq=False)
class Scan:
    """One scan. origin: (3,) m, world position of the sensor. angles: (n,) rad,
    world-frame beam directions in [-π, π). ranges: (n,) m, ``max_range`` where
    ``hit`` (n,) bool is False."""

    origin: np.ndarray
    angles: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class ScanBatch:
    """Scans of n simulations: origin (n, 3) m; angles, ranges (n, beams); hit (n, beams)."""

    origin: np.ndarray
    angles: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray

    def __getitem__(self, i: int) -> Scan:
        return Scan(self.origin[i], self.angles[i], self.ranges[i], self.hit[i])


class _Mount:
    """Where the LiDAR site sits on the robot's free-floating root body.

    The site must be rigidly attached to the root (no joint in between), so its
    pose is the root pose from ``qpos`` composed with a constant offset.
    """

    def __init__(self, model: mujoco.MjModel, site: str) -> None:
        sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
        if sid < 0:
            raise ValueError(f"the model has no site '{site}'")
        self.body = int(model.site_bodyid[sid])
        root = self.body
        while model.body_jntnum[root] == 0 and model.body_parentid[root] != 0:
            root = int(model.body_parentid[root])
        jnt = int(model.body_jntadr[root])
        if model.body_jntnum[root] != 1 or model.jnt_type[jnt] != mujoco.mjtJoint.mjJNT_FREE:
            raise ValueError(f"site '{site}' must ride rigidly on a body with one free joint")
        self.qadr = int(model.jnt_qposadr[jnt])
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        rot_root = data.xmat[root].reshape(3, 3)
        self.offset = rot_root.T @ (data.site_xpos[sid] - data.xpos[root])  # (3,) m, root frame
        self.rot = rot_root.T @ data.site_xmat[sid].reshape(3, 3)  # site axes in the root frame

    def poses(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sensor positions (n, 3) m and yaws (n,) rad from qpos rows (n, nq)."""
        q = qpos[:, self.qadr : self.qadr + 7]
        rot = _quat_to_mat(q[:, 3:7])  # (n, 3, 3)
        origin = q[:, :3] + rot @ self.offset
        x_axis = rot @ self.rot[:, 0]
        return origin, np.arctan2(x_axis[:, 1], x_axis[:, 0])


class _LidarBase:
    """What a single and a batched LiDAR share: parameters, mount, beam angles, group mask."""

    def __init__(
        self,
        model: mujoco.MjModel,
        params: LidarParams = LidarParams(),
        rng: np.random.Generator | None = None,
        site: str = SITE,
    ) -> None:
        if params.noise_std > 0 and rng is None:
            raise ValueError("a noisy LiDAR needs an explicit np.random.Generator")
        self.model, self.params, self.rng = model, params, rng
        self._mount = _Mount(model, site)
        self._local = params.local_angles()
        self._mask = group_mask(LIDAR_GROUPS)


class Lidar(_LidarBase):
    """Planar LiDAR on ``site`` of ``model``, scanning one MjData.

    rng: required when ``params.noise_std > 0``; the same seed gives the same noise.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._geomid = np.zeros(self.params.beams, dtype=np.int32)
        self._dist = np.zeros(self.params.beams)

    def scan(self, data: mujoco.MjData) -> Scan:
        """Scan the world in ``data``, whose geom poses must be current (mj_step, mj_forward)."""
        origin, yaw = self._mount.poses(data.qpos[None, :])
        angles = _wrap(yaw[0] + self._local)
        vec = _directions(angles)
        mujoco.mj_multiRay(
            self.model,
            data,
            origin[0],
            vec.ravel(),
            self._mask,
            1,
            self._mount.body,
            self._geomid,
            self._dist,
            None,
            self.params.beams,
            self.params.max_range,
        )
        ranges, hit = _finish(self._dist, self.params, self.rng)
        return Scan(origin=origin[0], angles=angles, ranges=ranges, hit=hit)


class BatchLidar(_LidarBase):
    """The same LiDAR for every simulation of a ``mujoco.batch.Batch`` of one model."""

    def scan(self, batch: mjbatch.Batch, ids: np.ndarray | None = None) -> ScanBatch:
        """Scan simulations ``ids`` (sorted; None: all) from their current state rows."""
        qpos = batch.bind("qpos")
        qpos = qpos if ids is None else qpos[np.asarray(ids)]
        origin, yaw = self._mount.poses(qpos)
        angles = _wrap(yaw[:, None] + self._local)
        vec = _directions(angles)
        pnt = np.broadcast_to(origin[:, None, :], vec.shape)
        dist, _ = batch.ray(
            pnt, vec, geomgroup=self._mask, flg_static=True, bodyexclude=self._mount.body, ids=ids
        )
        ranges, hit = _finish(dist, self.params, self.rng)
        return ScanBatch(origin=origin, angles=angles, ranges=ranges, hit=hit)


def _finish(
    dist: np.ndarray, params: LidarParams, rng: np.random.Generator | None
) -> tuple[np.ndarray, np.ndarray]:
    """Ranges and hit flags from ray distances (-1: no hit); noise on hits only."""
    # Batch.ray has no cutoff, so hits past the range are dropped here.
    hit = (dist >= 0.0) & (dist <= params.max_range)
    ranges = np.where(hit, dist, params.max_range)
    if params.noise_std > 0:
        noisy = ranges + rng.normal(0.0, params.noise_std, ranges.shape)
        ranges = np.where(hit, np.clip(noisy, 0.0, params.max_range), ranges)
    return ranges, hit


def _directions(angles: np.ndarray) -> np.ndarray:
    """Horizontal unit vectors (..., 3) for angles (...) rad."""
    return np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=-1)


def _wrap(angles: np.ndarray) -> np.ndarray:
    return (angles + np.pi) % (2.0 * np.pi) - np.pi


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of unit quaternions (n, 4) [w, x, y, z]."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )
