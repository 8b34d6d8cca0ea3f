"""The recorder node as a real process: bad input, clean finalisation, and the sim at speed.

The sim starts held (real-time factor 1e-9) as in the demo; once the
recorder's subscriptions are in the graph, the real-time factor is set to
the demo's, and not one odom message may be lost: consecutive stamps exactly
one publish period apart, every periodic topic as many from the first
instant all of them have. SIGTERM (and SIGINT) leave a finished bag.
"""

import re
import signal
import time

import numpy as np
from package_facts import CHECKOUT
import pytest
from ros_helpers import MATCH_SETTLE, run_node, seconds, start_node, stop_node
from rosgraph_msgs.msg import Clock

from ramming_sim.cli.demo import HOLD_FACTOR, REAL_TIME_FACTOR
from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.bag_writer import BagWriter
from ramming_sim.logs.scene import SCENARIO_RECORD, scenario_from_record

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SIM_NODE = 'ramming_sim'
CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
PERIOD_NS = 10_000_000          # odom at 100 Hz of simulated time
#: s of simulated time recorded at the demo's real-time factor (6 s of wall time when the
#: machine keeps up; a loaded one takes longer, and records the same)
RECORD_SIMULATED = 18.0
RECORD_TIMEOUT = 120.0          # s wall: a bound for failing, not a measure


def test_existing_bag_is_refused_with_one_line(ros_env, tmp_path):
    BagWriter(str(tmp_path / 'run')).close()
    result = run_node('recorder', ['--ros-args', '-p', f'output:={tmp_path / "run"}'], ros_env)
    assert result.returncode == 2
    assert 'exists' in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert 'Traceback' not in result.stderr


def test_missing_output_is_refused(ros_env):
    result = run_node('recorder', [], ros_env)
    assert result.returncode == 2 and 'output' in result.stderr


#: topics each stamped message of the sim's publish period goes to
PERIODIC = ('/odom', '/pitch', '/ice_force', '/ice_force/contact', '/ice_force/friction',
            '/thrust', '/clock')


def _start_recorded_sim(probe, ros_env, tmp_path, factor):
    """A held sim and a recorder; the sim released to ``factor`` once the recorder listens.

    (sim, recorder, bag, sim log, recorder log, the probe's /clock messages).
    """
    bag = tmp_path / 'run'
    sim_log, rec_log = tmp_path / 'sim.log', tmp_path / 'recorder.log'
    sim = start_node('sim', ['--ros-args', '--params-file', CONFIG, '-p', 'ice.thickness:=3.5',
                             '-p', f'sim.real_time_factor:={HOLD_FACTOR}'], ros_env, sim_log)
    recorder = start_node('recorder', ['--ros-args', '-p', f'output:={bag}'], ros_env, rec_log)
    probe.subscribe('/clock', Clock)
    assert probe.spin_until(lambda: all(probe.subscribed(t, 'recorder') for t in PERIODIC),
                            60.0), rec_log.read_text()
    assert probe.spin_until(
        lambda: probe.node.get_publishers_info_by_topic('/odom'), 60.0), sim_log.read_text()
    # in the graph is not yet matched: a fresh-clone CI run released the sim before the
    # recorder matched it (the other worker compiling kernels), and the bag stayed empty
    probe.spin_for(MATCH_SETTLE)
    assert probe.set_parameter(SIM_NODE, 'sim.real_time_factor', factor).successful
    return sim, recorder, bag, sim_log, rec_log, probe.received['/clock']


def _wait_simulated(probe, clock, simulated, log):
    assert probe.spin_until(lambda: clock and seconds(clock[-1][1].clock) >= simulated,
                            RECORD_TIMEOUT), log.read_text()


def test_sim_at_the_demos_rate_loses_no_odom_and_sigterm_finalises(probe, ros_env, tmp_path):
    sim, recorder, bag, sim_log, rec_log, clock = _start_recorded_sim(
        probe, ros_env, tmp_path, REAL_TIME_FACTOR)
    try:
        _wait_simulated(probe, clock, RECORD_SIMULATED, sim_log)
        recorder.terminate()        # SIGTERM
        recorder.wait(30)
    finally:
        code, output = stop_node(recorder, rec_log)
        stop_node(sim, sim_log)
    assert code == 0, output
    assert (bag / 'metadata.yaml').is_file()
    read = Bag(str(bag))
    assert read.damage is None
    stamps = np.array([m.log_time for m in read.messages(['/odom'])])
    assert len(stamps) > 300, f'only {len(stamps)} odom messages'
    gaps = np.flatnonzero(np.diff(stamps) != PERIOD_NS)
    assert len(gaps) == 0, f'odom gaps after stamps {stamps[gaps][:5]}'
    assert scenario_from_record(read.metadata[SCENARIO_RECORD]).ice.thickness == 3.5
    # a subscription matched after the sim sped up misses the first messages of its topic:
    # the topics are compared from the first instant all of them have
    times = {name: np.array([m.log_time for m in read.messages([name])]) for name in PERIODIC}
    common = max(t[0] for t in times.values())
    assert common - stamps[0] < 5e9, 'a topic began more than 5 simulated s after odom'
    for name, t in times.items():
        assert np.sum(t >= common) == pytest.approx(np.sum(stamps >= common), abs=2), name


#: real-time factor of the sim stopped before its recorder: fast, so that the held recorder
#: falls thousands of messages behind
FAST_FACTOR = 20.0
HELD = 1.0      # s wall the recorder is stopped (SIGSTOP) while the sim publishes


def test_a_sim_stopped_before_its_starved_recorder_leaves_it_every_message(probe, ros_env,
                                                                           tmp_path):
    """One Ctrl-C stops the sim while its recorder is behind: the bag still ends where it did.

    The recorder is held (SIGSTOP) while the sim publishes, so its transport
    drops what it cannot queue; the sim gets SIGINT, then the recorder resumes.
    A sample the transport dropped comes again only from its writer, so the sim
    must wait for its readers before it exits: every periodic topic of the bag
    ends at the instant the sim logs as its last, odom without a gap.
    """
    sim, recorder, bag, sim_log, rec_log, clock = _start_recorded_sim(
        probe, ros_env, tmp_path, FAST_FACTOR)
    try:
        _wait_simulated(probe, clock, 2.0, sim_log)
        recorder.send_signal(signal.SIGSTOP)
        time.sleep(HELD)
        sim.send_signal(signal.SIGINT)
        time.sleep(0.5)
        recorder.send_signal(signal.SIGCONT)
        sim.wait(30)                # the recorder is stopped only once the sim has exited
    finally:
        recorder.send_signal(signal.SIGCONT)
        code, output = stop_node(recorder, rec_log)
        sim_code, sim_output = stop_node(sim, sim_log)
    assert code == 0 and sim_code == 0, (output, sim_output)
    last = re.search(r'SIGINT: stopped at ([0-9.]+) s simulated; every reader has all', sim_output)
    assert last, sim_output
    read = Bag(str(bag))
    stamps = np.array([m.log_time for m in read.messages(['/odom'])])
    assert len(np.flatnonzero(np.diff(stamps) != PERIOD_NS)) == 0, 'odom has gaps'
    for name in PERIODIC[:-1]:      # /clock keeps only its newest message (KEEP_LAST 1)
        assert max(m.log_time for m in read.messages([name])) * 1e-9 == pytest.approx(
            float(last.group(1)), abs=5e-3), name
