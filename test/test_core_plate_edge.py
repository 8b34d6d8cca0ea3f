"""The floating plate's elastic edge: its compliance against the classical solutions.

Hetenyi's semi-infinite beam (the zero wavenumber, and a finite-difference
beam), Westergaard's edge deflection of a plate under a point load, the strip
for a wide load; the stiffness the flexure stage uses interpolates the table
and joins the strip beyond it.
"""

import math

import numpy as np
import pytest
from test_core_ice import _beam_edge_moment

from ramming_sim.core.ice import CHARACTERISTIC_PER_BREAKING
from ramming_sim.core.plate_edge import (
    COMPLIANCE_STEP,
    WIDEST,
    compliance_table,
    edge_compliance,
    edge_stiffness,
    line_load_compliance,
)

K = 1010.0 * 9.8        # N/m^3, the foundation rho_w g


def test_a_uniform_line_load_sinks_the_edge_as_hetenyis_beam():
    """C(0) = sqrt(2): w0 = sqrt(2) Q / (k l_c) = 2 Q lambda / k, as a finite-difference beam."""
    _, _, deflection = _beam_edge_moment()      # in Q lambda / k
    assert line_load_compliance(0.0) == pytest.approx(math.sqrt(2.0), rel=1e-12)
    assert deflection / math.sqrt(2.0) == pytest.approx(line_load_compliance(0.0), rel=2e-3)


def test_a_point_load_sinks_the_edge_as_westergaard_found():
    """0.408 P / (k l^2) for Poisson's ratio 0; about 0.408 (1 + 0.4 nu) for others."""
    assert edge_compliance([0.0])[0] == pytest.approx(0.408, abs=5e-4)
    for nu in (0.15, 0.3):
        assert edge_compliance([0.0], nu)[0] == pytest.approx(0.408 * (1.0 + 0.4 * nu),
                                                              rel=0.015)


def test_a_wide_load_tends_to_the_strip_and_wider_loads_sink_it_less():
    ratios = np.array([0.0, 0.5, 1.0, 2.0, 4.0, 10.0, 40.0])
    c = edge_compliance(ratios)
    assert np.all(np.diff(c) < 0.0)
    strip = math.sqrt(2.0) / ratios[1:]
    assert np.all(np.diff(c[1:] / strip) > 0.0) and c[-1] / strip[-1] == pytest.approx(1.0,
                                                                                       abs=0.03)
    assert np.all(c[1:] < strip)        # the plate spreads the load beyond its width


def test_edge_stiffness_interpolates_the_table_and_joins_the_strip():
    table = compliance_table()
    lc = 20.0
    breaking = lc / CHARACTERISTIC_PER_BREAKING
    for node in (0, 7, len(table) - 2):
        width = node * COMPLIANCE_STEP * lc
        assert edge_stiffness(breaking, width, 1010.0, 9.8, table) == pytest.approx(
            K * lc ** 2 / table[node], rel=1e-12)
    between = edge_stiffness(breaking, 7.5 * COMPLIANCE_STEP * lc, 1010.0, 9.8, table)
    assert between == pytest.approx(K * lc ** 2 / (0.5 * (table[7] + table[8])), rel=1e-12)
    end = WIDEST * lc
    left = edge_stiffness(breaking, end * (1 - 1e-12), 1010.0, 9.8, table)
    right = edge_stiffness(breaking, end * (1 + 1e-12), 1010.0, 9.8, table)
    assert left == pytest.approx(right, rel=1e-9)
    wide = 1e5 * lc
    assert edge_stiffness(breaking, wide, 1010.0, 9.8, table) == pytest.approx(
        K * lc * wide / math.sqrt(2.0), rel=1e-4)
    # a point load: 2.45 times the strip reading's rho_w g l_c^2 (width plus 1.417 l_c)
    assert edge_stiffness(breaking, 0.0, 1010.0, 9.8, table) / (K * lc ** 2) == pytest.approx(
        1.0 / 0.408, rel=2e-3)
