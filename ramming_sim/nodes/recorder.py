"""ROS 2 node ``recorder``: the sim's and the autopilot's topics into a rosbag2 MCAP bag.

Run as ``recorder --ros-args -p output:=run``: writes ``run/run_0.mcap`` and
``run/metadata.yaml`` as ``ros2 bag record -s mcap`` does (see
:mod:`ramming_sim.logs.bag_writer`) and refuses an existing ``run/`` unless
``-p overwrite:=true``. Parameters:

- ``output`` (string): bag directory; ``overwrite`` (bool, false);
- ``topics`` (string array): topics to record; default the sim's topic table,
  ``thrust_cmd`` and ``autopilot/phase``, resolved in the recorder's namespace
  (``-r __ns:=/ship_a``: ``/ship_a/odom``, ...; ``/clock`` stays absolute), as
  are relative names given. Types of other names are taken from the graph when
  they appear;
- ``queue_depth`` (int, 10000): subscription depth, 100 s of the 100 Hz topics, so
  nothing is dropped while the recorder is starved of CPU (1000 lost 16 messages
  in a demo at real-time factor 3 on a loaded machine);
- ``chunk_size`` (int, bytes), ``compression`` (zstd, lz4 or none).

Messages are received serialized and written as they are. Log time is
simulated time: the header stamp for stamped types (``/clock`` its own
time); for the others, the simulated time when they were published
(:mod:`ramming_sim.logs.publication_time`: the sim's ``odom`` is always
subscribed as the time base, recorded or not). The recorder outlives a
killed sim: one warning line tells the gap in odom, and a new sim's stamps
are logged after the old one's (:mod:`ramming_sim.logs.sim_epochs`). The
scenario record (every parameter, hull geometry) comes from the parameter
service of the node publishing ``odom``. SIGINT and SIGTERM finalise the bag (exit 0); a bad
parameter, an existing bag or an output that cannot be created exits 2 with a
one-line reason, and so does a failed write (a full disk): the line says how
many messages the bag holds, readable as a cut bag.
"""

import argparse
import struct
import sys
import time

from ..conventions import stamp_ns
from ..logs.publication_time import PublicationTime
from ..logs.sim_epochs import SimEpochs
from .command_line import refuse, split_ros_args
from .stoppable import run_stoppable

NODE_NAME = 'recorder'
SPIN_TIMEOUT = 0.05         # s wall
GRAPH_PERIOD = 0.5          # s wall, how often topics of unknown type are looked up
SCENARIO_TIMEOUT = 60.0     # s wall from the first odom publisher to its answer
#: s wall: a request sent while the service's reply writer has not yet matched this
#: client's reader gets no answer (a start-up race of ROS 2 services; a CI demo lost its
#: scenario record to it), so an unanswered request is sent again after this long
SCENARIO_RETRY = 2.0
#: after the stop signal, messages are taken until every topic has either delivered one
#: published after the signal (its writer is past it: DDS delivers a reliable writer's
#: messages in order, so all before it are in) or been quiet for DRAIN_QUIET s wall; at
#: most DRAIN_LIMIT s wall (a sim publishing faster than the bag is written never lets up)
DRAIN_QUIET = 0.5
DRAIN_LIMIT = 10.0
TIME_BASE = '/odom'
#: rmw's placeholders for the node of an endpoint whose node is not yet discovered
#: (rmw_dds_common's graph cache)
UNKNOWN_NODE = ('_NODE_NAME_UNKNOWN_', '_NODE_NAMESPACE_UNKNOWN_')
#: relative, as the autopilot names them: resolved in the recorder's namespace (and its
#: ram results, ros/ram_result.py)
AUTOPILOT_TOPICS = (('thrust_cmd', 'std_msgs/msg/Float64', False),
                    ('autopilot/phase', 'std_msgs/msg/String', True))   # transient local
_STAMP_FIRST = ('std_msgs/Header', 'builtin_interfaces/Time')


def known_topics(namespace='/'):
    """{absolute name: (type name, transient local)} of the sim's and autopilot's topics.

    Relative names are resolved in ``namespace`` (the recorder's, so a recorder run
    with ``-r __ns:=/ship_a`` records ``/ship_a/odom``); ``/clock`` stays absolute.
    """
    from ..logs.offline import absolute
    from ..logs.schemas import type_name_of
    from ..ros import ram_result
    from ..ros.topics import topic_table
    known = {absolute(t.name, namespace): (type_name_of(t.type), t.qos.transient_local)
             for t in topic_table()}
    autopilot = AUTOPILOT_TOPICS + ((ram_result.TOPIC, ram_result.TYPE_NAME,
                                     ram_result.QOS.transient_local),)
    known.update({absolute(name, namespace): (type_name, latched)
                  for name, type_name, latched in autopilot})
    return known


def stamp_of(data):
    """Stamp (ns) of CDR ``data`` whose first field is a Time (alone or in a Header)."""
    endian = '<' if data[1] == 1 else '>'
    return stamp_ns(*struct.unpack_from(endian + 'iI', data, 4))


class Recording:
    """One recording by the recorder node: its subscriptions, bag channels and scenario record."""

    def __init__(self, node, writer, topics, depth):
        from ..logs.schemas import first_field_type
        self.node, self.writer, self.depth = node, writer, depth
        self._first_field = first_field_type
        self.known = known_topics(node.get_namespace())
        self.pending = [t for t in topics if t not in self.known]
        self.subscriptions = {}
        self.registered = set()     # topics with a channel in the bag
        self.count = 0              # messages written
        self.last_source = {}       # topic: source timestamp (ns, wall) of its last message
        self.last_taken = {}        # topic: when its last message was taken (s, monotonic)
        self.scenario_done = False
        self._client = None
        self._scenario_future = None
        self._scenario_deadline = None  # set once a node publishes odom
        self._requested_at = 0.0        # s wall, when the pending request was sent
        self._names = None
        self._values = {}               # the sim's parameters answered so far
        self.times = PublicationTime()
        self.epochs = SimEpochs()
        self.recorded = set(topics)
        self.cut_ns = None              # wall ns: messages published later are not written
        for topic in topics:
            if topic in self.known:
                self._subscribe(topic, *self.known[topic])
        # the time base of unstamped messages: the sim's odom, recorded or not
        self.time_base = next((t for t in topics if t.endswith(TIME_BASE)),
                              node.resolve_topic_name(TIME_BASE[1:], only_expand=True))
        if self.time_base not in self.subscriptions and self.time_base in self.known:
            self._subscribe(self.time_base, *self.known[self.time_base])

    def _subscribe(self, topic, type_name, latched):
        from ..logs.schemas import message_class
        from ..ros.bursts import subscribe_in_bursts
        from ..ros.topics import Qos
        qos = Qos(transient_local=latched, depth=self.depth).profile()
        stamped = self._first_field(type_name) in _STAMP_FIRST
        self.subscriptions[topic] = subscribe_in_bursts(
            self.node, message_class(type_name), topic,
            lambda data, info: self._received(topic, type_name, stamped, data, info),
            qos, raw=True)

    def _received(self, topic, type_name, stamped, data, info):
        wall = time.monotonic_ns()
        source = info['source_timestamp']
        self.last_source[topic], self.last_taken[topic] = source, wall * 1e-9
        # after the stop, the time base still dates the unstamped messages held before it
        before_cut = self.cut_ns is None or source <= self.cut_ns
        stamp = stamp_of(data) if stamped else None
        if topic == self.time_base:
            stamp, gap = self.epochs.time_base(topic, stamp, source)
            if gap is not None:
                self.node.get_logger().warning(gap.line())
            released = self.times.time_base(source, stamp, wall)
        elif stamped:
            stamp = self.epochs.log_time(topic, stamp, source)
            released = []
        elif before_cut:
            released = self.times.unstamped(source, (topic, type_name, data), wall)
        else:
            released = []
        if stamped and before_cut and topic in self.recorded:
            self._write(topic, type_name, data, stamp)
        self._write_released(released)

    def _write(self, topic, type_name, data, log_time):
        if topic not in self.registered:
            self.registered.add(topic)
            offered = [i.qos_profile for i in self.node.get_publishers_info_by_topic(topic)]
            self.writer.add_topic(topic, type_name, offered)
        self.writer.write(topic, log_time, data)
        self.count += 1

    def _write_released(self, released):
        for (topic, type_name, data), log_time in released:
            self._write(topic, type_name, data, log_time)

    def release_held(self, final=False):
        """Write unstamped messages held too long (or, when ``final``, all of them)."""
        self._write_released(self.times.flush() if final
                             else self.times.expire(time.monotonic_ns()))

    def poll_graph(self):
        """Subscribe to wanted topics of unknown type once a publisher shows their type."""
        types = dict(self.node.get_topic_names_and_types())
        for topic in list(self.pending):
            if topic in types and '/msg/' in types[topic][0]:
                self._subscribe(topic, types[topic][0], False)
                self.pending.remove(topic)

    def poll_scenario(self):
        """Ask the node publishing odom for its parameters; write the scenario record once."""
        if self.scenario_done:
            return
        if self._scenario_future is None:
            self._request_scenario()
        elif self._scenario_future.done():
            self._take_scenario(self._scenario_future.result())
        elif time.monotonic() - self._requested_at > SCENARIO_RETRY:
            self._scenario_future.cancel()
            self._scenario_future = None
            self._request_scenario()
        if (not self.scenario_done and self._scenario_deadline is not None
                and time.monotonic() > self._scenario_deadline):
            self.node.get_logger().warning('the sim did not answer for its parameters: the '
                                           'bag has no scenario record (the report assumes '
                                           'the default hull)')
            self.scenario_done = True

    def _request_scenario(self):
        from rcl_interfaces.srv import GetParameters

        from ..node_settings import PROFILE, PROFILE_POINTS
        from ..params import names
        if self._client is None:
            odom = next((t for t in self.subscriptions if t.endswith('/odom')), None)
            publishers = self.node.get_publishers_info_by_topic(odom) if odom else []
            # discovery can report the odom writer before the node it belongs to: its
            # names are placeholders then (a client on them waits forever), so ask later
            if not publishers or {publishers[0].node_name,
                                  publishers[0].node_namespace} & set(UNKNOWN_NODE):
                return
            ns = publishers[0].node_namespace.rstrip('/')
            self._client = self.node.create_client(
                GetParameters, f'{ns}/{publishers[0].node_name}/get_parameters')
            self._scenario_deadline = time.monotonic() + SCENARIO_TIMEOUT
        if self._client.service_is_ready():
            # the profile's points only from a sim on a profile: a name the node has not
            # declared empties rclpy's whole answer
            self._names = [PROFILE_POINTS] if self._values else names() + [PROFILE]
            self._scenario_future = self._client.call_async(
                GetParameters.Request(names=self._names))
            self._requested_at = time.monotonic()

    def _take_scenario(self, response):
        """Keep the values answered; ask for the profile's points next, or write the record."""
        from rclpy.parameter import parameter_value_to_python

        from ..node_settings import PROFILE, PROFILE_POINTS
        self._scenario_future = None
        if len(response.values) != len(self._names):
            self.node.get_logger().warning(
                'the sim lacks parameters the recorder asked for (not a ramming_sim sim of '
                'this version?): the bag has no scenario record')
            self.scenario_done = True
            return
        self._values.update({n: parameter_value_to_python(v)
                             for n, v in zip(self._names, response.values)})
        if self._values.get(PROFILE) and PROFILE_POINTS not in self._values:
            self._request_scenario()
        else:
            self._write_scenario(dict(self._values))

    def _write_scenario(self, values):
        from ..core.profile import ThicknessProfile
        from ..logs.scene import SCENARIO_RECORD, scenario_record
        from ..node_settings import PROFILE, PROFILE_POINTS
        from ..params import ParameterError, Scenario
        points = values.pop(PROFILE_POINTS, None)
        path = values.pop(PROFILE, None)
        try:
            scenario = Scenario().with_values({n: v for n, v in values.items()
                                               if isinstance(v, (int, float))})
            profile = None if not points else (path or '', ThicknessProfile.from_flat(points))
        except (ParameterError, ValueError) as error:
            self.node.get_logger().warning(f'scenario of the sim refused ({error}): no record')
        else:
            self.writer.add_metadata(SCENARIO_RECORD, scenario_record(scenario, profile=profile))
            self.node.get_logger().info(
                "scenario record written from the sim's parameters"
                + ('' if profile is None else
                   f', with its thickness profile ({len(profile[1].x)} points)'))
        self.scenario_done = True


def _parser():
    return argparse.ArgumentParser(
        prog=NODE_NAME, description=__doc__.split('\n')[0],
        epilog='ROS arguments follow --ros-args, e.g. --ros-args -p output:=run '
               '-p overwrite:=true (docs/logs.md)')



def record(node, stop):
    """Create the bag and record until SIGINT or SIGTERM; the exit code."""
    from rclpy.executors import SingleThreadedExecutor

    from ..logs.bag_writer import BagExistsError, BagWriteError, BagWriter
    from ..ros.node_params import declare_settings
    value = declare_settings(node, settings(node.get_namespace()), read_only=True)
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
                recorder.release_held()
                next_graph = time.monotonic() + GRAPH_PERIOD
        drain(executor, recorder, time.time_ns())
    except BagWriteError as error:
        return refuse(NODE_NAME, error)
    finally:
        if writer.failed is None:
            recorder.release_held(final=True)
        writer.close()
    node.get_logger().info(f'{stop.signal_name}: wrote {recorder.count} messages to '
                           f'{writer.path}')
    return 0


def drain(executor, recorder, stopped_ns):
    """Take what was published before the stop (``stopped_ns``, wall), then return.

    On a loaded machine the recorder runs seconds behind the sim, and
    messages are still on their way when the signal comes; a fixed 0.3 s
    for the backlog lost its end (up to 2.6 simulated s at factor 4, and
    thousands of messages of a burst). What was published after the stop is
    taken but not written, so every topic of the bag ends at the same instant:
    a burst of odom taken past the stop once left the pitch 3 messages short
    of it in a CI run.
    """
    recorder.cut_ns = stopped_ns
    start = time.monotonic()
    while time.monotonic() < start + DRAIN_LIMIT:
        executor.spin_once(timeout_sec=SPIN_TIMEOUT / 5)
        now = time.monotonic()
        if all(recorder.last_source.get(topic, 0) > stopped_ns
               or now - max(recorder.last_taken.get(topic, start), start) > DRAIN_QUIET
               for topic in recorder.subscriptions):
            return


def settings(namespace='/'):
    """The recorder's parameters as settings (read at start-up; ramming_sim.ros.node_params)."""
    from ..logs.bag_writer import CHUNK_SIZE
    from ..node_settings import Setting
    from ..params import Limit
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


def _make_node():
    from rclpy.node import Node

    from ..ros.node_params import CheckedParameters

    class Recorder(CheckedParameters, Node):
        pass
    return Recorder(NODE_NAME, automatically_declare_parameters_from_overrides=True)


def main(argv=None):
    """Entry point of ``ros2 run ramming_sim recorder``: --help needs no ROS."""
    argv = sys.argv[1:] if argv is None else argv
    _parser().parse_args(split_ros_args(argv)[0])
    return run_stoppable(NODE_NAME, argv, _make_node, record)
