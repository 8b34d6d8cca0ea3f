"""The engine-order telegraph: order parsing, the thrust table and the live node."""

import signal
import subprocess
import time

import pytest
from std_msgs.msg import Float64

from ramming_sim.control.telegraph import (
    DEFAULT_THRUST,
    ORDERS,
    UnknownOrderError,
    parse_order,
    thrust_table,
)

SPELLINGS = {
    'full ahead': 'full_ahead', 'Half-Ahead': 'half_ahead', ' slow_ahead ': 'slow_ahead',
    'STOP': 'stop', '0': 'stop', 'st': 'stop', 'slow astern': 'slow_astern',
    'half  astern': 'half_astern', 'full-astern': 'full_astern', 'fa': 'full_ahead',
    'ha': 'half_ahead', 'sa': 'slow_ahead', 'sas': 'slow_astern', 'has': 'half_astern',
    'fas': 'full_astern',
}


@pytest.mark.parametrize('text,order', SPELLINGS.items())
def test_order_spellings(text, order):
    assert parse_order(text) == order


@pytest.mark.parametrize('text', ['', 'full', 'ahead', 'flank ahead', 'full ahead now'])
def test_unknown_orders_are_refused_with_the_list(text):
    with pytest.raises(UnknownOrderError, match='full ahead'):
        parse_order(text)


def test_default_table_is_ordered_and_signed():
    table = thrust_table(DEFAULT_THRUST)
    values = [table[o] for o in ORDERS]
    assert values == sorted(values, reverse=True)
    assert table['full_ahead'] == 1.6e6 and table['full_astern'] == -1.2e6
    assert table['stop'] == 0.0


@pytest.mark.parametrize('order,value', [('half_ahead', -1.0), ('slow_astern', 1.0),
                                         ('stop', 5.0)])
def test_table_refuses_a_wrong_sign(order, value):
    with pytest.raises(ValueError, match=order):
        thrust_table({**DEFAULT_THRUST, order: value})


def _wait_for(probe, count, timeout=10.0):
    assert probe.spin_until(lambda: len(probe.messages('/thrust_cmd')) >= count, timeout)


@pytest.mark.ros
def test_node_maps_each_order_to_its_thrust_and_stops_at_the_end(ros_env, tmp_path):
    from ros_helpers import BIN, Probe
    table = {**DEFAULT_THRUST, 'half_ahead': 0.7e6}
    process = subprocess.Popen([str(BIN / 'telegraph'), '--ros-args', '-p',
                                'half_ahead:=700000.0', '-p', 'command_period:=60.0'],
                               env=ros_env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    probe = Probe()
    try:
        probe.subscribe('/thrust_cmd', Float64)
        assert probe.spin_until(lambda: probe.node.count_publishers('/thrust_cmd') > 0, 20.0)
        # matched once a 'stop' typed reaches the probe (the first may go before matching)
        end = time.monotonic() + 20.0
        while not probe.received['/thrust_cmd'] and time.monotonic() < end:
            process.stdin.write('stop\n')
            process.stdin.flush()
            probe.spin_until(lambda: probe.received['/thrust_cmd'], 0.5)
        assert probe.messages('/thrust_cmd')[-1].data == 0.0
        for order in ORDERS:
            # a 'stop' of the handshake typed twice may still be on its way: each order
            # must come out as its thrust, not necessarily as the first message after it
            probe.clear()
            process.stdin.write(order.replace('_', ' ') + '\n')
            process.stdin.flush()
            assert probe.spin_until(lambda: probe.messages('/thrust_cmd') and probe.messages(
                '/thrust_cmd')[-1].data == table[order], 10.0), (
                order, [m.data for m in probe.messages('/thrust_cmd')])
        process.stdin.write('full ahead\nnonsense\n')
        process.stdin.flush()
        probe.clear()
        _wait_for(probe, 1)
        probe.clear()
        process.stdin.close()
        _wait_for(probe, 1)
        assert probe.messages('/thrust_cmd')[-1].data == 0.0
        assert process.wait(15.0) == 0
        output = process.stdout.read()
        assert "'nonsense' is no order" in output
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
            time.sleep(0.5)
            process.kill()
        probe.close()
