"""Start-up of the commands: wall seconds from launch to exit (or to the first ``odom``).

Every figure is the median of ``--runs`` fresh processes as installed (the
kernels compiled at install: the native module, ramming_sim.core.native),
and, where the command runs the core, the same on numba's kernels
(``RAMMING_SIM_NATIVE=0``: what a changed source or another CPU runs on)
from its warm cache, and one process of those with a cold cache (an empty
``NUMBA_CACHE_DIR``: the compile such a run pays once). ``sim`` is timed
from its launch to the first ``odom`` a subscriber in this process receives
(on a private DDS domain, localhost discovery). The ROS wheels' bootstrapper
re-executes every Python process once to set ``LD_LIBRARY_PATH``; its cost
is printed too. With ``--colcon`` the checkout is first built with ``colcon
build`` in a temporary workspace and the installed ``lib/ramming_sim/sim``,
what ``ros2 run ramming_sim sim`` runs, is timed as well. Usage::

    .venv/bin/python bench/bench_startup.py [--runs 5] [--colcon]
"""

import argparse
import os
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import time

BIN = Path(sys.executable).parent
CHECKOUT = Path(__file__).resolve().parent.parent
CAMPAIGN = ['campaign', '--thickness', '4.5', '--rams', '1', '--json']
NODES = ('sim', 'autopilot', 'telegraph', 'recorder', 'replay')
ODOM_TIMEOUT = 300.0    # s wall, a cold start on a busy machine included


def wall(command, env=None):
    """Wall seconds of one run of ``command`` to its exit (which must be 0)."""
    start = time.perf_counter()
    subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def median(function, runs):
    return statistics.median(function() for _ in range(runs))


def cold(env, scratch):
    """``env`` with a new empty numba cache under ``scratch``."""
    return {**env, 'NUMBA_CACHE_DIR': tempfile.mkdtemp(dir=scratch)}


def first_odom(command, env):
    """Wall seconds from launching ``command`` (a sim) to the first odom received here."""
    from nav_msgs.msg import Odometry
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from ramming_sim.ros.topics import DEFAULT_QOS
    context = Context()
    rclpy.init(context=context, args=[])
    node = rclpy.create_node('startup_probe', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    received = []
    node.create_subscription(Odometry, 'odom', received.append, DEFAULT_QOS.profile())
    start = time.perf_counter()
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        while not received:
            if process.poll() is not None or time.perf_counter() - start > ODOM_TIMEOUT:
                sys.exit(f'{command[0]} exited ({process.returncode}) or sent no odom')
            executor.spin_once(timeout_sec=0.01)
        return time.perf_counter() - start
    finally:
        process.terminate()
        process.wait(30)
        node.destroy_node()
        rclpy.shutdown(context=context)


def colcon_build(workspace):
    """Build the checkout with colcon in ``workspace``; (seconds, the package's prefix)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, '-m', 'colcon', '--log-base', workspace / 'log', 'build',
                    '--base-paths', CHECKOUT, '--build-base', workspace / 'build',
                    '--install-base', workspace / 'install'],
                   cwd=workspace, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start, workspace / 'install' / 'ramming_sim'


def row(what, command, *figures):
    """One line: ``what``, then each (label, seconds) of ``figures``, then ``command``."""
    text = ', '.join(f'{label} {seconds:6.2f} s'.strip() for label, seconds in figures)
    print(f'  {what:<46} {text}   ({command})')


def kernel_figures(function, fresh, scratch, runs):
    """(label, seconds) of ``function(env)`` on the native kernels, numba's warm, numba's cold."""
    from ramming_sim.core.native import SWITCH
    numba = {**fresh, SWITCH: '0'}
    return (('native', median(lambda: function(fresh), runs)),
            ('numba warm', median(lambda: function(numba), runs)),
            ('numba cold', function(cold(numba, scratch))))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--runs', type=int, default=5, help='runs per warm figure (median)')
    parser.add_argument('--colcon', action='store_true',
                        help='also time a colcon build and the installed sim')
    args = parser.parse_args()
    from ramming_sim.ros_env import ensure_ament_prefix
    ensure_ament_prefix()
    # this process's subscriber and the sims it starts share a private domain
    os.environ.update(ROS_DOMAIN_ID=str(os.getpid() % 100 + 100),
                      ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    print(f'{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}, '
          f'PYTHONDONTWRITEBYTECODE={os.environ.get("PYTHONDONTWRITEBYTECODE", "")!r}; '
          f'median of {args.runs} runs')
    # as a shell starts a command: the bootstrapper re-executes it once
    fresh = {k: v for k, v in os.environ.items() if k != '_ROS_WHEELS_BOOTSTRAP_COMPLETE'}
    with tempfile.TemporaryDirectory() as scratch:
        measure(args, fresh, Path(scratch))
    return 0


def measure(args, fresh, scratch):
    """Print every figure; cold caches and the colcon workspace go under ``scratch``."""
    python = [sys.executable, '-c', 'pass']
    bare = median(lambda: wall(python, {**os.environ, '_ROS_WHEELS_BOOTSTRAP_COMPLETE': '1'}),
                  args.runs)
    row('python -c pass, bootstrapper skipped', 'env _ROS_WHEELS_BOOTSTRAP_COMPLETE=1',
        ('', bare))
    row('python -c pass, with the bootstrapper re-exec', 'as a shell starts it',
        ('', median(lambda: wall(python, fresh), args.runs)))

    tool = [str(BIN / 'ramming-sim')]
    row('ramming-sim --help', 'ramming-sim --help',
        ('', median(lambda: wall([*tool, '--help'], fresh), args.runs)))
    row('ramming-sim campaign (1 ram, 4.5 m)', ' '.join(['ramming-sim', *CAMPAIGN]),
        *kernel_figures(lambda env: wall([*tool, *CAMPAIGN], env), fresh, scratch, args.runs))
    for node in NODES:
        row(f'{node} --help', f'{node} --help',
            ('', median(lambda: wall([str(BIN / node), '--help'], fresh), args.runs)))
    sim = [str(BIN / 'sim')]
    row('sim: launch to first odom', '.venv/bin/sim',
        *kernel_figures(lambda env: first_odom(sim, env), fresh, scratch, args.runs))
    if args.colcon:
        workspace = scratch / 'ws'
        workspace.mkdir()
        build, prefix = colcon_build(workspace)
        print(f'  colcon build, the kernels compiled in it: {build:.1f} s')
        site = prefix / 'lib' / f'python{sys.version_info[0]}.{sys.version_info[1]}'
        installed = {**fresh, 'PYTHONPATH': str(site / 'site-packages'), 'AMENT_PREFIX_PATH':
                     os.pathsep.join([str(prefix), fresh['AMENT_PREFIX_PATH']])}
        first = first_odom([str(prefix / 'lib' / 'ramming_sim' / 'sim')], installed)
        row('first run after colcon build: launch to first odom',
            'install/ramming_sim/lib/ramming_sim/sim, what ros2 run starts', ('', first))


if __name__ == '__main__':
    sys.exit(main())
