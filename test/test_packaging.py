"""Package metadata is consistent, and the physics core stays free of ROS."""

import configparser
import subprocess
import sys

from catkin_pkg.package import parse_package
from package_facts import CHECKOUT, EXEC_DEPENDS, EXECUTABLES
import pytest


def test_package_xml_is_valid_ament_python():
    package = parse_package(str(CHECKOUT / 'package.xml'))
    package.validate()
    assert package.name == 'ramming_sim'
    assert package.get_build_type() == 'ament_python'
    assert {dep.name for dep in package.exec_depends} >= EXEC_DEPENDS


def test_setup_py_entry_points_are_the_executables(tmp_path):
    """Read the entry points the way colcon's build does, via setup.py egg_info."""
    subprocess.run([sys.executable, 'setup.py', '--quiet', 'egg_info', '--egg-base', tmp_path],
                   cwd=CHECKOUT, check=True, timeout=120)
    entry_points = configparser.ConfigParser()
    entry_points.read(tmp_path / 'ramming_sim.egg-info' / 'entry_points.txt')
    assert set(entry_points['console_scripts']) == EXECUTABLES


def test_versions_agree():
    package = parse_package(str(CHECKOUT / 'package.xml'))
    import ramming_sim
    assert ramming_sim.__version__ == package.version


def test_core_does_not_import_rclpy():
    """The batch CLI and benchmarks must run without ROS, so the core may not pull it in."""
    if not list((CHECKOUT / 'ramming_sim' / 'core').glob('*.py')):
        pytest.skip('ramming_sim.core not written yet')
    code = (
        'import importlib, pkgutil, sys\n'
        'import ramming_sim.core as core\n'
        'for info in pkgutil.walk_packages(core.__path__, core.__name__ + "."):\n'
        '    importlib.import_module(info.name)\n'
        'sys.exit("rclpy" in sys.modules)\n'
    )
    result = subprocess.run([sys.executable, '-c', code], cwd=CHECKOUT, timeout=300)
    assert result.returncode == 0


#: modules that cost a start-up and only some commands need
HEAVY = ('matplotlib', 'distributed', 'dask', 'rclpy', 'numba', 'mcap')


def imported_by(module, argv):
    """The HEAVY modules in ``sys.modules`` after ``module.main(argv)``, in a fresh process."""
    code = (f'import importlib, sys\n'
            f'try:\n    importlib.import_module({module!r}).main({argv!r})\n'
            f'except SystemExit:\n    pass\n'
            f'print(" ".join(m for m in {HEAVY!r} if m in sys.modules))\n')
    result = subprocess.run([sys.executable, '-c', code], cwd=CHECKOUT, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return result.stdout.split('\n')[-2].split()


@pytest.mark.parametrize('node', ['sim', 'autopilot', 'telegraph', 'recorder', 'replay'])
def test_a_nodes_help_imports_neither_ros_nor_the_core(node):
    assert imported_by(f'ramming_sim.nodes.{node}', ['--help']) == []


def test_the_batch_tools_help_imports_no_command():
    assert imported_by('ramming_sim.cli.main', ['--help']) == []


def test_a_campaign_imports_none_of_them():
    """Not even numba: the native kernels serve (ramming_sim.core.native)."""
    argv = ['campaign', '--thickness', '4.5', '--rams', '1', '--json']
    assert imported_by('ramming_sim.cli.main', argv) == []
