"""Ship control logic without ROS: the ramming autopilot and the engine-order telegraph.

The nodes in :mod:`ramming_sim.nodes` are thin adapters around these modules,
so the decisions can be tested (and driven by the physics core) offline.
"""
