"""ROS 2 nodes of ramming_sim; each module is one executable with a main(argv=None).

``--help`` needs neither ROS nor the core: rclpy and the compiled core are
imported once the arguments are parsed (so the node classes of ``sim``,
``autopilot`` and ``telegraph`` live in ``sim_node``, ``autopilot_node`` and
``telegraph_node``). Their settings are data in :mod:`ramming_sim.node_settings`.
"""
