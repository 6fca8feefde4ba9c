"""Mission overlays drawn into a MuJoCo scene: decor geoms appended to ``mjvScene.geoms``.

:meth:`OverlayDrawer.draw` adds, in this order of priority, the robots' marks
(in a top-down view a halo scaled to the view under each robot, and the UAV
camera's footprint), the rendezvous point x_r and the checkpoint x_c as rings,
the UGV's route and waypoints, A* and MPPI waypoints, the predicted UGV
trajectory, the particles (coloured by cluster) and the UAV's known map as
translucent tiles in map colours (distinct from the world's brown mud and blue
water). All of it lies flat near the ground, below the robots' tops. Geoms that
would pass ``scene.maxgeom`` are dropped (counted, never raised), so raise the
renderer's ``max_geom`` for busy scenes. A known map becomes few boxes:
:func:`merge_cells` joins cells of a class into rectangles, and the boxes are
cached while the map does not change. The robots are found through their body
names (``rosbot/base``, ``crazyflie/body``), whatever their geoms.

Drawing only writes the scene; the simulation never sees it.
"""

from __future__ import annotations

import dataclasses
import hashlib

import mujoco
import numpy as np

from sos_mj.mission.video_frame import OverlayFrame
from sos_mj.planning.grid import GridSpec

# Terrain codes of mapping.grid.Terrain (FREE, OBSTACLE, MUD, WATER) → tile colour of the
# UAV's known map: map colours, unlike the world's own brown mud and blue water
TILE_RGB = {0: (0.55, 0.9, 0.55), 1: (0.85, 0.15, 0.55), 2: (1.0, 0.62, 0.0), 3: (0.0, 0.9, 0.95)}
# cluster label → particle colour (label -1: grey)
CLUSTER_RGB = (
    (0.12, 0.47, 0.71),
    (1.0, 0.5, 0.05),
    (0.17, 0.63, 0.17),
    (0.84, 0.15, 0.16),
    (0.58, 0.4, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.74, 0.74, 0.13),
)
# overlay colours (rgb), shared with the legend
UGV_RGB = (1.0, 0.3, 0.1)
UAV_RGB = (0.2, 0.95, 1.0)
FOOTPRINT_RGB = (0.2, 0.95, 1.0)
ROUTE_RGB = (1.0, 0.85, 0.1)
WAYPOINT_RGB = (1.0, 0.55, 0.0)
ASTAR_RGB = (0.1, 0.8, 0.95)
MPPI_RGB = (0.2, 0.95, 0.3)
PREDICTED_RGB = (0.9, 0.2, 0.9)
RENDEZVOUS_RGB = (0.1, 0.9, 0.2)
CHECKPOINT_RGB = (0.95, 0.1, 0.1)

UGV_BODY, UAV_BODY, DOWNCAM = "rosbot/base", "crazyflie/body", "crazyflie/downcam"


@dataclasses.dataclass(frozen=True)
class OverlayStyle:
    """Sizes (m, lines in px) and heights of the overlay geoms.

    Everything lies flat near the ground, below the robots' tops, so no overlay
    hides a robot from above or from the chase camera.
    """

    z: float = 0.02  # m, height of lines and markers above the ground
    tile_z: float = 0.012  # m, height of the known-map tiles (above the 2 mm mud slabs)
    tile_half_height: float = 0.0005  # m: paper-thin, so seams do not show in perspective
    line_px: float = 3.0  # px, width of polylines
    particle_radius: float = 0.04  # m, half side of the flat square particles (a few
    # triangles each, where a sphere has hundreds; a software rasteriser feels the difference)
    waypoint_radius: float = 0.07  # m, flat discs
    marker_radius: float = 0.3  # m, x_r and x_c rings
    tile_alpha: float = 0.35
    max_segments: int = 200  # longer polylines are subsampled
    halo_px: float = 13.0  # px, least radius of a robot's halo in a top-down view
    ring_segments: int = 36  # segments of a circle


@dataclasses.dataclass(frozen=True)
class UgvView:
    """What the UGV agent shows: its route polyline (k, 2) m and waypoints (m, 2) m."""

    route: np.ndarray | None = None
    waypoints: np.ndarray | None = None


@dataclasses.dataclass(frozen=True)
class RobotMarks:
    """Where the robots are, for their markers.

    ugv: (x, y, z, yaw) of body ``rosbot/base``; uav: (x, y, z) of body
    ``crazyflie/body`` or None; footprint: m, radius on the ground of the UAV
    camera's footprint (0 while the UAV sits on the UGV).
    """

    ugv: np.ndarray
    uav: np.ndarray | None = None
    footprint: float = 0.0


_FLOOR_AND_TERRAIN = np.array([1, 0, 0, 0, 1, 0], dtype=np.uint8)  # groups FLOOR, TERRAIN


def robot_marks(model, data, min_height: float = 0.5) -> RobotMarks | None:
    """The robots' marks, found through their body names (None without a UGV).

    The footprint is the downward camera's disc (``sensing.camera``): R_a at the
    working altitude, shrinking with the camera's height over the ground below it
    (cast straight down onto the floor and terrain); 0 below ``min_height``.
    """
    from sos_mj.sensing.camera import CameraParams

    ugv_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, UGV_BODY)
    if ugv_id < 0:
        return None
    xmat = data.xmat[ugv_id].reshape(3, 3)
    ugv = np.array([*data.xpos[ugv_id], np.arctan2(xmat[1, 0], xmat[0, 0])])
    uav_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, UAV_BODY)
    if uav_id < 0:
        return RobotMarks(ugv)
    uav = np.array(data.xpos[uav_id])
    footprint = 0.0
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, DOWNCAM)
    if cam >= 0:
        params = CameraParams()
        origin = np.array(data.cam_xpos[cam], dtype=float)
        geomid = np.array([-1], dtype=np.int32)
        height = mujoco.mj_ray(
            model, data, origin, np.array([0.0, 0.0, -1.0]), _FLOOR_AND_TERRAIN, 1, -1, geomid
        )
        if height >= min_height:
            mount_z = float(model.cam_pos[cam][2])
            footprint = params.radius * min(1.0, height / (params.altitude + mount_z))
    return RobotMarks(ugv, uav, footprint)


class OverlayDrawer:
    """Adds a mission's overlays to a scene; keeps the known-map boxes between frames."""

    def __init__(self, style: OverlayStyle = OverlayStyle()):
        self.style = style
        self.dropped = 0  # geoms left out for want of scene.maxgeom
        self._tile_key: bytes | None = None
        self._tiles: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # size, pos, rgba

    def draw(
        self,
        scene,
        ugv: UgvView | None,
        frame: OverlayFrame | None,
        marks: RobotMarks | None = None,
        metres_per_px: float | None = None,
    ) -> None:
        """Append the overlay geoms of ``ugv`` and ``frame`` to ``scene``.

        With ``marks``, the UAV camera's footprint is outlined; with
        ``metres_per_px`` too (a top-down view), each robot gets a halo of at
        least ``style.halo_px`` px so that it reads at any arena size.
        """
        s = self.style
        f = frame or OverlayFrame()
        if marks is not None and metres_per_px is not None:
            self._halos(scene, marks, metres_per_px)
        if marks is not None and marks.uav is not None and marks.footprint > 0:
            ground = marks.ugv[2] - 0.03
            self._ring(scene, marks.uav[:2], marks.footprint, ground, (*FOOTPRINT_RGB, 0.9), 2.0)
        self._ring(scene, f.rendezvous, s.marker_radius, s.z, (*RENDEZVOUS_RGB, 1.0), 3.0)
        self._ring(scene, f.checkpoint, s.marker_radius, s.z, (*CHECKPOINT_RGB, 1.0), 3.0)
        if ugv is not None:
            self._polyline(scene, ugv.route, (*ROUTE_RGB, 1.0))
            self._points(scene, ugv.waypoints, s.waypoint_radius, (*WAYPOINT_RGB, 1.0))
        self._polyline(scene, f.astar, (*ASTAR_RGB, 1.0))
        self._points(scene, f.astar, s.waypoint_radius, (*ASTAR_RGB, 1.0))
        self._polyline(scene, f.mppi, (*MPPI_RGB, 1.0))
        self._points(scene, f.mppi, s.waypoint_radius, (*MPPI_RGB, 1.0))
        self._polyline(scene, f.predicted, (*PREDICTED_RGB, 1.0))
        self._particles(scene, f.particles, f.clusters)
        if f.known_map is not None and f.map_spec is not None:
            self._known_map(scene, f.known_map, f.map_spec)

    # ------------------------------------------------------------------ pieces

    def _next(self, scene):
        if scene.ngeom >= scene.maxgeom:
            self.dropped += 1
            return None
        geom = scene.geoms[scene.ngeom]
        scene.ngeom += 1
        return geom

    def _many(self, scene, kind, size, xy, z: float, rgba) -> None:
        """One geom of ``kind`` and ``size`` (3,) at each point (n, 2), rgba (4,) or (n, 4)."""
        pts = np.empty((len(xy), 3))
        pts[:, :2], pts[:, 2] = xy, z
        size = np.asarray(size, dtype=float)
        colours = np.broadcast_to(np.asarray(rgba, dtype=np.float32), (len(xy), 4))
        for pos, colour in zip(pts, colours, strict=True):
            geom = self._next(scene)
            if geom is None:
                return
            _init(geom, kind, size, pos, colour)

    def _halos(self, scene, marks: RobotMarks, metres_per_px: float) -> None:
        """A translucent disc, an outline and a heading tick under the UGV; a ring under the UAV."""
        s = self.style
        radius = max(0.25, s.halo_px * metres_per_px)
        x, y, z, yaw = marks.ugv
        base = z - 0.03  # below the body, so the robot draws over its halo
        self._many(scene, _CYLINDER, (radius, 0.002, 0.0), [(x, y)], base, (*UGV_RGB, 0.35))
        self._ring(scene, (x, y), radius, base + 0.003, (*UGV_RGB, 1.0), 2.5)
        tip = np.array([x + 1.6 * radius * np.cos(yaw), y + 1.6 * radius * np.sin(yaw)])
        self._polyline(scene, np.array([[x, y], tip]), (*UGV_RGB, 1.0), base + 0.004, 3.0)
        if marks.uav is not None:
            ux, uy, uz = marks.uav
            r = 0.8 * radius
            self._ring(scene, (ux, uy), r, uz - 0.05, (*UAV_RGB, 1.0), 2.5)
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):  # reticle ticks, clear of the centre
                tick = np.array(
                    [[ux + 0.55 * r * dx, uy + 0.55 * r * dy], [ux + r * dx, uy + r * dy]]
                )
                self._polyline(scene, tick, (*UAV_RGB, 1.0), uz - 0.05, 1.5)

    def _ring(self, scene, xy, radius: float, z: float, rgba, px: float) -> None:
        """A circle of ``radius`` m at height ``z`` drawn as a closed polyline."""
        if xy is None:
            return
        angle = np.linspace(0.0, 2 * np.pi, self.style.ring_segments + 1)
        cx, cy = np.reshape(xy, 2)
        pts = np.stack([cx + radius * np.cos(angle), cy + radius * np.sin(angle)], 1)
        self._polyline(scene, pts, rgba, z, px)

    def _points(self, scene, xy, radius: float, rgba) -> None:
        if xy is not None:
            xy = np.asarray(xy, dtype=float).reshape(-1, 2)
            self._many(scene, _CYLINDER, (radius, 0.004, 0.0), xy, self.style.z, rgba)

    def _polyline(self, scene, xy, rgba, z: float | None = None, px: float | None = None) -> None:
        if xy is None or len(xy) < 2:
            return
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if len(xy) - 1 > self.style.max_segments:
            keep = np.linspace(0, len(xy) - 1, self.style.max_segments + 1).round().astype(int)
            xy = xy[keep]
        zs = np.full((len(xy), 1), self.style.z if z is None else z)
        pts = np.hstack([xy, zs])
        rgba = np.asarray(rgba, dtype=np.float32)
        width = self.style.line_px if px is None else px
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            geom = self._next(scene)
            if geom is None:
                return
            _init(geom, _LINE, _ONES, _ZERO, rgba)
            mujoco.mjv_connector(geom, _LINE, width, a, b)

    def _particles(self, scene, xy, labels) -> None:
        if xy is None:
            return
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        labels = np.full(len(xy), -1) if labels is None else np.asarray(labels).reshape(-1)
        palette = np.array([(*rgb, 1.0) for rgb in CLUSTER_RGB], dtype=np.float32)
        colours = palette[labels % len(palette)]
        colours[labels < 0] = (0.6, 0.6, 0.6, 1.0)
        half = self.style.particle_radius
        self._many(scene, _BOX, (half, half, 0.01), xy, self.style.z, colours)

    def _known_map(self, scene, classes: np.ndarray, spec: GridSpec) -> None:
        key = hashlib.blake2b(classes.tobytes(), digest_size=16).digest() + repr(spec).encode()
        if key != self._tile_key:
            z, thin = self.style.tile_z, self.style.tile_half_height
            self._tiles = [
                (np.array([*half, thin]), np.array([*centre, z]), np.asarray(rgba, np.float32))
                for centre, half, rgba in map_tiles(classes, spec, self.style.tile_alpha)
            ]
            self._tile_key = key
        for size, pos, rgba in self._tiles:
            geom = self._next(scene)
            if geom is None:
                return
            _init(geom, _BOX, size, pos, rgba)


_BOX = int(mujoco.mjtGeom.mjGEOM_BOX)
_CYLINDER, _LINE = int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_LINE)
_DECOR = int(mujoco.mjtCatBit.mjCAT_DECOR)
_EYE, _ONES, _ZERO = np.eye(3).ravel(), np.ones(3), np.zeros(3)


def _init(geom, kind: int, size: np.ndarray, pos: np.ndarray, rgba: np.ndarray) -> None:
    """Fill a scene geom: size (3,) and pos (3,) float64, rgba (4,) float32, no rotation."""
    mujoco.mjv_initGeom(geom, kind, size, pos, _EYE, rgba)
    geom.category = _DECOR


def map_tiles(
    classes: np.ndarray, spec: GridSpec, alpha: float = 0.35
) -> list[tuple[np.ndarray, np.ndarray, tuple]]:
    """Boxes covering a class map: (centre (2,) m, half size (2,) m, rgba) per rectangle.

    classes: (ny, nx) int terrain codes on ``spec`` (-1 unknown, left out).
    """
    tiles = []
    x0, y0 = spec.origin
    for code, rgb in TILE_RGB.items():
        for iy0, iy1, ix0, ix1 in merge_cells(classes == code):
            lo = np.array([x0 + ix0 * spec.res, y0 + iy0 * spec.res])
            hi = np.array([x0 + ix1 * spec.res, y0 + iy1 * spec.res])
            tiles.append((0.5 * (lo + hi), 0.5 * (hi - lo), (*rgb, alpha)))
    return tiles


def merge_cells(mask: np.ndarray) -> np.ndarray:
    """Rectangles (k, 4) int ``[iy0, iy1, ix0, ix1)`` that tile the True cells of ``mask``.

    Each row's runs of True cells are joined with the rectangle above when
    they span exactly the same columns, so a blob becomes a few boxes rather
    than one per cell. The rectangles are disjoint and cover ``mask`` exactly.
    """
    mask = np.asarray(mask, dtype=bool)
    done: list[tuple[int, int, int, int]] = []
    open_: dict[tuple[int, int], int] = {}  # (ix0, ix1) → first row
    for iy, row in enumerate(mask):
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
        runs = set(zip(edges[0::2].tolist(), edges[1::2].tolist(), strict=True))
        for span in [s for s in open_ if s not in runs]:
            done.append((open_.pop(span), iy, *span))
        for span in runs:
            open_.setdefault(span, iy)
    done.extend((iy0, len(mask), *span) for span, iy0 in open_.items())
    return np.array(sorted(done), dtype=int).reshape(-1, 4)
