"""Topics as numpy columns (logs/bag_columns.py): the numbers of decoding message by message.

Bags written here with rclpy's serializer hold the layouts the sim writes
(fixed frame ids), layouts that are not fixed (frame ids that change, in
length or only in content) and a type the fast path does not know; every
column must equal the field of mcap_ros2's decoding of each message, NaN
and infinities included, and only fixed layouts may skip that decoding.
"""

import math

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from std_msgs.msg import Float32, Float64

from ramming_sim.logs.bag_columns import read_columns
from ramming_sim.logs.bag_reader import Bag, get_field
from ramming_sim.logs.bag_writer import BagWriter

STAMP = ('header.stamp.sec', 'header.stamp.nanosec')
ODOM = STAMP + ('pose.pose.position.x', 'pose.pose.position.z', 'pose.pose.orientation.y',
                'pose.pose.orientation.w', 'twist.twist.linear.x', 'twist.twist.linear.z')
WRENCH = STAMP + ('wrench.force.x', 'wrench.force.z', 'wrench.torque.y')
COUNT = 300
#: not NaN first: a first message with a NaN never matches its decoding (NaN != NaN), so
#: its topic would be decoded message by message (the same numbers, slower)
SPECIAL = (1.6e6, math.nan, math.inf, -math.inf, -0.0, 5e-324)


def _odom(i, frame='odom'):
    msg = Odometry()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(i * 10_000_000, 1_000_000_000)
    msg.header.frame_id, msg.child_frame_id = frame, 'base_link'
    angle = 0.001 * i
    msg.pose.pose.position.x, msg.pose.pose.position.z = 0.37 * i, -0.01 * i
    msg.pose.pose.orientation.y, msg.pose.pose.orientation.w = math.sin(angle), math.cos(angle)
    msg.twist.twist.linear.x, msg.twist.twist.linear.z = 5.0 - 0.01 * i, 0.002 * i
    msg.pose.covariance = [float(k + i) for k in range(36)]
    return msg


def _wrench(i):
    msg = WrenchStamped()
    msg.header.stamp.sec, msg.header.stamp.nanosec = i, 7 * i
    msg.header.frame_id = 'base_link'
    msg.wrench.force.x = SPECIAL[i % len(SPECIAL)]
    msg.wrench.force.z, msg.wrench.torque.y = -1e7 * i, 1e-3 * i
    return msg


def _bag(path, messages, serialize=lambda topic, i, msg: serialize_message(msg)):
    """A bag of ``messages``: {topic: (type name, [message])}, interleaved in log time."""
    writer = BagWriter(str(path))
    for topic, (type_name, _) in messages.items():
        writer.add_topic(topic, type_name)
    for i in range(COUNT):
        for k, (topic, (_, msgs)) in enumerate(messages.items()):
            if i < len(msgs):
                writer.write(topic, i * 1000 + k, serialize(topic, i, msgs[i]))
    writer.close()
    return Bag(str(path))


def _expected(bag, topic, fields):
    decoded = [bag.decode(m) for m in bag.messages([topic])]
    return {name: [get_field(msg, name) for msg in decoded] for name in fields}


def _assert_columns_equal_decoding(bag, fields):
    read = read_columns(bag, fields)
    for topic, names in fields.items():
        expected = _expected(bag, topic, names)
        assert list(read[topic]['log_time']) == [m.log_time for m in bag.messages([topic])]
        for name in names:
            np.testing.assert_array_equal(read[topic][name], np.array(expected[name]),
                                          err_msg=f'{topic} {name}')
            assert [math.copysign(1.0, v) for v in read[topic][name]] == \
                [math.copysign(1.0, v) for v in expected[name]], (topic, name)


def _decodes(bag, monkeypatch):
    """A counter of the bag's message-by-message decodings."""
    calls = []
    decode = bag.decode
    monkeypatch.setattr(bag, 'decode', lambda message: calls.append(message) or decode(message))
    return calls


def test_fixed_layouts_are_cut_from_the_bytes_with_the_decoded_values(tmp_path, monkeypatch):
    thrust = [Float64(data=SPECIAL[i % len(SPECIAL)] * (i + 1)) for i in range(COUNT)]
    bag = _bag(tmp_path / 'sim', {
        '/odom': ('nav_msgs/msg/Odometry', [_odom(i) for i in range(COUNT)]),
        '/ice_force': ('geometry_msgs/msg/WrenchStamped', [_wrench(i) for i in range(COUNT)]),
        '/thrust': ('std_msgs/msg/Float64', thrust),
        '/silent': ('std_msgs/msg/Float64', [])})
    fields = {'/odom': ODOM, '/ice_force': WRENCH, '/thrust': ('data',), '/silent': ('data',)}
    calls = _decodes(bag, monkeypatch)
    read = read_columns(bag, fields)
    # each fixed topic decodes its first message once: mcap_ros2's decoding, from which
    # the layout is learnt and against which the columns' first row is checked
    assert len(calls) == 3 and len(read['/silent']['data']) == 0
    assert read['/odom']['header.stamp.sec'].dtype == np.int32
    _assert_columns_equal_decoding(bag, fields)


#: the alignment padding of the layouts above: CDR leaves its bytes undefined (rclpy's
#: serializer writes whatever its buffer held), so they may differ message to message
PADDING = {'/odom': (21, 22, 23, 38, 39, 40, 41, 42, 43), '/ice_force': (26, 27)}


def _with_padding(topic, i, msg):
    data = bytearray(serialize_message(msg))
    for k in PADDING[topic]:
        data[k] = (i * 37 + k) % 256
    return bytes(data)


def test_padding_bytes_that_differ_keep_the_fixed_layout(tmp_path, monkeypatch):
    bag = _bag(tmp_path / 'padding', {
        '/odom': ('nav_msgs/msg/Odometry', [_odom(i) for i in range(COUNT)]),
        '/ice_force': ('geometry_msgs/msg/WrenchStamped', [_wrench(i) for i in range(COUNT)])},
        _with_padding)
    fields = {'/odom': ODOM, '/ice_force': WRENCH}
    calls = _decodes(bag, monkeypatch)
    read_columns(bag, fields)
    assert len(calls) == 2
    _assert_columns_equal_decoding(bag, fields)


@pytest.mark.parametrize('frames', [('odom', 'map'), ('odom', 'map0')],
                         ids=['lengths_differ', 'bytes_differ'])
def test_frame_ids_that_change_are_decoded_message_by_message(tmp_path, monkeypatch, frames):
    odom = [_odom(i, frames[i % 2]) for i in range(COUNT)]
    bag = _bag(tmp_path / 'frames', {'/odom': ('nav_msgs/msg/Odometry', odom)})
    calls = _decodes(bag, monkeypatch)
    read_columns(bag, {'/odom': ODOM})
    assert len(calls) > COUNT
    _assert_columns_equal_decoding(bag, {'/odom': ODOM})


def test_a_type_without_a_fixed_layout_is_decoded(tmp_path):
    bag = _bag(tmp_path / 'float32', {
        '/thrust': ('std_msgs/msg/Float32', [Float32(data=0.5 * i) for i in range(COUNT)])})
    _assert_columns_equal_decoding(bag, {'/thrust': ('data',)})
