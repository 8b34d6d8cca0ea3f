"""The ``recorder`` node itself, imported with rclpy only when it runs (see :mod:`.recorder`)."""

import time

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from ..logs.bag_writer import CHUNK_SIZE, BagExistsError, BagWriteError, BagWriter
from ..node_settings import RECORDER_NAME as NODE_NAME
from ..node_settings import Setting
from ..params import Limit
from ..ros.node_params import CheckedParameters, declare_settings
from .command_line import refuse
from .recording import Recording, known_topics

SPIN_TIMEOUT = 0.05         # s wall
GRAPH_PERIOD = 0.5          # s wall, how often topics of unknown type are looked up
#: after the stop signal, messages are taken until every topic has either delivered one
#: published after the signal (its writer is past it: DDS delivers a reliable writer's
#: messages in order, so all before it are in) or been quiet for DRAIN_QUIET s wall; at
#: most DRAIN_LIMIT s wall (a sim publishing faster than the bag is written never lets up).
#: Quiet is not done: a sample lost in transport holds every later one of its writer back
#: until the writer's periodic heartbeat (Fast DDS: every 3 s) has it sent again, so the
#: quiet must outlast one heartbeat. At 0.5 s a recorder starved by a second test worker
#: lost the last 4 simulated s of /pitch and 17 s of /thrust of a CI demo
#: (test_recorder_drain.py: 5 of a 20 000-message burst at 0.5 s, every one at 3.5 s).
#: A topic without a writer is done as soon as spins find nothing left to take: no
#: writer can send or repeat a sample, and one that left cleanly (the sim waits for
#: every reader's acknowledgement before it exits) left nothing on the way.
DRAIN_QUIET = 3.5
DRAIN_LIMIT = 10.0
#: spins in a row that took no message before a topic without a writer is done: one
#: spin may have served something else (a parameter service) with messages still queued
IDLE_SPINS = 3


def settings(namespace='/'):
    """The recorder's parameters as settings (read at start-up; ramming_sim.ros.node_params)."""
    return {
        'output': Setting('', None, 'bag directory'),
        'overwrite': Setting(False, None, 'replace an existing bag'),
        'topics': Setting(sorted(known_topics(namespace)), None, 'topics to record'),
        'queue_depth': Setting(10000, Limit(1, 1_000_000, 'messages', 'subscription depth',
                                            low_open=False)),
        'chunk_size': Setting(CHUNK_SIZE, Limit(1024, 1_000_000_000, 'bytes',
                                                'MCAP chunk size', low_open=False)),
        'compression': Setting('zstd', None, 'chunk compression',
                               choices=('zstd', 'lz4', 'none')),
    }


class RecorderNode(CheckedParameters, Node):
    """The recorder's node: its settings, read at start-up (``values``), and nothing else."""

    def __init__(self):
        super().__init__(NODE_NAME, automatically_declare_parameters_from_overrides=True)
        self.values = declare_settings(self, settings(self.get_namespace()), read_only=True)


def record(node, stop):
    """Create the bag and record until SIGINT or SIGTERM; the exit code."""
    value = node.values
    if not value['output']:
        return refuse(NODE_NAME, 'no output bag: pass --ros-args -p output:=DIR')
    try:
        writer = BagWriter(value['output'], overwrite=value['overwrite'],
                           chunk_size=value['chunk_size'], compression=value['compression'])
    except BagExistsError as error:
        return refuse(NODE_NAME, f'{error} (-p overwrite:=true replaces a bag)')
    except BagWriteError as error:
        return refuse(NODE_NAME, f'output = {error}')
    topics = [node.resolve_topic_name(t, only_expand=True) for t in value['topics']]
    recorder = Recording(node, writer, topics, value['queue_depth'])
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    node.get_logger().info(f'recording {len(value["topics"])} topics to {writer.path}')
    next_graph = 0.0
    try:
        while not stop.requested:
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
            if time.monotonic() >= next_graph:
                recorder.poll_graph()
                recorder.poll_scenario()
                recorder.watch_time_base(time.monotonic())
                recorder.release_held()
                next_graph = time.monotonic() + GRAPH_PERIOD
        node.get_logger().info(f'{stop.signal_name}: taking what was published before it '
                               f'(until every topic is past it, without a writer or quiet '
                               f'{DRAIN_QUIET:g} s, at most {DRAIN_LIMIT:g} s), then '
                               'finishing the bag')
        took = drain(executor, recorder, time.time_ns())
        node.get_logger().info(f'{stop.signal_name}: took it in {took:.2f} s')
    except BagWriteError as error:
        return refuse(NODE_NAME, error)
    finally:
        if writer.failed is None:
            recorder.release_held(final=True)
        writer.close()
    node.get_logger().info(f'{stop.signal_name}: wrote {recorder.count} messages to '
                           f'{writer.path}{recorder.lost_line()}')
    return 0


def drain(executor, recorder, stopped_ns):
    """Take what was published before the stop (``stopped_ns``, wall), then return.

    On a loaded machine the recorder runs seconds behind the sim, and
    messages are still on their way when the signal comes; a fixed 0.3 s
    for the backlog lost its end (up to 2.6 simulated s at factor 4, and
    thousands of messages of a burst). What was published after the stop is
    taken but not written, so every topic of the bag ends at the same instant:
    a burst of odom taken past the stop once left the pitch 3 messages short
    of it in a CI run. Returns the seconds it took.
    """
    recorder.cut_ns = stopped_ns
    start = time.monotonic()
    busy, idle = [], 0
    while time.monotonic() < start + DRAIN_LIMIT:
        before = recorder.received
        executor.spin_once(timeout_sec=SPIN_TIMEOUT / 5)
        now = time.monotonic()
        idle = idle + 1 if recorder.received == before else 0
        busy = [topic for topic in sorted(recorder.subscriptions)
                if recorder.last_source.get(topic, 0) <= stopped_ns
                and now - max(recorder.last_taken.get(topic, start), start) <= DRAIN_QUIET
                and not (idle >= IDLE_SPINS and recorder.node.count_publishers(topic) == 0)]
        if not busy:
            return now - start
    recorder.node.get_logger().warning(
        f'still taking messages published before the stop after {DRAIN_LIMIT:g} s: '
        f'the bag may lack the end of {", ".join(busy)}')
    return time.monotonic() - start
