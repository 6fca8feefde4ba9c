"""Scenarios: the MJCF arenas users author, and everything that reads, checks or writes them.

- :mod:`~sos_mj.scenario.format`: the names a scenario gives its parts (floor, start,
  goal, mud, water, obstacles, C_t numerics) and the limits they keep; no MuJoCo.
- :mod:`~sos_mj.scenario.semantics`: what is where (:class:`ScenarioInfo`), plain numpy
  data shared by every layer.
- :mod:`~sos_mj.scenario.load`: loading and validation of a file or of text with its
  included and asset files in memory, into a :class:`Scenario` with its semantics and
  floor heights.
- :mod:`~sos_mj.scenario.compose`: world composition, public, used by the
  :class:`~sos_mj.sim.world.World` and by the particle engine's belief world.
- :mod:`~sos_mj.scenario.generate`: random scenarios drawn from a seed, written as MJCF;
  the route check that accepts a draw is given to it
  (:mod:`sos_mj.experiments.generate` gives the ground-truth A* of
  :mod:`sos_mj.experiments.safe_route`).

The package sits beside the simulator's models (it composes the ROSbot, the Crazyflie and
the mud physics of :mod:`sos_mj.sim`) and below the stateful world; nothing is imported
here, so reading the plain-data modules never loads MuJoCo.
"""
