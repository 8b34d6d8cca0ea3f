"""Plate-ice formulas (Eqs. 4, 5) against values worked out by hand."""

import math

import pytest

from ramming_sim.core import bearing_force, breaking_length, characteristic_length, freeboard

E, RHO_W, G = 300e6, 1010.0, 9.8

# h, l_c, breaking length, P: l_c = (E h^3 / (12 * 1010 * 9.8))^(1/4) with 12 rho_w g = 118776
HAND = [
    (1.0, 7.0893, 7.8743, 0.259e6),      # (2525.8)^(1/4)
    (3.0, 16.160, 17.949, 2.331e6),      # (68195.9)^(1/4)
    (4.5, 21.903, 24.328, 5.24475e6),    # (230160.5)^(1/4)
]


@pytest.mark.parametrize('h, lc, x, p', HAND)
def test_characteristic_and_breaking_length_and_bearing_force(h, lc, x, p):
    assert characteristic_length(h, E, RHO_W, G) == pytest.approx(lc, rel=2e-4)
    assert breaking_length(h, E, RHO_W, G) == pytest.approx(x, rel=2e-4)
    assert bearing_force(0.5e6, h) == pytest.approx(p, rel=1e-9)


def test_breaking_length_is_pi_over_four_root_two_lc():
    lc = characteristic_length(2.0, E, RHO_W, G)
    assert breaking_length(2.0, E, RHO_W, G) / lc == pytest.approx(math.pi / 4 * math.sqrt(2))


def test_freeboard_of_floating_plate():
    assert freeboard(4.5, 916.0, 1010.0) == pytest.approx(4.5 * 94.0 / 1010.0)
