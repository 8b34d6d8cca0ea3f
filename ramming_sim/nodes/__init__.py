"""ROS 2 nodes of ramming_sim; each module is one executable with a main(argv=None)."""
