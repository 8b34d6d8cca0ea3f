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

from ..control.autopilot import AutopilotSettings
from .command_line import split_ros_args
from .stoppable import run_stoppable

NODE_NAME = 'autopilot'

_DEFAULTS = AutopilotSettings()
#: name -> (default, description, unit, low, high); doubles unless the default is an int
PARAMETERS = {
    'ahead_thrust': (_DEFAULTS.ahead_thrust, 'thrust ordered ahead, whole ship', 'N',
                     0.0, 1.0e8),
    'astern_thrust': (_DEFAULTS.astern_thrust, 'thrust ordered astern (a positive number), '
                      'whole ship', 'N', 0.0, 1.0e8),
    'backing_distance': (_DEFAULTS.backing_distance, 'distance of the bow behind the last '
                         'arrival point (initially the ice edge) at which backing stops',
                         'm', 0.0, 5000.0),
    'rams': (_DEFAULTS.rams, 'rams to run, 0 = until stopped', '1', 0, 100000),
    'stop_speed': (_DEFAULTS.stop_speed, 'a ram ends when the ship moves astern faster than '
                   'this for stop_duration (sim.ram_end_speed)', 'm/s', 0.0, 5.0),
    'stop_duration': (_DEFAULTS.stop_duration, 'see stop_speed (sim.ram_end_duration)', 's',
                      0.0, 60.0),
    'ram_time_limit': (_DEFAULTS.ram_time_limit, 'a ram longer than this after first contact '
                       'ends timed out (sim.ram_time_limit)', 's', 0.0, 3600.0),
    'bow_offset_x': (_DEFAULTS.bow_offset[0], 'stem at the design waterline, x in base_link',
                     'm', -500.0, 500.0),
    'bow_offset_z': (_DEFAULTS.bow_offset[1], 'stem at the design waterline, z in base_link',
                     'm', -100.0, 100.0),
    'odom_timeout': (2.0, 'steady-clock silence of odom after which the node stops the ship '
                     'and exits', 's', 0.1, 3600.0),
    'command_timeout': (1.0, 'steady-clock silence of odom after which no thrust_cmd is '
                        'published until odom comes back', 's', 0.05, 3600.0),
    'command_period': (0.5, 'wall period at which the held thrust command is repeated', 's',
                       0.01, 60.0),
    'progress_period': (2.0, 'wall period of the progress log line', 's', 0.1, 3600.0),
}


def _parser():
    names = ', '.join(PARAMETERS)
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
