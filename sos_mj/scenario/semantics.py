"""Semantic description of a scenario: what is where, in plain numpy terms.

The scenario loader (:mod:`sos_mj.scenario.load`) produces a :class:`ScenarioInfo`
from the MJCF file; mapping rasterises it as ground truth and tests compare maps
against it. Nothing here imports MuJoCo.

All positions are world-frame metres, angles radians. A footprint is the
projection of a geom onto the ground plane; only rotations about z are allowed
for scenario geoms, so every footprint is a yawed rectangle, ellipse or stadium.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np

FootprintKind = Literal["box", "ellipse", "capsule"]


@dataclasses.dataclass(frozen=True)
class Footprint:
    """Ground-plane footprint of one geom.

    kind: ``box`` (half extents ``half_size``), ``ellipse`` (semi-axes
    ``half_size``; a cylinder or sphere has equal axes) or ``capsule`` (a
    stadium: radius ``half_size[1]``, segment half length ``half_size[0]``
    along the local x axis).
    """

    name: str
    kind: FootprintKind
    center: tuple[float, float]  # m
    yaw: float  # rad, rotation of the local x axis from world x
    half_size: tuple[float, float]  # m
    height: float = 0.0  # m, top of the geom above the ground

    def local(self, xy: np.ndarray) -> np.ndarray:
        """World points (..., 2) in the footprint's local frame (..., 2)."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        d = np.asarray(xy, dtype=float) - np.asarray(self.center)
        return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)

    def contains(self, xy: np.ndarray, pad: float = 0.0) -> np.ndarray:
        """Boolean mask (...) of the points (..., 2) inside the footprint grown by ``pad`` m."""
        p = self.local(xy)
        hx, hy = self.half_size
        if self.kind == "box":
            q = np.abs(p) - np.array([hx, hy])
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
            return outside <= pad
        if self.kind == "ellipse":
            # Exact for circles; for a padded ellipse, growing both axes is a close bound.
            # A sub-atomic axis (a hostile file's 1e-260 m) squares past the float range:
            # inf is outside, as it should be, without a warning.
            with np.errstate(over="ignore"):
                return (p[..., 0] / (hx + pad)) ** 2 + (p[..., 1] / (hy + pad)) ** 2 <= 1.0
        if self.kind == "capsule":
            x = np.clip(p[..., 0], -hx, hx)
            return np.hypot(p[..., 0] - x, p[..., 1]) <= hy + pad
        raise ValueError(f"unknown footprint kind {self.kind!r}")

    def bounding_radius(self) -> float:
        """Radius (m) of a circle about ``center`` that holds the footprint."""
        hx, hy = self.half_size
        if self.kind == "box":
            return float(np.hypot(hx, hy))
        if self.kind == "capsule":
            return float(hx + hy)
        return float(max(hx, hy))


@dataclasses.dataclass(frozen=True)
class MudPatch:
    footprint: Footprint
    ct: float  # C_t, terrain efficiency in (0, 1]


@dataclasses.dataclass(frozen=True)
class ScenarioInfo:
    """Everything a planner's ground truth needs to know about a scenario."""

    name: str
    bounds: tuple[float, float, float, float]  # (x_min, x_max, y_min, y_max), m
    start: tuple[float, float, float]  # (x, y, yaw): both robots start here, m and rad
    goal: tuple[float, float]  # x_d, m
    obstacles: tuple[Footprint, ...] = ()
    mud: tuple[MudPatch, ...] = ()
    water: tuple[Footprint, ...] = ()  # hazards H

    @property
    def size(self) -> tuple[float, float]:
        """Arena extent (width along x, depth along y), m."""
        x0, x1, y0, y1 = self.bounds
        return x1 - x0, y1 - y0

    def in_bounds(self, xy: np.ndarray, pad: float = 0.0) -> np.ndarray:
        xy = np.asarray(xy, dtype=float)
        x0, x1, y0, y1 = self.bounds
        return (
            (xy[..., 0] >= x0 + pad)
            & (xy[..., 0] <= x1 - pad)
            & (xy[..., 1] >= y0 + pad)
            & (xy[..., 1] <= y1 - pad)
        )

    def obstacle_at(self, xy: np.ndarray, pad: float = 0.0) -> np.ndarray:
        return _any_contains(self.obstacles, xy, pad)

    def water_at(self, xy: np.ndarray, pad: float = 0.0) -> np.ndarray:
        return _any_contains(self.water, xy, pad)

    def ct_at(self, xy: np.ndarray) -> np.ndarray:
        """C_t at each point (...); 1 off mud, the lowest C_t where patches overlap."""
        xy = np.asarray(xy, dtype=float)
        ct = np.ones(xy.shape[:-1])
        for patch in self.mud:
            inside = patch.footprint.contains(xy)
            ct = np.where(inside, np.minimum(ct, patch.ct), ct)
        return ct

    def summary(self) -> str:
        w, d = self.size
        return (
            f"{self.name}: arena {w:g} x {d:g} m, {len(self.obstacles)} obstacles, "
            f"{len(self.mud)} mud, {len(self.water)} water"
        )


def _any_contains(shapes: tuple[Footprint, ...], xy: np.ndarray, pad: float) -> np.ndarray:
    xy = np.asarray(xy, dtype=float)
    mask = np.zeros(xy.shape[:-1], dtype=bool)
    for shape in shapes:
        mask |= shape.contains(xy, pad)
    return mask
