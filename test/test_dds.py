"""Two ROS processes exchange a std_msgs/String over DDS on this run's domain."""

import subprocess
import sys
import uuid

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

TIMEOUT = 30.0

TALKER = """
import sys
import rclpy
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node('dds_test_talker')
publisher = node.create_publisher(String, sys.argv[1], 10)
node.create_timer(0.1, lambda: publisher.publish(String(data=sys.argv[2])))
rclpy.spin(node)
"""

LISTENER = """
import sys
import time
import rclpy
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node('dds_test_listener')
received = []
node.create_subscription(String, sys.argv[1], lambda msg: received.append(msg.data), 10)
deadline = time.monotonic() + float(sys.argv[3])
while sys.argv[2] not in received and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.1)
print('received:', sorted(set(received)))
sys.exit(0 if sys.argv[2] in received else 1)
"""


def test_talker_reaches_listener(ros_env):
    topic = f'dds_test_{uuid.uuid4().hex[:8]}'
    payload = f'ramming {uuid.uuid4().hex}'
    talker = subprocess.Popen([sys.executable, '-c', TALKER, topic, payload], env=ros_env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        listener = subprocess.run(
            [sys.executable, '-c', LISTENER, topic, payload, str(TIMEOUT)], env=ros_env,
            capture_output=True, text=True, timeout=TIMEOUT + 30)
    finally:
        talker.kill()
        talker_err = talker.communicate(timeout=10)[1]
    assert listener.returncode == 0, (
        f'listener: {listener.stdout}{listener.stderr}\ntalker: {talker_err}')
