"""ROS 2 nodes of ramming_sim; each module is one executable with a main(argv=None).

``--help`` needs neither ROS nor the core: rclpy and the compiled core are
imported once the arguments are parsed (the node classes of ``autopilot``
and ``telegraph`` live in ``autopilot_node`` and ``telegraph_node`` for that).
"""
