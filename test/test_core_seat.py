"""The crushed seat's window: it rolls on over ice crushed through, and a crack re-bases it."""

from core_helpers import SOFT_UNBREAKABLE
import numpy as np
import pytest

from ramming_sim.core import Simulator
from ramming_sim.core.births import break_plate
from ramming_sim.core.model import (
    PLATE_BOTTOM,
    PLATE_BREAKING,
    PLATE_EDGE,
    PLATE_TOP,
    PLATE_WINDOW_OFFSET,
)
from ramming_sim.core.ram import campaign_steps, run_campaign
from ramming_sim.core.seat import ROLL_AT, roll_window
from ramming_sim.params import Scenario


def _sim(window):
    return Simulator(Scenario().with_values({**SOFT_UNBREAKABLE, 'sim.plate_window': window}))


def test_a_bow_crushing_past_the_window_meets_the_ice_as_a_long_window_does():
    short, long = (Scenario().with_values({**SOFT_UNBREAKABLE, 'sim.plate_window': w})
                   for w in (30.0, 400.0))
    rolled, unrolled = run_campaign(short, 44.3e3, 2), run_campaign(long, 44.3e3, 2)
    # the two rams crush far past the short window's 30 m, and stop against the plate
    assert rolled.rams[1].arrival_point > 60.0
    assert not any(r.timed_out for r in rolled.rams)
    assert sum(r.floes_broken for r in rolled.rams) == 0
    # every sample the same, to the bit: the rolled window holds every column where
    # the long one does
    assert np.array_equal(np.array(rolled.history), np.array(unrolled.history))
    assert [r.arrival_point for r in rolled.rams] == [r.arrival_point for r in unrolled.rams]
    # and the short window did roll: by more than its own length
    sim = _sim(30.0)
    for _ in campaign_steps(sim, 44.3e3, 2):
        pass
    assert sim.data.plate[PLATE_WINDOW_OFFSET] * sim.model.column_spacing > 30.0


def test_the_window_drops_only_ice_crushed_through_and_only_near_its_end():
    sim = _sim(20.0)
    d, s = sim.data, sim.model.column_spacing
    n = d.columns.shape[0]
    top, bottom = d.plate[PLATE_TOP], d.plate[PLATE_BOTTOM]
    d.columns[:4] = bottom                  # crushed through
    d.columns[4] = bottom + 0.5             # a crushed seat, ice left
    d.channel[:6] = 7.0
    edge = d.plate[PLATE_EDGE]
    before = d.columns.copy()
    roll_window(sim.model, d.plate, d.columns, d.channel, edge + (ROLL_AT * n - 1) * s)
    assert np.array_equal(d.columns, before) and d.plate[PLATE_WINDOW_OFFSET] == 0
    roll_window(sim.model, d.plate, d.columns, d.channel, edge + (ROLL_AT * n + 1) * s)
    assert d.plate[PLATE_WINDOW_OFFSET] == 4
    assert np.array_equal(d.columns[:n - 4], before[4:])
    assert np.all(d.columns[n - 4:] == top) and np.all(d.channel[n - 4:] == 0.0)
    assert np.array_equal(d.channel[:2], [7.0, 7.0]) and d.channel[2] == 0.0
    # the EM reading: nothing where the bow crushed through, the seat at its column
    assert sim.ice_thickness_at(edge + 3.5 * s) == 0.0
    assert sim.ice_thickness_at(edge + 4.5 * s) == pytest.approx(0.5)
    # nothing more to drop: the first column holds ice
    roll_window(sim.model, d.plate, d.columns, d.channel, edge + (ROLL_AT * n + 5) * s)
    assert d.plate[PLATE_WINDOW_OFFSET] == 4


@pytest.mark.parametrize('offset, shift, moved', [(2, 10, 8), (25, 10, 0)])
def test_a_crack_re_bases_the_window_on_the_new_edge(offset, shift, moved):
    sim = _sim(20.0)
    d, m, s = sim.data, sim.model, sim.model.column_spacing
    n = d.columns.shape[0]
    d.columns[:] = d.plate[PLATE_TOP] - 0.1 * np.arange(n) / n
    before = d.columns.copy()
    d.plate[PLATE_WINDOW_OFFSET] = offset
    d.plate[PLATE_BREAKING] = shift * s
    m = m._replace(cusp_coefficient=0.0)        # the crack at the breaking length, Eq. 5
    edge = d.plate[PLATE_EDGE]
    break_plate(m, d)
    assert d.plate[PLATE_EDGE] == pytest.approx(edge + shift * s)
    assert d.plate[PLATE_WINDOW_OFFSET] == max(offset - shift, 0)
    # every kept column is where it was, absolutely: edge + (offset + i) s
    assert np.allclose(d.columns[:n - moved], before[moved:], atol=1e-12)
