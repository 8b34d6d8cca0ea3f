"""Helpers for tests with real ROS processes: start nodes, collect messages, call services.

:func:`start_node` runs an installed executable (``.venv/bin/<name>``) with
its output in a file; :func:`stop_node` sends SIGINT and returns the exit
code and the output. :class:`Probe` is a node of its own context in the test
process that records every message of the topics it subscribes to (with the
wall time of receipt) and calls services and parameter services.
"""

from pathlib import Path
import signal
import subprocess
import sys
import time

import rclpy
from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter, parameter_value_to_python

from ramming_sim.ros.topics import DEFAULT_QOS, Qos

#: deep enough that a burst of messages at a high real-time factor is not dropped
RECORDING_QOS = Qos(depth=10000)
#: s wall between a subscription showing in the graph and trusting it matched: DDS matches
#: endpoints after the graph shows them, and nothing of another process's matching can be
#: observed; under load (the other test worker compiling kernels) it took over 1 s
MATCH_SETTLE = 3.0

BIN = Path(sys.executable).parent


def start_node(name, args, env, log_path, stdin=None):
    """Start venv executable ``name`` with ``args``; stdout and stderr go to ``log_path``.

    ``stdin=subprocess.PIPE`` keeps a node that reads its standard input (the
    telegraph) from seeing the end of it.
    """
    log = open(log_path, 'w')
    return subprocess.Popen([str(BIN / name), *args], env=env, stdin=stdin, stdout=log,
                            stderr=subprocess.STDOUT, text=True)


def stop_node(process, log_path, timeout=15.0):
    """SIGINT, wait; (exit code, output)."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode, Path(log_path).read_text()


def run_node(name, args, env, timeout=60.0):
    """Run an executable to completion; the CompletedProcess."""
    return subprocess.run([str(BIN / name), *args], env=env, capture_output=True, text=True,
                          timeout=timeout)


def seconds(stamp):
    """builtin_interfaces/Time in s."""
    return stamp.sec + stamp.nanosec * 1e-9


class Probe:
    """A test node that records messages and talks to services, in a context of its own."""

    def __init__(self, name='test_probe'):
        self.context = Context()
        rclpy.init(context=self.context, args=[])
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.received = {}
        self._matched = {}
        self._publishers = {}

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def subscribe(self, topic, msg_type, qos=RECORDING_QOS):
        """Record every message on ``topic`` as (wall time, message) in ``received[topic]``.

        Subscribing again to a topic already recorded changes nothing.
        """
        if topic in self.received:
            return
        self.received[topic] = []
        self._matched[topic] = 0

        def matched(status):
            self._matched[topic] = status.current_count
        self.node.create_subscription(
            msg_type, topic, lambda msg: self.received[topic].append((time.monotonic(), msg)),
            qos.profile(), event_callbacks=SubscriptionEventCallbacks(matched=matched))

    def matched_publishers(self, topic):
        """Publishers whose data this probe's subscription to ``topic`` receives now.

        Matching comes after the graph shows a publisher (``count_publishers``): a
        reliable volatile reader hears nothing a writer sent before they matched.
        """
        return self._matched[topic]

    def messages(self, topic):
        return [m for _, m in self.received[topic]]

    def clear(self):
        for log in self.received.values():
            log.clear()

    def spin_for(self, duration):
        end = time.monotonic() + duration
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(end - time.monotonic(), 0.0)))

    def spin_until(self, predicate, timeout):
        """Spin until ``predicate()`` is true; False on timeout."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.05)
        return predicate()

    def newest_time(self, topic):
        """Simulated time (s) of the newest message on ``topic`` (its header stamp or clock)."""
        if not self.received[topic]:
            return None
        msg = self.received[topic][-1][1]
        return seconds(msg.clock if hasattr(msg, 'clock') else msg.header.stamp)

    def spin_simulated(self, topic, duration, timeout=60.0):
        """Spin until ``topic`` has gone ``duration`` s of simulated time past its newest message.

        Counted from the newest message at the call, or from the first one
        received if there is none yet; False on timeout (``timeout`` s wall).
        A wait in simulated time holds on a loaded machine, where the sim runs
        slower than its real-time factor.
        """
        start = self.newest_time(topic)
        if start is None:
            if not self.spin_until(lambda: self.received[topic], timeout):
                return False
            start = self.newest_time(topic)
        return self.spin_until(lambda: self.newest_time(topic) >= start + duration - 1e-9,
                               timeout)

    def subscribed(self, topic, node, namespace=None):
        """Whether node ``node`` (in ``namespace``, if given) has a subscription on ``topic``."""
        return any(i.node_name == node and namespace in (None, i.node_namespace)
                   for i in self.node.get_subscriptions_info_by_topic(topic))

    def publish(self, topic, msg):
        if topic not in self._publishers:
            self._publishers[topic] = self.node.create_publisher(type(msg), topic,
                                                                 DEFAULT_QOS.profile())
        self.spin_until(lambda: self._publishers[topic].get_subscription_count() > 0, 10.0)
        self._publishers[topic].publish(msg)

    def call(self, srv_type, name, request, timeout=10.0):
        """Call service ``name``; the response (AssertionError if none)."""
        client = self.node.create_client(srv_type, name)
        assert client.wait_for_service(timeout_sec=timeout), f'no service {name}'
        future = client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=timeout)
        self.node.destroy_client(client)
        assert future.done(), f'{name} did not answer'
        return future.result()

    def get_parameters(self, node_name, names):
        """{name: value} of parameters of a remote node."""
        from rcl_interfaces.srv import GetParameters
        response = self.call(GetParameters, f'/{node_name}/get_parameters',
                             GetParameters.Request(names=list(names)))
        return {n: parameter_value_to_python(v) for n, v in zip(names, response.values)}

    def set_parameter(self, node_name, name, value):
        """Set one parameter of a remote node; its SetParametersResult."""
        from rcl_interfaces.srv import SetParameters
        request = SetParameters.Request(parameters=[Parameter(name, value=value)
                                                    .to_parameter_msg()])
        return self.call(SetParameters, f'/{node_name}/set_parameters', request).results[0]

