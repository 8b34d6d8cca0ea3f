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

from ..node_settings import REPLAY_NAME as NODE_NAME
from ..params import Limit, ParameterError
from ..ros_env import ensure_ament_prefix
from .command_line import refuse, split_ros_args
from .stoppable import run_stoppable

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
    from ..ros.topics import CLOCK_TOPIC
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

    from .replay_node import ReplayNode, play

    def replay(node, stop):
        try:
            return play(node, bag, topics, args, stop)
        except BagError as error:
            return refuse(NODE_NAME, f'{error}; stopped after the readable part')
    return run_stoppable(NODE_NAME, ros, ReplayNode, replay)
