"""What a strategy shows in a mission video: one :class:`OverlayFrame` per control cycle.

A strategy sets ``ctx.overlay`` (a :class:`OverlayFrame`) in its ``cycle`` hook;
the video recorder draws the latest one into every frame until the next
replaces it. Every field is optional, so a strategy fills only what it has.
Drawing never feeds back into the mission: nothing reads these but the recorder.

All positions are world-frame metres on the ground plane.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from sos_mj.planning.grid import GridSpec


@dataclasses.dataclass(frozen=True)
class OverlayFrame:
    """Per-cycle overlay data of a strategy (the UAV's view of the mission).

    predicted:   (k, 2) m, the UGV trajectory the UAV predicts (V_g's positions)
    particles:   (n, 2) m, virtual particle positions
    clusters:    (n,) int, cluster label of each particle (-1: none)
    astar:       (m, 2) m, A* (smoothed) waypoints X*
    mppi:        (m', 2) m, MPPI-adjusted waypoints X'
    rendezvous:  (2,) m, the projected rendezvous point x_r
    checkpoint:  (2,) m, the rerouting checkpoint x_c
    uav_state:   short text, e.g. "explore", "rendezvous"
    known_map:   (ny, nx) int8 terrain classes of the UAV's map on ``map_spec``
                 (mapping.grid.Terrain codes; -1 unknown)
    map_spec:    the grid of ``known_map``
    """

    predicted: np.ndarray | None = None
    particles: np.ndarray | None = None
    clusters: np.ndarray | None = None
    astar: np.ndarray | None = None
    mppi: np.ndarray | None = None
    rendezvous: np.ndarray | None = None
    checkpoint: np.ndarray | None = None
    uav_state: str = ""
    known_map: np.ndarray | None = None
    map_spec: GridSpec | None = None
