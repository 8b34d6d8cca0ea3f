"""Ctrl-C on a batch command: one line, exit 130, no traceback, no process left, a whole bag.

Each command runs as a subprocess in a session of its own; once it is really
at work (a ram recorded, a case done, the pool's workers busy) SIGINT goes to
its whole process group, as a terminal's Ctrl-C does.
"""

import os
import signal
import subprocess
import sys
import threading
import time

import psutil
import yaml

from ramming_sim.logs import report
from ramming_sim.logs.bag_reader import Bag, Message, readable_records
from ramming_sim.logs.scene import CAMPAIGN_RECORD

CLI = [sys.executable, '-m', 'ramming_sim.cli.main']
#: wall seconds allowed for a command to get to work, and to end after the SIGINT
START_TIMEOUT = 60.0
STOP_TIMEOUT = 10.0
POLL = 0.05
#: short rams (1 s simulated each), many of them: the campaign is at work when interrupted
SHORT_RAMS = ['--rams', '500', '--sim-ram-time-limit', '1']


class Command:
    """A ``ramming-sim`` subprocess, leader of its own session, its stderr read as it comes."""

    def __init__(self, args, cwd):
        self.process = subprocess.Popen(CLI + args, cwd=cwd, start_new_session=True,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                        text=True)
        self.stderr = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.process.stderr:
            self.stderr.append(line)

    def wait_until(self, condition, what):
        end = time.monotonic() + START_TIMEOUT
        while not condition():
            assert self.process.poll() is None, (
                f'exited ({self.process.returncode}) before {what}: {"".join(self.stderr)}')
            assert time.monotonic() < end, f'not {what} within {START_TIMEOUT:g} s'
            time.sleep(POLL)

    def interrupt(self):
        """SIGINT to the group; the exit code and the whole stderr, within STOP_TIMEOUT."""
        os.killpg(self.process.pid, signal.SIGINT)
        try:
            self.process.stdout.read()
            code = self.process.wait(STOP_TIMEOUT)
        except subprocess.TimeoutExpired:
            os.killpg(self.process.pid, signal.SIGKILL)
            raise
        self._reader.join(STOP_TIMEOUT)
        return code, ''.join(self.stderr)

    def session(self):
        """The processes left in the command's session (its leader's pid)."""
        left = []
        for process in psutil.process_iter():
            try:
                if os.getsid(process.pid) == self.process.pid and process.status() != 'zombie':
                    left.append(process)
            except (ProcessLookupError, psutil.NoSuchProcess):
                pass
        return left

    def workers(self):
        """The session's processes forked by another than the leader (the pool's workers)."""
        return [p for p in self.session()
                if p.pid != self.process.pid and p.ppid() != self.process.pid]


def _assert_interrupted(command, name, code, stderr):
    assert code == 130, stderr
    assert 'Traceback' not in stderr and 'KeyboardInterrupt' not in stderr, stderr
    assert stderr.strip().splitlines()[-1].startswith(f'ramming-sim {name}: interrupted'), stderr
    end = time.monotonic() + STOP_TIMEOUT
    while command.session() and time.monotonic() < end:
        time.sleep(POLL)
    assert not command.session(), f'left behind: {command.session()}'


def _recorded_ns(mcap):
    """The latest log time (simulated ns) of a message readable in a bag being written."""
    if not os.path.exists(mcap):
        return -1
    return max((r.log_time for r in readable_records(mcap) if isinstance(r, Message)),
               default=-1)


def test_campaign_interrupted_leaves_a_whole_bag_of_the_rams_finished(tmp_path):
    bag = tmp_path / 'bag'
    command = Command(['campaign', *SHORT_RAMS, '--bag', str(bag), '--history',
                       str(tmp_path / 'history.csv')], tmp_path)
    # rams of 1 s simulated: past 2.5 s the first two are finished
    command.wait_until(lambda: _recorded_ns(bag / 'bag_0.mcap') > 2.5e9, 'two rams recorded')
    code, stderr = command.interrupt()
    _assert_interrupted(command, 'campaign', code, stderr)
    assert f'the bag {bag} holds the run up to it' in stderr
    assert not (tmp_path / 'history.csv').exists()
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['message_count'] > 0
    read = Bag(str(bag))        # finished: its summary read, the close's records in it
    assert read.damage is None and {'rosbag2', CAMPAIGN_RECORD} <= set(read.metadata)
    from independent_readers import read_with_rosbags
    counts = read_with_rosbags(bag, lambda topic, ns, message: None)
    assert counts['/odom'] > 0
    assert len(report.rams(report.load(str(bag)))) >= 2


def test_campaign_without_bag_interrupted(tmp_path):
    # nothing to see from outside without a bag: past its start-up's CPU time it is ramming
    command = Command(['campaign', '--rams', '10000', '--sim-ram-time-limit', '1'], tmp_path)
    command.wait_until(lambda: psutil.Process(command.process.pid).cpu_times().user > 1.5,
                       'at work')
    code, stderr = command.interrupt()
    _assert_interrupted(command, 'campaign', code, stderr)


def test_sweep_on_a_pool_interrupted_ends_its_busy_workers(tmp_path):
    # campaigns of ten rams of the default length: each far longer than the bound below
    command = Command(['sweep', '--rams', '10', '--thickness', '3:4:0.5', '--jobs', '2',
                       '--no-progress'], tmp_path)
    command.wait_until(lambda: sum(p.cpu_times().user > 0.5 for p in command.workers()) >= 2,
                       'two workers at a case')
    started = time.monotonic()
    code, stderr = command.interrupt()
    assert time.monotonic() - started < 5.0, 'the workers ran on'
    _assert_interrupted(command, 'sweep', code, stderr)


def test_validate_interrupted_after_its_first_ram(tmp_path):
    command = Command(['validate', '--samples', '40', '--bands', '4.5'], tmp_path)
    command.wait_until(lambda: any('1/40 cases' in line for line in command.stderr),
                       'a ram done')
    code, stderr = command.interrupt()
    _assert_interrupted(command, 'validate', code, stderr)
