"""The scenario format: the names a scenario's MJCF gives its parts and the rules they keep.

A scenario is plain MJCF (README, "Scenario format"). The loader
(:mod:`sos_mj.scenario.load`) reads its parts by name:

- the geom :data:`FLOOR` (a plane or a heightfield) is the arena: its x and y
  half-sizes are the arena's bounds;
- the sites :data:`START` (position and yaw of both robots) and :data:`GOAL`;
- geoms whose names begin with :data:`MUD` are mud patches, their C_t in a
  numeric named :data:`CT` + the geom's name (default :data:`DEFAULT_CT`, in
  (0, 1]); geoms beginning with :data:`WATER` are water (hazards); geoms
  beginning with :data:`OBSTACLE`, and any other geom that collides, are obstacles.
  Each is one of :data:`SUPPORTED_GEOMS`, rotated about z only.

The arena's maps must fit :data:`MAX_MAP_CELLS` cells of :data:`MAP_RES` m
(:func:`check_map_budget`). Nothing here imports MuJoCo: the generator and the
command line check sizes with it before anything is compiled.
"""

from __future__ import annotations

import math

FLOOR = "floor"  # geom: the arena's floor
START = "start"  # site: where both robots start, and their heading
GOAL = "goal"  # site: the UGV's goal
MUD = "mud"  # prefix of mud geoms
WATER = "water"  # prefix of water geoms
OBSTACLE = "obstacle"  # prefix of obstacle geoms (any other colliding geom is one too)
CT = "ct_"  # prefix of the numeric holding a mud geom's C_t: ct_<geom name>

DEFAULT_CT = 0.5  # C_t of a mud geom without a ct_<name> numeric
# geom types a scenario's obstacles, mud and water may have (the floor: plane or hfield)
SUPPORTED_GEOMS = ("box", "cylinder", "capsule", "sphere", "ellipsoid")

# Memory budget of the arena's maps (occupancy, cost, truth rasters): at most this many
# MAP_RES m cells (an arena of 100 m x 100 m); larger arenas are refused before any is made.
MAP_RES = 0.1  # m, the missions' map resolution
MAX_MAP_CELLS = 1_000_000


class ScenarioError(ValueError):
    """A scenario that cannot be used; one line for the user, starting with the path."""


def check_map_budget(width: float, depth: float) -> None:
    """Refuse an arena (m) whose maps of MAP_RES m cells would exceed MAX_MAP_CELLS."""
    cells = (width / MAP_RES) * (depth / MAP_RES)  # floats: an absurd size cannot overflow
    if not cells <= MAX_MAP_CELLS:
        side = math.sqrt(MAX_MAP_CELLS) * MAP_RES
        raise ScenarioError(
            f"arena {width:g} x {depth:g} m needs {cells:.3g} map cells of {MAP_RES:g} m, more "
            f"than the limit of {MAX_MAP_CELLS:,} cells (an arena of {side:g} x {side:g} m)"
        )
