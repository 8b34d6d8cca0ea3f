"""Ice-edge crushing (Eqs. 1-3) at the 19 deg stem, against the hand calculation."""

import math

import pytest

from ramming_sim.core import Simulator
from ramming_sim.params import Scenario


def _stem_in_corner(depth, vx=1.0):
    """A level ship whose stem has crossed the ice corner by ``depth`` (m), moving ahead."""
    sim = Simulator(Scenario().with_values({'ice.thickness': 3.0}))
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
    sim = _stem_in_corner(0.6)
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
