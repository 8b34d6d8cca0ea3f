"""Floes: hydrostatic freeboard and quadratic drag (Eq. 7) against analytic values."""

from core_helpers import open_water_simulator
import numpy as np
import pytest

from ramming_sim.core import Simulator, freeboard

LENGTH, THICKNESS = 20.0, 4.0


def _floe(sim, z, vx=0.0):
    sim.add_floe(sim.bow_x + 60.0, z, LENGTH, THICKNESS)
    sim.data.v[1, 0] = vx
    return sim.floes()[0]


def _tops(sim, seconds):
    tops = []
    for _ in range(int(seconds / 0.01)):
        sim.advance(20, 0.0)
        tops.append(sim.floes()[0].z + 0.5 * THICKNESS)
    return np.array(tops)


def test_floe_released_off_equilibrium_settles_at_its_freeboard():
    """Drag (Eq. 7) damps the heave; the floe oscillates about, then rests at, its freeboard."""
    sim = open_water_simulator()
    _floe(sim, 1.0)
    early = _tops(sim, 20.0)
    _tops(sim, 100.0)
    late = _tops(sim, 20.0)
    expected = freeboard(THICKNESS, 916.0, 1010.0)
    assert np.ptp(late) < 0.5 * np.ptp(early)
    assert late.mean() == pytest.approx(expected, abs=0.01)
    assert abs(sim.floes()[0].angle) < 1e-3


def test_drag_alone_decelerates_as_the_quadratic_law_says():
    sim = open_water_simulator()
    z_eq = freeboard(THICKNESS, 916.0, 1010.0) - 0.5 * THICKNESS
    v0 = 2.0
    _floe(sim, z_eq, vx=v0)
    seconds = 10.0
    sim.advance(int(seconds / sim.model.dt), 0.0)
    mass = 916.0 * LENGTH * THICKNESS
    immersed_height = THICKNESS * 916.0 / 1010.0
    k = 0.5 * 0.5 * 1010.0 * immersed_height
    expected = v0 / (1.0 + k * v0 * seconds / mass)
    assert sim.floes()[0].vx == pytest.approx(expected, rel=0.01)


def test_floe_ids_go_on_across_a_reset_and_into_a_simulator_that_replaces_it():
    """A viewer keys markers on floe ids: none may come again after ``~/reset``.

    The sim node resets its simulator, or replaces it with one built from
    changed parameters, which starts counting where the old one stopped.
    """
    def born(sim):
        sim.add_floe(sim.bow_x + 60.0, 0.0, LENGTH, THICKNESS)
        return sim.floes()[-1].id

    sim = open_water_simulator()
    assert [born(sim), born(sim)] == [1, 2]
    sim.reset()
    assert sim.floes() == [] and born(sim) == 3
    replaced = Simulator(sim.scenario.with_values({'ice.thickness': 3.0}), None,
                         sim.next_floe_id)
    assert born(replaced) == 4
