"""The ship floats level at design draft; heave and pitch periods from the waterplane.

With added masses the periods lengthen by sqrt(1 + a) and thrust accelerates the
ship by T / (m (1 + a_11)).
"""

import math

from core_helpers import open_water_simulator, ship_state
import numpy as np
import pytest


def _period(signal, dt):
    """Mean period from the upward zero crossings of a signal about its mean."""
    s = np.asarray(signal) - np.mean(signal)
    ups = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    assert len(ups) >= 3, 'no oscillation'
    return float(np.mean(np.diff(ups))) * dt


def _record(sim, seconds, index):
    steps = 10
    out = []
    for _ in range(int(seconds / (steps * sim.model.dt))):
        sim.advance(steps, 0.0)
        out.append(ship_state(sim)[index])
    return out, steps * sim.model.dt


def test_ship_at_rest_floats_level_at_design_draft():
    sim = open_water_simulator()
    z0 = ship_state(sim)[1]
    sim.advance(20000, 0.0)
    x, z, angle, vx, vz, w = ship_state(sim)
    assert abs(z - z0) < 2e-3
    assert abs(angle) < 2e-5
    keel = sim.hull_outline_world()[:, 1].min()
    assert keel == pytest.approx(-sim.scenario.ship.design_draft, abs=2e-3)


@pytest.mark.parametrize('added', [0.0, 1.0])
def test_heave_period_matches_waterplane_stiffness(added):
    sim = open_water_simulator(**{'ship.heave_added_mass': added})
    sim.data.q[0, 1] += 0.5
    heave, dt = _record(sim, 40.0, 1)
    expected = 2 * math.pi * math.sqrt(sim.hull.mass * (1.0 + added) / sim.hull.heave_stiffness)
    assert _period(heave, dt) == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize('added', [0.0, 1.0])
def test_pitch_period_matches_waterplane_stiffness(added):
    sim = open_water_simulator(**{'ship.pitch_added_inertia': added})
    sim.data.q[0, 2] += math.radians(0.5)
    pitch, dt = _record(sim, 40.0, 2)
    expected = 2 * math.pi * math.sqrt(sim.hull.inertia * (1.0 + added)
                                       / sim.hull.pitch_stiffness)
    assert _period(pitch, dt) == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize('added', [0.0, 0.05])
def test_thrust_accelerates_the_ship_and_its_surge_added_mass(added):
    sim = open_water_simulator(**{'ship.surge_added_mass': added})
    thrust = 40.0e3
    sim.advance(2000, thrust)               # one second from rest
    acceleration = ship_state(sim)[3]
    assert acceleration == pytest.approx(thrust / (sim.hull.mass * (1.0 + added)), rel=1e-3)


def test_ship_mass_is_displacement_per_breadth():
    sim = open_water_simulator()
    assert sim.hull.mass == pytest.approx(20.0e6 / 28.0)
