"""ROS 2 node relaying engine-order telegraph commands to the ship.

``telegraph`` reads orders typed in the terminal, one a line (``full ahead``,
``half astern``, ``stop``, or their initials ``fa`` ... ``fas``; ``help``
lists them), and publishes the thrust its table maps the order to on
``thrust_cmd`` (std_msgs/Float64, whole ship, N), repeating the held order
every ``command_period`` s. The table is a parameter per order (N, ahead
positive). At end of input, on SIGINT or SIGTERM it orders stop (0 N) before
it exits. The pure parsing is :mod:`ramming_sim.control.telegraph`.
"""

import argparse
import sys

from ..control.telegraph import ORDERS
from ..node_settings import TELEGRAPH_NAME as NODE_NAME
from .command_line import refuse, split_ros_args
from .stoppable import run_stoppable


def _parser():
    return argparse.ArgumentParser(
        prog=NODE_NAME, description=__doc__.split('\n')[0],
        epilog='Orders: ' + ', '.join(o.replace('_', ' ') for o in ORDERS) + '. ROS arguments '
               'follow --ros-args, e.g. --ros-args -p full_ahead:=1.2e6 (docs/operation.md).')


def main(argv=None):
    """Entry point of ``ros2 run ramming_sim telegraph``: --help needs no ROS."""
    argv = sys.argv[1:] if argv is None else argv
    _parser().parse_args(split_ros_args(argv)[0])
    from .telegraph_node import TelegraphNode, take_orders
    try:
        return run_stoppable(NODE_NAME, argv, TelegraphNode, take_orders)
    except ValueError as error:
        return refuse(NODE_NAME, error)
