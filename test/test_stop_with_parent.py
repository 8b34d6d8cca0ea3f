"""A node started by the demo stops when the demo dies, even by SIGKILL (nodes/stoppable.py)."""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from ramming_sim.nodes.stoppable import PARENT_VARIABLE

#: a child as a node is: it arms the link, then runs until SIGTERM, and says so
CHILD = """
import signal, sys, time
from ramming_sim.nodes.stoppable import stop_with_parent
stopped = []
signal.signal(signal.SIGTERM, lambda number, frame: stopped.append(number))
stop_with_parent()
print('armed', flush=True)
end = time.monotonic() + 60
while not stopped and time.monotonic() < end:
    time.sleep(0.01)
print('SIGTERM' if stopped else 'still running', flush=True)
"""
#: its parent, as the demo is: it names itself in the child's environment and waits
PARENT = """
import os, subprocess, sys, time
out = open(sys.argv[1], 'w')
child = subprocess.Popen([sys.executable, '-c', sys.argv[2]], stdout=out,
                         env=dict(os.environ, {variable}=str(os.getpid())))
print(child.pid, flush=True)
time.sleep(60)
""".format(variable=PARENT_VARIABLE)


def _wait_for(predicate, timeout=30.0):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        time.sleep(0.02)
    return predicate()


def _alive(pid):
    try:
        return Path(f'/proc/{pid}/status').read_text().split('State:')[1].split()[0] != 'Z'
    except (FileNotFoundError, IndexError):
        return False


def test_child_gets_sigterm_when_its_parent_is_killed(tmp_path):
    out = tmp_path / 'child.out'
    parent = subprocess.Popen([sys.executable, '-c', PARENT, str(out), CHILD],
                              stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    try:
        assert _wait_for(lambda: 'armed' in out.read_text()), out.read_text()
        assert _alive(child)
        parent.kill()           # SIGKILL: no handler of the parent's runs
        parent.wait()
        assert _wait_for(lambda: not _alive(child)), 'the child outlived its parent'
    finally:
        if _alive(child):
            os.kill(child, signal.SIGKILL)
    assert out.read_text().split() == ['armed', 'SIGTERM']


def test_child_of_a_parent_already_gone_stops_at_once(tmp_path):
    """The variable names a pid that is not the parent: the parent died before the link."""
    result = subprocess.run([sys.executable, '-c', CHILD], capture_output=True, text=True,
                            env=dict(os.environ, **{PARENT_VARIABLE: str(2 ** 22 + 1)}),
                            timeout=60)
    assert result.stdout.split() == ['armed', 'SIGTERM']


def test_without_the_variable_nothing_is_armed():
    script = CHILD.replace('60', '0.5')
    env = {k: v for k, v in os.environ.items() if k != PARENT_VARIABLE}
    result = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                            env=env, timeout=60)
    assert result.stdout.split() == ['armed', 'still', 'running']
