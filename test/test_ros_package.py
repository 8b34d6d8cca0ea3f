"""The checkout is a working ament_python package: colcon builds it and ROS tools find it.

Sourcing a colcon install's setup.bash only chains underlays that have local_setup files;
the PyPI wheels' prefix has none, so, like a user with ROS sourced, the shell exports
AMENT_PREFIX_PATH for the venv prefix first.
"""

import json
import os
from pathlib import Path
import shlex
import shutil
import subprocess
import sys

from package_facts import CHECKOUT, EXECUTABLES
import pytest

from ramming_sim.core.kernel_cache import NOTICE, STAMP
from ramming_sim.core.native import MODULE, SWITCH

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


COMPILING = NOTICE.split(' (')[0]
PYTHON_DIR = Path('lib', f'python{sys.version_info[0]}.{sys.version_info[1]}', 'site-packages')


def campaign(prefix, env=(), wrap=()):
    """``ramming-sim campaign`` of one ram from the install at ``prefix``; (result, stderr).

    Python lists every import on stderr (``PYTHONPROFILEIMPORTTIME``, which the
    ROS wheels' re-execution keeps): :func:`imports_numba` reads it.

    The ram is cut at 5 s simulated: what is tested is where the kernels come
    from, and the default ram (105 s, 9 floes) took seconds per run.
    """
    prefix = Path(prefix)
    command = [*wrap, sys.executable, '-m', 'ramming_sim.cli.main', 'campaign', '--rams', '1',
               '--sim-ram-time-limit', '5', '--json',
               '--config', str(prefix / 'share/ramming_sim/config/shirase_ii.yaml')]
    environment = {k: v for k, v in os.environ.items() if k not in ('NUMBA_CACHE_DIR', SWITCH)}
    environment.update(PYTHONPATH=str(prefix / PYTHON_DIR), PYTHONPROFILEIMPORTTIME='1',
                       **dict(env))
    # not in the checkout, which -m would import instead of the install
    result = subprocess.run(command, capture_output=True, text=True, timeout=600,
                            cwd=prefix.parent, env=environment)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout), result.stderr


def imports_numba(stderr):
    """Whether a process whose stderr this is imported numba (:func:`campaign`'s import list)."""
    return any(line.startswith('import time:') and line.rpartition('|')[2].strip() == 'numba'
               for line in stderr.splitlines())


def read_only(path):
    """A command prefix that runs a command with ``path`` read-only.

    root may write anywhere, so for root a read-only bind mount in a mount
    namespace of its own; for anyone else, no write permission.
    """
    if os.geteuid() == 0:
        return ['unshare', '-m', 'sh', '-c',
                'mount --bind "$0" "$0" && mount -o remount,bind,ro "$0" && exec "$@"', str(path)]
    for item in [path, *path.rglob('*')]:
        item.chmod(item.stat().st_mode & ~0o222)
    return []


def test_the_build_compiles_the_kernels_into_the_install(prefix):
    """colcon build runs setup.py install, which compiles the core into the install: numba's
    cache and the native module, so that a run loads no numba at all."""
    core = Path(prefix, PYTHON_DIR, 'ramming_sim', 'core')
    assert (core / '__pycache__' / STAMP).is_file()
    assert list((core / '__pycache__').glob('step.run_steps-*.nbi'))
    assert list(core.glob(MODULE + '.*.so')) and (core / (MODULE + '.json')).is_file()
    _, stderr = campaign(prefix)
    assert COMPILING not in stderr
    assert not imports_numba(stderr)
    _, stderr = campaign(prefix, {SWITCH: '0'})
    assert COMPILING not in stderr and imports_numba(stderr)


def test_a_moved_install_keeps_its_kernels_and_a_read_only_one_compiles_once(prefix, tmp_path):
    """A moved or read-only install keeps its native kernels; numba's (the fallback) go to a
    per-user cache where the install is read-only: one compile, announced, then loads."""
    moved = tmp_path / 'prefix'
    shutil.copytree(prefix, moved, symlinks=True)
    expected, stderr = campaign(moved)
    assert COMPILING not in stderr and not imports_numba(stderr)   # records of contents
    user_cache = {'XDG_CACHE_HOME': str(tmp_path / 'cache')}
    wrap = read_only(moved)
    result, stderr = campaign(moved, user_cache, wrap)
    assert result == expected and COMPILING not in stderr and not imports_numba(stderr)
    results = [campaign(moved, {**user_cache, SWITCH: '0'}, wrap) for _ in range(2)]
    assert [stderr.count(COMPILING) for _, stderr in results] == [1, 0]
    assert all(result == expected for result, _ in results)
    caches = list((tmp_path / 'cache' / 'numba').glob('core_*'))
    assert len(caches) == 1 and (caches[0] / STAMP).is_file()
