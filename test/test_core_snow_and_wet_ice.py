"""Snow on the plate and melt water on the hull, against hand calculations.

Snow: its weight sinks the plate (Archimedes) and its floes, and the bow
crushes it at its own strength before it reaches the ice under it. Wet ice:
the ship-ice friction is the wet coefficient where the contact is wet; the
ice-ice friction stays that of the ice.
"""

import math

import numpy as np
import pytest

from ramming_sim.core import Simulator, freeboard
from ramming_sim.core.births import break_plate
from ramming_sim.core.flank import flank_load
from ramming_sim.core.ice import waterline_slope
from ramming_sim.core.impulse import resolve_contacts
from ramming_sim.core.model import PLATE_BOTTOM, PLATE_EDGE, PLATE_TOP, SHIP
from ramming_sim.models import preset
from ramming_sim.params import Scenario

THICKNESS, SNOW = 3.0, 0.5
SNOWY = {'ice.thickness': THICKNESS, 'ice.snow_thickness': SNOW}
THETA = math.radians(19.0)
SIGMA_C, SIGMA_S = 0.7e6, 0.1e6


def _top():
    return THICKNESS * (1.0 - 916.0 / 1010.0) - 350.0 * SNOW / 1010.0


def _stem_at(gap, vx=1.0, **values):
    """A level ship whose stem, at the ice top's height, is ``gap`` m before the edge."""
    sim = Simulator(Scenario().with_values({**SNOWY, 'ice.flexural_strength': 1e7, **values}))
    sim.place_ship_for_ram(speed=vx, gap=gap)
    return sim


def test_snow_sinks_the_plate_and_lies_on_every_column():
    sim = Simulator(Scenario().with_values(SNOWY))
    plate = sim.data.plate
    assert plate[PLATE_TOP] == pytest.approx(_top(), rel=1e-12)
    assert plate[PLATE_TOP] - plate[PLATE_BOTTOM] == pytest.approx(THICKNESS, rel=1e-12)
    assert plate[PLATE_TOP] == pytest.approx(freeboard(THICKNESS, 916.0, 1010.0, 350.0 * SNOW))
    np.testing.assert_allclose(sim.data.columns, _top() + SNOW, rtol=0, atol=1e-12)
    # what the EM sensor reads (the ice_thickness topic): snow + ice
    assert sim.ice_thickness_at(sim.plate_edge + 5.0) == pytest.approx(THICKNESS + SNOW)


def test_the_plate_beyond_a_crack_has_its_snow_the_crushed_snow_left_with_the_floe():
    sim = _stem_at(0.5)
    sim.advance(1, 0.0)                   # the stem crushes the snow at the edge only
    crushed = sim.data.columns.copy()
    assert crushed[0] < _top() + SNOW
    break_plate(sim.model, sim.data)
    columns = sim.data.columns
    np.testing.assert_allclose(columns, _top() + SNOW, rtol=0, atol=1e-12)
    assert sim.floes()[0].length == pytest.approx(sim.data.plate[PLATE_EDGE])


def test_a_floe_carries_its_snow_and_floats_at_the_plates_freeboard():
    sim = Simulator(Scenario().with_values({**SNOWY, 'ship.heave_damping_ratio': 0.0}))
    sim.place_ship_for_ram(speed=0.0, gap=500.0)
    sim.add_floe(sim.bow_x + 60.0, _top() - 0.5 * THICKNESS, 20.0, THICKNESS)
    floe_mass = (916.0 * THICKNESS + 350.0 * SNOW) * 20.0
    assert 1.0 / sim.data.inv_mass[1, 0] == pytest.approx(floe_mass)
    sim.advance(2000, 0.0)
    floe = sim.floes()[0]
    assert floe.z + 0.5 * THICKNESS == pytest.approx(_top(), abs=1e-6)
    assert abs(floe.vz) < 1e-6


def test_snow_alone_is_crushed_at_the_snows_strength():
    """The stem short of the ice edge at the ice top, but into the snow above it."""
    sim = _stem_at(0.5)
    sim.advance(1, 0.0)
    s = sim.sample
    # the stem reaches the edge 0.5 tan(theta) above the ice top and leaves the snow at SNOW
    expected_length = (SNOW - 0.5 * math.tan(THETA)) / math.sin(THETA)
    assert s.crush_length == pytest.approx(expected_length, abs=0.06)
    f_nom = SIGMA_S * s.crush_length
    assert s.contact[0] == pytest.approx(-f_nom * math.sin(THETA), rel=1e-9)
    assert s.contact[1] == pytest.approx(f_nom * math.cos(THETA), rel=1e-9)
    assert (sim.data.columns >= sim.data.plate[PLATE_TOP]).all()


@pytest.mark.parametrize('strength', [SIGMA_S, 2.0 * SIGMA_S])
def test_the_waterline_reading_crushes_the_snow_over_the_bows_planform_at_the_snows_top(
        strength):
    """The stem into the snow only, each column over the bow's breadth there (3D).

    With ``ship.contact_width`` 1 a column carries its force over the bow's
    waterline breadth; in the snow that is the waterline at the snow's top,
    which the stem reaches 0.5 / tan(theta) ahead of where it meets the ice
    top. Its vertical force per metre of breadth is sigma_s times the planform
    in contact over B: the sum over the crushed columns of b(u) ds, u the
    column's distance behind the stem at the snow's top.
    """
    sim = _stem_at(0.5, **{'ship.contact_width': 1.0,
                           'ice.snow_compressive_strength': strength})
    sim.advance(1, 0.0)
    ds, breadth = sim.model.column_spacing, sim.scenario.ship.breadth
    entrance = breadth / math.tan(math.radians(30.0))
    into_snow = SNOW / math.tan(THETA) - 0.5
    u = into_snow - (np.arange(int(into_snow / ds) + 1) + 0.5) * ds
    u = u[u > 0.0]
    planform = (breadth * (1.0 - (1.0 - u / entrance) ** 2)).sum() * ds
    assert sim.sample.contact[1] == pytest.approx(strength * planform / breadth, rel=0.02)
    assert (sim.data.columns >= sim.data.plate[PLATE_TOP]).all()


def test_under_the_snow_the_ice_is_crushed_at_the_ices_strength():
    """The stem 0.5 m into the ice at its top: ice below the top, snow above it.

    Per metre of breadth the vertical force is sigma times the columns' width
    in contact: sigma_c over the 0.5 m of ice, sigma_s over the 0.5 / tan(theta)
    m where the stem is in the snow.
    """
    sim = _stem_at(-0.5)
    sim.advance(1, 0.0)
    expected = SIGMA_C * 0.5 + SIGMA_S * SNOW / math.tan(THETA)
    spacing = sim.model.column_spacing
    assert sim.sample.contact[1] == pytest.approx(expected, abs=2 * SIGMA_C * spacing)
    bare = _stem_at(-0.5, **{'ice.snow_thickness': 0.0})
    bare.advance(1, 0.0)
    assert bare.sample.contact[1] == pytest.approx(SIGMA_C * 0.5, abs=2 * SIGMA_C * spacing)


@pytest.mark.parametrize('wet, expected', [(0.0, 0.1), (1.0, 0.05), (0.5, 0.075)])
def test_melt_water_lowers_the_ship_ice_friction(wet, expected):
    sim = _stem_at(-0.5, **{'ice.snow_thickness': 0.0, 'ice.wet_fraction': wet})
    sim.advance(1, 0.0)
    s = sim.sample
    f_nom = SIGMA_C * s.crush_length
    assert s.friction[0] == pytest.approx(-expected * f_nom * math.cos(THETA), rel=1e-9)
    assert s.friction[1] == pytest.approx(-expected * f_nom * math.sin(THETA), rel=1e-9)


def _sliding_contact(sim, b):
    """A floe sliding fast along body ``b`` while pressing into it; (normal, friction) impulse."""
    d = sim.data
    d.v[:] = 0.0
    d.v[1] = (3.0, -0.5, 0.0)
    d.contacts[0, :7] = (1, b, d.q[1, 0], d.q[1, 1] - 1.0, 0.0, 1.0, 0.0)
    d.n_contacts[0] = 1
    resolve_contacts(sim.model, d)
    return d.contacts[0, 7], d.contacts[0, 8]


def test_melt_water_wets_the_hull_contacts_only():
    sim = Simulator(Scenario().with_values({'ice.wet_fraction': 1.0}))
    sim.add_floe(0.0, -50.0, 10.0, 3.0)
    sim.add_floe(0.0, -60.0, 10.0, 3.0)
    for body, friction in ((SHIP, 0.05), (2, 0.1)):
        normal, tangential = _sliding_contact(sim, body)
        assert normal > 0
        assert abs(tangential) == pytest.approx(friction * normal, rel=1e-12)


def _flank_model(snow):
    values = {**preset('extended'), 'ice.thickness': THICKNESS, 'ice.snow_thickness': snow,
              'ship.flare_angle_deg': 20.0}
    return Simulator(Scenario().with_values(values)).model


@pytest.mark.parametrize('z_hull', [-1.0, 0.1])
def test_the_flanks_crush_the_snow_beside_the_stem_at_the_snows_strength(z_hull):
    """A flank station in snow h_s on the ice: horizontal load -s b'(u) (sigma_c h + sigma_s h_s).

    h is the sides' height in the ice (0 where the hull's bottom is in the snow,
    z_hull above the ice top), h_s their height in the snow; friction f N on the
    sides' area 2 s (h + h_s) / (cos(alpha) cos(psi)) at each pressure, against
    the motion; the vertical load is the bare ice's (the columns bear the snow's).
    """
    bare, snowy = _flank_model(0.0), _flank_model(SNOW)
    top, bottom, u, breadth, vx = _top(), _top() - THICKNESS, 6.0, 10.0, 2.0
    with_snow = flank_load(snowy, u, breadth, 0.0, z_hull, top, bottom, vx, 0.0)
    without = flank_load(bare, u, breadth, 0.0, z_hull, top, bottom, vx, 0.0)
    slope = waterline_slope(u, 28.0, 28.0 / math.tan(math.radians(30.0)))
    spacing, psi = snowy.column_spacing, math.radians(20.0)
    ice = max(top - z_hull, 0.0)
    snow = top + SNOW - max(z_hull, top)
    assert with_snow[0] == pytest.approx(-spacing * slope * (SIGMA_C * ice + SIGMA_S * snow))
    assert with_snow[1] == pytest.approx(without[1])
    cos_a = 1.0 / math.sqrt(1.0 + (0.5 * slope) ** 2)
    area = 2.0 * spacing * (ice + snow) / (cos_a * math.cos(psi))
    assert with_snow[6] == pytest.approx(area)
    normal = 2.0 * spacing * (SIGMA_C * ice + SIGMA_S * snow) / (cos_a * math.cos(psi))
    assert with_snow[2] == pytest.approx(-0.1 * normal) and with_snow[3] == 0.0
    assert with_snow[5] == pytest.approx(breadth - 2.0 * ice * math.tan(psi))
    assert without[0] == pytest.approx(-spacing * slope * SIGMA_C * ice)
