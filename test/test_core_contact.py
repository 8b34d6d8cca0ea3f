"""Ice-edge crushing (Eqs. 1-3) at the 19 deg stem, against the hand calculation."""

import math

import numpy as np
import pytest

from ramming_sim.core import Simulator
from ramming_sim.core.births import break_plate
from ramming_sim.core.model import PLATE_BREAKING
from ramming_sim.params import Scenario


def _stem_in_corner(depth, vx=1.0, **values):
    """A level ship whose stem has crossed the ice corner by ``depth`` (m), moving ahead."""
    sim = Simulator(Scenario().with_values({'ice.thickness': 3.0, **values}))
    sim.place_ship_for_ram(speed=vx, gap=-depth)
    return sim


def test_crushing_force_components_at_the_stem():
    sim = _stem_in_corner(0.5)
    sim.advance(1, 0.0)
    s = sim.sample
    theta = math.radians(19.0)
    f = 0.1
    f_nom = 0.7e6 * s.crush_length
    assert f_nom > 0
    assert s.contact[0] == pytest.approx(-f_nom * math.sin(theta), rel=1e-9)
    assert s.contact[1] == pytest.approx(f_nom * math.cos(theta), rel=1e-9)
    total_x = s.contact[0] + s.friction[0]
    total_z = s.contact[1] + s.friction[1]
    assert total_x == pytest.approx(f_nom * (-math.sin(theta) - f * math.cos(theta)), rel=1e-9)
    assert total_z == pytest.approx(f_nom * (math.cos(theta) - f * math.sin(theta)), rel=1e-9)
    assert total_z > 2.0 * abs(total_x)


def test_crushed_length_is_the_hull_line_across_the_ice_corner():
    """Overlap of the stem with a square corner: hypotenuse d / cos(theta)."""
    for depth in (0.3, 0.6, 1.0):
        sim = _stem_in_corner(depth)
        sim.advance(1, 0.0)
        expected = depth / math.cos(math.radians(19.0))
        assert sim.sample.crush_length == pytest.approx(expected, abs=0.06)


def test_crushing_consumes_the_ice_and_leaves_a_seat():
    sim = _stem_in_corner(0.6, **{'ice.flexural_strength': 1e7})   # a plate that holds
    top = sim.data.plate[1]
    sim.advance(1, 0.0)
    columns = sim.data.columns
    assert columns[0] < top - 0.1
    assert columns[int(0.6 / sim.model.column_spacing) + 2] == top
    crushed = columns.copy()
    sim.place_ship_for_ram(speed=0.0, gap=1.0)
    sim.advance(1, 0.0)
    assert (sim.data.columns == crushed).all()


def test_no_crushing_force_when_the_hull_moves_away():
    sim = _stem_in_corner(0.5, vx=-1.0)
    sim.advance(1, 0.0)
    assert sim.sample.contact[1] == 0.0
    assert sim.sample.touching


def test_the_plate_takes_the_force_the_ship_feels():
    """Newton's third law: the plate's load is the whole ship's vertical force from it."""
    for width in (0.0, 1.0):
        sim = _stem_in_corner(0.8, **{'ship.contact_width': width})
        sim.advance(1, 0.0)
        s = sim.sample
        assert s.plate_load > 0
        assert s.plate_load == pytest.approx(28.0 * (s.contact[1] + s.friction[1]), rel=1e-12)


def test_strip_contact_spans_the_whole_breadth():
    sim = _stem_in_corner(0.8, **{'ship.contact_width': 0.0})
    sim.advance(1, 0.0)
    assert sim.sample.contact_width == 28.0


def test_waterline_contact_carries_sigma_c_times_the_planform_area():
    """Each column over the breadth of the bow at the ice top: F_z = sigma_c * int b(s) ds.

    A parabolic waterline b(s) = B (2 s / L - s^2 / L^2), L = B / tan(30 deg),
    over the crushed corner of depth d: int_0^d b = B (d^2 / L - d^3 / (3 L^2)).
    """
    breadth, entrance = 28.0, 28.0 / math.tan(math.radians(30.0))
    for depth in (0.5, 1.0, 2.0):
        sim = _stem_in_corner(depth, **{'ship.contact_width': 1.0})
        sim.advance(1, 0.0)
        area = breadth * (depth ** 2 / entrance - depth ** 3 / (3 * entrance ** 2))
        assert breadth * sim.sample.contact[1] == pytest.approx(0.7e6 * area, rel=0.08), depth
        width = breadth * (2 * depth / entrance - (depth / entrance) ** 2)
        assert sim.sample.contact_width == pytest.approx(width, rel=0.05)


@pytest.mark.parametrize('flare_deg', [0.0, 30.0])
def test_flanks_make_the_horizontal_load_sigma_c_times_the_section_at_the_edge(flare_deg):
    """Divergence theorem: under a uniform sigma_c the horizontal load is sigma_c A_x.

    A_x is the bow's transverse section at the ice edge inside the ice: for a
    stem at theta crossed by d, top breadth b(d), depth d tan(theta), sides
    flared psi from the vertical: A_x = d tan(theta) b(d) - (d tan(theta))^2 tan(psi).
    The vertical load stays sigma_c times the planform, and the plate takes it.
    """
    breadth, entrance = 28.0, 28.0 / math.tan(math.radians(30.0))
    tan_t, tan_p = math.tan(math.radians(19.0)), math.tan(math.radians(flare_deg))
    for depth in (0.5, 1.0, 2.0):
        sim = _stem_in_corner(depth, **{'ship.contact_width': 1.0, 'ship.flank_crushing': 1.0,
                                        'ship.flare_angle_deg': flare_deg})
        sim.advance(1, 0.0)
        top = breadth * (2 * depth / entrance - (depth / entrance) ** 2)
        section = depth * tan_t * top - (depth * tan_t) ** 2 * tan_p
        assert -breadth * sim.sample.contact[0] == pytest.approx(0.7e6 * section, rel=0.05)
        planform = breadth * (depth ** 2 / entrance - depth ** 3 / (3 * entrance ** 2))
        assert breadth * sim.sample.contact[1] == pytest.approx(0.7e6 * planform, rel=0.08)
        vertical = breadth * (sim.sample.contact[1] + sim.sample.friction[1])
        assert sim.sample.plate_load == pytest.approx(vertical, rel=1e-9)


def test_flanks_carry_nothing_while_the_hull_backs_out():
    sim = _stem_in_corner(1.0, vx=-1.0, **{'ship.contact_width': 1.0,
                                          'ship.flank_crushing': 1.0})
    sim.advance(1, 0.0)
    assert sim.sample.contact[0] == 0.0 and sim.sample.friction[0] == 0.0


FLANKS = {'ship.contact_width': 1.0, 'ship.flank_crushing': 1.0,
          'ice.flexural_strength': 1e7}    # a plate that holds


def test_the_flanks_leave_a_channel_as_wide_as_the_waterline_they_crushed():
    """Each crossed column keeps the breadth b(d - x) of the bow's waterline over it."""
    breadth, entrance = 28.0, 28.0 / math.tan(math.radians(30.0))
    depth = 2.0
    sim = _stem_in_corner(depth, **FLANKS)
    sim.advance(1, 0.0)
    spacing = sim.model.column_spacing
    crossed = int(depth / spacing)
    behind = depth - (np.arange(crossed) + 0.5) * spacing
    expected = breadth * (2 * behind / entrance - (behind / entrance) ** 2)
    np.testing.assert_allclose(sim.data.channel[:crossed], expected, rtol=0.02)
    assert (sim.data.channel[crossed + 1:] == 0.0).all()


def test_flanks_within_the_channel_crush_nothing_the_stem_crushes_on():
    """A bow inside a channel already crushed carries only the stem's load (Eq. 3).

    Ice that the flanks crushed is gone, as the seat's is: the horizontal load
    falls from sigma_c A_x to tan(theta) times the vertical, and the vertical
    load (the waterline's planform) is unchanged.
    """
    tan_t = math.tan(math.radians(19.0))
    fresh = _stem_in_corner(1.0, **FLANKS)
    fresh.advance(1, 0.0)
    cut = _stem_in_corner(1.0, **FLANKS)
    cut.data.channel[:] = 28.0
    cut.advance(1, 0.0)
    assert -cut.sample.contact[0] == pytest.approx(tan_t * cut.sample.contact[1], rel=1e-9)
    assert cut.sample.contact[1] == pytest.approx(fresh.sample.contact[1], rel=1e-9)
    assert -fresh.sample.contact[0] > 1.5 * -cut.sample.contact[0]
    assert abs(cut.sample.friction[0]) < abs(fresh.sample.friction[0])


def test_a_crack_keeps_the_channel_beyond_it_and_the_new_ice_has_none():
    sim = _stem_in_corner(1.0, **FLANKS)
    spacing, n = sim.model.column_spacing, sim.data.channel.shape[0]
    sim.data.channel[:] = np.arange(n, dtype=float)
    shift = int(round(sim.data.plate[PLATE_BREAKING] / spacing))
    break_plate(sim.model, sim.data)
    np.testing.assert_array_equal(sim.data.channel[:n - shift], np.arange(shift, n))
    assert (sim.data.channel[n - shift:] == 0.0).all()
