"""ROS 2 adapter of the physics core: topic table, message builders, node parameters.

Everything here except :mod:`.node_params` is free of rclpy node objects, so the
live ``sim`` node and offline writers (bags from the campaign command) share the
same topics, types, rates and message contents.
"""
