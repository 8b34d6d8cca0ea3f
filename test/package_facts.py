"""Facts about the package that several tests check the build artefacts against."""

from pathlib import Path

CHECKOUT = Path(__file__).resolve().parent.parent

EXECUTABLES = {'sim', 'autopilot', 'recorder', 'replay', 'telegraph', 'ramming-sim'}

EXEC_DEPENDS = {
    'rclpy', 'std_msgs', 'geometry_msgs', 'nav_msgs', 'visualization_msgs', 'std_srvs',
    'rosgraph_msgs', 'diagnostic_msgs', 'builtin_interfaces', 'rcl_interfaces',
    'ament_index_python', 'python3-numpy', 'python3-yaml', 'python3-matplotlib',
}
