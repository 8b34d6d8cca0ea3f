"""The autopilot SIGKILLed with the bow in the ice, and a new one started (issue 14, item 2).

A sim (real-time factor ``FACTOR``) starts held (factor 1e-9) with the ship
at rest 7 m before the ice edge; a recorder and an autopilot
(``backing_distance`` 0, ``rams`` 2) come up, then the sim runs: the
autopilot orders full ahead on its first sample and the ship rams the 4 m
plate at about 1 m/s. At rest, the ship waits for the autopilot however long
DDS takes to match it (a ship under way would reach the ice unpiloted).
Once its phase is ``ramming`` and the probe hears contact on
``ice_force/contact``, the autopilot is killed. The sim must keep the last
order and publish on without a gap. The sim is then paused (its
``~/pause`` service) while a new autopilot starts, so that its first odom
sample is known: none before it, so no command may come; then the sim runs
again and the new autopilot's first orders are checked against the ship's
state as the probe heard it, and its cycle up to the next ram. Bounds are
in simulated time or on conditions; the one wall window is the autopilot's
own wall rule (it would repeat an order every ``command_period``). Once the
next ram has ended the sim is paused for good: the rest is reading.
"""

import itertools
import math
import signal
import time

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from package_facts import CHECKOUT
import pytest
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64, String
from std_srvs.srv import SetBool

from ramming_sim.control.autopilot import AutopilotSettings
from ramming_sim.conventions import rep103_pitch
from ramming_sim.core.hull import bow_x
from ramming_sim.ros.topics import Qos

pytestmark = [pytest.mark.ros, pytest.mark.slow]

CONFIG = str(CHECKOUT / 'config' / 'shirase_ii.yaml')
FACTOR = 5.0                # simulated s per wall s asked of the sim
SETTINGS = AutopilotSettings(backing_distance=0.0)
AHEAD, ASTERN = SETTINGS.ahead_thrust, SETTINGS.astern_thrust
#: s wall, the autopilot's repeat period of a held order (default 0.5): the first autopilot
#: lives about a wall second from the sim's start to the kill, and every one of its few
#: orders must not fall before the recorder has matched it
COMMAND_PERIOD = 0.1
PERIOD_NS = 10_000_000      # odom every 10 ms of simulated time
HELD = 2.0                  # s simulated the sim runs on with no autopilot, before the pause
PILOT_PARAMS = ('backing_distance:=0.0', 'rams:=2', 'odom_timeout:=60.0',
                f'command_period:={COMMAND_PERIOD}')
SIM_NODE = 'ramming_sim'
#: Pa, ten times Table 2's: the plate holds, so the ram slides up, stops and slides back
#: with no floe broken (the contact physics the sim sustains at FACTOR on a busy machine)
STRENGTH = 5.0e6


def _stamp_ns(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _bow(odom):
    """Bow x (m) as the autopilot computes it from an odom message."""
    q = odom.pose.pose.orientation
    pitch_up = -rep103_pitch(q.x, q.y, q.z, q.w)
    return bow_x((odom.pose.pose.position.x, 0.0, pitch_up), SETTINGS.bow_offset)


def _gap_wall(line):
    """s wall of a recorder's 'no odom for 8.2 s of wall time, ...' line."""
    return float(line.split('no odom for ')[1].split()[0])


def _logged_at(line):
    """s since the epoch (system clock) in a node's '[WARN] [1797450528.216394703] ...'."""
    return float(line.split('] [')[1].split(']')[0])


def _without_trailing_zeros(values):
    while values and values[-1] == 0.0:
        values = values[:-1]
    return values


def _endpoints(probe, topic, publishers):
    infos = (probe.node.get_publishers_info_by_topic(topic) if publishers
             else probe.node.get_subscriptions_info_by_topic(topic))
    return {bytes(info.endpoint_gid) for info in infos if info.node_name == 'autopilot'}


def test_autopilot_killed_in_ice_contact_and_restarted(ros_env, tmp_path):
    from independent_readers import read_with_rosbags
    from ros_helpers import Probe, start_node, stop_node
    bag = tmp_path / 'run'
    logs = {name: tmp_path / f'{name}.log' for name in ('sim', 'recorder', 'pilot1', 'pilot2')}
    sim_args = ['--ros-args', '--params-file', CONFIG, '-p', 'sim.real_time_factor:=1e-9',
                '-p', 'sim.initial_speed:=0.0', '-p', 'sim.start_gap:=7.0',
                '-p', f'ice.flexural_strength:={STRENGTH}']
    # two probes: 'probe' records the sim's 100 Hz topics and falls behind them at a high
    # factor (one message a spin); 'watch' hears the few messages that decide, at once,
    # and the sim's time (the newest /clock only)
    probe, watch = Probe('killed_in_ice_probe'), Probe('killed_in_ice_watch')
    for topic, msg_type in (('/odom', Odometry), ('/thrust', Float64),
                            ('/ice_force/contact', WrenchStamped)):
        probe.subscribe(topic, msg_type)
    watch.subscribe('/thrust_cmd', Float64)
    watch.subscribe('/autopilot/phase', String, Qos(transient_local=True, depth=10))
    watch.subscribe('/clock', Clock, Qos(depth=1))

    def heard(topic, since=-math.inf):
        owner = probe if topic in probe.received else watch
        return [m for t, m in owner.received[topic] if t > since]
    phases = lambda since=-math.inf: [m.data for m in heard('/autopilot/phase', since)]  # noqa
    ticks = lambda: [(t, m.clock.sec * 1_000_000_000 + m.clock.nanosec)  # noqa: E731
                     for t, m in watch.received['/clock']]

    def clock(wall=math.inf):
        """The sim's time (ns) as the watch last heard it before ``wall``."""
        return max([ns for t, ns in ticks() if t <= wall], default=0)

    def wall_at(stamp):
        return min(t for t, ns in ticks() if ns >= stamp)

    def spin_until(predicate, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            watch.executor.spin_once(timeout_sec=0.0)
            probe.executor.spin_once(timeout_sec=0.005)
        return predicate()

    def pilot(name):
        args = ['--ros-args']
        for param in PILOT_PARAMS:
            args += ['-p', param]
        return start_node('autopilot', args, ros_env, logs[name])

    processes = {'sim': start_node('sim', sim_args, ros_env, logs['sim'])}
    try:
        # the sim publishes its time 0 as it starts, then holds: the recorder and the
        # autopilot start after that, or they would count the hold as a silent sim
        assert spin_until(lambda: probe.node.count_publishers('/odom') >= 1, 60.0), \
            logs['sim'].read_text()
        processes['recorder'] = start_node('recorder', ['--ros-args', '-p', f'output:={bag}'],
                                           ros_env, logs['recorder'])
        processes['pilot1'] = pilot('pilot1')
        # the sim runs once the recorder and the autopilot listen and the probe's readers
        # have matched the sim's writers (the graph shows a publisher before its data
        # flows; under load the probe once heard odom only from 13 s on): the bag and the
        # probe's record from the start
        assert spin_until(lambda: _endpoints(probe, '/odom', False)
                                and probe.node.count_subscribers('/thrust_cmd') >= 2
                                and probe.node.count_subscribers('/odom') >= 3
                                and all(probe.matched_publishers(topic) >= 1
                                        for topic in probe.received), 60.0), \
            logs['pilot1'].read_text() + logs['recorder'].read_text()
        assert watch.set_parameter(SIM_NODE, 'sim.real_time_factor', FACTOR).successful
        run_wall = time.monotonic()
        # 'ramming': the autopilot has just taken a sample with the bow in contact
        assert spin_until(lambda: 'ramming' in phases(), 60.0), logs['pilot1'].read_text()
        processes['pilot1'].send_signal(signal.SIGKILL)
        processes['pilot1'].wait(10)
        killed_at = clock()
        assert spin_until(lambda: clock() >= killed_at + HELD * 1e9, 60.0)
        response = watch.call(SetBool, f'/{SIM_NODE}/pause', SetBool.Request(data=True))
        pause_wall = time.monotonic()
        assert response.success, response.message
        # 'paused at simulated time 6.270 s': the last period published
        paused_at = round(float(response.message.split('simulated time ')[1].split()[0])
                          * 100) * PERIOD_NS
        last_odom = lambda: _stamp_ns(heard('/odom')[-1]) if heard('/odom') else 0  # noqa
        assert spin_until(lambda: last_odom() == paused_at
                                and len(heard('/thrust')) == len(heard('/odom'))
                                and _stamp_ns(heard('/ice_force/contact')[-1]) == paused_at,
                                30.0), (last_odom(), paused_at)
        # the sim held the dead autopilot's last order (thrust_cmd_timeout 0) from the kill
        # to the pause; /thrust and odom are published together every period, so the n-th of
        # one is of the n-th of the other
        held = [thrust.data for odom, thrust in zip(heard('/odom'), heard('/thrust'))
                if _stamp_ns(odom) >= killed_at]
        assert len(held) >= HELD * 100 and set(held) == {AHEAD}, set(held)
        assert {m.data for m in heard('/thrust_cmd')} == {AHEAD}
        # the bow on the ice from the first contact through the kill to the take-over
        contacts = [(_stamp_ns(m), m.wrench.force.x) for m in heard('/ice_force/contact')]
        first_contact = next(stamp for stamp, fx in contacts if fx != 0.0)
        lost = [stamp for stamp, fx in contacts if stamp >= first_contact and fx == 0.0]
        assert not lost, f'no contact at {lost[0] * 1e-9:.2f} s'
        # in contact at the kill: the autopilot said 'ramming' (its first touching sample)
        # before it; killed_at, the watch's newest /clock then, is only a lower bound of the
        # sim's time at the kill (under load it trailed the first contact by 1 s), so the
        # contact is bounded by the pause
        assert first_contact < paused_at
        # the new autopilot, with the sim paused: no odom, so not a single order
        old_subscriptions = _endpoints(watch, '/odom', False)
        old_ice = _endpoints(watch, '/ice_force', False)
        old_publishers = _endpoints(watch, '/thrust_cmd', True)
        restart_wall = time.monotonic()
        processes['pilot2'] = pilot('pilot2')
        # both streams it pairs into samples: odom alone gives it none
        assert spin_until(lambda: _endpoints(watch, '/odom', False) - old_subscriptions
                                and _endpoints(watch, '/ice_force', False) - old_ice
                                and _endpoints(watch, '/thrust_cmd', True) - old_publishers
                                and 'backing' in phases(restart_wall), 60.0), \
            logs['pilot2'].read_text()
        spin_until(lambda: False, 10 * COMMAND_PERIOD)     # an order: repeated each period
        assert heard('/thrust_cmd', restart_wall) == [], 'orders before the first odom sample'
        assert processes['pilot2'].poll() is None, logs['pilot2'].read_text()
        resume_wall, resumed_at = time.monotonic(), time.time()
        assert watch.call(SetBool, f'/{SIM_NODE}/pause', SetBool.Request(data=False)).success
        orders = lambda: [(t, m.data) for t, m in watch.received['/thrust_cmd']  # noqa: E731
                          if t > restart_wall]
        assert spin_until(orders, 60.0), logs['pilot2'].read_text()
        first_order_wall, first_order = orders()[0]
        # Autopilot.__init__: phase 'backing', thrust -astern_thrust; Autopilot.update in
        # 'backing' orders ahead only once bow <= reference - backing_distance, the reference
        # being 0.0 (the initial edge) for a pilot that has not rammed, here 0 - 0. Every odom
        # from the resumption to the first order had the bow in the ice (bow > 0), so that
        # branch was never taken: the right first order is full astern, the ram in progress
        # ended unmeasured (docs/operation.md, "A restarted autopilot").
        # The bow in the ice at the take-over is tested, not assumed: on every odom from
        # the resumption to the first period the sim applied the new order in (/thrust of
        # the same period; the autopilot decided on samples before it, however long DDS took
        # to match it to the sim, and however far the watch's newest /clock trailed the sim)
        # (each pair of the probe's odom and thrust is looked at once: a predicate that went
        # over every message heard at each spin slowed the probe, under load, below the
        # sim's rate, and it never caught up with the take-over)
        paired = {'next': 0, 'at': None}

        def applied_at():
            odoms, thrusts = probe.received['/odom'], probe.received['/thrust']
            while paired['at'] is None and paired['next'] < min(len(odoms), len(thrusts)):
                (_, odom), (_, thrust) = odoms[paired['next']], thrusts[paired['next']]
                paired['next'] += 1
                if _stamp_ns(odom) > paused_at and thrust.data != AHEAD:
                    paired['at'] = _stamp_ns(odom)
            return paired['at']
        assert spin_until(lambda: applied_at() is not None, 60.0)
        decided_by = applied_at()
        taken_over = [m for m in heard('/odom') if paused_at < _stamp_ns(m) < decided_by]
        taken_over_at = _stamp_ns(taken_over[0])
        assert min(_bow(m) for m in taken_over) > 0.0
        assert first_order == -ASTERN, orders()
        # backing: full astern until the bow is back at the edge, then full ahead until the
        # sternway is off ('accelerating'), then the next ram at the first contact with
        # the bow at or beyond the edge, ended by RamEnd: astern again for the second ram
        # (and, backing_distance 0 counting from the arrival point, ahead again at once: the
        # astern order of the ram's end lasts a sample or two, published or not)
        cycle = ['backing', 'accelerating', 'ramming', 'backing']
        runs = lambda: [k for k, _ in itertools.groupby(v for _, v in orders())]  # noqa: E731
        assert spin_until(lambda: phases(restart_wall)[:4] == cycle
                          and runs()[:2] == [-ASTERN, AHEAD], 120.0), \
            (phases(restart_wall), runs(), logs['pilot2'].read_text())
        ram_wall = [t for t, m in watch.received['/autopilot/phase'] if t > restart_wall][3]
        ram_at = clock(ram_wall)
        assert phases(restart_wall)[:4] == cycle
        values = [thrust for _, thrust in orders()]
        assert runs()[:2] == [-ASTERN, AHEAD] and set(runs()) == {AHEAD, -ASTERN}, runs()
        ahead_wall = orders()[values.index(AHEAD)][0]
        ahead_at = clock(ahead_wall)
        backed = [m for m in heard('/odom') if _stamp_ns(m) <= ahead_at]
        assert min(_bow(m) for m in backed) <= 0.0, 'ahead before the bow was back at the edge'
        assert processes['pilot2'].poll() is None
        factor = (ram_at - taken_over_at) * 1e-9 / (ram_wall - resume_wall)
        contact_factor = (paused_at - first_contact) * 1e-9 / (pause_wall
                                                                - wall_at(first_contact))
        run_factor = (paused_at * 1e-9 - 0.01) / (pause_wall - run_wall)
        # the sim paused for good: the rest of the test needs no more ramming
        assert watch.call(SetBool, f'/{SIM_NODE}/pause', SetBool.Request(data=True)).success
        # stopped while the probe listens, so that it hears all its orders but the last 0 N
        processes['pilot2'].send_signal(signal.SIGINT)
        assert spin_until(lambda: processes['pilot2'].poll() is not None
                                and heard('/thrust_cmd')[-1].data == 0.0, 30.0)
        assert processes['pilot2'].returncode == 0, logs['pilot2'].read_text()
    finally:
        for name in ('pilot2', 'pilot1', 'recorder', 'sim'):
            if name in processes:
                stop_node(processes[name], logs[name])
        heard_cmd = [m.data for m in watch.messages('/thrust_cmd')]
        stamps = [_stamp_ns(m) for m in probe.messages('/odom')]
        probe.close()
        watch.close()
    assert processes['recorder'].returncode == 0, logs['recorder'].read_text()
    # odom every 10 ms, through the kill and the pause, as the probe heard it
    steps = {b - a for a, b in zip(stamps, stamps[1:])}
    assert steps == {PERIOD_NS}, sorted(steps)[:5]
    assert min(stamps) < first_contact < killed_at < paused_at < max(stamps)
    # the recorder saw the pause as a gap of the same sim, nothing lost in simulated time; so
    # were the hold, had it heard the sim's time 0 before the release, and any stall of the
    # sim's publication (Fast DDS after the kill: docs/reliability.md)
    gaps = [line for line in logs['recorder'].read_text().splitlines() if 'no odom for' in line]
    paused = [line for line in gaps if _gap_wall(line) >= 0.8 * (resume_wall - pause_wall)
              and 0.0 <= _logged_at(line) - resumed_at < 1.0]
    assert len(paused) == 1, (gaps, resumed_at)
    assert all('0.01 s of simulated time' in line and 'new sim' not in line for line in gaps)

    odom, commands = [], []

    def visit(topic, log_time, msg):
        if topic == '/odom':
            odom.append(_stamp_ns(msg))
        elif topic == '/thrust_cmd':
            commands.append(msg.data)
    counts = read_with_rosbags(bag, visit)
    assert counts['/odom'] == len(odom) and min(odom) < first_contact and max(odom) > ram_at
    missing = {s for s in stamps if min(odom) <= s <= max(odom)} - set(odom)
    assert not missing, f'odom lost: {sorted(missing)[:5]}'
    # both autopilots' orders, in order: the first's full ahead, the second's as the probe
    # heard them to its 0 N as it stopped (SIGINT). The recorder, as the probe, may miss the
    # first few repeats of an order while it matches a new publisher (the probe the last
    # 0 N): of the second's, only astern repeats before its first ahead order
    pilot1_count = commands.index(-ASTERN)
    assert set(commands[:pilot1_count]) == {AHEAD} and pilot1_count >= 1, commands[:5]
    bag_pilot2 = _without_trailing_zeros(commands[pilot1_count:])
    heard_pilot2 = _without_trailing_zeros(heard_cmd[heard_cmd.index(-ASTERN):])
    unrecorded = len(heard_pilot2) - len(bag_pilot2)
    assert 0 <= unrecorded < heard_pilot2.index(AHEAD), (unrecorded, bag_pilot2[:5])
    assert heard_pilot2[unrecorded:] == bag_pilot2
    assert commands[-1] == 0.0
    summary = [line for line in logs['pilot2'].read_text().splitlines() if 'ram 1/2:' in line]
    assert len(summary) == 1, logs['pilot2'].read_text()
    print(f'\nfirst contact {first_contact * 1e-9:.2f} s, autopilot killed at '
          f'{killed_at * 1e-9:.2f} s, sim paused at {paused_at * 1e-9:.2f} s, taken over at '
          f'{taken_over_at * 1e-9:.2f} s, next ram ended at {ram_at * 1e-9:.2f} s simulated; '
          f'real-time factor {run_factor:.2f} from the release to the pause, '
          f'{contact_factor:.2f} from the first contact to the pause, {factor:.2f} '
          f'from the take-over to the end of the next ram; {len(stamps)} odom heard, '
          f'{len(odom)} in the bag; {pilot1_count} orders of the first autopilot, '
          f'{len(bag_pilot2)} of the second ({unrecorded} heard, not in the bag); '
          f'{summary[0].split("]: ")[-1]}; recorder: '
          f'{paused[0].split("]: ")[-1]}; the first order applied '
          f'{(decided_by - paused_at) * 1e-9:.2f} s simulated after the resumption')
