"""The recorder, stopped while it runs behind, still writes everything published before."""

import re
import signal
import time

import pytest
from rclpy.duration import Duration
from ros_helpers import Probe, start_node, stop_node
from std_msgs.msg import Float64

from ramming_sim.logs.bag_reader import Bag
from ramming_sim.nodes.recorder_node import DRAIN_QUIET
from ramming_sim.ros.topics import Qos

pytestmark = pytest.mark.ros
BURST = 20000           # messages published before the signal
AFTER_PERIOD = 0.01     # s wall between the messages published after the signal
#: s wall the held recorder stays stopped after the burst: its transport drops what it
#: cannot queue, so the burst has holes that only the writer's heartbeat repairs
HELD = 0.5


def _record_burst(ros_env, tmp_path, held, publish_after, topic='/thrust_cmd',
                  depth=4 * BURST, leave=False):
    """Publish BURST ``topic`` messages, SIGINT the recorder; its bag's values and its log.

    ``held``: the recorder is stopped (SIGSTOP) over the burst and resumed as
    the signal comes, so the whole burst is still to be taken then.
    ``publish_after``: the publisher goes on after the signal, as a running sim
    does; otherwise it is silent, as a held or dead sim is.
    ``leave``: the publisher, once the recorder has acknowledged the burst, is
    destroyed before the signal, as a sim that was stopped first is.
    """
    bag, log = tmp_path / 'run', tmp_path / 'recorder.log'
    recorder = start_node('recorder', ['--ros-args', '-p', f'output:={bag}',
                                       '-p', f'queue_depth:={depth}'], ros_env, log)
    probe = Probe('drain_probe')
    try:
        # a writer history deeper than the burst: reliable KEEP_LAST overwrites samples not
        # yet acknowledged, so a shallower one loses messages whenever the recorder is slow
        publisher = probe.node.create_publisher(Float64, topic, Qos(depth=2 * BURST).profile())
        assert probe.spin_until(lambda: publisher.get_subscription_count() > 0, 60.0), \
            log.read_text()
        probe.spin_for(1.0)                 # the recorder's reader matched, not only seen
        if held:
            recorder.send_signal(signal.SIGSTOP)
        for k in range(BURST):
            publisher.publish(Float64(data=float(k)))
        if held:
            time.sleep(HELD)
            recorder.send_signal(signal.SIGCONT)
        if leave:
            assert publisher.wait_for_all_acked(Duration(seconds=60.0))
            probe.node.destroy_publisher(publisher)
            probe.spin_for(1.0)             # the recorder's graph without the writer
        recorder.send_signal(signal.SIGINT)
        k, end = BURST, time.monotonic() + 60.0
        while recorder.poll() is None and time.monotonic() < end:
            if publish_after:
                publisher.publish(Float64(data=float(k)))
                k += 1
            time.sleep(AFTER_PERIOD)
    finally:
        code, output = stop_node(recorder, log)
        probe.close()
    assert code == 0, output
    read = Bag(str(bag))
    return [read.decode(m).data for m in read.messages([topic])], output


def test_sigint_in_a_backlog_writes_every_message_received(ros_env, tmp_path):
    """A burst as fast as the probe publishes, SIGINT at its end, the publisher going on.

    Every message published before the signal must be in the bag, in order.
    """
    values, _ = _record_burst(ros_env, tmp_path, held=False, publish_after=True)
    assert len(values) >= BURST
    assert values == [float(k) for k in range(len(values))]


def test_a_held_recorder_waits_for_the_burst_its_transport_dropped(ros_env, tmp_path):
    """The burst reaches a stopped recorder, the publisher is silent after the signal.

    The transport drops what the stopped reader cannot queue; DDS's reliable
    delivery holds every later sample back until the writer's next heartbeat
    (3 s) has the lost ones sent again, so the recorder must not take a quiet
    topic for a drained one sooner (at 0.5 s of quiet the bag held 5 of the
    20 000). Every message, in order, and none after.
    """
    values, output = _record_burst(ros_env, tmp_path, held=True, publish_after=False)
    assert values == [float(k) for k in range(BURST)]
    assert 'lost before they reached the recorder' not in output


def test_a_topic_whose_writer_left_is_taken_without_waiting_for_quiet(ros_env, tmp_path):
    """The publisher leaves after its burst is acknowledged, then the recorder is stopped.

    No writer is left to send or repeat a sample, so the recorder takes what
    its queue holds and finishes: the drain it logs is shorter than the quiet
    a topic with a writer gets (DRAIN_QUIET), and the bag holds the burst.
    """
    values, output = _record_burst(ros_env, tmp_path, held=False, publish_after=False,
                                   leave=True)
    assert values == [float(k) for k in range(BURST)]
    took = float(re.search(r'SIGINT: took it in ([0-9.]+) s', output)[1])
    assert took < DRAIN_QUIET, output


#: the held recorder's subscription depth in the loss test: far less than the burst
SHALLOW = 100


def test_messages_lost_past_the_queue_depth_are_counted_and_said(ros_env, tmp_path):
    """A recorder held over a burst deeper than its ``queue_depth`` loses messages, and says so.

    Its reader keeps only the newest SHALLOW of a topic; the writer numbers its
    samples, so the numbers the recorder never took after the first it took are
    the messages lost (what a writer sent before a reader's first message is not
    counted: a recorder started late never had it): from the first message in
    the bag on, the bag's plus the lost make the burst, and a warning and the
    last line name the topic and the count.
    """
    values, output = _record_burst(ros_env, tmp_path, held=True, publish_after=False,
                                   topic='/pitch', depth=SHALLOW)
    assert values == sorted(values) and len(values) < BURST
    lost = int(re.search(r'lost before they reached the recorder: /pitch (\d+)', output)[1])
    assert lost == BURST - int(values[0]) - len(values), output
    assert values[-1] == BURST - 1.0
    assert re.search(r'WARN.*/pitch: \d+ messages lost before they reached the recorder',
                     output), output
