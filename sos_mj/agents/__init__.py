"""Robot agents: small classes over numpy maps that turn observations into commands.

``ugv``  the UGV of Sec. V-A/B: Fig. 2's Final Goal / Waypoint Tracking machine,
         optimistic A* routes with the eq. 4-6 frontier fallback, carrot control.

Agents see maps and poses only; the mission layer wires the simulator to them.
"""
