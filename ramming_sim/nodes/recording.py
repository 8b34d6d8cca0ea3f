"""What the ``recorder`` node records and how: subscriptions, bag channels, log times, scenario.

:class:`Recording` belongs to one :class:`~.recorder_node.RecorderNode`
(see :mod:`.recorder` for the node's behaviour): every message is received
serialized and written as it is, at its log time (the header stamp, or the
simulated time of publication, :mod:`ramming_sim.logs.publication_time`);
the scenario record is asked of the node publishing ``odom``.
"""

import struct
import time

from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python

from ..conventions import stamp_ns
from ..core.profile import ThicknessProfile
from ..logs.offline import absolute
from ..logs.publication_time import PublicationTime
from ..logs.scene import SCENARIO_RECORD, scenario_record
from ..logs.schemas import first_field_type, message_class, type_name_of
from ..logs.sim_epochs import SimEpochs
from ..node_settings import PROFILE, PROFILE_POINTS
from ..params import ParameterError, Scenario, names
from ..ros import ram_result
from ..ros.bursts import subscribe_in_bursts
from ..ros.topics import Qos, topic_table

SCENARIO_TIMEOUT = 60.0     # s wall from the first odom publisher to its answer
#: s wall: a request sent while the service's reply writer has not yet matched this
#: client's reader gets no answer (a start-up race of ROS 2 services; a CI demo lost its
#: scenario record to it), so an unanswered request is sent again after this long
SCENARIO_RETRY = 2.0
TIME_BASE = '/odom'
#: s wall: the time base (odom), heard before, silent this long is said once, while it
#: lasts (the gap itself is told when odom returns: :mod:`ramming_sim.logs.sim_epochs`)
SILENCE = 3.0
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
        self.node, self.writer, self.depth = node, writer, depth
        self.known = known_topics(node.get_namespace())
        self.single_writer = {absolute(t.name, node.get_namespace()) for t in topic_table()
                              if t.qos.depth > 1}
        self.pending = [t for t in topics if t not in self.known]
        self.subscriptions = {}
        self.registered = set()     # topics with a channel in the bag
        self.count = 0              # messages written
        self.last_source = {}       # topic: source timestamp (ns, wall) of its last message
        self.last_taken = {}        # topic: when its last message was taken (s, monotonic)
        self.received = 0           # messages taken, written or not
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
        self._silence_told = False      # the time base's current silence has been said
        self.sequence = {}              # topic: (sequence number, source ns), last counted
        self.lost = {}                  # topic: messages its writer sent that never came
        for topic in topics:
            if topic in self.known:
                self._subscribe(topic, *self.known[topic])
        # the time base of unstamped messages: the sim's odom, recorded or not
        self.time_base = next((t for t in topics if t.endswith(TIME_BASE)),
                              node.resolve_topic_name(TIME_BASE[1:], only_expand=True))
        if self.time_base not in self.subscriptions and self.time_base in self.known:
            self._subscribe(self.time_base, *self.known[self.time_base])

    def _subscribe(self, topic, type_name, latched):
        qos = Qos(transient_local=latched, depth=self.depth).profile()
        stamped = first_field_type(type_name) in _STAMP_FIRST
        self.subscriptions[topic] = subscribe_in_bursts(
            self.node, message_class(type_name), topic,
            lambda data, info: self._received(topic, type_name, stamped, data, info),
            qos, raw=True)

    def _received(self, topic, type_name, stamped, data, info):
        wall = time.monotonic_ns()
        source = info['source_timestamp']
        self._count_lost(topic, info.get('publication_sequence_number'), source)
        self.last_source[topic], self.last_taken[topic] = source, wall * 1e-9
        self.received += 1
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

    def _count_lost(self, topic, sequence, source):
        """Count what a writer published that this reader never got, and say it once a topic.

        DDS numbers each writer's samples 1, 2, ... and a reliable reader gets
        them in order, so a number skipped is a message lost for good (the
        writer's or this reader's history overwrote it before it was taken:
        the recorder far behind its ``queue_depth``). A number that goes back is
        a new writer (a new sim), and what a writer sent before the first message
        taken of it is not counted (a recorder started late never had it); a
        message published (``source``, wall ns) before the last one counted is a
        late one of an old writer, not counted either.
        The sim's topics only: ``thrust_cmd`` can have two writers (an autopilot
        and a telegraph), whose numbers interleave, and the sim's ``/clock``
        writer keeps only its newest message.
        """
        if sequence is None or topic not in self.single_writer:
            return
        last, last_source = self.sequence.get(topic, (None, 0))
        if source < last_source:
            return
        self.sequence[topic] = (sequence, source)
        if last is None or sequence <= last + 1:
            return
        if topic not in self.lost:
            self.node.get_logger().warning(
                f'{topic}: {sequence - last - 1} messages lost before they reached the '
                f'recorder (it fell more than queue_depth = {self.depth} behind); the '
                'count at the end says how many in all')
        self.lost[topic] = self.lost.get(topic, 0) + sequence - last - 1

    def lost_line(self):
        """'' or '; lost before they reached the recorder: /pitch 413, ...' for the last line."""
        if not self.lost:
            return ''
        return '; lost before they reached the recorder: ' + ', '.join(
            f'{topic} {count}' for topic, count in sorted(self.lost.items()))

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

    def watch_time_base(self, now):
        """Say once when the time base, heard before, has been silent ``SILENCE`` s (wall).

        A sim that dies, hangs, is paused or loses its network would otherwise
        leave the recorder without a word until odom returns, or for good.
        ``now``: time.monotonic().
        """
        last = self.last_taken.get(self.time_base)
        if last is None or now - last < SILENCE:
            self._silence_told = False
            return
        if not self._silence_told:
            self._silence_told = True
            self.node.get_logger().warning(
                f'{self.time_base} silent for {now - last:.1f} s of wall time: the sim is '
                'stopped, paused or out of reach; recording goes on')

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
