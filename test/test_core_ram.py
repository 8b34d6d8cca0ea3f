"""A ram as the paper describes it, the ram-end rule, and the thickness trend."""

import math

import numpy as np
import pytest

from ramming_sim.core import NumericalInstabilityError, Simulator, bearing_force, breaking_length
from ramming_sim.core.model import PLATE_BOTTOM, PLATE_DEFLECTION, PLATE_TOP
from ramming_sim.core.ram import RAM_START, SAMPLE_PERIOD, RamEnd, campaign_steps, run_campaign
from ramming_sim.models import preset
from ramming_sim.params import Scenario


def _paper_ram(**values):
    """The paper's Fig. 6-8 ram: 4.5 m, 40 kN/m, 5.0 m/s, no open-water resistance."""
    scenario = Scenario().with_values({'ice.thickness': 4.5,
                                       'ship.resistance_coefficient': 0.0,
                                       'sim.ram_time_limit': 10.0, **values})
    return run_campaign(scenario, 40e3, 1).rams[0], scenario


def _times(ram, kind):
    return [e.t_s for e in ram.events if e.kind == kind]


def test_paper_ram_event_by_event():
    """Contact at 1.4 s, bending failure at the first peak of the load, floe on the hull,
    the ship at the new edge with most of its speed (docs/model.md, "The paper's ram")."""
    ram, scenario = _paper_ram()
    contact = _times(ram, 'first_contact')[0]
    failure = _times(ram, 'bending_failure')[0]
    assert contact == pytest.approx(1.4, abs=0.1)
    assert 0.1 <= failure - contact <= 0.6
    assert failure == pytest.approx(1.7, abs=0.1)
    assert any(failure <= t < failure + 0.5 for t in _times(ram, 'floe_hull_contact'))
    new_edge = _times(ram, 'plate_contact')[0]
    crack = breaking_length(4.5, 300e6, 1010.0, 9.8)
    reached = next(e for e in ram.events if e.kind == 'plate_contact')
    assert reached.x_m == pytest.approx(crack, abs=2.0)
    assert crack / (new_edge - failure) > 4.5        # the floe cost the ship little speed


def test_failure_is_at_the_first_peak_of_the_plate_load():
    """Up to the failure the plate's load only rises; at the failure it is the capacity."""
    sim = Simulator(Scenario().with_values({'ice.thickness': 4.5,
                                            'ship.resistance_coefficient': 0.0}))
    steps = int(round(SAMPLE_PERIOD / sim.model.dt))
    loads, breaks = [], []
    while not breaks:
        breaks = sim.advance(steps, 40e3)
        loads.append(sim.sample.plate_load)
    rising = [x for x in loads if x > 0][:-1]
    assert len(rising) >= 10
    assert all(b >= a for a, b in zip(rising, rising[1:]))
    assert breaks[0].load >= breaks[0].capacity > 0
    assert breaks[0].capacity > bearing_force(0.5e6, 4.5)
    assert breaks[0].floe_length == pytest.approx(breaking_length(4.5, 300e6, 1010.0, 9.8))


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


def test_a_ship_pinned_by_its_thrust_ends_its_ram_after_the_stuck_duration():
    end = RamEnd(speed=0.05, duration=1.0, time_limit=100.0, stuck_duration=10.0)
    assert not end.update(0.0, 0.0, False)       # at rest before contact does not count
    assert not end.update(1.0, 2.0, True)
    assert not end.update(2.0, 0.01, True)       # stops against the ice
    assert not end.update(11.9, -0.01, True)
    assert not end.update(12.0, 0.2, True)       # moves again: the clock restarts
    assert not end.update(12.5, 0.0, True)
    assert not end.update(22.4, 0.0, True)
    assert end.update(22.5, 0.0, True) and not end.timed_out
    never = RamEnd(stuck_duration=0.0, time_limit=100.0)
    never.update(0.0, 1.0, True)
    assert not never.update(99.0, 0.0, True)


def test_no_ram_ends_before_its_earliest_end():
    """RamEnd.earliest_end, asked at any sample, is never after the end that comes.

    Random walks of the x-velocity about the thresholds (astern, standing
    still, ahead) and of the contact, 0.01 s samples; the bound is the batch
    length of a batched ram, so a later end only costs a shorter batch, an
    earlier one would run a batch past the ram's end.
    """
    rng = np.random.default_rng(7)
    ends = 0
    for _ in range(300):
        end = RamEnd(speed=0.05, duration=1.0, time_limit=float(rng.uniform(2.0, 30.0)),
                     stuck_duration=float(rng.choice([0.0, 2.0, 10.0])))
        vx, bounds = float(rng.uniform(-0.2, 0.2)), []
        for k in range(4000):
            time = round(0.01 * k, 10)
            vx += float(rng.normal(0.0, 0.02))
            bounds.append(end.earliest_end(time))
            if end.update(time, vx, bool(rng.random() < 0.9)):
                assert all(bound <= time + 1e-9 for bound in bounds)
                assert max(bounds) > time - 0.011    # and tight: the end is one of them
                ends += 1
                break
    assert ends == 300


@pytest.mark.slow
def test_average_penetration_falls_as_the_ice_thickens():
    """The paper's trend, as a trend: neighbouring cases differ by about a floe, and which
    ram breaks one floe more is chaotic, so the averages fall along their fitted line and
    from the thinnest to the thickest, not necessarily between every pair. The ram limit
    is the protocol's 120 s: a shorter one clips the thin cases' rams (once 60 s clipped
    3.5 and 4.0 m to the same 200 m)."""
    cases = [(3.0, 35e3), (3.5, 35e3), (4.0, 40e3), (4.5, 40e3), (5.0, 45e3)]
    averages = []
    for thickness, thrust in cases:
        scenario = Scenario().with_values({'ice.thickness': thickness})
        rams = run_campaign(scenario, thrust, 3).rams
        averages.append(sum(r.penetration for r in rams[1:]) / 2)
    slope = np.polyfit([h for h, _ in cases], averages, 1)[0]
    assert slope < -0.2 * averages[0] / 2.0, averages   # at least 20 % less per 2 m
    assert averages[0] > averages[-1] * 1.3, averages


def test_instability_stops_the_run_with_a_clear_error():
    sim = Simulator(Scenario())
    sim.data.v[0, 0] = math.nan
    with pytest.raises(NumericalInstabilityError,
                       match="the ship's position is not a number; .*; no results"):
        sim.advance(10, 40e3)


def test_a_body_gaining_energy_from_nowhere_stops_the_run():
    sim = Simulator(Scenario())
    sim.add_floe(sim.bow_x + 60.0, -1.0, 10.0, 3.0)
    sim.data.v[1, 1] = 80.0
    with pytest.raises(NumericalInstabilityError,
                       match=r'floe 1 moves at \d+\.\d m/s \(no body of this model reaches '
                             '50 m/s'):
        sim.advance(10, 40e3)


def test_a_pitch_beyond_the_hull_model_stops_the_run():
    sim = Simulator(Scenario())
    sim.data.q[0, 2] = 0.35
    with pytest.raises(NumericalInstabilityError, match=r'pitch 20\.\d deg: beyond 17\.2 deg'):
        sim.advance(10, 40e3)


def test_a_ship_far_too_light_for_its_thrust_is_said_to_run_away():
    """300 t on Shirase II's hull at 40 kN/m accelerates at some 4 m/s^2: past 50 m/s in
    seconds, whatever the time step; the error says which body and how fast."""
    scenario = Scenario().with_values({'ice.thickness': 4.5, 'ship.displacement': 3e5})
    with pytest.raises(NumericalInstabilityError,
                       match=r'the ship moves at \d+\.\d m/s \(.*a ship far too light'):
        run_campaign(scenario, 40e3, 1)


def test_each_ram_starts_against_the_unloaded_plate():
    """A ram starts after the backing run: the plate's deflection (extended model) undone."""
    sim = Simulator(Scenario().with_values({**preset('extended'), 'ice.thickness': 5.2,
                                            'sim.initial_speed': 5.68}))
    top, bottom = sim.data.plate[PLATE_TOP], sim.data.plate[PLATE_BOTTOM]
    steps = campaign_steps(sim, 51e3, 2)
    assert next(steps) == (RAM_START, 1)
    while next(steps) != (RAM_START, 2):
        pass
    assert sim.data.plate[PLATE_DEFLECTION] == 0.0
    assert sim.data.plate[PLATE_TOP] == pytest.approx(top, abs=1e-9)
    assert sim.data.plate[PLATE_BOTTOM] == pytest.approx(bottom, abs=1e-9)
    assert sim.data.columns.max() == pytest.approx(top, abs=1e-9)     # the seat, risen
    assert sim.data.columns.min() < top - 1.0
