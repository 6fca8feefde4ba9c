"""Geom groups shared by the models, the scenario loader and the sensors.

The LiDAR casts rays against OBSTACLE alone, so it never sees the floor, mud,
water or either robot. The downward camera hides the robots' groups so that it
classifies only the ground and what stands on it.
"""

FLOOR = 0  # the arena floor (plane or heightfield)
OBSTACLE = 1  # solid obstacles and walls: the only group the UGV's LiDAR sees
ROBOT_VISUAL = 2  # visual-only robot geoms (both robots), contype = conaffinity = 0
ROBOT_COLLISION = 3  # UGV collision geoms
TERRAIN = 4  # mud and water surfaces
UAV_COLLISION = 5  # quadrotor collision geoms

NGROUP = 6  # mjNGROUP in MuJoCo 4.0.1


def mask(*groups: int) -> list[int]:
    """A geomgroup include-mask (length NGROUP, 0/1) with only ``groups`` set."""
    return [1 if g in groups else 0 for g in range(NGROUP)]
