"""The robots' sensors, cast into the simulated world; they return arrays, mapping folds them in.

Sensing reads the simulator (:mod:`sos_mj.sim`) and never the maps.

- :mod:`lidar`: the UGV's planar LiDAR (``mj_multiRay``; batched with ``Batch.ray``).
- :mod:`camera`: the UAV's downward camera, rendered (EGL) or ray-cast, as
  classified ground samples.
- :mod:`terrain`: terrain class codes (equal to mapping's) and the per-geom lookup.
- :mod:`geometry`: surface normals of primitive geoms.
- :mod:`rate`: sensor rates on simulated time.
"""
