"""The sim node on a thickness profile file (``ice.thickness_profile``), recorded.

The node reads the file at start-up: its plate is the profile's ice (the
plate marker's thickness is the profile's at the edge, not ``ice.thickness``),
it exposes the points it read as a read-only parameter, and the recorder puts
file and points into the bag's scenario record, so the report names the ice
from the bag alone. A file that gives no profile stops the node at start-up
with one line naming the parameter.
"""

import numpy as np
from package_facts import CHECKOUT
import pytest
from ros_helpers import seconds, start_node, stop_node
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import MarkerArray

from ramming_sim.cli.demo import HOLD_FACTOR
from ramming_sim.logs import report
from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.scene import SCENARIO_RECORD, profile_from_record
from ramming_sim.logs.shiplog import from_bag
from ramming_sim.node_settings import PROFILE_POINTS

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SIM_NODE = 'ramming_sim'
CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
#: (x from the initial edge [m], ice thickness [m]); the config's ice.thickness is 4.0 m
POINTS = ((0.0, 2.6), (40.0, 3.1), (120.0, 4.4))
RECORDED = 3.0      # s of simulated time recorded
TIMEOUT = 120.0     # s wall: a bound for failing, not a measure


def _plates(messages):
    """(edge x, thickness) of the plate marker of each floes message."""
    plates = [m for msg in messages for m in msg.markers if m.ns == 'plate']
    return [(m.pose.position.x - 0.5 * m.scale.x, m.scale.z) for m in plates]


def test_the_sim_runs_on_the_profile_and_the_bag_describes_it(probe, ros_env, tmp_path):
    path = tmp_path / 'track.csv'
    path.write_text('x [m],ice thickness [m]\n' + ''.join(f'{x},{h}\n' for x, h in POINTS))
    bag = tmp_path / 'run'
    sim_log, rec_log = tmp_path / 'sim.log', tmp_path / 'recorder.log'
    sim = start_node('sim', ['--ros-args', '--params-file', CONFIG, '-p',
                             f'ice.thickness_profile:={path}', '-p',
                             f'sim.real_time_factor:={HOLD_FACTOR}'], ros_env, sim_log)
    recorder = start_node('recorder', ['--ros-args', '-p', f'output:={bag}'], ros_env, rec_log)
    probe.subscribe('/clock', Clock)
    probe.subscribe('floes', MarkerArray)
    clock = probe.received['/clock']
    try:
        # the sim held until the recorder hears it (as the demo does)
        assert probe.spin_until(lambda: all(probe.subscribed(t, 'recorder')
                                            for t in ('/odom', '/floes')), TIMEOUT), \
            rec_log.read_text()
        assert probe.set_parameter(SIM_NODE, 'sim.real_time_factor', 5.0).successful
        assert probe.spin_until(lambda: clock and seconds(clock[-1][1].clock) >= RECORDED
                                and probe.received['floes'] and 'scenario record written'
                                in rec_log.read_text(), TIMEOUT), sim_log.read_text()
        flat = probe.get_parameters(SIM_NODE, [PROFILE_POINTS])[PROFILE_POINTS]
        refused = probe.set_parameter(SIM_NODE, 'ice.thickness_profile', '')
        recorder.terminate()
        recorder.wait(30)
    finally:
        code, output = stop_node(recorder, rec_log)
        sim_code, sim_output = stop_node(sim, sim_log)
    assert code == 0 and sim_code == 0, output + sim_output
    assert 'with its thickness profile (3 points)' in output
    assert f'ice from {path} (3 points)' in sim_output
    assert list(flat) == [v for point in POINTS for v in point]
    assert not refused.successful and 'start-up only' in refused.reason
    # every plate the ship met is the profile's ice at its edge (not the config's 4.0 m)
    plates = _plates(probe.messages('floes'))
    assert plates
    for edge, thickness in plates:
        assert thickness == pytest.approx(np.interp(edge, *zip(*POINTS)), rel=1e-9), edge
    read = Bag(str(bag))
    named, profile = profile_from_record(read.metadata[SCENARIO_RECORD])
    assert named == str(path)
    assert list(zip(profile.x, profile.h)) == list(POINTS)
    line = report.ice_line(from_bag(str(bag)))
    assert line == f'ice: thickness profile {path}, 3 points over 0.0-120.0 m, 2.60-4.40 m thick'
