"""ROS 2 node ``replay``: republish a recorded bag with its original timing, as ``ros2 bag play``.

Run as ``replay BAG [--rate 2.0] [--loop] [--topics /odom /pitch] [--delay 1.0]``.
Every recorded message is published, serialized as it was recorded, on its
topic with the recorded QoS (reliability, durability), at wall time
``start + (log time - first log time) / rate``; ``/clock`` follows the log
time (the recorded ``/clock`` is not replayed; ``--no-clock`` replays it
instead of generating it). A damaged file replays what is readable, saying
so; an unreadable one, or one whose channels are not cdr with ros2msg schemas
(a foreign MCAP), exits 2 with one line. SIGINT and SIGTERM stop (exit 0).
"""

import argparse
import sys
import time

from ..params import Limit, ParameterError
from ..ros_env import ensure_ament_prefix
from .command_line import refuse, split_ros_args
from .stoppable import run_stoppable

NODE_NAME = 'replay'
CLOCK_TOPIC = '/clock'
MIN_DEPTH = 100             # publisher history: enough for reliable 100 Hz topics
ACK_TIMEOUT = 4.0           # s wall for acknowledgements (Fast DDS heartbeats come every 3 s)
RATE = Limit(0.0, 1000.0, '1', 'playback rate, log seconds per wall second')
DELAY = Limit(0.0, 3600.0, 's', 'wall seconds before the first message', low_open=False)


def _parser():
    parser = argparse.ArgumentParser(prog=NODE_NAME, description=__doc__.split('\n')[0])
    parser.add_argument('bag', help='bag directory or .mcap file')
    parser.add_argument('--rate', type=float, default=1.0,
                        help='playback rate, log seconds per wall second (default 1)')
    parser.add_argument('--loop', action='store_true', help='start again at the end')
    parser.add_argument('--topics', nargs='+', metavar='TOPIC', help='only these topics')
    parser.add_argument('--delay', type=float, default=1.0, metavar='S',
                        help='wall seconds between creating the publishers and the first '
                             'message, for discovery (default 1)')
    parser.add_argument('--no-clock', action='store_true',
                        help='do not generate /clock (replay a recorded one instead)')
    return parser


def _qos(profiles):
    """The publisher QoS of a topic's recorded offered profiles (rosbag2 v9 dicts)."""
    from ..ros.topics import Qos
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
    from rclpy.duration import Duration

    from ..logs.schemas import DefinitionNotFoundError, message_class
    from ..ros.messages import clock
    recorded = bag.topics()
    try:
        publishers = {t: node.create_publisher(message_class(recorded[t].type_name), t,
                                               _qos(recorded[t].qos_profiles)) for t in topics}
    except DefinitionNotFoundError as error:
        return refuse(NODE_NAME, f'{bag.path}: {error}')
    clock_pub = None
    if not args.no_clock:
        from rosgraph_msgs.msg import Clock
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


def _checked_node():
    """The replay node: it has no parameters, so any name given is refused (ParameterError)."""
    from rclpy.node import Node

    from ..ros.node_params import CheckedParameters, declare_settings

    class Replay(CheckedParameters, Node):
        pass
    node = Replay(NODE_NAME, automatically_declare_parameters_from_overrides=True)
    try:
        declare_settings(node, {})
    except ParameterError as error:
        node.destroy_node()
        raise ParameterError(f'{error}: its settings are the options --rate, --loop, '
                             '--topics, --delay, --no-clock') from None
    return node


def main(argv=None):
    """Entry point of ``ros2 run ramming_sim replay BAG``."""
    argv = sys.argv[1:] if argv is None else argv
    own, ros = split_ros_args(argv)
    args = _parser().parse_args(own)
    try:
        RATE.check(args.rate, '--rate')
        DELAY.check(args.delay, '--delay')
    except ParameterError as error:
        return refuse(NODE_NAME, error)
    ensure_ament_prefix()
    from ..logs.bag_reader import Bag, BagError
    try:
        bag = Bag(args.bag)
    except BagError as error:
        return refuse(NODE_NAME, error)
    if bag.damage:
        print(f'{NODE_NAME}: warning: {bag.damage}; replaying the readable part',
              file=sys.stderr)
    recorded = bag.topics()
    topics = args.topics or [t for t in recorded if args.no_clock or t != CLOCK_TOPIC]
    missing = [t for t in topics if t not in recorded]
    if missing:
        return refuse(NODE_NAME, f'{missing[0]}: not in the bag (it has '
                                 f'{", ".join(sorted(recorded))})')
    try:
        bag.check_ros2(topics)
    except BagError as error:
        return refuse(NODE_NAME, error)

    def replay(node, stop):
        try:
            return play(node, bag, topics, args, stop)
        except BagError as error:
            return refuse(NODE_NAME, f'{error}; stopped after the readable part')
    return run_stoppable(NODE_NAME, ros, _checked_node, replay)
