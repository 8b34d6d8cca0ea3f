"""ROS 2 node driving the ramming cycle: back off, accelerate, ram, repeat.

``autopilot`` uses only the sim's ROS interface, as it would a ship's bridge:
it subscribes ``odom`` and ``ice_force``, publishes ``thrust_cmd`` (whole
ship, N) and its phase on ``~/phase`` (std_msgs/String, transient local), and
logs a one-line summary after each ram. The decisions are those of
:class:`ramming_sim.control.autopilot.Autopilot`; see docs/operation.md.

It commands 0 thrust and exits when done (code 0), on SIGINT/SIGTERM (code 0),
when odom has been silent for ``odom_timeout`` s of steady wall time after the
first message and when odom comes from a new sim (its simulated time went
back) (both code 3). rclpy's signal handler is not installed, so the context is
still alive to publish that last command. Once odom has been silent for
``command_timeout`` s it publishes no thrust_cmd (one warning says why) until
odom comes back: orders are not sent into the void of a dead sim.
"""

import argparse
import sys

from ..node_settings import AUTOPILOT_NAME as NODE_NAME
from ..node_settings import AUTOPILOT_SETTINGS
from .command_line import split_ros_args
from .stoppable import run_stoppable


def _parser():
    names = ', '.join(AUTOPILOT_SETTINGS)
    return argparse.ArgumentParser(
        prog=NODE_NAME, description=__doc__.split('\n')[0],
        epilog=f'ROS arguments follow --ros-args, e.g. --ros-args -p rams:=3. Parameters: '
               f'{names} (docs/operation.md).')


def main(argv=None):
    """Entry point of ``ros2 run ramming_sim autopilot``: --help needs no ROS."""
    argv = sys.argv[1:] if argv is None else argv
    _parser().parse_args(split_ros_args(argv)[0])
    from .autopilot_node import AutopilotNode, run
    return run_stoppable(NODE_NAME, argv, AutopilotNode, run)
