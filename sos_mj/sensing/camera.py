"""The UAV's downward camera: which terrain class lies where on the ground below it.

Footprint. The camera is square (``pixels`` × ``pixels``) and looks straight
down along the UAV's body -z axis. Its field of view is set on the model
(``cam_fovy``) so that at the working ``altitude`` the circle inscribed in the
image at ground level has radius R_a (``radius``, 3.0 m by default: 1.5 × the
UGV's 2.0 m LiDAR range, the paper's ratio):

    fovy = 2 · atan(R_a / h),   h = altitude + the camera's height on the body

which is 90.1° at the default 3.0 m altitude. Only ground points within R_a of
the nadir (the point below the camera) are reported, so the footprint is the
disc of radius R_a whatever the UAV's tilt. 3.0 m rather than a lower flight
keeps the view narrow: at 90° the ground sampling distance varies by 2× across
the disc (5× at 127°, the view 1.5 m would need), and 0.6 m obstacles hide
less of the ground behind them. On a plane above the ground (an obstacle's
top) the inscribed circle is smaller, :meth:`DownCamera.radius_at`: 2.4 m at
0.6 m.

Classification. Each pixel's line of sight ends on a geom of the world (the
robots' geom groups are hidden); the pixel reports the xy of that 3-D point
and the class of the geom: OBSTACLE for geoms in group ``OBSTACLE``, MUD (with
its C_t) and WATER by the scenario's names, FREE for the floor. Water wins
over mud: a mud sample that lies inside a water footprint (a pool within a mud
patch, whose slabs the ray or the renderer meets in either order) is WATER, as
in the ground truth and for the world's hazard check. An obstacle
pixel counts only where the surface faces up (the top of a box or cylinder):
the side walls project onto the footprint's outline, and the floor they hide
is simply not seen, so keeping them would paint obstacle onto the cells just
outside it. Samples on an obstacle's rim where the floor behind it is hidden
are flagged (``GroundView.edge``), so a consumer can tell that the ground
beyond them is unseen rather than free or obstacle.

Backends. ``render`` (the default) draws segmentation and depth images with
``mujoco.Renderer`` on EGL (set ``MUJOCO_GL=egl`` before importing mujoco).
``ray`` casts the same pixel rays with ``mujoco.mj_multiRay`` and needs no GL;
it drops hits nearer than the renderer's near clipping plane, so the two agree
up to rasterisation at geom edges.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from typing import Literal

import mujoco
import numpy as np

from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sensing.geometry import surface_normals
from sos_mj.sensing.lidar import LidarParams
from sos_mj.sensing.terrain import CAMERA_GROUPS, UNSEEN, GeomClasses, Terrain, group_mask

log = logging.getLogger(__name__)

CAMERA = "crazyflie/downcam"
Backend = Literal["render", "ray"]
BACKENDS: tuple[str, ...] = ("render", "ray")

# Camera axes in the body frame that look straight down with the image's top
# towards the body's +x: x_cam = -y_body, y_cam = +x_body, z_cam = +z_body.
_DOWN_QUAT = np.array([math.sqrt(0.5), 0.0, 0.0, -math.sqrt(0.5)])
# A plain int: numpy compares arrays with the pybind enum object element by element, slowly.
_OBJ_GEOM = int(mujoco.mjtObj.mjOBJ_GEOM)


class RenderUnavailable(RuntimeError):
    """Offscreen rendering cannot start here; the message is one line for the user."""


@dataclasses.dataclass(frozen=True)
class CameraParams:
    """Downward camera settings.

    radius: R_a, m, footprint radius at ground level (1.5 × the LiDAR's
    default range = 3.0 m). altitude: m, working height of the UAV body above
    the ground (3.0). pixels: side of the square image (192: about 3 cm per
    pixel at the nadir, 10 samples per 0.1 m cell). rate: frames per second of
    simulated time (2 Hz: the footprint moves 0.75 m between frames at the
    UAV's 1.5 m/s top speed). min_up: smallest upward component of an
    obstacle's surface normal for a pixel to count (0.1: everything but
    near-vertical sides). occlusion_step: m, a depth step between neighbouring
    pixels larger than this marks an occluding edge (0.1: a sixth of the 0.6 m
    obstacles, far above the millimetres of mud and water slabs and the few
    centimetres between pixels down a wall facing the camera).
    """

    radius: float = 1.5 * LidarParams().max_range
    altitude: float = 3.0
    pixels: int = 192
    rate: float = 2.0
    min_up: float = 0.1
    occlusion_step: float = 0.1

    def __post_init__(self) -> None:
        if not (self.radius > 0 and self.altitude > 0 and self.pixels >= 2 and self.rate > 0):
            raise ValueError("need radius > 0, altitude > 0, pixels >= 2 and rate > 0")

    @property
    def period(self) -> float:
        """s between frames."""
        return 1.0 / self.rate

    def fovy(self, mount_z: float = 0.0) -> float:
        """Field of view (vertical = horizontal), deg, of a camera ``mount_z`` m above the body."""
        height = self.altitude + mount_z
        if height <= 0:
            raise ValueError(f"the camera would be {height:g} m above the ground at the altitude")
        return math.degrees(2.0 * math.atan(self.radius / height))


@dataclasses.dataclass(frozen=True, eq=False)
class GroundView:
    """One frame. points: (k, 2) m, world xy of the ground samples. classes:
    (k,) int8 :class:`Terrain` codes. ct: (k,) C_t (1.0 off mud). nadir: (2,) m,
    world xy below the camera; every point lies within R_a of it. edge: (k,)
    bool, samples on an occluding edge (an obstacle's rim with the floor far
    below behind it): the ground just beyond them, away from the nadir, is
    hidden in this frame, so they say nothing about it."""

    points: np.ndarray
    classes: np.ndarray
    ct: np.ndarray
    nadir: np.ndarray
    edge: np.ndarray


class DownCamera:
    """The downward camera of a compiled world, for one MjData at a time.

    Construction writes the field of view (and, if the model's camera does not
    look down, a downward orientation) into ``model``'s camera ``camera``.
    backend: ``render`` or ``ray`` (module docstring); ``render`` raises
    :class:`RenderUnavailable` where EGL cannot start.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        info: ScenarioInfo,
        params: CameraParams = CameraParams(),
        backend: Backend = "render",
        camera: str = CAMERA,
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"unknown camera backend {backend!r}: use {' or '.join(BACKENDS)}")
        self.model, self.params, self.backend = model, params, backend
        self.cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.cam < 0:
            raise ValueError(f"the model has no camera '{camera}'")
        _point_down(model, self.cam)
        self.mount_z = float(model.cam_pos[self.cam][2])  # m, camera above the body origin
        model.cam_fovy[self.cam] = params.fovy(self.mount_z)
        self.lookup = GeomClasses.build(model, info)
        self._water = info  # water footprints win over the mud slabs they lie in
        self._rays = _pixel_rays(params.pixels, model.cam_fovy[self.cam])
        self._mask = group_mask(CAMERA_GROUPS)
        self._near = float(model.vis.map.znear * model.stat.extent)
        self._renderer = _make_renderer(model, params.pixels) if backend == "render" else None
        self._option = _scene_option()
        n = self._rays.shape[0]
        self._geomid = np.zeros(n, dtype=np.int32)
        self._dist = np.zeros(n)

    def radius_at(self, height: float) -> float:
        """Radius (m) of the circle inscribed in the image on a plane ``height`` m above the
        ground, at the working altitude: R_a on the ground, less on obstacle tops."""
        camera_height = self.params.altitude + self.mount_z
        return self.params.radius * (camera_height - height) / camera_height

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __enter__(self) -> DownCamera:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def capture(self, data: mujoco.MjData) -> GroundView:
        """Classify the ground the camera sees in ``data`` (geom poses must be current).

        Refreshes ``data``'s camera and light poses (``mj_camlight``) and nothing else.
        """
        # Camera poses follow the model's camera fields, which construction may have changed.
        mujoco.mj_camlight(self.model, data)
        origin = data.cam_xpos[self.cam].copy()
        # (n, 3) world rays, each of unit length along the optical axis
        dirs = self._rays @ data.cam_xmat[self.cam].reshape(3, 3).T
        if self._renderer is not None:
            geom, depth = self._render(data)
        else:
            geom, depth = self._cast(data, origin, dirs)
        return self._classify(data, origin, dirs, geom, depth)

    # -------------------------------------------------------------- backends

    def _render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        r = self._renderer
        r.update_scene(data, camera=self.cam, scene_option=self._option)
        r.enable_segmentation_rendering()
        seg = r.render()
        r.enable_depth_rendering()
        depth = r.render().astype(float).ravel()
        geom = np.where(seg[..., 1] == _OBJ_GEOM, seg[..., 0], -1).ravel()
        return geom, depth

    def _cast(self, data, origin, dirs) -> tuple[np.ndarray, np.ndarray]:
        mujoco.mj_multiRay(
            self.model,
            data,
            origin,
            dirs.ravel(),
            self._mask,
            1,
            -1,
            self._geomid,
            self._dist,
            None,
            dirs.shape[0],
            np.inf,
        )
        # Match the renderer, which clips everything nearer than its near plane.
        geom = np.where(self._dist >= self._near, self._geomid, -1)
        return geom, self._dist.copy()

    # -------------------------------------------------------------- classification

    def _classify(self, data, origin, dirs, geom, depth) -> GroundView:
        edge = _occluding_edges(geom, depth, self.params)
        seen = geom >= 0
        geom, edge = geom[seen], edge[seen]
        points = origin + depth[seen, None] * dirs[seen]
        classes = self.lookup.classes[geom]
        ct = self.lookup.ct[geom]
        mud = np.flatnonzero(classes == Terrain.MUD)
        if mud.size and self._water.water:
            wet = mud[self._water.water_at(points[mud, :2])]
            classes[wet], ct[wet] = Terrain.WATER, 1.0
        keep = classes != UNSEEN
        obstacle = classes == Terrain.OBSTACLE
        if obstacle.any():
            up = surface_normals(self.model, data, geom[obstacle], points[obstacle])[:, 2]
            keep[np.flatnonzero(obstacle)[up < self.params.min_up]] = False
        nadir = origin[:2]
        # dx² + dy² by columns: the same floats as summing the squared (n, 2) rows, without
        # numpy's reduction over an axis of two, about 15× slower on a frame's 37k rays
        dx, dy = points[:, 0] - nadir[0], points[:, 1] - nadir[1]
        keep &= dx * dx + dy * dy <= self.params.radius**2
        return GroundView(
            points=points[keep, :2],
            classes=classes[keep],
            ct=ct[keep],
            nadir=nadir,
            edge=edge[keep],
        )


def _occluding_edges(geom: np.ndarray, depth: np.ndarray, params: CameraParams) -> np.ndarray:
    """Pixels (n,) bool with an 8-neighbour that sees another geom ``occlusion_step`` m deeper.

    geom: (n,) geom ids, -1 where nothing was hit; depth: (n,) m along the
    optical axis; both row-major over the square image. A deeper neighbour on
    the same geom is the crease down a wall facing the camera, not an
    occlusion. Pixels on the image border compare with neighbours inside it.
    """
    side = params.pixels
    g = geom.reshape(side, side)
    z = np.where(g >= 0, depth.reshape(side, side), np.inf)
    edge = np.zeros(z.shape, dtype=bool)
    step = params.occlusion_step
    whole = slice(None)
    for dy, dx in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1), (1, -1), (-1, 1)]:
        here = tuple(_shifted(d, whole) for d in (dy, dx))
        there = tuple(_shifted(-d, whole) for d in (dy, dx))
        with np.errstate(invalid="ignore"):  # inf - inf where two misses meet
            deeper = z[there] - z[here] > step
        edge[here] |= deeper & (g[there] != g[here])
    return edge.ravel()


def _shifted(d: int, whole: slice) -> slice:
    """The slice of an axis whose elements have a neighbour ``d`` (-1, 0, 1) further on."""
    return whole if d == 0 else (slice(None, -1) if d > 0 else slice(1, None))


def _pixel_rays(pixels: int, fovy_deg: float) -> np.ndarray:
    """Camera-frame rays (pixels², 3) through pixel centres, row-major from the image's top
    left, scaled to unit depth along the optical axis (z = -1)."""
    t = math.tan(math.radians(fovy_deg) / 2.0)
    u = (2.0 * (np.arange(pixels) + 0.5) / pixels - 1.0) * t
    x, y = np.meshgrid(u, -u)  # image rows run down, camera y runs up
    return np.stack([x.ravel(), y.ravel(), -np.ones(x.size)], axis=1)


def _point_down(model: mujoco.MjModel, cam: int) -> None:
    """Give camera ``cam`` a straight-down orientation in its body if it lacks one."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.cam_quat[cam])
    if rot[8] > 0.999:  # camera z along body z: it looks along body -z, down
        return
    log.warning(
        "camera '%s' does not look along its body's -z axis; orienting it downwards",
        model.camera(cam).name,
    )
    model.cam_quat[cam] = _DOWN_QUAT


def _make_renderer(model: mujoco.MjModel, pixels: int) -> mujoco.Renderer:
    try:
        return mujoco.Renderer(model, pixels, pixels)
    except Exception as err:  # GL failures surface as several exception types
        reason = " ".join(str(err).split()) or type(err).__name__
        raise RenderUnavailable(
            f"the camera's render backend needs offscreen OpenGL through EGL (MUJOCO_GL=egl),"
            f" which is unavailable here ({reason}); use --backend ray for the GL-free backend"
        ) from None


def _scene_option() -> mujoco.MjvOption:
    """Show the world's geom groups only: no robots, no sites, no decorations."""
    option = mujoco.MjvOption()
    option.geomgroup[:] = group_mask(CAMERA_GROUPS)
    option.sitegroup[:] = 0
    return option
