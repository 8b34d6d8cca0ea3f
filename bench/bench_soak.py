"""The long soak: hours of ramming in-process under the autopilot, and its figures.

Runs what ``ramming-sim soak --hours H --seed S`` runs (the autopilot's
cycle on the physics core, the ice drawn anew for every ram), default the
issue's 6 simulated hours, printing a progress line every simulated hour,
then the figures, the goals and the wall time. Usage::

    .venv/bin/python bench/bench_soak.py [--hours 6] [--seed 1] [--json]
"""

import argparse
import json
import os
import sys
import time

from ramming_sim.cli.soak import HOURS, failed_goals, print_report, soak


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--hours', type=float, default=6.0,
                        help='simulated hours (default 6, the goal; shorten for a quick look)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the ice draws (default 1)')
    parser.add_argument('--json', action='store_true', help='also print the JSON object')
    args = parser.parse_args()
    HOURS.check(args.hours, '--hours')
    print(f'soak: {args.hours:g} simulated hours, seed {args.seed}; {os.cpu_count()} CPUs, '
          f'load average {os.getloadavg()[0]:.2f}', flush=True)
    start = time.perf_counter()
    figures, growth = soak(args.hours * 3600.0, args.seed,
                           progress=lambda line: print(f'  {line}', flush=True))
    print_report(figures, growth)
    print(f'wall time {time.perf_counter() - start:.0f} s (first call of the core included), '
          f'load average {os.getloadavg()[0]:.2f}')
    if args.json:
        print(json.dumps(figures))
    return 1 if failed_goals(figures, growth) else 0


if __name__ == '__main__':
    sys.exit(main())
