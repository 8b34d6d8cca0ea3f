"""The recorder, stopped while it runs behind, still writes everything published before."""

import signal
import time

import pytest
from ros_helpers import Probe, start_node, stop_node
from std_msgs.msg import Float64

from ramming_sim.logs.bag_reader import Bag
from ramming_sim.ros.topics import Qos

pytestmark = pytest.mark.ros
BURST = 20000           # messages published while the recorder is held
AFTER_PERIOD = 0.01     # s wall between the messages published after the signal


def test_sigint_in_a_backlog_writes_every_message_received(ros_env, tmp_path):
    """A burst of ``/thrust_cmd`` while the recorder is held (SIGSTOP), SIGINT as it resumes.

    So the whole burst is still to be taken when the signal comes, as when a
    loaded machine starves the recorder; the publisher goes on, as a running
    sim does. Every message published before the signal must be in the bag,
    in order, none lost.
    """
    bag, log = tmp_path / 'run', tmp_path / 'recorder.log'
    recorder = start_node('recorder', ['--ros-args', '-p', f'output:={bag}',
                                       '-p', f'queue_depth:={4 * BURST}'], ros_env, log)
    probe = Probe('drain_probe')
    try:
        # a writer history deeper than the burst: reliable KEEP_LAST overwrites samples not
        # yet acknowledged, so a shallower one loses messages whenever the recorder is slow
        publisher = probe.node.create_publisher(Float64, '/thrust_cmd',
                                                Qos(depth=2 * BURST).profile())
        assert probe.spin_until(lambda: publisher.get_subscription_count() > 0, 60.0), \
            log.read_text()
        for k in range(BURST):
            publisher.publish(Float64(data=float(k)))
        recorder.send_signal(signal.SIGINT)
        k, end = BURST, time.monotonic() + 60.0
        while recorder.poll() is None and time.monotonic() < end:
            publisher.publish(Float64(data=float(k)))
            k += 1
            time.sleep(AFTER_PERIOD)
    finally:
        code, output = stop_node(recorder, log)
        probe.close()
    assert code == 0, output
    read = Bag(str(bag))
    values = [read.decode(m).data for m in read.messages(['/thrust_cmd'])]
    assert len(values) >= BURST
    assert values == [float(k) for k in range(len(values))]
