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


def _beam_edge_moment(n=6001, length=12.0):
    """Largest |M| / (Q / lambda) of a semi-infinite beam on a Winkler foundation, end load Q.

    Also where it lies, and the end's deflection in units of Q lambda / k (its size).

    Finite differences of EI w'''' + k w = 0 with lambda = 1 (EI = 1, k = 4), a free
    end loaded by a unit shear force (M = 0, V = 1), the far end clamped at rest.
    """
    import numpy as np
    h = length / (n - 1)
    a = np.zeros((n, n))
    b = np.zeros(n)
    for i in range(n):
        row = np.zeros(n + 4)           # columns -2 .. n+1
        row[i:i + 5] += np.array([1.0, -4.0, 6.0, -4.0, 1.0]) / h ** 4
        row[i + 2] += 4.0
        a[i] = row[2:n + 2]
        # ghost points at the free end: w'' = 0 and w''' = -V / EI
        a[i, 0] += 2.0 * row[1] + 4.0 * row[0]
        a[i, 1] += -row[1] - 4.0 * row[0]
        a[i, 2] += row[0]
        b[i] -= row[0] * 2.0 * h ** 3
    w = np.linalg.solve(a, b)
    moment = -(w[2:] - 2.0 * w[1:-1] + w[:-2]) / h ** 2
    return np.max(np.abs(moment)), np.argmax(np.abs(moment)) * h + h, abs(w[0]) * 4.0


def test_line_capacity_is_that_of_the_beam_behind_eq_5():
    """Q_f: the end load whose largest moment (at the breaking length) is sigma_f h^2 / 6."""
    from ramming_sim.core.ice import EDGE_MOMENT, line_capacity
    moment, where, _ = _beam_edge_moment()
    assert moment == pytest.approx(EDGE_MOMENT, rel=2e-3)
    assert where == pytest.approx(math.pi / 4, abs=0.01)
    lc = characteristic_length(4.5, E, RHO_W, G)
    q = line_capacity(0.5e6, 4.5, lc)
    lam = 1.0 / (math.sqrt(2.0) * lc)
    assert 6.0 * EDGE_MOMENT * q / lam / 4.5 ** 2 == pytest.approx(0.5e6)
    assert q == pytest.approx(169.0e3, rel=1e-3)


def test_spread_capacity_joins_kashteljan_and_the_beam():
    """P (1 + b / b0): P for a point load, Q_f b for a load along a long edge."""
    from ramming_sim.core.ice import bearing_capacity, line_capacity, spread_width
    for h in (3.0, 4.5, 5.0):
        lc = characteristic_length(h, E, RHO_W, G)
        b0 = spread_width(h, E, RHO_W, G)
        p = bearing_force(0.5e6, h)
        assert b0 / lc == pytest.approx(1.417, abs=1e-3)
        assert bearing_capacity(p, b0, 0.0) == pytest.approx(p)
        wide = 1e4 * lc
        assert bearing_capacity(p, b0, wide) / wide == pytest.approx(
            line_capacity(0.5e6, h, lc), rel=2e-4)
        assert bearing_capacity(p, b0, 28.0, 1.0, 1.5) == pytest.approx(
            2.5 * bearing_capacity(p, b0, 28.0))


def test_parabolic_waterline_and_its_slope():
    from ramming_sim.core.ice import waterline_breadth, waterline_slope
    entrance = 28.0 / math.tan(math.radians(30.0))
    assert waterline_breadth(0.0, 28.0, entrance) == 0.0
    assert waterline_breadth(entrance, 28.0, entrance) == 28.0
    assert waterline_breadth(2 * entrance, 28.0, entrance) == 28.0
    ds = 1e-6
    slope = waterline_breadth(ds, 28.0, entrance) / ds / 2.0
    assert slope == pytest.approx(math.tan(math.radians(30.0)), rel=1e-4)
    for s in (1.0, 20.0, 40.0):
        numeric = (waterline_breadth(s + ds, 28.0, entrance)
                   - waterline_breadth(s - ds, 28.0, entrance)) / (2 * ds)
        assert waterline_slope(s, 28.0, entrance) == pytest.approx(numeric, rel=1e-5)
    assert waterline_slope(entrance + 1.0, 28.0, entrance) == 0.0


def test_wedge_capacity_of_the_straight_edge_ignores_the_width():
    """Su et al. (2010): C_f (theta / pi)^2 sigma_f h^2 with theta = pi, any contact width."""
    from ramming_sim.core.ice import bearing_capacity, edge_capacity, spread_width
    from ramming_sim.params import IceParams, WaterParams
    water = WaterParams()
    for h in (3.0, 4.5):
        wedge, spread = edge_capacity(IceParams(thickness=h, edge_capacity_coefficient=3.1),
                                      water)
        assert wedge == pytest.approx(3.1 * 0.5e6 * h ** 2)
        assert bearing_capacity(wedge, spread, 0.0) == bearing_capacity(wedge, spread, 28.0)
        assert wedge / bearing_force(0.5e6, h) == pytest.approx(3.1 / 0.518)
        assert edge_capacity(IceParams(thickness=h), water) == pytest.approx(
            (bearing_force(0.5e6, h), spread_width(h, E, RHO_W, G)))


def test_edge_response_time_by_hand():
    """tau = sqrt((rho_i h / rho_w + l_c / pi) / g): 4.73 m ice, l_c = 22.73 m."""
    from ramming_sim.core.ice import edge_response_time
    lc = characteristic_length(4.73, E, RHO_W, G)
    assert lc == pytest.approx(22.73, abs=0.01)
    tau = edge_response_time(breaking_length(4.73, E, RHO_W, G), 4.73, 916.0, RHO_W, G)
    assert tau == pytest.approx(math.sqrt((916.0 * 4.73 / 1010.0 + 22.73 / math.pi) / 9.8),
                                rel=1e-3)
    assert tau == pytest.approx(1.086, abs=0.005)


def test_flexure_stage_lowers_the_plate_as_a_first_order_lag():
    """Under a held load W the edge sinks W / k (1 - (1 - dt / tau)^n), top and seat alike."""
    import numpy as np

    from ramming_sim.core.ice import edge_response_time
    from ramming_sim.core.model import (
        OUT_CONTACT_WIDTH,
        OUT_PLATE_LOAD,
        PLATE_BOTTOM,
        PLATE_BREAKING,
        PLATE_DEFLECTION,
        PLATE_THICKNESS,
        PLATE_TOP,
        build_model,
        new_data,
    )
    from ramming_sim.core.plate_edge import edge_stiffness
    from ramming_sim.core.step import _flexure
    from ramming_sim.params import Scenario
    scenario = Scenario().with_values({'ice.plate_flexure': 1.0, 'ice.thickness': 4.73})
    model, _ = build_model(scenario)
    data = new_data(scenario, model)
    plate, columns = data.plate, data.columns
    top, bottom, seat = plate[PLATE_TOP], plate[PLATE_BOTTOM], columns.copy()
    data.out[OUT_PLATE_LOAD], data.out[OUT_CONTACT_WIDTH] = 20e6, 8.0
    for _ in range(2000):
        _flexure(model, data.out, plate, columns)
    k = edge_stiffness(plate[PLATE_BREAKING], 8.0, RHO_W, G, model.edge_compliance)
    tau = edge_response_time(plate[PLATE_BREAKING], plate[PLATE_THICKNESS], 916.0, RHO_W, G)
    sunk = 20e6 / k * (1.0 - (1.0 - model.dt / tau) ** 2000)
    assert plate[PLATE_DEFLECTION] == pytest.approx(sunk, rel=1e-9)
    assert top - plate[PLATE_TOP] == pytest.approx(sunk, rel=1e-9)
    assert bottom - plate[PLATE_BOTTOM] == pytest.approx(sunk, rel=1e-9)
    assert np.allclose(seat - columns, sunk)
    rigid = Scenario().with_values({'ice.thickness': 4.73})
    model, _ = build_model(rigid)
    data = new_data(rigid, model)
    data.out[OUT_PLATE_LOAD] = 20e6
    _flexure(model, data.out, data.plate, data.columns)
    assert data.plate[PLATE_DEFLECTION] == 0.0


def test_the_crack_is_at_the_breaking_length_or_the_wedges_cusp():
    """Eq. 5's (pi/4) sqrt(2) l_c, or Su et al.'s cusp 0.3 l_c (1 - 0.14 |v_n|), held at half."""
    from ramming_sim.core.ice import crack_distance
    lc = characteristic_length(4.5, E, RHO_W, G)
    breaking = breaking_length(4.5, E, RHO_W, G)
    assert crack_distance(breaking, 0.0, -0.14, 1.0) == breaking
    for speed, factor in ((0.0, 1.0), (1.0, 0.86), (-2.0, 0.72), (5.0, 0.5)):
        assert crack_distance(breaking, 0.3, -0.14, speed) == pytest.approx(0.3 * lc * factor)


def test_an_extended_ram_sheds_cusps_the_paper_ram_breaking_lengths():
    """Every floe of an extended ram is a cusp of 0.5-1 times 0.3 l_c; the paper's Eq. 5."""
    from ramming_sim.core.simulator import Simulator
    from ramming_sim.models import preset
    from ramming_sim.params import Scenario
    lengths = {}
    for model in ('extended', 'paper'):
        sim = Simulator(Scenario().with_values({**preset(model), 'ice.thickness': 3.0}))
        events = []
        while sim.time < 60.0 and len(events) < 3:
            events += sim.advance(200, 40e3)
        lengths[model] = [e.floe_length for e in events]
    lc = characteristic_length(3.0, E, RHO_W, G)
    assert len(lengths['extended']) >= 2 and len(lengths['paper']) >= 2
    assert all(0.5 * 0.3 * lc - 1e-9 <= x <= 0.3 * lc + 1e-9 for x in lengths['extended'])
    assert lengths['paper'] == pytest.approx([breaking_length(3.0, E, RHO_W, G)]
                                             * len(lengths['paper']))
