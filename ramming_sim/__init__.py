"""Icebreaker ramming simulation: physics core, ROS 2 nodes and a batch CLI."""

__version__ = '0.1.0'
