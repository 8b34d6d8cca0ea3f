"""Eq. 6: an impulse between two free bodies conserves momentum and gives restitution."""

import numpy as np
import pytest

from ramming_sim.core import Simulator
from ramming_sim.core.impulse import resolve_contacts
from ramming_sim.core.model import SHIP
from ramming_sim.params import Scenario


def _two_floes(friction):
    sim = Simulator(Scenario().with_values({'ice.friction': friction}))
    sim.data.alive[SHIP] = False
    a = sim.add_floe(0.0, -50.0, 10.0, 3.0, angle=0.2)
    b = sim.add_floe(9.0, -51.0, 6.0, 2.0, angle=-0.4)
    d = sim.data
    d.v[1] = (2.0, 0.3, 0.05)
    d.v[2] = (-1.0, -0.2, -0.1)
    # one contact: impulse on body 1 along n, from body 2, at p, with no overlap
    n = np.array([-0.8, 0.6])
    d.contacts[0, :7] = (1, 2, 4.6, -50.4, n[0], n[1], 0.0)
    d.n_contacts[0] = 1
    return sim, (a, b), np.array([4.6, -50.4]), n


def _momenta(d, point):
    mass = 1.0 / d.inv_mass[1:3]
    inertia = 1.0 / d.inv_inertia[1:3]
    linear = (mass[:, None] * d.v[1:3, :2]).sum(axis=0)
    r = d.q[1:3, :2] - point
    angular = (inertia * d.v[1:3, 2] + mass * (r[:, 0] * d.v[1:3, 1]
                                                - r[:, 1] * d.v[1:3, 0])).sum()
    return linear, angular


def _normal_relative_speed(d, p, n):
    def at(b):
        r = p - d.q[b, :2]
        return d.v[b, :2] + d.v[b, 2] * np.array([-r[1], r[0]])
    return float((at(1) - at(2)) @ n)


@pytest.mark.parametrize('friction', [0.0, 0.1, 1.0])
def test_impulse_conserves_linear_and_angular_momentum(friction):
    sim, _, p, n = _two_floes(friction)
    before = _momenta(sim.data, p)
    resolve_contacts(sim.model, sim.data)
    after = _momenta(sim.data, p)
    np.testing.assert_allclose(after[0], before[0], rtol=1e-12, atol=1e-6)
    assert after[1] == pytest.approx(before[1], rel=1e-12)


def test_impulse_gives_the_coefficient_of_restitution():
    sim, _, p, n = _two_floes(0.0)
    v_before = _normal_relative_speed(sim.data, p, n)
    assert v_before < 0
    resolve_contacts(sim.model, sim.data)
    v_after = _normal_relative_speed(sim.data, p, n)
    assert v_after == pytest.approx(-0.7 * v_before, rel=1e-9)
