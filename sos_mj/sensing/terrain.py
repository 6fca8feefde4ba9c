"""What each geom of a world is to the downward camera: a terrain class and a C_t.

Sensing must not import mapping (the data flow runs sensing → mapping), so the
class codes are declared here again; a test checks they equal
:class:`sos_mj.mapping.grid.Terrain` value for value.
"""

from __future__ import annotations

import dataclasses
import enum

import mujoco
import numpy as np

from sos_mj.scenario.semantics import ScenarioInfo
from sos_mj.sim import groups

UNSEEN = -1  # class of a geom the camera must never report (robot geoms)


class Terrain(enum.IntEnum):
    """Ground classes the camera reports; the same codes as mapping's ``Terrain``."""

    FREE = 0
    OBSTACLE = 1
    MUD = 2
    WATER = 3


# The geom groups the sensors may see. The camera sees the world and nothing of
# either robot; the LiDAR sees only solid obstacles.
CAMERA_GROUPS = (groups.FLOOR, groups.OBSTACLE, groups.TERRAIN)
LIDAR_GROUPS = (groups.OBSTACLE,)


def group_mask(group_ids: tuple[int, ...]) -> np.ndarray:
    """geomgroup include-mask (NGROUP,) uint8, as mj_ray and the scene option take it."""
    return np.array(groups.mask(*group_ids), dtype=np.uint8)


@dataclasses.dataclass(frozen=True, eq=False)
class GeomClasses:
    """Per-geom lookup tables of a compiled world.

    classes: (ngeom,) int8, a :class:`Terrain` code, or ``UNSEEN`` for geoms in
    no camera group. ct: (ngeom,) float, C_t of mud geoms, 1.0 elsewhere.
    """

    classes: np.ndarray
    ct: np.ndarray

    @classmethod
    def build(cls, model: mujoco.MjModel, info: ScenarioInfo) -> GeomClasses:
        """Classify every geom: obstacles by group, mud and water by the scenario's names.

        A geom in a camera group that is neither an obstacle, mud nor water
        (the floor, decorations) is FREE ground.
        """
        group = np.asarray(model.geom_group)
        classes = np.full(model.ngeom, UNSEEN, dtype=np.int8)
        classes[np.isin(group, CAMERA_GROUPS)] = Terrain.FREE
        classes[group == groups.OBSTACLE] = Terrain.OBSTACLE
        ct = np.ones(model.ngeom)
        for patch in info.mud:
            gid = _geom_id(model, patch.footprint.name)
            classes[gid], ct[gid] = Terrain.MUD, patch.ct
        for water in info.water:
            classes[_geom_id(model, water.name)] = Terrain.WATER
        return cls(classes=classes, ct=ct)


def _geom_id(model: mujoco.MjModel, name: str) -> int:
    gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    if gid < 0:
        raise ValueError(f"the scenario names geom '{name}', which the world does not have")
    return gid
