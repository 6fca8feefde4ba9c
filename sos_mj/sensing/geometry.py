"""Outward surface normals of primitive geoms at points on their surfaces.

The downward camera keeps an obstacle pixel only where the surface it sees
faces up (see :mod:`sos_mj.sensing.camera`). The rendered backend knows the
geom and the 3-D point of each pixel but not the normal, so both backends take
it from here, from the geom's shape, and agree exactly.
"""

from __future__ import annotations

import mujoco
import numpy as np

_G = mujoco.mjtGeom


def surface_normals(
    model: mujoco.MjModel, data: mujoco.MjData, geom_ids: np.ndarray, points: np.ndarray
) -> np.ndarray:
    """World-frame unit normals (k, 3) at ``points`` (k, 3) m on geoms ``geom_ids`` (k,).

    Exact for boxes, cylinders, spheres, ellipsoids and capsules; any other
    type (planes, meshes, height fields) gets its local z axis, which is right
    for the planes and flat slabs a scenario's ground is made of.
    """
    geom_ids = np.asarray(geom_ids, dtype=np.intp)
    points = np.asarray(points, dtype=float)
    rot = data.geom_xmat[geom_ids].reshape(-1, 3, 3)
    p = np.einsum("kji,kj->ki", rot, points - data.geom_xpos[geom_ids])  # local frame
    size = model.geom_size[geom_ids]
    gtype = model.geom_type[geom_ids]
    n = np.zeros_like(p)
    n[:, 2] = 1.0
    for kind, fn in _LOCAL.items():
        sel = gtype == kind  # kind is a plain int: comparing with the enum object is slow
        if sel.any():
            n[sel] = fn(p[sel], size[sel])
    n = np.einsum("kij,kj->ki", rot, n)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def _box(p: np.ndarray, size: np.ndarray) -> np.ndarray:
    # The face a point lies on is the axis where it is relatively farthest out.
    axis = np.argmax(np.abs(p) / size, axis=1)
    n = np.zeros_like(p)
    rows = np.arange(len(p))
    n[rows, axis] = np.sign(p[rows, axis])
    return n


def _cylinder(p: np.ndarray, size: np.ndarray) -> np.ndarray:
    radius, half = size[:, 0], size[:, 1]
    radial = np.hypot(p[:, 0], p[:, 1])
    cap = np.abs(p[:, 2]) / half >= radial / radius
    n = np.stack([p[:, 0], p[:, 1], np.zeros(len(p))], axis=1)
    n[cap] = np.stack([np.zeros(cap.sum()), np.zeros(cap.sum()), np.sign(p[cap, 2])], axis=1)
    return n


def _sphere(p: np.ndarray, size: np.ndarray) -> np.ndarray:
    return p


def _ellipsoid(p: np.ndarray, size: np.ndarray) -> np.ndarray:
    return p / size**2


def _capsule(p: np.ndarray, size: np.ndarray) -> np.ndarray:
    axis_point = np.zeros_like(p)
    axis_point[:, 2] = np.clip(p[:, 2], -size[:, 1], size[:, 1])
    return p - axis_point


_LOCAL = {
    int(_G.mjGEOM_BOX): _box,
    int(_G.mjGEOM_CYLINDER): _cylinder,
    int(_G.mjGEOM_SPHERE): _sphere,
    int(_G.mjGEOM_ELLIPSOID): _ellipsoid,
    int(_G.mjGEOM_CAPSULE): _capsule,
}
