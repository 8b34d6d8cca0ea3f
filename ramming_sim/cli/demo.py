"""``ramming-sim demo``: the main job, sim + autopilot + recorder, then the report.

Starts the three executables as separate processes (each in a process group
of its own, output in ``runs/<timestamp>/<name>.log``) on a private
``ROS_DOMAIN_ID`` (unless one is set) with localhost-only discovery. The sim
starts held (real-time factor 1e-9) at rest, ``sim.start_gap`` before the
edge; once the autopilot and the recorder are subscribed, the demo sets the
real-time factor, so the bag holds the run from its first step. The autopilot
backs off, rams ``--rams`` times and exits; then the recorder is stopped
(SIGINT: it finalises the bag), then the sim, and the monitoring CSV, the
table and the PNG figures are written next to the bag. On Ctrl-C, on a
timeout or when a process fails, every process it started is killed (its
whole process group) before it returns; if the demo itself is killed, they
get SIGTERM (the recorder finalises its bag).
"""

from dataclasses import dataclass
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from ..control.autopilot import AutopilotSettings
from ..nodes.stoppable import PARENT_VARIABLE
from ..ros_env import ensure_ament_prefix
from .paths import PathArgument

#: the defaults: impact speed about 5 m/s in 4 m ice; 3 rams of up to 120 s each
THICKNESS = 4.0         # m
RAMS = 3
REAL_TIME_FACTOR = 3.0  # many floes alive: at 5 the recorder fell behind on two cores
BACKING_DISTANCE = AutopilotSettings().backing_distance   # m
TIMEOUT = 600.0         # s wall for the rams, which run to the ram time limit
#: real-time factor the sim starts with: held until the others listen
HOLD_FACTOR = 1e-9
READY_TIMEOUT = 60.0    # s wall for each process to start and discover the others
#: wall seconds between the graph showing a subscription and its endpoints being matched
SETTLE_TIME = 0.5
#: wall seconds the held sim leaves the recorder to write what it has queued
DRAIN_TIME = 2.0
STOP_TIMEOUT = 30.0     # s wall for a process to exit after SIGINT
POLL_PERIOD = 0.2       # s wall
#: s wall the demo listens at most after the autopilot exits, for a last result in flight
#: (the autopilot waits for its readers' acknowledgement before it exits)
RESULTS_TIME = 3.0
PROGRESS_PERIOD = 2.0   # s wall between progress lines


class DemoError(RuntimeError):
    """The demo cannot go on; the message says why."""


def add_arguments(parser):
    parser.add_argument('--thickness', type=float, default=THICKNESS,
                        help=f'ice thickness [m] (default {THICKNESS:g})')
    parser.add_argument('--rams', type=int, default=RAMS, help=f'rams (default {RAMS})')
    parser.add_argument('--real-time-factor', type=float, default=REAL_TIME_FACTOR,
                        help='simulated seconds per wall second, 0 = as fast as possible '
                             f'(default {REAL_TIME_FACTOR:g})')
    parser.add_argument('--backing-distance', type=float, default=BACKING_DISTANCE,
                        help=f'autopilot backing distance [m] (default {BACKING_DISTANCE:g})')
    parser.add_argument('--runs', default='runs', metavar='DIR', action=PathArgument,
                        help='parent of the run directory runs/<timestamp> (default runs)')
    parser.add_argument('--timeout', type=float, default=TIMEOUT,
                        help=f'wall seconds allowed for the rams (default {TIMEOUT:g})')
    parser.add_argument('--ram-time-limit', type=float, default=None, metavar='S',
                        help='simulated seconds after first contact at which a ram is timed '
                             'out, for the sim (its record: the report) and the autopilot '
                             "(default: the scenario's sim.ram_time_limit)")


def demo_environment():
    """Set up this process's environment, which the children inherit; return it.

    The ament prefix, a private domain unless ROS_DOMAIN_ID is set, localhost-only
    discovery, unbuffered output; the children's, also this process's pid, so they
    stop when it dies (:func:`ramming_sim.nodes.stoppable.stop_with_parent`).
    """
    ensure_ament_prefix()
    os.environ.setdefault('ROS_DOMAIN_ID', str(os.getpid() % 100 + 1))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ['PYTHONUNBUFFERED'] = '1'
    return dict(os.environ, **{PARENT_VARIABLE: str(os.getpid())})


@dataclass
class Child:
    """One started executable: its process (leader of its own group) and log file."""

    name: str
    process: subprocess.Popen
    log: Path


class Processes:
    """The executables the demo started; each in a new session, so a group kill reaches all."""

    def __init__(self, run_dir, env):
        self.run_dir = run_dir
        self.env = env
        self.children = {}

    def start(self, name, ros_args):
        log = self.run_dir / f'{name}.log'
        with open(log, 'w', encoding='utf-8') as out:
            process = subprocess.Popen([str(Path(sys.prefix, 'bin', name)), '--ros-args',
                                        *ros_args], env=self.env, stdout=out,
                                       stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                       start_new_session=True)
        self.children[name] = Child(name, process, log)
        print(f'started {name} (pid {process.pid}), log {log}', flush=True)
        return self.children[name]

    def check_running(self, names):
        for name in names:
            code = self.children[name].process.poll()
            if code is not None:
                raise DemoError(f'{name} exited with code {code}; see '
                                f'{self.children[name].log}')

    def stop(self, name, timeout=STOP_TIMEOUT):
        """SIGINT to the group, wait; SIGKILL the group if it does not exit. The exit code."""
        process = self.children[name].process
        _signal_group(process, signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            print(f'{name} did not stop within {timeout:g} s: killed', file=sys.stderr)
        _signal_group(process, signal.SIGKILL)
        return process.wait()

    def kill_all(self):
        """SIGINT every group still alive, then SIGKILL after a grace period; reap all."""
        alive = [c.process for c in self.children.values() if c.process.poll() is None]
        for process in alive:
            _signal_group(process, signal.SIGINT)
        end = time.monotonic() + 5.0
        for process in alive:
            try:
                process.wait(max(end - time.monotonic(), 0.01))
            except subprocess.TimeoutExpired:
                pass
        for child in self.children.values():
            _signal_group(child.process, signal.SIGKILL)
            child.process.wait()


def _signal_group(process, number):
    """Signal the process group led by ``process``; a group already gone is fine."""
    try:
        os.killpg(process.pid, number)
    except (ProcessLookupError, PermissionError):
        pass


def _wait(graph, processes, what, ready):
    """Spin the graph until ``ready(node)`` while every process runs; DemoError on a timeout."""
    from ..nodes.demo_graph import GraphTimeoutError
    try:
        graph.wait(ready, lambda: processes.check_running(processes.children), READY_TIMEOUT)
    except GraphTimeoutError:
        raise DemoError(f'{what} not within {READY_TIMEOUT:g} s') from None


def _set_real_time_factor(graph, value):
    if not graph.set_real_time_factor(value):
        raise DemoError('the sim refused its real-time factor')


def _recorder_listens(node):
    return node.count_subscribers('/odom') >= 1


def _autopilot_listens(node):
    return (node.count_subscribers('/odom') >= 2 and node.count_publishers('/thrust_cmd') >= 1
            and node.count_subscribers('/autopilot/phase') >= 1)


def start_all(processes, graph, args):
    """The held sim, then the autopilot, each once the others listen; then release the sim.

    The autopilot starts last: it would take a held sim's silence for a lost link.
    """
    limit = getattr(args, 'ram_time_limit', None)
    limits = ([], []) if limit is None else (['-p', f'sim.ram_time_limit:={float(limit)}'],
                                             ['-p', f'ram_time_limit:={float(limit)}'])
    processes.start('sim', ['-p', f'ice.thickness:={float(args.thickness)}',
                            '-p', 'sim.initial_speed:=0.0',
                            '-p', f'sim.real_time_factor:={HOLD_FACTOR}', *limits[0]])
    _wait(graph, processes, 'the sim', graph.sim_ready)
    _wait(graph, processes, 'the recorder subscribed to the sim', _recorder_listens)
    processes.start('autopilot', ['-p', f'rams:={args.rams}', '-p',
                                  f'backing_distance:={float(args.backing_distance)}', *limits[1]])
    _wait(graph, processes, 'the autopilot subscribed to the sim', _autopilot_listens)
    time.sleep(SETTLE_TIME)
    _set_real_time_factor(graph, args.real_time_factor)


def finish(processes, graph):
    """Hold the sim, let the recorder drain its queues, finalise the bag, stop the sim."""
    _set_real_time_factor(graph, HOLD_FACTOR)
    time.sleep(DRAIN_TIME)
    if processes.stop('recorder') != 0:
        raise DemoError(f'recorder failed to finalise the bag; see {processes.run_dir}/'
                        'recorder.log')
    processes.stop('sim')


def follow_autopilot(processes, graph, rams, timeout):
    """Show progress and each ram's result until the autopilot exits; the results.

    The results are the autopilot's own (its ``autopilot/ram`` topic), the
    progress the demo's: ram, phase, the sim's time and the real-time factor
    every PROGRESS_PERIOD s of wall time.
    """
    from ..control.supervision import RateMeter
    autopilot = processes.children['autopilot']
    meter, printed = RateMeter(), 0
    next_progress = time.monotonic()
    end = next_progress + timeout
    tty = sys.stdout.isatty()
    exited_at = None
    while exited_at is None or (len(graph.results) < rams
                                and time.monotonic() < exited_at + RESULTS_TIME):
        graph.executor.spin_once(timeout_sec=POLL_PERIOD)
        for summary in graph.results[printed:]:
            print(('\n' if tty else '') + summary.line(), flush=True)
        printed = len(graph.results)
        wall = time.monotonic()
        if wall >= next_progress and exited_at is None:
            next_progress = wall + PROGRESS_PERIOD
            text = (f'ram {min(printed + 1, rams)} of {rams}, {graph.phase or "starting"}, '
                    f'simulated time {graph.sim_time:.1f} s, real-time factor '
                    f'{meter.measure(wall, graph.sim_time):.1f}')
            print(f'\r{text:<78}' if tty else text, end='' if tty else '\n', flush=True)
        code = autopilot.process.poll()
        if code is not None and exited_at is None:
            if tty:
                print()
            if code != 0:
                raise DemoError(f'autopilot exited with code {code}; see {autopilot.log}')
            exited_at = wall        # its last results may still be on their way
        elif code is None:
            processes.check_running(('sim', 'recorder'))
            if wall > end:
                raise DemoError(f'the rams did not finish within {timeout:g} s of wall time')
    if len(graph.results) < rams:
        print(f'ramming-sim demo: warning: {len(graph.results)} of {rams} ram results reached '
              'the demo; the report below is read from the bag', file=sys.stderr)
    return graph.results


def write_report(run_dir, bag):
    """Monitoring CSV, table and figures of the bag into ``run_dir``; the printed table.

    What ``ramming-sim export`` and ``ramming-sim report --out run_dir`` write,
    from one reading of the bag (decoding it is most of their cost).
    """
    from ..logs import report
    from ..logs.monitoring import write_csv
    from ..params import ParameterError
    from ..user_error import UserError
    refusals = (ParameterError, UserError, OSError)
    try:
        log = report.load(str(bag))
        if log.bag.damage:
            print(f'ramming-sim export: warning: {log.bag.damage}', file=sys.stderr)
        with open(run_dir / 'monitoring.csv', 'w', newline='', encoding='utf-8') as stream:
            write_csv(log, stream)
    except refusals as error:
        raise DemoError(f'export of the bag failed: {error}') from None
    ram_list = report.rams(log)
    if not ram_list:
        raise DemoError(f'report of the bag failed: {bag}: no completed ram in the log')
    lines = report.table(log, ram_list)
    try:
        paths = report.figures(log, ram_list, str(run_dir))
    except refusals as error:
        raise DemoError(f'report of the bag failed: {error}') from None
    text = '\n'.join(lines + [''] + [f'wrote {path}' for path in paths]) + '\n'
    (run_dir / 'table.txt').write_text(text, encoding='utf-8')
    return text


def _warn(text):
    print(f'ramming-sim demo: warning: {text}', file=sys.stderr, flush=True)


def _interrupt(number, frame):
    raise KeyboardInterrupt


def run(args):
    # SIGINT explicitly too: Python keeps an inherited SIG_IGN (a command started in the
    # background by a non-interactive shell ignores SIGINT), and the demo, ignoring it,
    # would never stop its children (a test's SIGINT went unheeded for 30 s)
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, _interrupt)
    if args.rams < 1:
        print('ramming-sim demo: --rams must be at least 1', file=sys.stderr)
        return 2
    run_dir = Path(args.runs, time.strftime('%Y%m%d-%H%M%S'))
    run_dir.mkdir(parents=True, exist_ok=False)
    env = demo_environment()
    print(f'ramming-sim demo: {args.rams} rams in {args.thickness:g} m ice at real-time '
          f'factor {args.real_time_factor:g}, ROS_DOMAIN_ID={env["ROS_DOMAIN_ID"]}, '
          f'run directory {run_dir}', flush=True)
    processes = Processes(run_dir, env)
    bag = run_dir / 'bag'
    started = time.monotonic()
    graph = None
    try:
        processes.start('recorder', ['-p', f'output:={bag}'])
        from ..nodes.demo_graph import Graph
        graph = Graph(_warn)
        start_all(processes, graph, args)
        follow_autopilot(processes, graph, args.rams, args.timeout)
        finish(processes, graph)
        table = write_report(run_dir, bag)
    except DemoError as error:
        print(f'ramming-sim demo: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('ramming-sim demo: interrupted', file=sys.stderr)
        return 130
    finally:
        processes.kill_all()
        if graph is not None:
            graph.close()
    print(table, end='')
    print(f'ramming-sim demo: done in {time.monotonic() - started:.0f} s; {run_dir}')
    return 0
