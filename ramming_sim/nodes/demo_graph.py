"""The short-lived ROS node of ``ramming-sim demo`` (:mod:`ramming_sim.cli.demo`).

It watches the graph until the demo's processes listen to each other, sets the
sim's real-time factor, and follows the autopilot's ram results and phase and
the sim's ``/clock``. Imported once the demo runs, as every node here.
"""

import time

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from ..conventions import seconds, stamp_ns
from ..ros import ram_result
from ..ros.topics import CLOCK_QOS, CLOCK_TOPIC, Qos

#: s wall the sim has to answer a parameter change
SET_TIMEOUT = 10.0
SPIN_TIMEOUT = 0.1      # s wall


class GraphTimeoutError(RuntimeError):
    """What :meth:`Graph.wait` waited for did not come."""


class Graph:
    """The demo's node, in a context of its own; ``warn(text)`` hears an unreadable result."""

    def __init__(self, warn):
        self.context = Context()
        rclpy.init(context=self.context, args=[])
        self.node = rclpy.create_node('ramming_demo', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.client = self.node.create_client(SetParameters, '/ramming_sim/set_parameters')
        self.results, self.phase, self.sim_time = [], '', 0.0

        def on_clock(msg):
            self.sim_time = seconds(stamp_ns(msg.clock.sec, msg.clock.nanosec))

        def on_result(msg):
            try:
                self.results.append(ram_result.summary(msg))
            except ValueError as error:     # not the autopilot's: say so, carry on
                warn(f'/{ram_result.TOPIC}: {error}')

        # from the start on: results and phase are transient local
        self.node.create_subscription(DiagnosticStatus, f'/{ram_result.TOPIC}', on_result,
                                      ram_result.QOS.profile())
        self.node.create_subscription(String, '/autopilot/phase',
                                      lambda msg: setattr(self, 'phase', msg.data),
                                      Qos(transient_local=True, depth=1).profile())
        self.node.create_subscription(Clock, CLOCK_TOPIC, on_clock, CLOCK_QOS.profile())

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def wait(self, ready, check, timeout):
        """Spin until ``ready(node)``, calling ``check()`` meanwhile.

        GraphTimeoutError after ``timeout`` s of wall time.
        """
        end = time.monotonic() + timeout
        while not ready(self.node):
            check()
            if time.monotonic() > end:
                raise GraphTimeoutError(f'not within {timeout:g} s')
            self.executor.spin_once(timeout_sec=SPIN_TIMEOUT)

    def sim_ready(self, node):
        return self.client.service_is_ready()

    def set_real_time_factor(self, value):
        """Set the sim's real-time factor; whether the sim took it."""
        request = SetParameters.Request(parameters=[
            Parameter('sim.real_time_factor', value=float(value)).to_parameter_msg()])
        future = self.client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=SET_TIMEOUT)
        return future.done() and future.result().results[0].successful
