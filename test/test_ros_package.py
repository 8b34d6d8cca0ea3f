"""The checkout is a working ament_python package: colcon builds it and ROS tools find it.

Sourcing a colcon install's setup.bash only chains underlays that have local_setup files;
the PyPI wheels' prefix has none, so, like a user with ROS sourced, the shell exports
AMENT_PREFIX_PATH for the venv prefix first.
"""

import os
import shlex
import subprocess
import sys

from package_facts import CHECKOUT, EXECUTABLES
import pytest

pytestmark = pytest.mark.slow


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    """Build the checkout with colcon into a temporary workspace; return the install base."""
    work = tmp_path_factory.mktemp('colcon')
    subprocess.run(
        [sys.executable, '-m', 'colcon', '--log-base', work / 'log', 'build',
         '--base-paths', CHECKOUT, '--build-base', work / 'build',
         '--install-base', work / 'install'],
        cwd=work, check=True, timeout=600)
    return work / 'install'


def in_sourced_shell(install, command):
    """Run a shell command after sourcing the install, with the venv as ROS underlay."""
    script = (f'export AMENT_PREFIX_PATH={shlex.quote(sys.prefix)}\n'
              f'source {shlex.quote(str(install / "setup.bash"))}\n'
              f'{command}\n')
    return subprocess.run(['bash', '-c', script], capture_output=True, text=True, timeout=120,
                          env={k: v for k, v in os.environ.items() if k != 'AMENT_PREFIX_PATH'})


@pytest.fixture(scope='module')
def prefix(install):
    """The ramming_sim prefix as ament_index_python sees it in the sourced shell."""
    code = "from ament_index_python import get_package_prefix as p; print(p('ramming_sim'))"
    result = in_sourced_shell(install, f'{shlex.quote(sys.executable)} -c {shlex.quote(code)}')
    assert result.returncode == 0, result.stderr
    return result.stdout.strip()


def test_colcon_sees_an_ament_python_package(tmp_path):
    result = subprocess.run(
        [sys.executable, '-m', 'colcon', '--log-base', tmp_path, 'list',
         '--base-paths', CHECKOUT],
        cwd=tmp_path, check=True, capture_output=True, text=True, timeout=120)
    assert result.stdout.split() == ['ramming_sim', str(CHECKOUT), '(ros.ament_python)']


def test_prefix_is_the_fresh_install(install, prefix):
    assert os.path.samefile(prefix, install / 'ramming_sim')


def test_share_files_are_installed(prefix):
    share = os.path.join(prefix, 'share', 'ramming_sim')
    assert os.path.isfile(os.path.join(share, 'package.xml'))
    assert os.path.isfile(os.path.join(share, 'launch', 'ramming.launch.xml'))
    sources = sorted(p.name for p in (CHECKOUT / 'config').iterdir() if p.is_file())
    assert sources, 'config/ holds no files'
    assert sorted(os.listdir(os.path.join(share, 'config'))) == sources


@pytest.mark.parametrize('exe', sorted(EXECUTABLES))
def test_executable_runs_help(install, prefix, exe):
    """What `ros2 run ramming_sim <exe> --help` executes, from the sourced install."""
    path = os.path.join(prefix, 'lib', 'ramming_sim', exe)
    assert os.access(path, os.X_OK), f'{path} is not an executable'
    result = in_sourced_shell(install, f'{shlex.quote(path)} --help')
    assert result.returncode == 0, result.stderr
    assert 'usage:' in result.stdout


def test_every_module_is_installed(prefix):
    """find_packages() only picks up directories with an __init__.py; none may be left out."""
    site = os.path.join(prefix, 'lib', f'python{sys.version_info[0]}.{sys.version_info[1]}',
                        'site-packages')
    missing = [str(path.relative_to(CHECKOUT)) for path in (CHECKOUT / 'ramming_sim').rglob('*.py')
               if not os.path.isfile(os.path.join(site, path.relative_to(CHECKOUT)))]
    assert not missing, f'not installed (missing __init__.py?): {missing}'
