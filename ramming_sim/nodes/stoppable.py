"""Running a node that must act after SIGINT or SIGTERM (publish a last command, close a file).

rclpy's own signal handler shuts the context down at the signal, so nothing
could be published any more. :func:`run_stoppable` initialises rclpy without
it and installs a :class:`~ramming_sim.control.supervision.StopRequest`
instead, which the node's loop polls; rclpy is shut down after the loop.
"""

from ..control.supervision import StopRequest
from ..params import ParameterError
from ..ros_env import ensure_ament_prefix
from .command_line import refuse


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
