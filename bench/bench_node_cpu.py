"""CPU use of the ``sim`` node at real-time factor 1: percent of one core over 20 s.

Starts ``.venv/bin/sim`` (the packaged scenario, every topic published at
its rate) on its own DDS domain with localhost discovery, lets it start up
and load numba's cache, then reads the process's user + system CPU time
from psutil at the start and end of the window. Usage::

    .venv/bin/python bench/bench_node_cpu.py [--seconds 20] [--warmup 8] [-- ros args]
"""

import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time

import psutil

from ramming_sim.ros_env import ensure_ament_prefix

SIM = Path(sys.executable).parent / 'sim'


def cpu_seconds(process):
    times = process.cpu_times()
    return times.user + times.system


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--seconds', type=float, default=20.0, help='measured window')
    parser.add_argument('--warmup', type=float, default=8.0, help='start-up not measured')
    parser.add_argument('ros_args', nargs='*', help='extra -p NAME:=VALUE after --ros-args')
    args = parser.parse_args()
    ensure_ament_prefix()
    env = {**os.environ, 'ROS_DOMAIN_ID': str(os.getpid() % 100 + 100),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'PYTHONUNBUFFERED': '1'}
    command = [str(SIM), '--ros-args', '-p', 'sim.real_time_factor:=1.0', *args.ros_args]
    with tempfile.TemporaryFile('w+') as log:
        node = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            time.sleep(args.warmup)
            if node.poll() is not None:
                log.seek(0)
                print(f'sim exited with {node.returncode}:\n{log.read()}', file=sys.stderr)
                return 1
            process = psutil.Process(node.pid)
            start, start_cpu = time.monotonic(), cpu_seconds(process)
            time.sleep(args.seconds)
            wall, cpu = time.monotonic() - start, cpu_seconds(process) - start_cpu
        finally:
            node.send_signal(signal.SIGINT)
            node.wait(15)
    print(f'sim node, real_time_factor 1: {100 * cpu / wall:.1f} % of one core over '
          f'{wall:.1f} s ({cpu:.2f} s CPU); load average {os.getloadavg()[0]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
