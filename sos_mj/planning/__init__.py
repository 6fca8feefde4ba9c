"""Pure-numpy planners of the SoS framework (Sherman & Bezzo, IROS 2024, Sec. V).

Nothing here imports the simulator or MuJoCo: dynamics, rollouts and terrain
lookups are injected by the caller.

- :mod:`grid`: GridSpec, the world <-> cell convention shared with mapping.
- :mod:`astar`: A* on an 8-connected cost grid (eq. 12).
- :mod:`smoothing`: line-of-sight smoothing and exact polyline cost.
- :mod:`frontier`: frontier cells and frontier-point selection (eq. 4-6).
- :mod:`clusters`: particle clusters (eq. 10-11).
- :mod:`rendezvous`: rendezvous point (Algorithm 1).
- :mod:`triggers`: self trigger (eq. 13-15) and event trigger.
- :mod:`mppi`: MPPI waypoint refinement (eq. 16-21).
"""
