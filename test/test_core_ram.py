"""A ram as the paper describes it, the ram-end rule, and the thickness trend."""

import math

import pytest

from ramming_sim.core import NumericalInstabilityError, Simulator, breaking_length
from ramming_sim.core.ram import SAMPLE_PERIOD, RamEnd, run_campaign
from ramming_sim.params import Scenario


def _ram_history(thickness=4.5, thrust=40e3):
    sim = Simulator(Scenario().with_values({'ice.thickness': thickness}))
    end = RamEnd.for_scenario(sim.scenario.sim)
    rows, breaks = [], []
    steps = int(round(SAMPLE_PERIOD / sim.model.dt))
    while not end.update(sim.time, sim.ship_velocity[0], sim.sample.touching):
        breaks += sim.advance(steps, thrust)
        rows.append((sim.time, sim.ship_pose, sim.ship_velocity, sim.sample, len(sim.floes())))
    return sim, end, rows, breaks


def test_ram_sequence_at_4_5_m():
    """Contact, rising crushing force, bending failure, a floe, slide-up bow-up, stop, astern."""
    sim, end, rows, breaks = _ram_history()
    contact = next(i for i, r in enumerate(rows) if r[3].touching)
    assert rows[contact][0] == pytest.approx(1.4, abs=0.2)
    first_break = breaks[0]
    before = [r for r in rows if rows[contact][0] <= r[0] < first_break.time]
    vertical = [r[3].contact[1] for r in before]
    assert max(vertical[-5:]) > 3 * max(vertical[:2]) > 0
    assert first_break.floe_length == pytest.approx(breaking_length(4.5, 300e6, 1010.0, 9.8))
    assert first_break.vertical_force * 3.0 >= first_break.bearing_force
    after = [r for r in rows if r[0] > first_break.time + 0.05]
    assert after[0][4] == 1
    assert math.degrees(max(r[1][2] for r in after)) > 1.0
    assert min(r[2][0] for r in after) < -0.05
    assert end.ended and not end.timed_out


def test_ram_end_rule():
    end = RamEnd(speed=0.05, duration=1.0, time_limit=10.0)
    assert not end.update(0.0, -1.0, False)      # astern before any contact does not count
    assert not end.update(0.5, 1.0, True)
    assert not end.update(1.0, -0.1, True)
    assert not end.update(1.5, -0.1, False)
    assert not end.update(1.9, -0.04, False)     # back above the threshold: restart
    assert not end.update(2.0, -0.1, False)
    assert end.update(3.0, -0.1, False)
    assert not end.timed_out
    late = RamEnd(time_limit=5.0)
    assert late.update(5.0, 3.0, True) and late.timed_out


@pytest.mark.slow
def test_average_penetration_falls_as_the_ice_thickens():
    cases = [(3.0, 35e3), (3.5, 35e3), (4.0, 40e3), (4.5, 40e3), (5.0, 45e3)]
    averages = []
    for thickness, thrust in cases:
        scenario = Scenario().with_values({'ice.thickness': thickness,
                                           'sim.ram_time_limit': 60.0})
        rams = run_campaign(scenario, thrust, 3).rams
        averages.append(sum(r.penetration for r in rams[1:]) / 2)
    assert all(a > b for a, b in zip(averages, averages[1:])), averages


def test_instability_stops_the_run_with_a_clear_error():
    sim = Simulator(Scenario())
    sim.data.v[0, 0] = math.nan
    with pytest.raises(NumericalInstabilityError, match='no results'):
        sim.advance(10, 40e3)


def test_a_body_gaining_energy_from_nowhere_stops_the_run():
    sim = Simulator(Scenario())
    sim.add_floe(sim.bow_x + 60.0, -1.0, 10.0, 3.0)
    sim.data.v[1, 1] = 80.0
    with pytest.raises(NumericalInstabilityError):
        sim.advance(10, 40e3)
