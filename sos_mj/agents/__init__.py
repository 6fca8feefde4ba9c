"""Robot agents: state machines over their own maps, sensors and radio messages.

``ugv``              the UGV of Sec. V-A/B: Fig. 2's Final Goal / Waypoint Tracking
                     machine, optimistic A* routes with the eq. 4-6 frontier fallback,
                     carrot control; it reports its own state estimate over the radio.
``uav``              the UAV of Sec. V-C to V-F: Fig. 4's machine (``UavAgent``), its map
                     and the protocols of the simulations it is given (particles, MPPI).
``uav_decisions``    the UAV's pure decisions: route costs, Δ_X, unknown cells, hazards.
``messages``         the radio's typed messages (``StateReport``, ``Waypoints``) and their
                     byte encoding.
``particle_policy``  the UGV's closed loop, vectorised over virtual particles.

Agents never see the simulator or the ground truth: the mission layer feeds them
sensor readings and messages and carries out their commands.
"""
