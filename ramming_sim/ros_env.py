"""Make a PyPI-only ROS 2 install usable without sourcing a setup script.

The ros-jazzy-* wheels put their ament prefix (``share/ament_index``, message
definitions, ...) at the venv root but do not set ``AMENT_PREFIX_PATH``, so
``ament_index_python`` and ``ros2 run``-style lookups would find nothing.
Call :func:`ensure_ament_prefix` before importing rclpy or spawning ROS processes.
"""

import os
from pathlib import Path
import sys

_MARKER = Path('share', 'ament_index', 'resource_index', 'packages', 'ramming_sim')


def _colcon_prefix():
    """Return the install prefix this package lives in (colcon install), or None."""
    for parent in Path(__file__).resolve().parents:
        if (parent / _MARKER).is_file():
            return str(parent)
    return None


def ensure_ament_prefix():
    """Prepend the venv root and this package's install prefix to AMENT_PREFIX_PATH.

    Also select Fast DDS as the RMW unless the user chose one. Safe to call repeatedly:
    prefixes already on the path are not added again. Does not import rclpy.
    """
    paths = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    for prefix in (sys.prefix, _colcon_prefix()):
        if prefix and prefix not in paths:
            paths.insert(0, prefix)
    os.environ['AMENT_PREFIX_PATH'] = os.pathsep.join(paths)
    os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
