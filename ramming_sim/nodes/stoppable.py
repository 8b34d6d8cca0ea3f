"""Running a node that must act after SIGINT or SIGTERM (publish a last command, close a file).

rclpy's own signal handler shuts the context down at the signal, so nothing
could be published any more. :func:`run_stoppable` initialises rclpy without
it and installs a :class:`~ramming_sim.control.supervision.StopRequest`
instead, which the node's loop polls; rclpy is shut down after the loop.
"""

from ..control.supervision import StopRequest
from ..ros_env import ensure_ament_prefix


def run_stoppable(name, ros_args, make_node, loop):
    """``loop(make_node(), stop)`` in an rclpy context without rclpy's signal handler.

    ``ros_args`` are the process arguments for rclpy (``--ros-args ...``);
    returns what ``loop`` returns, the exit code.
    """
    ensure_ament_prefix()
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    rclpy.init(args=[name, *ros_args], signal_handler_options=SignalHandlerOptions.NO)
    stop = StopRequest().install()
    node = None
    try:
        node = make_node()
        return loop(node, stop)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
