"""The replay node: recorded messages come back in order, unchanged, on time, with /clock.

A bag of numbered odometry and pitch (100 Hz, 3 s) is replayed to a raw
subscriber in the test process: the bytes must equal the recorded ones in
order, and at rate 1 the median timing error (receipt against log time,
about the median latency) must stay below 10 ms. Damaged input replays
its readable part with a warning, or exits 2 with one line.
"""

import time

from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from ros_helpers import Probe, run_node, start_node, stop_node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64

from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.bag_writer import BagWriter

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SECONDS = 3.0
PERIOD_NS = 10_000_000
COUNT = int(SECONDS * 1e9 / PERIOD_NS)
X_STEP = 0.05       # m of odometry x per message: its index
DELAY = 5.0         # s wall for discovery before the first message (2 s was short under load)


def make_bag(path):
    writer = BagWriter(str(path), chunk_size=4096)
    writer.add_topic('/odom', 'nav_msgs/msg/Odometry', [QoSProfile(depth=10)])
    writer.add_topic('/pitch', 'std_msgs/msg/Float64', [QoSProfile(depth=10)])
    for i in range(COUNT):
        stamp = (i + 1) * PERIOD_NS
        odom = Odometry(child_frame_id='base_link')
        odom.header.frame_id = 'odom'
        odom.header.stamp.sec, odom.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
        odom.pose.pose.position.x = X_STEP * i
        writer.write('/odom', stamp, serialize_message(odom))
        writer.write('/pitch', stamp, serialize_message(Float64(data=1e-3 * i)))
    writer.close()
    return path


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    return make_bag(tmp_path_factory.mktemp('replay') / 'run')


@pytest.fixture
def listener():
    probe = Probe('replay_test_listener')
    probe.raw = {'/odom': [], '/pitch': [], '/clock': []}
    qos = QoSProfile(depth=1000)
    for topic, msg_type in (('/odom', Odometry), ('/pitch', Float64), ('/clock', Clock)):
        probe.node.create_subscription(
            msg_type, topic, lambda data, t=topic: probe.raw[t].append((time.monotonic(), data)),
            qos, raw=True)
    yield probe
    probe.close()


def missing(listener):
    """First and last indices of the recorded odometry the listener did not get."""
    got = {round(deserialize_message(d, Odometry).pose.pose.position.x / X_STEP)
           for _, d in listener.raw['/odom']}
    lost = sorted(set(range(COUNT)) - got)
    return f'lost {len(lost)}: {lost[:3]} ... {lost[-3:]}'


def replay(listener, args, env, log_path, expected, timeout=30.0):
    """Run replay to its end while the listener spins; (exit code, output).

    ``expected`` {topic: count}: after the replay's exit (it waits for its
    reliable readers' acknowledgements) the listener spins until it has taken
    that many messages of each topic, or 10 s went by.
    """
    process = start_node('replay', args, env, log_path)
    listener.spin_until(lambda: process.poll() is not None, timeout)
    listener.spin_until(lambda: all(len(listener.raw[t]) >= n for t, n in expected.items()),
                        10.0)
    return stop_node(process, log_path)


def test_replay_equals_the_recording_in_order_content_and_time(bag, listener, ros_env,
                                                               tmp_path):
    recorded = [m for m in Bag(str(bag)).messages(['/odom'])]
    code, output = replay(listener, [str(bag), '--delay', str(DELAY)], ros_env,
                          tmp_path / 'replay.log',
                          {'/odom': len(recorded), '/pitch': COUNT, '/clock': len(recorded)})
    assert code == 0, output
    received = listener.raw['/odom']
    assert len(received) == len(recorded), (missing(listener), output)
    assert [data for _, data in received] == [m.data for m in recorded]
    wall = np.array([t for t, _ in received])
    log = np.array([m.log_time for m in recorded]) / 1e9
    lag = wall - log                    # constant latency aside, receipt follows log time
    error = np.abs(lag - np.median(lag))
    assert np.median(error) < 0.010, f'median timing error {np.median(error) * 1e3:.1f} ms'
    pitch = Bag(str(bag)).messages(['/pitch'])
    assert [d for _, d in listener.raw['/pitch']] == [m.data for m in pitch]
    assert len(listener.raw['/clock']) >= len(recorded)


def test_rate_and_topic_filter(bag, listener, ros_env, tmp_path):
    count = COUNT
    code, output = replay(listener, [str(bag), '--rate', '2.0', '--topics', '/odom',
                                     '--delay', str(DELAY)], ros_env,
                          tmp_path / 'replay.log', {'/odom': count})
    assert code == 0, output
    wall = [t for t, _ in listener.raw['/odom']]
    assert len(wall) == count and not listener.raw['/pitch'], (missing(listener), output)
    assert np.median(np.diff(wall)) == pytest.approx(PERIOD_NS / 1e9 / 2.0, abs=2e-3)


def test_truncated_bag_replays_its_readable_part(bag, listener, ros_env, tmp_path):
    data = (bag / 'run_0.mcap').read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:len(data) // 2])
    readable = sum(1 for _ in Bag(str(cut)).messages(['/odom']))
    code, output = replay(listener, [str(cut), '--delay', str(DELAY)], ros_env,
                          tmp_path / 'replay.log', {'/odom': readable})
    assert code == 0 and 'readable part' in output and 'Traceback' not in output
    assert len(listener.raw['/odom']) == readable > 0


def test_unreadable_input_is_one_line_and_exit_2(ros_env, tmp_path):
    garbage = tmp_path / 'garbage.mcap'
    garbage.write_bytes(b'\x00' * 100)
    for path in (garbage, tmp_path / 'missing'):
        result = run_node('replay', [str(path)], ros_env)
        assert result.returncode == 2
        assert len(result.stderr.strip().splitlines()) == 1 and 'Traceback' not in result.stderr
