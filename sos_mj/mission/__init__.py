"""Missions: the simulated world, its sensors, the maps and the agents, wired together.

``runner``      the control loop, :class:`~sos_mj.mission.runner.Strategy` hooks,
                outcomes, events and metrics (:class:`~sos_mj.mission.runner.MissionResult`).
``strategies``  ``ugv_alone`` and ``ideal``; a UAV strategy is one more entry in
                :data:`~sos_mj.mission.strategies.STRATEGIES`.
"""
