"""The ``telegraph`` node itself, imported with rclpy only when it runs (see :mod:`.telegraph`)."""

import queue
import sys
import threading
import time

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float64

from ..control.telegraph import ORDERS, UnknownOrderError, parse_order, thrust_table
from ..node_settings import TELEGRAPH_NAME as NODE_NAME
from ..node_settings import TELEGRAPH_SETTINGS as SETTINGS
from ..ros.node_params import CheckedParameters, declare_settings

SPIN_TIMEOUT = 0.05         # s wall
FINAL_WAIT = 0.5            # s wall, for the stop order to leave before the node goes
END_OF_INPUT = None


class TelegraphNode(CheckedParameters, Node):
    """Publishes the thrust of the order in force."""

    def __init__(self):
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True)
        values = declare_settings(self, SETTINGS, read_only=True)
        self.table = thrust_table(values)
        self.period = values['command_period']
        self.publisher = self.create_publisher(Float64, 'thrust_cmd', 10)
        self.order = 'stop'
        self.sent = -float('inf')   # wall s of the last publication

    def give(self, order):
        """Make ``order`` the order in force and publish it now."""
        self.order = order
        self.publish(time.monotonic(), force=True)
        self.get_logger().info(f'{order.replace("_", " ")}: thrust_cmd {self.table[order]:g} N')

    def publish(self, wall, force=False):
        if force or wall - self.sent >= self.period:
            self.publisher.publish(Float64(data=self.table[self.order]))
            self.sent = wall


def _read_lines(lines, sink):
    """Put every line of ``lines`` into ``sink``, then END_OF_INPUT (a daemon thread's job)."""
    for line in lines:
        sink.put(line)
    sink.put(END_OF_INPUT)


def _handle(node, line):
    """Act on one typed line; False at end of input."""
    if line is END_OF_INPUT:
        return False
    text = line.strip()
    if not text:
        return True
    if text.lower() in ('help', '?'):
        print('orders: ' + ', '.join(f'{o.replace("_", " ")} ({node.table[o]:g} N)'
                                     for o in ORDERS), flush=True)
        return True
    try:
        node.give(parse_order(text))
    except UnknownOrderError as error:
        print(error, flush=True)
    return True


def run(node, stop, lines):
    """Relay orders until end of input or a stop request; order stop; the exit code."""
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    typed = queue.Queue()
    threading.Thread(target=_read_lines, args=(lines, typed), daemon=True).start()
    going = True
    while going and not stop.requested:
        try:
            while going:
                going = _handle(node, typed.get_nowait())
        except queue.Empty:
            pass
        node.publish(time.monotonic())
        executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    node.give('stop')
    end = time.monotonic() + FINAL_WAIT
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    return 0


def take_orders(node, stop):
    """The node's loop on the terminal: orders typed on standard input."""
    print('telegraph: type an order (help lists them)', flush=True)
    return run(node, stop, sys.stdin)
