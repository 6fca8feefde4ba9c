"""Missions: the simulated world, its sensors, the radio and the agents, wired together.

``runner``       the control loop (it alone holds the World), ``MissionContext`` (what a
                 strategy sees), outcomes, events and metrics (``MissionResult``).
``radio``        the channel between the robots: range r_c, seeded loss, latency, stats.
``bodies``       the UAV's body over the world: its sensors and its flight command.
``strategies``   ``ugv_alone`` and ``ideal`` (its route planned on the truth by the
                 runner), and the registry :data:`~sos_mj.mission.strategies.STRATEGIES`.
``proposed``     the paper's method: the UAV agent wired to its particles and MPPI.
``uav_explore``  the UAV Explore baseline.
``prediction``   the virtual particles (V_g); ``refinement`` MPPI waypoint refinement.
``overlay``      what a strategy shows in a video.
"""
