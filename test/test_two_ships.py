"""Two ships, one network (issue 14): two sims in namespaces on one DDS domain, each with its
own autopilot and recorder, all started with ``--ros-args -r __ns:=/ship_x``.

The ships differ in every way a bag shows: start gap (their positions never overlap),
ordered thrust (the autopilots' ``ahead_thrust``) and ice thickness (the scenario record).
Both sims start held, as in the demo, and run at real-time factor 4 from rest in open
water once every subscription of their ship is in the graph; ``publish_clock`` off
(``/clock`` is absolute: two sims would share it). A probe hears both ships' odometry.
"""

import contextlib
import signal
import subprocess

from independent_readers import read_with_rosbags
from nav_msgs.msg import Odometry
from package_facts import CHECKOUT
import pytest
from ros_helpers import MATCH_SETTLE, Probe, seconds, start_node, stop_node
from std_msgs.msg import Float64

from ramming_sim.cli.demo import HOLD_FACTOR
from ramming_sim.control.autopilot import AutopilotSettings
from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.offline import absolute
from ramming_sim.logs.scene import SCENARIO_RECORD, scenario_from_record
from ramming_sim.ros.topics import topic_table

pytestmark = [pytest.mark.ros, pytest.mark.slow]

CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
PERIOD_NS = 10_000_000      # odom at 100 Hz of simulated time
SIM_NODE = 'ramming_sim'
RUN_FACTOR = 4.0            # real-time factor once both ships are ready
SPAN = 5.0                  # s simulated both ships run, and both bags must hold
#: s simulated by which each bag's odom has begun: the sims start at 0 once every endpoint
#: is matched, so a bag may miss only what DDS delivered before it matched
FIRST_ODOM = 0.5
SHIPS = {'/ship_a': {'start_gap': 500.0, 'thickness': 2.0, 'ahead': 1.6e6},
         '/ship_b': {'start_gap': 300.0, 'thickness': 3.5, 'ahead': 1.0e6}}
#: x of the CG in odom at the start (the bow start_gap before the ice edge); they move < 20 m
START_X = {ns: -ship['start_gap'] - AutopilotSettings().bow_offset[0]
           for ns, ship in SHIPS.items()}


def _stamp_ns(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _start_ship(ns, ship, bag, env, tmp_path):
    ros = ['--ros-args', '-r', f'__ns:={ns}']
    sim = ros + ['--params-file', CONFIG, '-p', 'publish_clock:=false',
                 '-p', f'sim.real_time_factor:={HOLD_FACTOR}', '-p', 'sim.initial_speed:=0.0',
                 '-p', f'sim.start_gap:={ship["start_gap"]}',
                 '-p', f'ice.thickness:={ship["thickness"]}']
    pilot = ros + ['-p', 'backing_distance:=0.0', '-p', 'odom_timeout:=60.0',
                   '-p', f'ahead_thrust:={ship["ahead"]}']
    args = {'recorder': ros + ['-p', f'output:={bag}'], 'autopilot': pilot, 'sim': sim}
    logs = {name: tmp_path / f'{ns[1:]}_{name}.log' for name in args}
    return {(ns, name): (start_node(name, a, env, logs[name]), logs[name])
            for name, a in args.items()}


def _stop(processes, *names):
    """SIGINT to the processes of ``names`` of both ships at once, then wait for each."""
    group = [value for (_, name), value in processes.items() if name in names]
    for process, _ in group:
        process.send_signal(signal.SIGINT)
    for process, log in group:      # a second SIGINT would kill a node finishing its work
        with contextlib.suppress(subprocess.TimeoutExpired):
            process.wait(30)
        stop_node(process, log)


def _ready(probe, ns):
    """Every subscription of ship ``ns`` in the graph and the probe hearing its odom writer."""
    return (all(probe.subscribed(f'{ns}/{topic}', 'recorder', ns)
                for topic in ('odom', 'pitch', 'thrust', 'thrust_cmd', 'autopilot/phase'))
            and probe.subscribed(f'{ns}/odom', 'autopilot', ns)
            and probe.subscribed(f'{ns}/thrust_cmd', SIM_NODE, ns)
            and probe.node.get_publishers_info_by_topic(f'{ns}/odom'))


def test_two_namespaced_ships_on_one_domain_keep_to_their_own_bags_at_full_rate(
        ros_env, tmp_path):
    probe = Probe('two_ships_probe')
    processes = {}
    odom = lambda ns: probe.received[f'{ns}/odom']                            # noqa: E731
    sim_time = lambda ns: seconds(odom(ns)[-1][1].header.stamp) if odom(ns) else 0.0  # noqa
    try:
        for ns, ship in SHIPS.items():
            probe.subscribe(f'{ns}/odom', Odometry)
            probe.subscribe(f'{ns}/thrust', Float64)
            processes.update(_start_ship(ns, ship, tmp_path / ns[1:], ros_env, tmp_path))
        logs = lambda: '\n'.join(log.read_text() for _, log in processes.values())  # noqa
        assert probe.spin_until(lambda: all(_ready(probe, ns) for ns in SHIPS), 120.0), logs()
        # graph to matched endpoints: nothing to observe. 1 s (the demo's settle) once left
        # ship_b's recorder matched 1 s of wall time after the release, its bag's odom from
        # 4.08 s simulated, in a fresh-clone run beside the other worker's kernel compiles
        probe.spin_for(MATCH_SETTLE)
        for ns in SHIPS:
            assert probe.set_parameter(f'{ns[1:]}/{SIM_NODE}', 'sim.real_time_factor',
                                       RUN_FACTOR).successful
        # both ships under way under their autopilot's order for SPAN simulated s
        assert probe.spin_until(lambda: all(
            sim_time(ns) >= SPAN and ship['ahead'] in {m.data for m in
                                                       probe.messages(f'{ns}/thrust')}
            for ns, ship in SHIPS.items()), 120.0), logs()
    finally:
        _stop(processes, 'recorder')    # first: the autopilots' last 0 N stays out of the bags
        _stop(processes, 'autopilot', 'sim')
        probe.close()
    for ns, name in processes:
        if name == 'recorder':
            assert processes[ns, name][0].returncode == 0, processes[ns, name][1].read_text()

    heard = {ns: {_stamp_ns(m): m.pose.pose.position.x for m in probe.messages(f'{ns}/odom')}
             for ns in SHIPS}
    for ns, ship in SHIPS.items():
        other = next(n for n in SHIPS if n != ns)
        got = {}
        counts = read_with_rosbags(tmp_path / ns[1:], lambda topic, log_time, msg: got.setdefault(
            topic, []).append((log_time, msg)))
        expected = {absolute(t.name, ns) for t in topic_table() if t.name != '/clock'}
        assert set(counts) == expected | {f'{ns}/thrust_cmd', f'{ns}/autopilot/phase'}, ns
        # full rate: every period from the first odom to the last, across the whole span
        odom = {log_time: msg.pose.pose.position.x for log_time, msg in got[f'{ns}/odom']}
        assert all(log_time == _stamp_ns(msg) for log_time, msg in got[f'{ns}/odom'])
        stamps = sorted(odom)
        assert len(stamps) == counts[f'{ns}/odom']
        gaps = [(a, b) for a, b in zip(stamps, stamps[1:]) if b - a != PERIOD_NS]
        assert gaps == [], f'{ns}: odom gaps {gaps[:5]}'
        assert stamps[0] <= FIRST_ODOM * 1e9 and stamps[-1] >= SPAN * 1e9, (ns, stamps[0],
                                                                             stamps[-1])
        # every odom is this ship's: nearer its start than the other's, as the probe heard it
        assert all(abs(x - START_X[ns]) < abs(x - START_X[other]) for x in odom.values()), ns
        window = [s for s in stamps if s <= max(heard[ns])]     # while the probe listened
        both = [s for s in window if s in heard[ns]]
        assert len(both) >= 0.9 * len(window) and all(odom[s] == heard[ns][s] for s in both), ns
        # its own autopilot's orders, applied by its own sim; its own sim's scenario
        assert {m.data for _, m in got[f'{ns}/thrust_cmd']} == {ship['ahead']}, ns
        applied = [m.data for _, m in got[f'{ns}/thrust']]
        assert set(applied[applied.index(ship['ahead']):]) == {ship['ahead']}, ns
        scenario = scenario_from_record(Bag(str(tmp_path / ns[1:])).metadata[SCENARIO_RECORD])
        assert (scenario.ice.thickness, scenario.sim.start_gap) == (ship['thickness'],
                                                                    ship['start_gap']), ns
        print(f'\n{ns}: {len(stamps)} odom from {stamps[0] * 1e-9:.2f} to '
              f'{stamps[-1] * 1e-9:.2f} s simulated, no gap, {len(both)} as the probe heard '
              f'them; {len(got[f"{ns}/thrust_cmd"])} thrust_cmd; {len(counts)} topics')
