"""Running a node that must act after SIGINT or SIGTERM (publish a last command, close a file).

rclpy's own signal handler shuts the context down at the signal, so nothing
could be published any more. :func:`run_stoppable` initialises rclpy without
it and installs a :class:`~ramming_sim.control.supervision.StopRequest`
instead, which the node's loop polls; rclpy is shut down after the loop.

A process started with ``RAMMING_SIM_PARENT`` set to its parent's pid (the
demo does so) gets SIGTERM when that parent dies, however it dies: a demo
killed with SIGKILL left a sim ramming and a recorder writing for good.
"""

import ctypes
import os
import signal

from ..control.supervision import StopRequest
from ..params import ParameterError
from ..ros_env import ensure_ament_prefix
from .command_line import refuse

#: the environment variable naming the pid whose death stops this process
PARENT_VARIABLE = 'RAMMING_SIM_PARENT'
_PR_SET_PDEATHSIG = 1       # linux/prctl.h


def stop_with_parent():
    """SIGTERM to this process when the parent named by ``RAMMING_SIM_PARENT`` dies.

    Linux's parent-death signal (``prctl(PR_SET_PDEATHSIG)``); if the parent
    is already gone, SIGTERM at once. Nothing without the variable, or off Linux.
    """
    parent = os.environ.get(PARENT_VARIABLE)
    if not parent or not parent.isdigit():
        return
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return
    prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
    if os.getppid() != int(parent):
        os.kill(os.getpid(), signal.SIGTERM)


def run_stoppable(name, ros_args, make_node, loop):
    """``loop(make_node(), stop)`` in an rclpy context without rclpy's signal handler.

    ``ros_args`` are the process arguments for rclpy (``--ros-args ...``);
    returns what ``loop`` returns, the exit code. Bad ROS arguments or a bad
    parameter (:class:`~ramming_sim.params.ParameterError`, rclpy's
    ``ParameterException``) are refused in one line, exit 2.
    """
    ensure_ament_prefix()
    import rclpy
    from rclpy.exceptions import ParameterException
    from rclpy.impl.implementation_singleton import rclpy_implementation
    from rclpy.signals import SignalHandlerOptions
    try:
        rclpy.init(args=[name, *ros_args], signal_handler_options=SignalHandlerOptions.NO)
    except rclpy_implementation.RCLError as error:
        return refuse(name, str(error).split('\n')[0])
    stop = StopRequest().install()
    stop_with_parent()
    node = None
    try:
        node = make_node()
        return loop(node, stop)
    except (ParameterError, ParameterException) as error:
        return refuse(name, error)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
