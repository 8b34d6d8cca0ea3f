"""Speed-up of ``ramming-sim sweep`` on 10 equal cases: 1 job against 2 jobs.

Each configuration runs the real command end to end in a fresh process
(start-up, spawning the workers and loading numba's cache included), and the
two tables must be equal. A case is 50 rams at 4.5 m (about 1.3 s of work),
so that start-up does not dominate. Then the machine's own ceiling: two
independent ``--jobs 1`` sweeps of half the cases at the same time, against
one alone; no pool can beat that ratio. Usage::

    .venv/bin/python bench/bench_sweep.py [--cases 10] [--rams 50] [-- extra sweep flags]
"""

import argparse
import json
import os
import subprocess
import sys
import time


def sweep_command(cases, rams, jobs, extra):
    thrust = ','.join(['40'] * cases)
    return [sys.executable, '-m', 'ramming_sim.cli.main', 'sweep', '--thickness', '4.5',
            '--thrust', thrust, '--rams', str(rams), '--jobs', str(jobs), '--json',
            '--no-progress', *extra]


def concurrent_sweeps(cases, rams, extra, copies):
    """Wall seconds of ``copies`` independent --jobs 1 sweeps started together."""
    start = time.perf_counter()
    processes = [subprocess.Popen(sweep_command(cases, rams, 1, extra),
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                 for _ in range(copies)]
    if any(p.wait() != 0 for p in processes):
        sys.exit('a concurrent ramming-sim sweep failed')
    return time.perf_counter() - start


def timed_sweep(cases, rams, jobs, extra):
    """(wall seconds, JSON table) of one sweep run as a subprocess."""
    start = time.perf_counter()
    done = subprocess.run(sweep_command(cases, rams, jobs, extra), capture_output=True,
                          text=True)
    if done.returncode != 0:
        sys.exit(f'ramming-sim sweep --jobs {jobs} failed ({done.returncode}):\n{done.stderr}')
    return time.perf_counter() - start, json.loads(done.stdout)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--cases', type=int, default=10)
    parser.add_argument('--rams', type=int, default=50)
    parser.add_argument('extra', nargs='*', help='extra flags for ramming-sim sweep')
    args = parser.parse_args()
    print(f'{args.cases} equal cases (h = 4.5 m, 40 kN/m, {args.rams} rams each); '
          f'{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} '
          '(other work on the machine lowers the speed-up)')
    # one untimed run fills numba's on-disk cache, so neither timing includes compilation
    timed_sweep(1, 1, 1, args.extra)
    walls = {}
    tables = {}
    for jobs in (1, 2):
        walls[jobs], tables[jobs] = timed_sweep(args.cases, args.rams, jobs, args.extra)
        print(f'--jobs {jobs}: {walls[jobs]:.2f} s wall')
    if tables[1] != tables[2]:
        print('tables of 1 and 2 jobs differ', file=sys.stderr)
        return 1
    print(f'speed-up 2 jobs / 1 job: {walls[1] / walls[2]:.2f}x (tables equal)')
    half = args.cases // 2
    alone = concurrent_sweeps(half, args.rams, args.extra, 1)
    both = concurrent_sweeps(half, args.rams, args.extra, 2)
    print(f'ceiling of this machine: one --jobs 1 sweep of {half} cases {alone:.2f} s alone, '
          f'two at once {both:.2f} s: 2 jobs can be at most {2 * alone / both:.2f}x faster')
    return 0


if __name__ == '__main__':
    sys.exit(main())
