"""Bad input, a matrix (issue 14, item 3), the node half: parameters and thrust of the nodes.

(a) At start-up, through a YAML ``--params-file`` and through ``-p``: a value
out of range, of the wrong type, non-finite (nan, inf where a number is
declared) and a name the node does not have. Every cell: exit status 2,
exactly one line on stderr naming the parameter and what is allowed (its
range, type or the choices), no traceback; the recorder creates no bag. An
unknown name is refused by every node, as the ``sim`` always did: a typo
(``ram`` for ``rams``) silently ignored would run with the default
(docs/ros_interface.md). These processes run a few at a time, in a namespace
of their own, while the nodes of (b) start.

(b) At run time, through the ``set_parameters`` service (``ros2 param set``)
of one running node each: the same four kinds of value. Every cell: the
result unsuccessful, its reason naming the parameter and what is allowed;
the value unchanged (``get_parameters``; an unknown name stays undeclared);
the node running and publishing. The ``autopilot``, the ``telegraph`` and
the ``recorder`` read their parameters once, at start-up: a valid value is
refused too (read-only), naming how to give it. The recorder's bag, written
through every cell, keeps every odom message (consecutive stamps one period
apart, up to the last the test received).

(c) ``thrust_cmd`` of -inf and 1e12 (nan, inf and -1e12 are in
test_sim_node.py): ignored, or clamped to ``thrust_limit_ahead``; a burst of
bad commands gives at most one warning per throttle period; every published
``thrust`` finite and within the limits. The sim cells of (a) already in
test_sim_node.py (an unknown name by ``-p`` and in a file, ``-p`` of a wrong
type and out of range) are not repeated.
"""

from concurrent.futures import ThreadPoolExecutor
import math
import os
import re
import subprocess

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import numpy as np
from package_facts import CHECKOUT
import pytest
from rcl_interfaces.srv import ListParameters
from rclpy.serialization import serialize_message
from ros_helpers import Probe, run_node, start_node, stop_node
from std_msgs.msg import Float64
from test_bad_input import one_line

from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.bag_writer import BagWriter
from ramming_sim.nodes.sim_node import WARN_THROTTLE

pytestmark = [pytest.mark.ros]

CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
SIM = 'ramming_sim'
PUBLISH_RATE = 20.0             # Hz of simulated time: a fifth of the messages of 100 Hz
PERIOD_NS = round(1e9 / PUBLISH_RATE)
#: remapped, so that neither the autopilot nor the telegraph steers the sim of (c)
AUTOPILOT_THRUST = '/autopilot_thrust_cmd'
TELEGRAPH_THRUST = '/telegraph_thrust_cmd'
THRUST_LIMITS = (-1.2e6, 1.6e6)     # N, the sim's defaults

# --- (a) start-up ---------------------------------------------------------------------

#: cell -> (executable, 'yaml' or 'p', parameter, value as YAML text, words of the line).
#: Both ways end in the same overrides, so each node takes each kind one way, and each kind
#: comes both ways across the nodes (the sim's other four cells are in test_sim_node.py).
START_UP = {
    'sim-yaml-out_of_range': ('sim', 'yaml', 'publish_rate', '5000.0', '(0, 2000] Hz'),
    'sim-yaml-wrong_type': ('sim', 'yaml', 'sim.real_time_factor', 'fast', 'a number'),
    'sim-yaml-non_finite': ('sim', 'yaml', 'ice.thickness', '.nan', '[0.1, 30] m'),
    'sim-p-non_finite': ('sim', 'p', 'thrust_limit_ahead', '.inf', '[0, 1e+08] N'),
    'autopilot-p-out_of_range': ('autopilot', 'p', 'ahead_thrust', '2.0e8', '[0, 1e+08] N'),
    'autopilot-yaml-wrong_type': ('autopilot', 'yaml', 'rams', 'many', 'an integer'),
    'autopilot-p-non_finite': ('autopilot', 'p', 'backing_distance', '.nan', '[0, 5000] m'),
    'autopilot-yaml-unknown': ('autopilot', 'yaml', 'ahead', '1.0e6', 'ahead_thrust'),
    'telegraph-yaml-out_of_range': ('telegraph', 'yaml', 'command_period', '0.0',
                                    '[0.01, 60] s'),
    'telegraph-p-wrong_type': ('telegraph', 'p', 'half_ahead', 'fast', 'a number'),
    'telegraph-yaml-non_finite': ('telegraph', 'yaml', 'slow_ahead', '.inf',
                                  '[-1e+08, 1e+08] N'),
    'telegraph-p-unknown': ('telegraph', 'p', 'flank_ahead', '2.0e6', 'full_ahead'),
    'recorder-yaml-out_of_range': ('recorder', 'yaml', 'queue_depth', '0', '[1, 1e+06]'),
    'recorder-p-wrong_type': ('recorder', 'p', 'overwrite', 'maybe', 'true or false'),
    'recorder-p-non_finite': ('recorder', 'p', 'chunk_size', '.nan', 'an integer'),
    'recorder-yaml-unknown': ('recorder', 'yaml', 'depth', '10', 'queue_depth'),
    'replay-p-unknown': ('replay', 'p', 'rate', '2.0', '--rate'),
}
#: replay's options, its only settings: cell -> (option, value, words of the line)
REPLAY_OPTIONS = {
    'replay-rate-nan': ('--rate', 'nan', '(0, 1000]'),
    'replay-rate-inf': ('--rate', 'inf', '(0, 1000]'),
    'replay-delay-nan': ('--delay', 'nan', '[0, 3600] s'),
    'replay-delay-inf': ('--delay', 'inf', '[0, 3600] s'),
    'replay-delay-negative': ('--delay', '-1', '[0, 3600] s'),
}
STARTUP_NS = '/startup'         # the refused processes' namespace: no clash with (b)
#: processes at once: all 22 at once starve one another on 2 shared cores
STARTUP_WORKERS = 8


def params_file(path, node, name, text):
    """A ``--params-file`` for ``node`` setting dotted ``name`` to YAML ``text``, nested."""
    keys = name.split('.')
    lines = [f'/**/{node}:', '  ros__parameters:']
    lines += [f'{"  " * (i + 2)}{key}:' for i, key in enumerate(keys[:-1])]
    lines.append(f'{"  " * (len(keys) + 1)}{keys[-1]}: {text}')
    path.write_text('\n'.join(lines) + '\n')
    return path


def one_message_bag(path):
    """A bag of one std_msgs/Float64 on /thrust_cmd: replay reaches ROS with it."""
    writer = BagWriter(str(path))
    writer.add_topic('/thrust_cmd', 'std_msgs/msg/Float64')
    writer.write('/thrust_cmd', 0, serialize_message(Float64(data=1.0)))
    writer.close()
    return path


def node_env():
    """This run's domain (conftest set it), unbuffered output."""
    return {**os.environ, 'PYTHONUNBUFFERED': '1'}


def _start_up_command(cell, directory, bag):
    """(executable, argv, bag directory the recorder must not create) of a cell."""
    if cell in REPLAY_OPTIONS:
        option, value, _ = REPLAY_OPTIONS[cell]
        return 'replay', [str(bag), option, value], None
    program, way, name, text, _ = START_UP[cell]
    head = {'replay': [str(bag), '--delay', '0'], 'recorder': []}.get(program, [])
    ros = ['--ros-args', '-r', f'__ns:={STARTUP_NS}']
    output = directory / f'{cell}-bag'
    if program == 'recorder':
        ros += ['-p', f'output:={output}']
    if way == 'yaml':
        node = {'sim': SIM}.get(program, program)
        ros += ['--params-file', str(params_file(directory / f'{cell}.yaml', node, name, text))]
    else:
        ros += ['-p', f'{name}:={text}']
    return program, head + ros, output if program == 'recorder' else None


@pytest.fixture(scope='module')
def start_ups(tmp_path_factory, launched):
    """{cell: (CompletedProcess or None on a timeout, bag the recorder must not create)}.

    ``STARTUP_WORKERS`` at a time, while the nodes of (b) start (``launched``):
    their names are apart (``/startup/...``), and a refused process ends before
    it subscribes.
    """
    directory = tmp_path_factory.mktemp('start_up')
    bag = one_message_bag(directory / 'one')
    commands = {cell: _start_up_command(cell, directory, bag)
                for cell in [*START_UP, *REPLAY_OPTIONS]}
    env = node_env()

    def run(command):
        program, argv, _ = command
        try:
            return run_node(program, argv, env, timeout=120.0)
        except subprocess.TimeoutExpired:
            return None     # it did not exit: the cell fails, saying so
    with ThreadPoolExecutor(STARTUP_WORKERS) as pool:
        results = dict(zip(commands, pool.map(run, commands.values())))
    return {cell: (results[cell], commands[cell][2]) for cell in commands}


@pytest.mark.parametrize('cell', [*START_UP, *REPLAY_OPTIONS])
def test_bad_start_up_parameter_exits_2_in_one_line(cell, start_ups):
    result, bag = start_ups[cell]
    assert result is not None, f'{cell}: still running after 120 s (the value was taken)'
    name, words = ((REPLAY_OPTIONS[cell][0], REPLAY_OPTIONS[cell][2]) if cell in REPLAY_OPTIONS
                   else (START_UP[cell][2], START_UP[cell][4]))
    assert result.returncode == 2, (result.returncode, result.stderr)
    line = one_line(result.stderr, name, words)
    assert line.startswith(f'{cell.split("-")[0]}: '), line
    if cell.endswith('unknown'):
        assert 'unknown parameter' in line
    if bag is not None:
        assert not bag.exists()


# --- (b) run time ---------------------------------------------------------------------

#: cell -> (node, parameter, value, words of the reason)
RUN_TIME = {
    'sim-out_of_range': (SIM, 'publish_rate', 5000.0, '(0, 2000] Hz'),
    'sim-wrong_type': (SIM, 'ice.thickness', 'thick', '[0.1, 30] m'),
    'sim-non_finite': (SIM, 'thrust_limit_ahead', math.nan, '[0, 1e+08] N'),
    'sim-unknown': (SIM, 'ice.colour', 1.0, 'unknown parameter'),
    'autopilot-out_of_range': ('autopilot', 'ahead_thrust', 2.0e8, '[0, 1e+08] N'),
    'autopilot-wrong_type': ('autopilot', 'rams', 'many', 'an integer'),
    'autopilot-non_finite': ('autopilot', 'backing_distance', math.inf, '[0, 5000] m'),
    'autopilot-unknown': ('autopilot', 'ram', 3, 'rams'),
    'autopilot-read_only': ('autopilot', 'rams', 5, 'start-up'),
    'telegraph-out_of_range': ('telegraph', 'command_period', 0.0, '[0.01, 60] s'),
    'telegraph-wrong_type': ('telegraph', 'full_ahead', 'fast', 'a number'),
    'telegraph-non_finite': ('telegraph', 'slow_ahead', math.nan, '[-1e+08, 1e+08] N'),
    'telegraph-unknown': ('telegraph', 'flank_ahead', 2.0e6, 'full_ahead'),
    'telegraph-read_only': ('telegraph', 'half_ahead', 7.0e5, 'start-up'),
    'recorder-out_of_range': ('recorder', 'queue_depth', 0, '[1, 1e+06]'),
    'recorder-wrong_type': ('recorder', 'overwrite', 'yes', 'true or false'),
    'recorder-non_finite': ('recorder', 'chunk_size', math.nan, 'an integer'),
    'recorder-unknown': ('recorder', 'outptu', 'run', 'output'),
    'recorder-read_only': ('recorder', 'queue_depth', 5, 'start-up'),
}
#: node -> a topic it publishes all the time
PUBLISHES = {SIM: ('odom', Odometry), 'autopilot': (AUTOPILOT_THRUST, Float64),
             'telegraph': (TELEGRAPH_THRUST, Float64)}


class Running:
    """The four nodes of (b) and (c), one process each, and the probe that talks to them."""

    def __init__(self, directory):
        self.directory = directory
        self.probe = Probe('bad_node_params_probe')
        self.bag = directory / 'recorded'
        env = node_env()
        self.logs = {name: directory / f'{name}.log' for name in (SIM, 'autopilot',
                                                                   'telegraph', 'recorder')}
        self.processes = {
            SIM: start_node('sim', ['--ros-args', '--params-file', CONFIG,
                                    '-p', 'sim.start_gap:=1000.0', '-p', 'sim.initial_speed:=1.0',
                                    '-p', f'publish_rate:={PUBLISH_RATE}'],
                            env, self.logs[SIM]),
            'recorder': start_node('recorder', ['--ros-args', '-p', f'output:={self.bag}'], env,
                                   self.logs['recorder']),
            # an integer for a double at start-up: taken as that double
            'autopilot': start_node('autopilot', ['--ros-args', '-r',
                                                  f'thrust_cmd:={AUTOPILOT_THRUST}',
                                                  '-p', 'ahead_thrust:=1000000'],
                                    env, self.logs['autopilot']),
            'telegraph': start_node('telegraph', ['--ros-args', '-r',
                                                  f'thrust_cmd:={TELEGRAPH_THRUST}',
                                                  '-p', 'full_ahead:=1600000',
                                                  '-p', 'command_period:=0.2'],
                                    env, self.logs['telegraph'], stdin=subprocess.PIPE),
        }
        for topic, msg_type in PUBLISHES.values():
            self.probe.subscribe(topic, msg_type)
        self.probe.subscribe('thrust', Float64)
        self.probe.subscribe('diagnostics', DiagnosticArray)
        self.ready = False

    def log(self, name):
        return self.logs[name].read_text()

    def publishing(self, name, timeout=30.0):
        """Whether node ``name`` publishes a message after this call (within ``timeout``)."""
        if name not in PUBLISHES:
            return self.processes[name].poll() is None
        topic = PUBLISHES[name][0]
        self.probe.received[topic].clear()
        return self.probe.spin_until(lambda: self.probe.received[topic], timeout)

    def wait_ready(self):
        if self.ready:
            return
        for name in PUBLISHES:
            assert self.publishing(name, 60.0), self.log(name)
        assert self.probe.spin_until(lambda: self.probe.subscribed('/odom', 'recorder'), 60.0), \
            self.log('recorder')
        self.ready = True

    def listed(self, node, name):
        response = self.probe.call(ListParameters, f'/{node}/list_parameters',
                                   ListParameters.Request())
        return name in response.result.names

    def stop(self, name):
        """SIGINT node ``name`` (once); its (exit code, output)."""
        process = self.processes.pop(name, None)
        if process is None:
            return None
        if process.stdin is not None:
            process.stdin.close()
        return stop_node(process, self.logs[name])

    def close(self):
        try:
            stopped = {name: self.stop(name)    # the sim last: the others need its odom
                       for name in sorted(self.processes, key=lambda n: n == SIM)}
        finally:
            self.probe.close()
        return stopped


@pytest.fixture(scope='module')
def launched(tmp_path_factory):
    """The nodes of (b) and (c), started; stopped (exit 0, no traceback) at the end."""
    nodes = Running(tmp_path_factory.mktemp('running'))
    try:
        yield nodes
    finally:
        stopped = nodes.close()
    for name, (code, output) in stopped.items():
        assert code == 0 and 'Traceback' not in output, (name, output)


@pytest.fixture(scope='module')
def running(launched, start_ups):
    """The nodes of (b) and (c), publishing, after every start-up cell ended."""
    launched.wait_ready()
    return launched


@pytest.mark.parametrize('cell', RUN_TIME)
def test_bad_run_time_parameter_is_refused_and_the_node_goes_on(cell, running):
    node, name, value, words = RUN_TIME[cell]
    probe = running.probe
    unknown = cell.endswith('unknown')
    before = None if unknown else probe.get_parameters(node, [name])[name]
    result = probe.set_parameter(node, name, value)
    assert not result.successful, (cell, result.reason)
    assert name in result.reason and words in result.reason, result.reason
    assert '\n' not in result.reason
    if unknown:
        assert 'unknown parameter' in result.reason and not running.listed(node, name)
    else:
        after = probe.get_parameters(node, [name])[name]
        assert after == before and type(after) is type(before), (before, after)
    assert running.processes[node].poll() is None, running.log(node)
    assert running.publishing(node), running.log(node)
    assert f'parameter change refused: {name}' in running.log(node)


def test_start_up_integer_for_a_double_is_that_double(running):
    values = running.probe.get_parameters('autopilot', ['ahead_thrust'])
    assert values == {'ahead_thrust': 1.0e6} and isinstance(values['ahead_thrust'], float)
    assert running.probe.get_parameters('telegraph', ['full_ahead']) == {'full_ahead': 1.6e6}
    assert running.probe.messages(TELEGRAPH_THRUST)[-1].data == 0.0    # the order in force: stop


# --- (c) thrust -----------------------------------------------------------------------


def thrust_settles_at(probe, value):
    """Spin until the sim reports ``value`` N applied."""
    return probe.spin_until(lambda: probe.received['thrust'] and math.isclose(
        probe.received['thrust'][-1][1].data, value, rel_tol=1e-12), 10.0)


def counter(probe, key):
    """The sim's diagnostics counter ``key`` (commands_rejected, ...), once it has published."""
    assert probe.spin_until(lambda: probe.received['diagnostics'], 10.0)
    values = {kv.key: kv.value for kv in probe.messages('diagnostics')[-1].status[0].values}
    return int(values[key])


def counted(probe, key, count):
    """Spin until the sim's counter ``key`` reaches ``count``."""
    return probe.spin_until(lambda: counter(probe, key) >= count, 30.0)


@pytest.mark.parametrize('command,applied,key,warning', [
    (-math.inf, 4.0e5, 'commands_rejected', 'thrust_cmd -inf ignored: not a finite number'),
    (1.0e12, THRUST_LIMITS[1], 'commands_clamped', 'thrust_cmd 1e+12 N clamped to 1.6e+06 N'),
])
def test_absurd_thrust_is_ignored_or_clamped(command, applied, key, warning, running):
    probe = running.probe
    probe.publish('thrust_cmd', Float64(data=4.0e5))
    assert thrust_settles_at(probe, 4.0e5), running.log(SIM)
    before, first = counter(probe, key), len(probe.received['thrust'])
    probe.publish('thrust_cmd', Float64(data=command))
    assert counted(probe, key, before + 1), running.log(SIM)
    assert thrust_settles_at(probe, applied)
    values = {m.data for _, m in probe.received['thrust'][first:]}
    assert values <= {4.0e5, applied}, values
    assert warning in running.log(SIM)
    assert running.publishing(SIM)


def warning_times(log, text):
    """Stamps (s) of the sim's warning lines holding ``text``."""
    return [float(t) for t in re.findall(r'^\[WARN\] \[(\d+\.\d+)\] \[ramming_sim\]: '
                                         r'thrust_cmd .*' + re.escape(text), log, re.M)]


@pytest.mark.parametrize('command,key,text', [
    (math.nan, 'commands_rejected', 'ignored: not a finite number'),
    (-1.0e12, 'commands_clamped', 'clamped to -1.2e+06 N')])
def test_a_burst_of_bad_thrust_warns_at_most_once_per_throttle_period(command, key, text,
                                                                     running):
    """A burst within the subscription's depth (10): every one counted, few warned."""
    probe, burst = running.probe, 8
    before, warned = counter(probe, key), len(warning_times(running.log(SIM), text))
    for _ in range(burst):
        probe.publish('thrust_cmd', Float64(data=command))
    assert counted(probe, key, before + burst), running.log(SIM)
    times = warning_times(running.log(SIM), text)
    assert times and len(times) - warned < burst, times
    assert np.all(np.diff(times) >= 0.99 * WARN_THROTTLE), times
    probe.publish('thrust_cmd', Float64(data=0.0))
    assert thrust_settles_at(probe, 0.0)


def test_every_published_thrust_was_finite_and_within_the_limits(running):
    values = np.array([m.data for m in running.probe.messages('thrust')])
    assert len(values) > 0 and np.all(np.isfinite(values))
    assert np.all((values >= THRUST_LIMITS[0]) & (values <= THRUST_LIMITS[1]))


def test_the_recorders_bag_kept_every_message_through_the_refusals(running):
    """Stopped last but the sim: consecutive odom one period apart, up to the last received."""
    probe = running.probe
    assert running.publishing(SIM)
    last = probe.messages('odom')[-1].header.stamp
    last_ns = last.sec * 1_000_000_000 + last.nanosec
    code, output = running.stop('recorder')
    assert code == 0 and 'Traceback' not in output, output
    bag = Bag(str(running.bag))
    assert bag.damage is None
    stamps = np.array([m.log_time for m in bag.messages(['/odom'])])
    gaps = np.flatnonzero(np.diff(stamps) != PERIOD_NS)
    assert len(gaps) == 0, f'odom gaps after stamps {stamps[gaps][:5]}'
    assert stamps[-1] >= last_ns and len(stamps) > 100
