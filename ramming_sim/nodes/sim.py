"""ROS 2 node ``ramming_sim``: the icebreaker-in-plate-ice physics core, spoken over ROS.

Run as ``sim [--ros-args --params-file config/shirase_ii.yaml -p name:=value]``.
The packaged scenario file is always read first; later files and ``-p``
override it. Exit codes: 0 on SIGINT/SIGTERM, 2 for a bad parameter at
start-up (one line on stderr). Topics, services and parameters:
docs/ros_interface.md.
"""

import argparse
import sys

from ..params import ParameterError
from ..ros_env import ensure_ament_prefix
from .command_line import refuse, split_ros_args


def _parser():
    parser = argparse.ArgumentParser(
        prog='sim', description=__doc__.split('\n')[0],
        epilog='ROS arguments follow --ros-args, e.g. --ros-args --params-file '
               'shirase_ii.yaml -p ice.thickness:=4.0 -p sim.real_time_factor:=0')
    return parser


def run(argv):
    """Initialise ROS with the packaged scenario file first, spin the node; the exit code."""
    ensure_ament_prefix()
    import rclpy
    from rclpy.exceptions import ParameterException
    from rclpy.executors import ExternalShutdownException
    from rclpy.impl.implementation_singleton import rclpy_implementation

    from ..ros.node_params import default_scenario_file
    from ..ros.sim_node import SimNode

    args = ['sim', '--ros-args', '--params-file', default_scenario_file(), '--', *argv]
    try:
        rclpy.init(args=args)
    except rclpy_implementation.RCLError as error:
        return refuse('sim', str(error).split('\n')[0])
    node = None
    try:
        node = SimNode()
        rclpy.spin(node)
    except (ParameterError, ParameterException) as error:
        return refuse('sim', error)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except rclpy_implementation.RCLError:
        if rclpy.ok():
            raise               # a shutdown signal during a publish is a clean stop
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv=None):
    """Entry point: ``--help`` needs no ROS; otherwise run the node."""
    argv = sys.argv[1:] if argv is None else argv
    own, _ = split_ros_args(argv)
    _parser().parse_args(own)
    try:
        return run(argv)
    except KeyboardInterrupt:
        return 0
