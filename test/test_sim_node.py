"""The ``sim`` node as a real process over real DDS, checked from the test process.

One open-water node (start gap 1000 m, 1 m/s, real-time factor 5) serves the
interface, dynamics, command, parameter and service tests; the clock and
floe tests start nodes of their own.
"""

import math
import os

import numpy as np
from package_facts import CHECKOUT
import pytest
from rclpy.qos import ReliabilityPolicy
from ros_helpers import run_node, seconds, start_node, stop_node
from std_msgs.msg import Float64
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import Marker

from ramming_sim.core import Simulator
from ramming_sim.params import Scenario, names
from ramming_sim.ros.topics import topic_table

pytestmark = [pytest.mark.ros, pytest.mark.slow]

NODE = 'ramming_sim'
CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
OPEN_WATER = ['--ros-args', '--params-file', CONFIG, '-p', 'sim.real_time_factor:=5.0',
              '-p', 'sim.start_gap:=1000.0', '-p', 'sim.initial_speed:=1.0']
TOPICS = {t.name: t for t in topic_table(100.0)}
HEADER_TOPICS = ('odom', 'ice_force', 'ice_force/contact', 'ice_force/friction', 'diagnostics')


def wait_for_odom(probe, log_path):
    """Subscribe ``probe`` to odometry and wait for the first message."""
    probe.subscribe('odom', TOPICS['odom'].type)
    assert probe.spin_until(lambda: probe.received['odom'], 60.0), log_path.read_text()


def started(args, env, log_path, probe):
    """Start a sim node and wait until its odometry reaches ``probe``."""
    process = start_node('sim', args, env, log_path)
    wait_for_odom(probe, log_path)
    return process


@pytest.fixture(scope='class')
def open_water(tmp_path_factory):
    """The shared open-water node: (process, log path); stopped cleanly at the end."""

    from conftest import ros_env  # noqa: F401  (the fixture's environment is os.environ)
    log_path = tmp_path_factory.mktemp('sim') / 'sim.log'
    env = {**os.environ, 'PYTHONUNBUFFERED': '1'}     # conftest set this run's domain
    process = start_node('sim', OPEN_WATER, env, log_path)
    yield process, log_path
    code, output = stop_node(process, log_path)
    assert code == 0, output
    assert 'Traceback' not in output


def wait_for_node(probe, open_water):
    wait_for_odom(probe, open_water[1])
    return open_water


def node_scenario(probe):
    """The Scenario the remote node runs, from its parameters."""
    return Scenario().with_values(probe.get_parameters(NODE, names()))


def stamps(msgs):
    return np.array([seconds(m.header.stamp) for m in msgs])


def rate(times):
    return (len(times) - 1) / (times[-1] - times[0])


def rejected(probe):
    """The sim's count of rejected thrust commands, from its newest diagnostics."""
    values = probe.messages('diagnostics')[-1].status[0].values
    return int(next(kv.value for kv in values if kv.key == 'commands_rejected'))


def pause(probe, topics):
    """Pause the node; its simulated time (s) once ``topics`` have brought all sent before.

    The node pauses between publish periods, so each of these 100 Hz topics
    has a message stamped at that instant (the answer gives it to the ms).
    """
    paused = probe.call(SetBool, f'/{NODE}/pause', SetBool.Request(data=True))
    assert paused.success
    paused_at = float(paused.message.split()[-2])    # 'paused at simulated time T s'
    assert probe.spin_until(lambda: all(probe.newest_time(t) >= paused_at - 5e-4
                                        for t in topics), 10.0)
    return probe.newest_time(topics[0])


def thrust_reaches(probe, value):
    """Spin until the node reports ``value`` N applied."""
    return probe.spin_until(lambda: probe.received['thrust'] and math.isclose(
        probe.received['thrust'][-1][1].data, value, rel_tol=1e-9), 10.0)


def test_help_needs_no_ros():
    result = run_node('sim', ['--help'], None)
    assert result.returncode == 0
    assert 'usage: sim' in result.stdout
    assert 'rclpy' not in result.stderr


def test_bad_start_up_parameters_exit_2_with_one_line(ros_env, tmp_path):
    unknown_file = tmp_path / 'unknown.yaml'
    unknown_file.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n      colour: 1.0\n')
    cases = {
        'no_such_parameter': ['-p', 'no_such_parameter:=1.0'],
        'ice.colour': ['--params-file', str(unknown_file)],
        'ice.thickness: expected a number': ['-p', 'ice.thickness:=thick'],
        'ice.thickness = 99.0 is outside': ['-p', 'ice.thickness:=99.0'],
        'use_sim_time': ['-p', 'use_sim_time:=true'],
        'ice.thickness_profile: /no/such/track.csv: cannot read':
            ['-p', 'ice.thickness_profile:=/no/such/track.csv'],
    }
    processes = {k: start_node('sim', ['--ros-args', *args], ros_env, tmp_path / f'{i}.log')
                 for i, (k, args) in enumerate(cases.items())}
    for i, (reason, process) in enumerate(processes.items()):
        process.wait(60.0)
        code, output = stop_node(process, tmp_path / f'{i}.log')
        lines = output.strip().splitlines()
        assert code == 2, output
        assert len(lines) == 1 and reason in lines[0] and 'Traceback' not in output, output


def acceleration(probe, window, settle=1.0):
    """(fitted dvx/dt, mean v|v|) of the odometry over ``window`` simulated seconds.

    Call it once the node reports the new thrust applied. The window starts
    ``settle`` simulated seconds after a pause taken then: the pause's instant
    is after the thrust change, whatever backlog of older odometry the probe
    still holds, and the fit takes only odometry stamped within the window.
    """
    start = pause(probe, ('odom',)) + settle
    assert probe.call(SetBool, f'/{NODE}/pause', SetBool.Request(data=False)).success
    assert probe.spin_until(lambda: probe.newest_time('odom') >= start + window, 60.0)
    odom = [m for m in probe.messages('odom')
            if start <= seconds(m.header.stamp) <= start + window + 1e-9]
    t = stamps(odom)
    v = np.array([m.twist.twist.linear.x for m in odom])
    return np.polyfit(t, v, 1)[0], float(np.mean(v * np.abs(v)))


class TestOpenWaterNode:
    """One shared open-water node, stopped before the nodes of the later tests start."""

    def test_topics_types_frames_rates_and_clock(self, probe, open_water):
        wait_for_node(probe, open_water)
        assert probe.set_parameter(NODE, 'sim.real_time_factor', 2.0).successful
        for topic in TOPICS.values():
            probe.subscribe(topic.name, topic.type)
        assert probe.spin_until(lambda: all(probe.received[t] for t in TOPICS), 30.0), [
            t for t in TOPICS if not probe.received[t]]
        probe.clear()
        # 10 s of simulated time (5 s of wall time when the machine keeps up)
        odom = probe.received['odom']
        assert probe.spin_until(lambda: odom and seconds(odom[-1][1].header.stamp)
                                - seconds(odom[0][1].header.stamp) >= 10.0, 60.0)
        assert probe.set_parameter(NODE, 'sim.real_time_factor', 5.0).successful
        for name in HEADER_TOPICS:
            msgs = probe.messages(name)
            times = stamps(msgs)
            assert np.all(np.diff(times) > 0), name
            assert rate(times) == pytest.approx(TOPICS[name].rate, rel=0.1), name
        odom = probe.messages('odom')
        assert {(m.header.frame_id, m.child_frame_id) for m in odom} == {('odom', 'base_link')}
        assert {m.header.frame_id for m in probe.messages('ice_force')} == {'base_link'}
        clock = np.array([seconds(m.clock) for m in probe.messages('/clock')])
        assert np.all(np.diff(clock) > 0) and rate(clock) == pytest.approx(100.0, rel=0.1)
        span = np.ptp(stamps(odom))
        for name in ('pitch', 'thrust', 'ice_thickness', 'floes'):
            assert len(probe.messages(name)) == pytest.approx(span * TOPICS[name].rate + 1,
                                                              abs=0.1 * span * TOPICS[name].rate
                                                              + 2), name
        arrays = probe.messages('floes')
        marker_times = np.array([seconds(a.markers[0].header.stamp) for a in arrays])
        assert np.all(np.diff(marker_times) > 0)
        last = arrays[-1].markers
        assert last[0].action == Marker.DELETEALL
        assert {(m.ns, m.type) for m in last[1:]} == {('plate', Marker.CUBE),
                                                      ('hull', Marker.LINE_STRIP)}
        assert all(m.header.frame_id == 'odom' for m in last)
        keys = {kv.key for kv in probe.messages('diagnostics')[-1].status[0].values}
        assert {'real_time_factor_achieved', 'mean_step_cost_us', 'floes', 'commands_clamped',
                'commands_rejected'} <= keys
        info = probe.node.get_publishers_info_by_topic('/clock')
        assert [i.qos_profile.reliability for i in info] == [ReliabilityPolicy.RELIABLE]
        assert probe.messages('ice_thickness')[-1].data == 0.0      # open water

    def test_thrust_accelerates_as_f_equals_m_a_and_astern_reverses(self, probe, open_water):
        _, log_path = wait_for_node(probe, open_water)
        probe.subscribe('thrust', Float64)
        scenario = node_scenario(probe)
        ship = scenario.ship
        for command, applied in ((1.0e6, 1.0e6), (-1.0e12, -1.2e6)):
            probe.publish('thrust_cmd', Float64(data=command))
            assert thrust_reaches(probe, applied)
            measured, vv = acceleration(probe, 5.0)
            resistance = ship.resistance_coefficient * ship.breadth * vv
            expected = (applied - resistance) / ship.displacement
            assert measured == pytest.approx(expected, rel=0.03), (command, measured, expected)
        assert probe.spin_until(lambda: probe.received['odom'][-1][1].twist.twist.linear.x < -0.1,
                                30.0)
        assert 'clamped to -1.2e+06 N' in log_path.read_text()

    def test_nan_command_and_bad_parameter_leave_the_node_running(self, probe, open_water):
        process, log_path = wait_for_node(probe, open_water)
        probe.subscribe('thrust', Float64)
        probe.publish('thrust_cmd', Float64(data=5.0e5))
        assert thrust_reaches(probe, 5.0e5)
        probe.subscribe('diagnostics', TOPICS['diagnostics'].type)
        assert probe.spin_until(lambda: probe.received['diagnostics'], 30.0)
        before = rejected(probe)
        probe.publish('thrust_cmd', Float64(data=math.nan))
        probe.publish('thrust_cmd', Float64(data=math.inf))
        assert probe.spin_until(lambda: rejected(probe) == before + 2, 30.0)
        assert probe.spin_simulated('odom', 0.2)    # 20 thrust periods after the rejections
        assert all(m.data == pytest.approx(5.0e5) for m in probe.messages('thrust')[-10:])
        result = probe.set_parameter(NODE, 'ice.thickness', 99.0)
        assert not result.successful and 'ice.thickness' in result.reason and '30' in result.reason
        result = probe.set_parameter(NODE, 'ice.thickness', 0.0)        # the range is [0.1, 30]
        assert not result.successful and 'ice.thickness = 0.0 is outside' in result.reason
        assert probe.set_parameter(NODE, 'ice.thickness', 3).successful     # integer for a double
        assert probe.get_parameters(NODE, ['ice.thickness']) == {'ice.thickness': 3.0}
        probe.received['odom'].clear()
        assert probe.spin_until(lambda: probe.received['odom'], 5.0) and process.poll() is None
        log = log_path.read_text()
        assert 'not a finite number' in log and 'parameter change refused: ice.thickness' in log

    def test_thrust_cmd_timeout_drops_a_standing_order_after_that_simulated_time(
            self, probe, open_water):
        """0 holds the order; 1.5 s drops it to zero 150 thrust messages (100 Hz) later."""
        _, log_path = wait_for_node(probe, open_water)
        probe.subscribe('thrust', Float64)
        assert probe.set_parameter(NODE, 'thrust_cmd_timeout', 1.5).successful
        assert not probe.set_parameter(NODE, 'thrust_cmd_timeout', -1.0).successful
        probe.publish('thrust_cmd', Float64(data=4.0e5))

        def dropped():
            values = [m.data for m in probe.messages('thrust')]
            return 4.0e5 in values and 0.0 in values[values.index(4.0e5):]
        assert probe.spin_until(dropped, 20.0)
        values = [m.data for m in probe.messages('thrust')]
        first = values.index(4.0e5)
        held = values[first:].index(0.0)
        assert 149 <= held <= 151, held
        assert 'no thrust_cmd for 1.5 s of simulated time' in log_path.read_text()
        assert probe.set_parameter(NODE, 'thrust_cmd_timeout', 0.0).successful
        probe.publish('thrust_cmd', Float64(data=3.0e5))
        assert thrust_reaches(probe, 3.0e5)
        probe.clear()
        assert probe.spin_simulated('odom', 5.0)
        assert [m.data for m in probe.messages('thrust')] == [3.0e5] * len(
            probe.messages('thrust'))
        probe.publish('thrust_cmd', Float64(data=0.0))

    def test_reset_and_pause_keep_simulated_time_going_forward(self, probe, open_water):
        wait_for_node(probe, open_water)
        probe.subscribe('/clock', TOPICS['/clock'].type)
        probe.publish('thrust_cmd', Float64(data=0.0))
        scenario = node_scenario(probe)
        start = Simulator(scenario)
        paused_at = pause(probe, ('/clock', 'odom'))
        probe.clear()
        probe.spin_for(1.0)     # an absence: 1 s wall would be 5 simulated s if it ran
        assert probe.messages('/clock') == [] and probe.messages('odom') == []
        assert probe.call(Trigger, f'/{NODE}/reset', Trigger.Request()).success
        assert probe.call(SetBool, f'/{NODE}/pause', SetBool.Request(data=False)).success
        assert probe.spin_until(lambda: probe.received['odom'], 5.0)
        first = probe.messages('odom')[0]
        elapsed = seconds(first.header.stamp) - paused_at
        assert 0.0 < elapsed < 1.0
        speed = scenario.sim.initial_speed
        x0 = start.ship_pose[0]
        assert first.pose.pose.position.x == pytest.approx(x0 + speed * elapsed, abs=0.05)
        assert first.twist.twist.linear.x == pytest.approx(speed, abs=0.02)
        assert probe.spin_simulated('/clock', 0.5)
        clock = np.array([seconds(m.clock) for m in probe.messages('/clock')])
        assert clock[0] > paused_at and np.all(np.diff(clock) > 0)


def test_real_time_factor_1_keeps_the_clock_within_2_percent(probe, ros_env, tmp_path):
    log_path = tmp_path / 'sim.log'
    process = started(['--ros-args', '--params-file', CONFIG], ros_env, log_path, probe)
    try:
        probe.subscribe('/clock', TOPICS['/clock'].type)
        probe.spin_for(20.0)
        received = probe.received['/clock']
        wall = received[-1][0] - received[0][0]
        simulated = seconds(received[-1][1].clock) - seconds(received[0][1].clock)
        assert simulated / wall == pytest.approx(1.0, rel=0.02)
    finally:
        code, output = stop_node(process, log_path)
    assert code == 0 and 'Traceback' not in output


def test_floes_match_the_core_run_offline_with_the_same_thrust(probe, ros_env, tmp_path):
    integers = tmp_path / 'integers.yaml'
    integers.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n      thickness: 4\n'
                        '    sim:\n      real_time_factor: 4\n      max_floes: 24\n')
    log_path = tmp_path / 'sim.log'
    args = ['--ros-args', '--params-file', CONFIG, '--params-file', str(integers)]
    process = started(args, ros_env, log_path, probe)
    try:
        for name in ('/clock', 'floes', 'thrust'):
            probe.subscribe(name, TOPICS[name].type)
        scenario = node_scenario(probe)
        assert scenario.ice.thickness == 4.0
        thrust = 1.25e6
        probe.publish('thrust_cmd', Float64(data=thrust))
        assert thrust_reaches(probe, thrust)
        reset_at = pause(probe, ('/clock',))
        assert probe.call(Trigger, f'/{NODE}/reset', Trigger.Request()).success
        probe.clear()
        assert probe.call(SetBool, f'/{NODE}/pause', SetBool.Request(data=False)).success
        assert probe.spin_until(lambda: probe.received['floes'] and seconds(
            probe.received['floes'][-1][1].markers[0].header.stamp) > reset_at + 10.0, 30.0)
    finally:
        code, output = stop_node(process, log_path)
    assert code == 0 and 'Traceback' not in output
    applied = [m.data for m in probe.messages('thrust')]
    assert applied and all(a == pytest.approx(thrust, rel=1e-12) for a in applied), [
        a for a in applied if a != pytest.approx(thrust, rel=1e-12)]
    offline = Simulator(scenario)
    dt, breadth, steps = scenario.sim.dt, scenario.ship.breadth, 0
    compared, offsets = {}, set()
    for array in probe.messages('floes'):
        target = round((seconds(array.markers[0].header.stamp) - reset_at) / dt)
        while steps < target:
            offline.advance(20, thrust / breadth)
            steps += 20
        markers = [m for m in array.markers if m.ns == 'floes']     # oldest first
        floes = offline.floes()
        assert len(markers) == len(floes)
        for m, floe in zip(markers, floes):
            # ids go on across ~/reset (stable for a viewer): a constant offset from offline
            offsets.add(m.id - floe.id)
            assert (m.pose.position.x, m.pose.position.z) == pytest.approx((floe.x, floe.z),
                                                                           abs=1e-6)
            assert (m.scale.x, m.scale.y, m.scale.z) == pytest.approx(
                (floe.length, breadth, floe.thickness))
            compared.setdefault(floe.id, []).append(m.pose.position.x)
    assert compared, 'no floe broke'
    assert len(offsets) == 1
    assert any(max(xs) - min(xs) > 0.01 for xs in compared.values()), 'no floe moved'
