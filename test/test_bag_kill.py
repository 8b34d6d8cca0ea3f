"""A recorder killed with SIGKILL leaves a bag whose finished chunks all read back.

A talker publishes numbered odometry (stamp = 1 ms x n); the recorder writes
small chunks; once at least three chunks are on disk it is killed. Every
message of those chunks must read back, in order and without a gap.
"""

from pathlib import Path
import signal
import subprocess
import sys
import time

from mcap.exceptions import McapError
from mcap.records import Chunk, Message
from mcap.stream_reader import StreamReader, breakup_chunk
import pytest

from ramming_sim.logs.bag_reader import Bag

pytestmark = [pytest.mark.ros, pytest.mark.slow]

TALKER = """
import sys
import rclpy
from nav_msgs.msg import Odometry

rclpy.init()
node = rclpy.create_node('kill_test_talker')
publisher = node.create_publisher(Odometry, '/odom', 1000)
n = [0]

def tick():
    n[0] += 1
    msg = Odometry()
    msg.header.stamp.sec, ns = divmod(n[0] * 1_000_000, 1_000_000_000)
    msg.header.stamp.nanosec = ns
    msg.pose.pose.position.x = float(n[0])
    publisher.publish(msg)

node.create_timer(0.002, tick)
rclpy.spin(node)
"""
CHUNK_SIZE = 4096
MIN_CHUNKS = 3
TIMEOUT = 60.0


def chunks_on_disk(path):
    """(finished chunks, messages in them) of an MCAP being written."""
    chunks = messages = 0
    try:
        with open(path, 'rb') as stream:
            for record in StreamReader(stream, emit_chunks=True).records:
                if isinstance(record, Chunk):
                    chunks += 1
                    messages += sum(isinstance(r, Message) for r in breakup_chunk(record))
    except (OSError, McapError, ValueError):
        pass        # the end of a file being written is not a whole record yet
    return chunks, messages


def test_sigkill_loses_at_most_the_last_chunk(ros_env, tmp_path):
    bag = tmp_path / 'killed'
    talker = subprocess.Popen([sys.executable, '-c', TALKER], env=ros_env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    recorder = subprocess.Popen(
        [str(Path(sys.executable).parent / 'recorder'), '--ros-args',
         '-p', f'output:={bag}', '-p', 'topics:=[/odom]', '-p', f'chunk_size:={CHUNK_SIZE}',
         '-p', 'compression:=none'],
        env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + TIMEOUT
        chunks, in_chunks = 0, 0
        while time.monotonic() < deadline and chunks < MIN_CHUNKS + 2:
            time.sleep(0.2)
            chunks, in_chunks = chunks_on_disk(bag / 'killed_0.mcap')
        assert chunks >= MIN_CHUNKS, 'the recorder wrote too few chunks'
        recorder.send_signal(signal.SIGKILL)
        recorder.wait(10)
    finally:
        for process in (recorder, talker):
            if process.poll() is None:
                process.kill()
                process.wait(10)
    assert not (bag / 'metadata.yaml').exists()
    read = Bag(str(bag))
    assert read.damage
    x = [m.pose.pose.position.x for _, _, m in read.decoded(['/odom'])]
    assert len(x) >= in_chunks > 0
    assert x == [x[0] + i for i in range(len(x))], 'a gap among the chunks before the kill'
    stamps = [m.log_time for m in read.messages(['/odom'])]
    assert stamps == [int(v) * 1_000_000 for v in x]
