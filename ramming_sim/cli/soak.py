"""``ramming-sim soak``: hours of ramming in-process, and whether the run stays sound.

A :class:`~ramming_sim.control.voyage.Voyage` (the autopilot's cycle on the
physics core, the ice drawn anew for every ram from ``--seed``) runs for
``--hours`` of simulated time from the default scenario file, the ship at
rest ``sim.start_gap`` before the edge as the demo starts it. Every
simulated second (:data:`CHECK_PERIOD`) every floating-point array of the
core's state is checked for non-finite values and this process's resident
memory (VmRSS) is sampled. An exception from the core (numerical
instability, or any other) is the soak's finding, not a crash: it is
reported in ``errors`` and, like a non-finite state, ends the soak, since
nothing after it would mean anything.

Goals (exit 0; 1 when one fails, 2 for bad input): no non-finite value, no
error, and resident memory growing less than :data:`GROWTH_LIMIT_MB` after the
first simulated hour (the largest sample after it minus the sample at it;
not assessed in a soak shorter than an hour, whose ``rss_mb_after_first_hour``
is null). MB are 2^20 bytes. The real-time factor is of the soak's loop, the
first call of the compiled core (cache load or compile) excluded.
"""

import json
import math
import sys
import time

from ..params import Limit, ParameterError

HOURS = Limit(0.0, 1000.0, 'h', 'simulated hours of ramming')
CHECK_PERIOD = 1.0          # s simulated between state checks and memory samples
FIRST_HOUR = 3600.0         # s simulated
GROWTH_LIMIT_MB = 20.0
PROGRESS_PERIOD = 3600.0    # s simulated between progress lines on stderr


def add_arguments(parser):
    parser.add_argument('--hours', type=float, required=True,
                        help=f'simulated hours of ramming, in {HOURS.text()}')
    parser.add_argument('--seed', type=int, default=1,
                        help='seed of the ice drawn for each ram (default 1)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def rss_mb():
    """Resident memory of this process (VmRSS), MB."""
    with open('/proc/self/status', encoding='ascii') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    raise OSError('no VmRSS in /proc/self/status')


def count_nonfinite(data):
    """Non-finite values in the floating-point arrays of a core ``Data``."""
    import numpy as np
    return sum(int(a.size - np.count_nonzero(np.isfinite(a)))
               for a in data if a.dtype.kind == 'f')


class Memory:
    """Resident-memory samples: the one at the first hour, the peak, the last, the growth."""

    def __init__(self):
        self.after_first_hour = None
        self.peak = self.final = rss_mb()
        self.peak_after_first_hour = -math.inf

    def sample(self, simulated_s):
        self.final = rss_mb()
        self.peak = max(self.peak, self.final)
        if self.after_first_hour is None and simulated_s >= FIRST_HOUR:
            self.after_first_hour = self.final
        elif self.after_first_hour is not None:
            self.peak_after_first_hour = max(self.peak_after_first_hour, self.final)

    @property
    def growth(self):
        """MB gained after the first hour (0 at the first hour itself), None before it."""
        if self.after_first_hour is None:
            return None
        return max(self.peak_after_first_hour, self.after_first_hour) - self.after_first_hour


def soak(seconds, seed, progress=None):
    """Ram for ``seconds`` of simulated time; returns ``(figures, memory growth MB or None)``.

    ``figures`` is the JSON object of ``--json``; ``progress``, if given, is
    called with a line every simulated hour.
    """
    import numpy as np

    from ..control.voyage import Voyage
    from ..core import Simulator
    from ..scenario_file import load_scenario
    from .scenario_args import NODE_SETTINGS
    scenario = load_scenario(None, {'sim.initial_speed': 0.0}, NODE_SETTINGS)
    voyage = Voyage(scenario, np.random.default_rng(seed))
    Simulator(scenario).advance(1, 0.0)     # load the compiled core before the clock runs
    sim = voyage.sim
    memory = Memory()
    errors, nonfinite, max_alive = [], 0, 0
    next_check, next_progress = CHECK_PERIOD, PROGRESS_PERIOD
    start = time.perf_counter()
    while sim.time < seconds and not (errors or nonfinite):
        try:
            voyage.sail()
        except Exception as error:  # any failure of the core is a finding, not a crash
            errors.append(f'{type(error).__name__} at simulated {sim.time:.3f} s: {error}')
        max_alive = max(max_alive, sim.floe_count)
        if sim.time >= next_check or sim.time >= seconds or errors:
            nonfinite = count_nonfinite(sim.data)
            memory.sample(sim.time)
            next_check += CHECK_PERIOD
        if progress is not None and sim.time >= next_progress:
            progress(f'{sim.time / 3600.0:.1f} of {seconds / 3600.0:g} simulated hours: '
                     f'{voyage.pilot.rams_done} rams, {voyage.floes_born} floes born, '
                     f'RSS {memory.final:.1f} MB, real-time factor '
                     f'{sim.time / (time.perf_counter() - start):.0f}')
            next_progress += PROGRESS_PERIOD
    wall = time.perf_counter() - start
    figures = {
        'simulated_s': round(sim.time, 3), 'rams': voyage.pilot.rams_done,
        'floes_born': voyage.floes_born, 'floes_retired': voyage.floes_retired,
        'max_floes_alive': max_alive,
        'rss_mb_after_first_hour': (None if memory.after_first_hour is None
                                    else round(memory.after_first_hour, 1)),
        'rss_mb_peak': round(memory.peak, 1), 'rss_mb_final': round(memory.final, 1),
        'nonfinite': nonfinite, 'errors': errors,
        'real_time_factor': round(sim.time / wall, 1) if wall > 0.0 else math.inf}
    return figures, memory.growth


def failed_goals(figures, growth):
    """The goals the figures miss, as phrases (empty: all hold)."""
    failed = []
    if figures['nonfinite']:
        failed.append(f"{figures['nonfinite']} non-finite value(s) in the state")
    if figures['errors']:
        failed.append(f"{len(figures['errors'])} error(s)")
    if growth is not None and growth >= GROWTH_LIMIT_MB:
        failed.append(f'memory grew {growth:.1f} MB after the first hour '
                      f'(limit {GROWTH_LIMIT_MB:g} MB)')
    return failed


def print_report(figures, growth, stream=sys.stdout):
    after = figures['rss_mb_after_first_hour']
    lines = [
        ('simulated time', f"{figures['simulated_s']:.1f} s "
                           f"({figures['simulated_s'] / 3600.0:.2f} h)"),
        ('rams', figures['rams']),
        ('floes born / retired', f"{figures['floes_born']} / {figures['floes_retired']}"),
        ('most floes alive', figures['max_floes_alive']),
        ('RSS after 1 h / peak / final', f"{'-' if after is None else f'{after:.1f}'} / "
                                         f"{figures['rss_mb_peak']:.1f} / "
                                         f"{figures['rss_mb_final']:.1f} MB"),
        ('growth after 1 h', '-' if growth is None else f'{growth:.1f} MB'),
        ('non-finite values', figures['nonfinite']),
        ('errors', len(figures['errors'])),
        ('real-time factor', figures['real_time_factor'])]
    for name, value in lines:
        print(f'{name:<30} {value}', file=stream)
    for error in figures['errors']:
        print(f'error: {error}', file=stream)
    failed = failed_goals(figures, growth)
    print('goals: ' + ('; '.join(failed) if failed else 'all hold'), file=stream)


def run(args):
    HOURS.check(args.hours, '--hours')
    if args.seed < 0:
        raise ParameterError(f'--seed = {args.seed} must be a non-negative integer')
    figures, growth = soak(args.hours * 3600.0, args.seed,
                           progress=lambda line: print(f'soak: {line}', file=sys.stderr))
    if args.json:
        print(json.dumps(figures))
    else:
        print_report(figures, growth)
    return 1 if failed_goals(figures, growth) else 0
