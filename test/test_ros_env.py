"""ensure_ament_prefix() makes the PyPI ROS prefix visible, once, without overriding choices."""

import os
import sys

from ramming_sim.ros_env import ensure_ament_prefix


def test_adds_venv_prefix_once_and_keeps_existing(monkeypatch):
    monkeypatch.setenv('AMENT_PREFIX_PATH', '/opt/ros/jazzy')
    ensure_ament_prefix()
    ensure_ament_prefix()
    paths = os.environ['AMENT_PREFIX_PATH'].split(os.pathsep)
    assert paths == [sys.prefix, '/opt/ros/jazzy']


def test_rmw_default_and_user_choice(monkeypatch):
    monkeypatch.delenv('RMW_IMPLEMENTATION', raising=False)
    ensure_ament_prefix()
    assert os.environ['RMW_IMPLEMENTATION'] == 'rmw_fastrtps_cpp'
    monkeypatch.setenv('RMW_IMPLEMENTATION', 'rmw_cyclonedds_cpp')
    ensure_ament_prefix()
    assert os.environ['RMW_IMPLEMENTATION'] == 'rmw_cyclonedds_cpp'


def test_messages_resolve_through_ament_index():
    """What rclpy needs at runtime: the wheels' packages are found via AMENT_PREFIX_PATH."""
    from ament_index_python import get_package_share_directory
    assert os.path.isfile(os.path.join(get_package_share_directory('std_msgs'), 'package.xml'))
