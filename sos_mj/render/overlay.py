"""Mission overlays drawn into a MuJoCo scene: decor geoms appended to ``mjvScene.geoms``.

:func:`draw` adds, in this order of priority, the rendezvous point x_r and the
checkpoint x_c, the UGV's route and waypoints, A* and MPPI waypoints, the
predicted UGV trajectory, the particles (coloured by cluster) and the UAV's
known map as translucent tiles. Geoms that would pass ``scene.maxgeom`` are
dropped (counted, never raised), so raise the renderer's ``max_geom`` for busy
scenes. A known map becomes few boxes: :func:`merge_cells` joins cells of a
class into rectangles, and the boxes are cached while the map does not change.

Drawing only writes the scene; the simulation never sees it.
"""

from __future__ import annotations

import dataclasses
import hashlib

import mujoco
import numpy as np

from sos_mj.mission.overlay import OverlayFrame
from sos_mj.planning.grid import GridSpec

# Terrain codes of mapping.grid.Terrain (FREE, OBSTACLE, MUD, WATER) → tile colour
TILE_RGB = {0: (0.55, 0.85, 0.55), 1: (0.15, 0.15, 0.18), 2: (0.85, 0.45, 0.7), 3: (0.2, 0.45, 1.0)}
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


@dataclasses.dataclass(frozen=True)
class OverlayStyle:
    """Sizes (m, lines in px) and heights of the overlay geoms."""

    z: float = 0.06  # m, height of lines and markers above the ground
    tile_z: float = 0.025  # m, height of the known-map tiles (above mud slabs)
    line_px: float = 3.0  # px, width of polylines
    particle_radius: float = 0.05  # m (half side: particles are small cubes, 12 triangles
    # each, where a sphere has hundreds; a software rasteriser feels the difference)
    waypoint_radius: float = 0.09  # m
    marker_radius: float = 0.3  # m, x_r and x_c discs
    tile_alpha: float = 0.35
    max_segments: int = 200  # longer polylines are subsampled


@dataclasses.dataclass(frozen=True)
class UgvView:
    """What the UGV agent shows: its route polyline (k, 2) m and waypoints (m, 2) m."""

    route: np.ndarray | None = None
    waypoints: np.ndarray | None = None


class OverlayDrawer:
    """Adds a mission's overlays to a scene; keeps the known-map boxes between frames."""

    def __init__(self, style: OverlayStyle = OverlayStyle()):
        self.style = style
        self.dropped = 0  # geoms left out for want of scene.maxgeom
        self._tile_key: bytes | None = None
        self._tiles: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # size, pos, rgba

    def draw(self, scene, ugv: UgvView | None, frame: OverlayFrame | None) -> None:
        """Append the overlay geoms of ``ugv`` and ``frame`` to ``scene``."""
        s = self.style
        f = frame or OverlayFrame()
        self._disc(scene, f.rendezvous, (0.1, 0.9, 0.2, 0.6))
        self._disc(scene, f.checkpoint, (0.95, 0.1, 0.1, 0.6))
        if ugv is not None:
            self._polyline(scene, ugv.route, (1.0, 0.85, 0.1, 1.0))
            self._points(scene, ugv.waypoints, s.waypoint_radius, (1.0, 0.55, 0.0, 1.0))
        self._polyline(scene, f.astar, (0.1, 0.8, 0.95, 1.0))
        self._points(scene, f.astar, s.waypoint_radius, (0.1, 0.8, 0.95, 1.0))
        self._polyline(scene, f.mppi, (0.2, 0.95, 0.3, 1.0))
        self._points(scene, f.mppi, s.waypoint_radius, (0.2, 0.95, 0.3, 1.0))
        self._polyline(scene, f.predicted, (0.9, 0.2, 0.9, 1.0))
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

    def _disc(self, scene, xy, rgba) -> None:
        if xy is not None:
            size = (self.style.marker_radius, 0.01, 0.0)
            self._many(scene, _CYLINDER, size, np.reshape(xy, (1, 2)), self.style.z, rgba)

    def _points(self, scene, xy, radius: float, rgba) -> None:
        if xy is not None:
            xy = np.asarray(xy, dtype=float).reshape(-1, 2)
            self._many(scene, _SPHERE, (radius, 0.0, 0.0), xy, self.style.z, rgba)

    def _polyline(self, scene, xy, rgba) -> None:
        if xy is None or len(xy) < 2:
            return
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if len(xy) - 1 > self.style.max_segments:
            keep = np.linspace(0, len(xy) - 1, self.style.max_segments + 1).round().astype(int)
            xy = xy[keep]
        z = np.full((len(xy), 1), self.style.z)
        pts = np.hstack([xy, z])
        rgba = np.asarray(rgba, dtype=np.float32)
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            geom = self._next(scene)
            if geom is None:
                return
            _init(geom, _LINE, _ONES, _ZERO, rgba)
            mujoco.mjv_connector(geom, _LINE, self.style.line_px, a, b)

    def _particles(self, scene, xy, labels) -> None:
        if xy is None:
            return
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        labels = np.full(len(xy), -1) if labels is None else np.asarray(labels).reshape(-1)
        palette = np.array([(*rgb, 1.0) for rgb in CLUSTER_RGB], dtype=np.float32)
        colours = palette[labels % len(palette)]
        colours[labels < 0] = (0.6, 0.6, 0.6, 1.0)
        half = self.style.particle_radius
        self._many(scene, _BOX, (half, half, half), xy, self.style.z, colours)

    def _known_map(self, scene, classes: np.ndarray, spec: GridSpec) -> None:
        key = hashlib.blake2b(classes.tobytes(), digest_size=16).digest() + repr(spec).encode()
        if key != self._tile_key:
            z = self.style.tile_z
            self._tiles = [
                (np.array([*half, 0.004]), np.array([*centre, z]), np.asarray(rgba, np.float32))
                for centre, half, rgba in map_tiles(classes, spec, self.style.tile_alpha)
            ]
            self._tile_key = key
        for size, pos, rgba in self._tiles:
            geom = self._next(scene)
            if geom is None:
                return
            _init(geom, _BOX, size, pos, rgba)


_SPHERE, _BOX = int(mujoco.mjtGeom.mjGEOM_SPHERE), int(mujoco.mjtGeom.mjGEOM_BOX)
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
