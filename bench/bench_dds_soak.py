"""The soak over DDS: ``sim``, ``autopilot`` and ``recorder`` as three processes, at full speed.

Issue 14: "the same for the sim node with the autopilot over DDS for 30 simulated minutes at
full speed: no odometry gap, bounded memory in all three processes". Full speed is the
package's own: ``sim.real_time_factor`` 0, "as fast as possible" (docs/ros_interface.md:
per 10 ms tick the node steps whole publish periods for 20 ms of wall time, then serves its
callbacks), so the achieved factor is whatever the core, DDS and the machine give.

It starts the three executables as ``ramming-sim demo`` does (its ``Processes`` and
``start_all``: the recorder, the sim held at rest 7 m before the 4.0 m ice, the autopilot with
``rams`` 0 = unlimited, then the sim released at the factor), on a ROS_DOMAIN_ID of its own
with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. It watches simulated time on the sim's
``diagnostics`` (stamped on the clock of ``odom``, once per simulated second: a fourth
full-rate ``odom`` reader would take CPU from the three measured processes) and reads VmRSS
from /proc/PID/status of the three every ``--sample`` wall seconds. Once ``--minutes`` of
simulated time have been published it stops the autopilot (SIGINT: it orders 0 N), holds
the sim, waits for the recorder to go idle (its queues written), stops the recorder and the
sim (SIGINT) and reads the bag back with rosbags (``test/independent_readers.py``, every
message decoded).

Goals (exit 0 if all hold, 1 if not): the bag's odom covers the simulated minutes with no
stamp gap beyond the period (10 ms) plus half a period, i.e. no message lost; every process
alive to the end and exit 0 on SIGINT; in each process RSS grows < 20 MB after the first 5
simulated minutes (the in-process soak's bound; the DDS histories, 10000 samples per
ship-state topic, are full by then). Rams are counted from the bag's ``/autopilot/phase``
(``ramming`` followed by another phase) and the autopilot's summary lines; odom lost between
the sim and the autopilot is its own count (``odom missed``, its stop line). Usage, in a
private network namespace (root)::

    unshare -n sh -c 'ip link set lo up && .venv/bin/python bench/bench_dds_soak.py'
        [--minutes 30] [--real-time-factor 0] [--sample 2] [--out DIR] [--json]
"""

import argparse
import json
import os
from pathlib import Path
import re
import sys
import tempfile
import time

BENCH = Path(__file__).resolve().parent
sys.path.insert(0, str(BENCH.parent / 'test'))

from independent_readers import read_with_rosbags  # noqa: E402

from ramming_sim.cli.demo import (  # noqa: E402
    HOLD_FACTOR,
    DemoError,
    Graph,
    Processes,
    demo_environment,
    start_all,
)
from ramming_sim.ros import ram_result  # noqa: E402

NAMES = ('sim', 'autopilot', 'recorder')
THICKNESS = 4.0             # m, the demo's
PERIOD_NS = 10_000_000      # odom at publish_rate 100 Hz
GAP_TOLERANCE_NS = PERIOD_NS // 2
WARMUP_S = 300.0            # simulated s before the memory reference
RSS_GROWTH_MB = 20.0
#: s of recorder CPU or run-queue wait per wall s under which its queues are written, for
#: IDLE_WINDOWS windows of 1 s in a row (its spin wakes every 50 ms when idle)
IDLE_DEMAND = 0.05
IDLE_WINDOWS = 2
DRAIN_TIMEOUT = 600.0       # s wall
WALL_TIMEOUT = 4 * 3600.0   # s wall, in case the sim crawls
PROGRESS_PERIOD = 30.0      # s wall
_AUTOPILOT_STOP = re.compile(r'stopped \((?P<reason>[^)]*)\).*; (?P<rams>\d+) rams, '
                             r'(?P<samples>\d+) samples from \S+ s, (?P<missed>\d+) odom '
                             r'missed, (?P<unpaired>\d+) unpaired')
_RECORDER_WROTE = re.compile(r'wrote (?P<count>\d+) messages')


def rss_mb(pid):
    """VmRSS of process ``pid`` in MB (2^20 bytes); None once it is gone."""
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def cpu_s(pid):
    """User + system CPU seconds of process ``pid`` (from /proc/PID/stat)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def demand_s(pid):
    """Seconds the threads of ``pid`` ran or waited runnable for a CPU (schedstat).

    A process starved on a loaded machine waits runnable; an idle one does neither.
    """
    total = 0
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            run, wait = (task / 'schedstat').read_text().split()[:2]
        except (OSError, ValueError):
            continue
        total += int(run) + int(wait)
    return total * 1e-9


class Watch:
    """Simulated time and achieved factor from the sim's diagnostics, on the demo's node."""

    def __init__(self, graph):
        from diagnostic_msgs.msg import DiagnosticArray
        self.sim_s = 0.0
        self.values = {}
        graph.node.create_subscription(DiagnosticArray, '/diagnostics', self._on, 10)

    def _on(self, msg):
        self.sim_s = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if msg.status:
            self.values = {kv.key: kv.value for kv in msg.status[0].values}


def soak(processes, graph, args, progress):
    """Run until ``args.minutes`` simulated; RSS samples, wall s, simulated s, max load, ..."""
    watch = Watch(graph)
    start_all(processes, graph, argparse.Namespace(
        thickness=THICKNESS, rams=0, real_time_factor=args.real_time_factor,
        backing_distance=170.0))
    released = time.monotonic()
    pids = {name: processes.children[name].process.pid for name in NAMES}
    samples = []            # (simulated s, {name: MB})
    max_load = os.getloadavg()[0]
    next_sample = next_line = released
    cpu = {n: cpu_s(p) for n, p in pids.items()}
    line_wall = released
    goal = args.minutes * 60.0
    while watch.sim_s < goal:
        processes.check_running(NAMES)
        now = time.monotonic()
        if now - released > WALL_TIMEOUT:
            raise DemoError(f'{goal:g} simulated s not reached in {WALL_TIMEOUT:g} s wall')
        if now >= next_sample:
            samples.append((watch.sim_s, {n: rss_mb(p) for n, p in pids.items()}))
            max_load = max(max_load, os.getloadavg()[0])
            next_sample = now + args.sample
        if now >= next_line:
            rss = ', '.join(f'{n} {samples[-1][1][n]:.1f}' for n in NAMES)
            busy = {n: cpu_s(p) for n, p in pids.items()}
            load = ', '.join(f'{n} {100 * (busy[n] - cpu[n]) / max(now - line_wall, 1e-3):.0f}'
                             for n in NAMES)
            cpu, line_wall = busy, now
            progress(f'{watch.sim_s:7.0f} s simulated, {now - released:6.0f} s wall, factor '
                     f'{watch.values.get("real_time_factor_achieved", "?")}, floes '
                     f'{watch.values.get("floes", "?")}; RSS MB {rss}; CPU % {load}; load '
                     f'{os.getloadavg()[0]:.2f}')
            next_line = now + PROGRESS_PERIOD
        graph.executor.spin_once(timeout_sec=0.1)
    samples.append((watch.sim_s, {n: rss_mb(p) for n, p in pids.items()}))
    return {'samples': samples, 'wall_s': time.monotonic() - released,
            'simulated_s': watch.sim_s, 'load_max': max(max_load, os.getloadavg()[0]),
            'diagnostics_at_stop': watch.values,
            'cpu_s': {n: round(cpu_s(p), 1) for n, p in pids.items()}}


def stop_all(processes, graph):
    """Autopilot (0 N), hold the sim, let the recorder write its queues, recorder, sim."""
    codes = {'autopilot': processes.stop('autopilot')}
    graph.set_real_time_factor(HOLD_FACTOR)
    recorder = processes.children['recorder'].process.pid
    start = time.monotonic()
    window, used, idle = start, demand_s(recorder), 0
    while time.monotonic() - start < DRAIN_TIMEOUT and idle < IDLE_WINDOWS:
        graph.executor.spin_once(timeout_sec=0.1)
        if time.monotonic() - window >= 1.0:
            rate = (demand_s(recorder) - used) / (time.monotonic() - window)
            idle = idle + 1 if rate < IDLE_DEMAND else 0
            window, used = time.monotonic(), demand_s(recorder)
    drained = time.monotonic() - start
    codes['recorder'] = processes.stop('recorder')
    codes['sim'] = processes.stop('sim')
    return codes, drained


def memory(samples):
    """{name: {after_first_5_min, peak, final, growth}} in MB; growth None if never warm."""
    out = {}
    for name in NAMES:
        series = [(t, mb[name]) for t, mb in samples if mb[name] is not None]
        warm = [mb for t, mb in series if t >= WARMUP_S]
        out[name] = {'after_first_5_min': warm[0] if warm else None,
                     'peak': max(mb for _, mb in series),
                     'final': series[-1][1],
                     'growth': max(warm) - warm[0] if warm else None}
    return out


def read_bag(bag, goal_s):
    """Figures of the bag's odom and phases, every message decoded by rosbags."""
    stamps, phases, results = [], [], []

    def visit(topic, log_time, msg):
        if topic == '/odom':
            stamps.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)
        elif topic == '/autopilot/phase':
            phases.append(msg.data)
        elif topic == f'/{ram_result.TOPIC}':
            results.append(ram_result.summary(msg))

    counts = read_with_rosbags(bag, visit)
    stamps.sort()
    unique = sorted(set(stamps))
    gaps = [b - a for a, b in zip(unique, unique[1:])]
    goal_ns = round(goal_s * 1e9)
    # every period from the first: the sim publishes 0 s in its constructor, which a reader
    # gets only if discovery was quicker (the goal asks for 0 or 0.01 s first)
    first = unique[0] if unique else 0
    expected = (unique[-1] - first) // PERIOD_NS + 1 if unique else 0
    return {
        'messages': sum(counts.values()),
        'odom_in_bag': len(stamps),
        'odom_duplicates': len(stamps) - len(unique),
        'odom_first_s': unique[0] * 1e-9 if unique else None,
        'odom_last_s': unique[-1] * 1e-9 if unique else None,
        'odom_expected': expected,
        'odom_lost': expected - len(unique),
        'odom_in_bag_goal': sum(1 for s in unique if s <= goal_ns),
        'odom_expected_goal': (goal_ns - first) // PERIOD_NS + 1,
        'max_odom_gap_s': max(gaps) * 1e-9 if gaps else None,
        'odom_gaps': sum(1 for g in gaps if g > PERIOD_NS + GAP_TOLERANCE_NS),
        'rams': sum(1 for a, b in zip(phases, phases[1:]) if a == 'ramming' and b != a),
        'phases': len(phases),
        'ram_results': results,
    }


def autopilot_figures(log, summaries):
    """The autopilot's rams (its recorded ``autopilot/ram`` results) and its stop line."""
    stop = _AUTOPILOT_STOP.search(log.read_text(errors='replace'))
    return {'rams_logged': len(summaries),
            'timed_out': sum(s.timed_out for s in summaries),
            'impact_speeds': [round(s.impact_speed, 3) for s in summaries],
            'rams_at_stop': int(stop['rams']) if stop else None,
            'odom_missed': int(stop['missed']) if stop else None,
            'unpaired': int(stop['unpaired']) if stop else None}


def failed_goals(figures):
    failed = []
    bag, goal = figures['bag'], figures['minutes'] * 60.0
    if figures['simulated_s'] < goal:
        failed.append(f'{figures["simulated_s"]:.1f} s simulated < {goal:g}')
    if bag['odom_first_s'] is None or bag['odom_first_s'] > PERIOD_NS * 1e-9 + 1e-6:
        failed.append(f'first odom in the bag at {bag["odom_first_s"]} s')
    if bag['odom_in_bag_goal'] != bag['odom_expected_goal']:
        failed.append(f'odom in the first {goal:g} s: {bag["odom_in_bag_goal"]} of '
                      f'{bag["odom_expected_goal"]}')
    if bag['max_odom_gap_s'] is None or bag['max_odom_gap_s'] * 1e9 > (PERIOD_NS
                                                                        + GAP_TOLERANCE_NS):
        failed.append(f'largest odom gap {bag["max_odom_gap_s"]} s')
    if bag['odom_duplicates']:
        failed.append(f'{bag["odom_duplicates"]} duplicate odom stamps')
    for name, code in figures['exit_codes'].items():
        if code != 0:
            failed.append(f'{name} exit {code}')
    for name, rss in figures['rss_mb'].items():
        if rss['growth'] is None or rss['growth'] >= RSS_GROWTH_MB:
            failed.append(f'{name} RSS growth {rss["growth"]} MB (bound {RSS_GROWTH_MB:g})')
    return failed


def print_report(figures):
    bag, pilot = figures['bag'], figures['autopilot']
    print(f'simulated {figures["simulated_s"]:.1f} s in {figures["wall_s"]:.0f} s wall: '
          f'real-time factor {figures["real_time_factor"]:.2f} (asked '
          f'{figures["real_time_factor_set"]:g}, 0 = as fast as possible)')
    print(f'rams completed: {bag["rams"]} in the bag\'s phases, {pilot["rams_logged"]} '
          f'results on autopilot/ram ({pilot["timed_out"]} timed out), impact speeds '
          f'{pilot["impact_speeds"]} m/s')
    if bag['max_odom_gap_s'] is None:
        print(f'bag: {bag["messages"]} messages, {bag["odom_in_bag"]} odom')
    else:
        print(f'bag: {bag["messages"]} messages; odom {bag["odom_in_bag"]} of '
              f'{bag["odom_expected"]} expected ({bag["odom_first_s"]:.2f} to '
              f'{bag["odom_last_s"]:.2f} s), {bag["odom_in_bag_goal"]} of '
              f'{bag["odom_expected_goal"]} in the first {figures["minutes"] * 60:g} s; lost '
              f'{bag["odom_lost"]}, duplicates {bag["odom_duplicates"]}; largest stamp gap '
              f'{bag["max_odom_gap_s"]:.3f} s ({bag["odom_gaps"]} gaps beyond '
              f'{(PERIOD_NS + GAP_TOLERANCE_NS) * 1e-9:g} s)')
    print(f'odom lost sim -> recorder: {bag["odom_lost"]}; sim -> autopilot: '
          f'{pilot["odom_missed"]} missed, {pilot["unpaired"]} unpaired (its stop line)')
    for name, rss in figures['rss_mb'].items():
        warm = rss['after_first_5_min']
        growth = 'not assessed' if warm is None else f'growth {rss["growth"]:.1f} MB'
        warm = 'n/a' if warm is None else f'{warm:.1f}'
        print(f'RSS {name}: {warm} MB after the first 5 simulated min, peak {rss["peak"]:.1f}, '
              f'final {rss["final"]:.1f} ({growth}; bound {RSS_GROWTH_MB:g} MB)')
    print(f'exit codes on SIGINT: {figures["exit_codes"]} (the recorder drained its queues '
          f'{figures["recorder_drain_s"]:g} s); CPU s {figures["cpu_s"]}')
    print(f'load average {figures["load_start"]:.2f} at the start, {figures["load_max"]:.2f} '
          f'at most, {figures["load_end"]:.2f} at the end ({os.cpu_count()} CPUs)')


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--minutes', type=float, default=30.0,
                        help='simulated minutes (default 30, the goal)')
    parser.add_argument('--real-time-factor', type=float, default=0.0,
                        help="the sim's factor (default 0: as fast as possible, full speed)")
    parser.add_argument('--sample', type=float, default=2.0,
                        help='wall seconds between RSS samples (default 2)')
    parser.add_argument('--out', help='keep the bag and logs in this new directory')
    parser.add_argument('--json', action='store_true', help='also print the JSON object')
    args = parser.parse_args()
    if not 0 < args.minutes <= 1000 or args.real_time_factor < 0 or args.sample <= 0:
        parser.error('--minutes in (0, 1000], --real-time-factor >= 0, --sample > 0')
    os.environ['ROS_DOMAIN_ID'] = str(os.getpid() % 100 + 100)
    env = demo_environment()        # ament prefix, LOCALHOST discovery, unbuffered output
    # compile the core now if its numba cache is stale (a core source changed): a sim
    # compiling in its constructor does not answer the demo's set_parameters within 10 s
    from ramming_sim.core import Simulator
    from ramming_sim.params import Scenario
    Simulator(Scenario()).advance(1, 0.0)
    with tempfile.TemporaryDirectory(prefix='dds_soak_') as scratch:
        run_dir = Path(args.out or scratch)
        run_dir.mkdir(parents=True, exist_ok=bool(args.out is None))
        print(f'DDS soak: {args.minutes:g} simulated min, sim.real_time_factor '
              f'{args.real_time_factor:g}, ROS_DOMAIN_ID {env["ROS_DOMAIN_ID"]}, '
              f'{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}', flush=True)
        figures = run(args, env, run_dir)
        if figures is None:
            return 1
    print_report(figures)
    failed = failed_goals(figures)
    figures['failed_goals'] = failed
    print('goals hold' if not failed else 'goals NOT met: ' + '; '.join(failed))
    if args.json:
        print(json.dumps(figures))
    return 1 if failed else 0


def run(args, env, run_dir):
    """The soak, the stop and the bag; the figures, or None after a failure (logs printed)."""
    processes, graph = Processes(run_dir, env), None
    load_start = os.getloadavg()[0]
    try:
        processes.start('recorder', ['-p', f'output:={run_dir / "bag"}'])
        graph = Graph()
        soaked = soak(processes, graph, args, lambda line: print(f'  {line}', flush=True))
        codes, drained = stop_all(processes, graph)
    except (DemoError, KeyboardInterrupt) as error:
        print(f'DDS soak failed: {error or "interrupted"}', file=sys.stderr)
        processes.kill_all()
        for name, child in processes.children.items():
            tail = child.log.read_text(errors='replace').splitlines()[-15:]
            print(f'--- {name} (exit {child.process.returncode}):', *tail, sep='\n',
                  file=sys.stderr)
        return None
    finally:
        processes.kill_all()
        if graph is not None:
            graph.close()
    load_end = os.getloadavg()[0]
    print(f'stopped; reading the bag with rosbags ({_size_mb(run_dir / "bag"):.0f} MB)',
          flush=True)
    wrote = _RECORDER_WROTE.search(processes.children['recorder'].log.read_text())
    started = time.monotonic()
    bag = read_bag(run_dir / 'bag', args.minutes * 60.0)
    bag['recorder_wrote'] = int(wrote['count']) if wrote else None
    bag['read_s'] = round(time.monotonic() - started, 1)
    samples = soaked.pop('samples')
    return {'minutes': args.minutes, **soaked,
            'real_time_factor': soaked['simulated_s'] / soaked['wall_s'],
            'real_time_factor_set': args.real_time_factor, 'bag': bag,
            'autopilot': autopilot_figures(processes.children['autopilot'].log,
                                           bag.pop('ram_results')),
            'rss_mb': memory(samples), 'rss_samples': len(samples), 'exit_codes': codes,
            'recorder_drain_s': round(drained, 1), 'load_start': load_start,
            'load_end': load_end}


def _size_mb(path):
    return sum(f.stat().st_size for f in path.rglob('*') if f.is_file()) / 2**20


if __name__ == '__main__':
    sys.exit(main())
