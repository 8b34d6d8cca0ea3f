"""Eq. 6: an impulse between two free bodies conserves momentum and gives restitution.

Also with a ship whose added masses make its inertia differ in x and z, and
friction: the ship-ice coefficient on the hull's contacts, the ice-ice one
between floes.
"""

import numpy as np
import pytest

from ramming_sim.core import Simulator
from ramming_sim.core.impulse import resolve_contacts
from ramming_sim.core.model import SHIP
from ramming_sim.params import Scenario


def _two_floes(friction, hull_friction=0.1):
    sim = Simulator(Scenario().with_values({'ice.ice_friction': friction,
                                            'ice.friction': hull_friction}))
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


def _ship_and_floe(friction, ice_friction=0.1):
    """A floe (body 1) against the ship's hull (body 0), the ship with its added masses."""
    sim = Simulator(Scenario().with_values({
        'ice.friction': friction, 'ice.ice_friction': ice_friction,
        'ship.surge_added_mass': 0.05,
        'ship.heave_added_mass': 0.9, 'ship.pitch_added_inertia': 0.7}))
    sim.place_ship_for_ram(speed=3.0, gap=20.0)
    sim.add_floe(sim.bow_x + 2.0, -1.0, 10.0, 3.0, angle=0.1)
    d = sim.data
    d.v[0, 1:] = (0.2, 0.01)
    d.v[1] = (-0.5, 0.4, 0.02)
    n = np.array([0.6, 0.8])
    point = np.array([sim.bow_x - 1.0, -1.5])
    d.contacts[0, :7] = (1, 0, point[0], point[1], n[0], n[1], 0.0)
    d.n_contacts[0] = 1
    return sim, point, n


def _momenta(d, point, bodies=(1, 2)):
    """Linear and angular momentum (about ``point``) of two bodies, per axis mass of each."""
    bodies = list(bodies)
    mass = 1.0 / d.inv_mass[bodies]
    inertia = 1.0 / d.inv_inertia[bodies]
    momentum = mass * d.v[bodies, :2]
    r = d.q[bodies, :2] - point
    angular = (inertia * d.v[bodies, 2] + r[:, 0] * momentum[:, 1]
               - r[:, 1] * momentum[:, 0]).sum()
    return momentum.sum(axis=0), angular


def _normal_relative_speed(d, p, n, bodies=(1, 2)):
    def at(b):
        r = p - d.q[b, :2]
        return d.v[b, :2] + d.v[b, 2] * np.array([-r[1], r[0]])
    return float((at(bodies[0]) - at(bodies[1])) @ n)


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


@pytest.mark.parametrize('friction', [0.0, 0.1, 1.0])
def test_impulse_on_a_ship_with_added_masses_conserves_momentum(friction):
    sim, p, _ = _ship_and_floe(friction)
    d = sim.data
    assert 1.0 / d.inv_mass[0, 1] == pytest.approx(1.9 * sim.model.ship_mass)
    before = _momenta(d, p, (0, 1))
    resolve_contacts(sim.model, d)
    after = _momenta(d, p, (0, 1))
    np.testing.assert_allclose(after[0], before[0], rtol=1e-12, atol=1e-6)
    assert after[1] == pytest.approx(before[1], rel=1e-12)


def test_impulse_on_a_ship_with_added_masses_gives_the_coefficient_of_restitution():
    sim, p, n = _ship_and_floe(0.0)
    v_before = _normal_relative_speed(sim.data, p, n, (1, 0))
    assert v_before < 0
    resolve_contacts(sim.model, sim.data)
    assert _normal_relative_speed(sim.data, p, n, (1, 0)) == pytest.approx(-0.7 * v_before,
                                                                         rel=1e-9)



def _sliding_friction(sim, p, n, bodies):
    """Resolve a sliding contact: |J_t| / J_n on ``bodies[0]``, and its slip before and after.

    The impulse is body a's change of momentum; the slip, the tangential
    relative speed at ``p``. Only a contact that slides the same way after the
    impulses as before them has its friction at Coulomb's limit, not holding.
    """
    d, t = sim.data, np.array([-n[1], n[0]])
    before, slid = d.v.copy(), _normal_relative_speed(d, p, t, bodies)
    resolve_contacts(sim.model, d)
    a = bodies[0]
    impulse = (d.v[a, :2] - before[a, :2]) / d.inv_mass[a]
    return abs(impulse @ t) / (impulse @ n), slid, _normal_relative_speed(d, p, t, bodies)


@pytest.mark.parametrize('ice_ice, ship_ice', [(0.2, 0.5), (0.05, 0.3)])
def test_floes_slide_on_each_other_with_the_ice_ice_friction(ice_ice, ship_ice):
    """Two floes sliding past each other: |J_t| = ice.ice_friction J_n, whatever ice.friction."""
    sim, _, p, n = _two_floes(ice_ice, hull_friction=ship_ice)
    ratio, slid, slides = _sliding_friction(sim, p, n, (1, 2))
    assert slid * slides > 0.0
    assert ratio == pytest.approx(ice_ice, rel=1e-9)


@pytest.mark.parametrize('ship_ice, ice_ice', [(0.3, 0.05), (0.05, 0.3)])
def test_a_floe_slides_on_the_hull_with_the_ship_ice_friction(ship_ice, ice_ice):
    """A floe sliding along the hull: |J_t| = ice.friction J_n, whatever ice.ice_friction."""
    sim, p, n = _ship_and_floe(ship_ice, ice_ice)
    ratio, slid, slides = _sliding_friction(sim, p, n, (1, 0))
    assert slid * slides > 0.0
    assert ratio == pytest.approx(ship_ice, rel=1e-9)
