"""The ``replay`` node itself, imported with rclpy only when it runs (see :mod:`.replay`)."""

import time

from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from ..logs.schemas import DefinitionNotFoundError, message_class
from ..node_settings import REPLAY_NAME as NODE_NAME
from ..params import ParameterError
from ..ros.messages import clock
from ..ros.node_params import CheckedParameters, declare_settings
from ..ros.topics import CLOCK_TOPIC, Qos
from .command_line import refuse

MIN_DEPTH = 100             # publisher history: enough for reliable 100 Hz topics
ACK_TIMEOUT = 4.0           # s wall for acknowledgements (Fast DDS heartbeats come every 3 s)


class ReplayNode(CheckedParameters, Node):
    """The replay's node: it has no parameters, so any name given is refused (ParameterError)."""

    def __init__(self):
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True)
        try:
            declare_settings(self, {})
        except ParameterError as error:
            self.destroy_node()
            raise ParameterError(f'{error}: its settings are the options --rate, --loop, '
                                 '--topics, --delay, --no-clock') from None


def _qos(profiles):
    """The publisher QoS of a topic's recorded offered profiles (rosbag2 v9 dicts)."""
    first = profiles[0] if profiles else {}
    return Qos(reliable=first.get('reliability') != 'best_effort',
               transient_local=first.get('durability') == 'transient_local',
               depth=max(int(first.get('depth', 0) or 0), MIN_DEPTH)).profile()


def _wait_until(target, stop):
    """Sleep until monotonic ``target``; False if a stop was requested meanwhile."""
    while not stop.requested:
        left = target - time.monotonic()
        if left <= 0.0:
            return True
        time.sleep(min(left, 0.1))
    return False


def play(node, bag, topics, args, stop):
    """Publish the bag's messages of ``topics`` in time, once or looping; the exit code."""
    recorded = bag.topics()
    try:
        publishers = {t: node.create_publisher(message_class(recorded[t].type_name), t,
                                               _qos(recorded[t].qos_profiles)) for t in topics}
    except DefinitionNotFoundError as error:
        return refuse(NODE_NAME, f'{bag.path}: {error}')
    clock_pub = None
    if not args.no_clock:
        clock_pub = node.create_publisher(Clock, CLOCK_TOPIC, 10)
    count = 0
    wall_start = time.monotonic() + args.delay
    while True:
        first = None
        for message in bag.messages(topics):
            first = message.log_time if first is None else first
            if not _wait_until(wall_start + (message.log_time - first) / 1e9 / args.rate, stop):
                return 0
            if clock_pub is not None:
                clock_pub.publish(clock(message.log_time))
            publishers[message.topic].publish(message.data)
            count += 1
        if not args.loop or first is None:
            break
        wall_start = time.monotonic()
    for publisher in [*publishers.values(), clock_pub]:
        if publisher is not None:   # reliable subscribers get the last messages too
            publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT))
    node.get_logger().info(f'replayed {count} messages of {len(topics)} topics')
    return 0
