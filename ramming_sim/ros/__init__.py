"""ROS 2 adapter of the physics core: topic table, message builders, node parameters.

No node lives here (they are in :mod:`ramming_sim.nodes`); everything but
:mod:`.node_params` and :mod:`.bursts` is free of rclpy node objects, so the
live ``sim`` node and offline writers (bags from the campaign command) share the
same topics, types, rates and message contents.
"""
