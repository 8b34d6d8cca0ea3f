"""What every executable does with its command line: ROS arguments apart, bad input refused.

:func:`split_ros_args` separates the executable's own arguments (parsed
with argparse, so ``--help`` needs no ROS) from the ``--ros-args`` blocks
that go to rclpy. :func:`refuse` is the one way bad input ends a process:
one line on stderr naming the program, exit code :data:`EXIT_BAD_INPUT`.
"""

import sys

#: exit code for bad input (a refused parameter, file or argument)
EXIT_BAD_INPUT = 2


def split_ros_args(argv):
    """(own, ros): the arguments outside and inside ``--ros-args ... [--]`` blocks."""
    own, ros, inside = [], [], False
    for arg in argv:
        if arg == '--ros-args':
            inside = True
            ros.append(arg)
        elif inside and arg == '--':
            inside = False
            ros.append(arg)
        else:
            (ros if inside else own).append(arg)
    return own, ros


def refuse(program, reason):
    """Print ``program: reason`` on one line to stderr; return :data:`EXIT_BAD_INPUT`."""
    print(f'{program}: {" ".join(str(reason).split())}', file=sys.stderr)
    return EXIT_BAD_INPUT
