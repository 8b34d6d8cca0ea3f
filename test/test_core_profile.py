"""Ice that varies along the track: the random variation's statistics, profiles, plates."""

import math

import numpy as np
import pytest

from ramming_sim.core import Simulator, breaking_length
from ramming_sim.core.profile import ThicknessProfile, ThicknessVariation, varied_thickness
from ramming_sim.logs.thickness_profile import ProfileFormatError, read_thickness_profile
from ramming_sim.params import Scenario


def test_variation_has_its_sd_and_exponential_correlation():
    """An Ornstein-Uhlenbeck record: mean 0, SD sd, correlation exp(-1) at one length."""
    sd, length = 0.4, 50.0
    variation = ThicknessVariation(sd, length, seed=7)
    step = length / 10.0
    x = np.arange(0.0, 2.0e5, step)
    d = np.array([variation.at(v) for v in x])
    assert abs(d.mean()) < 0.1 * sd     # 4000 correlation lengths: SE about sd / 45
    assert d.std() == pytest.approx(sd, rel=0.05)
    lag = 10                                    # samples per correlation length
    rho = np.corrcoef(d[:-lag], d[lag:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.03)
    assert np.corrcoef(d[:-3 * lag], d[3 * lag:])[0, 1] == pytest.approx(math.exp(-3.0),
                                                                         abs=0.03)


def test_variation_is_the_same_for_a_seed_whatever_the_order_of_queries():
    a, b = ThicknessVariation(0.5, 30.0, seed=3), ThicknessVariation(0.5, 30.0, seed=3)
    far = a.at(12000.0)
    assert [b.at(x) for x in (5.0, 12000.0)][1] == far
    assert ThicknessVariation(0.5, 30.0, seed=4).at(12000.0) != far
    assert varied_thickness(3.0, a, 5.0) == pytest.approx(3.0 + a.at(5.0))
    assert varied_thickness(1.0, ThicknessVariation(50.0, 30.0, seed=1), 0.0) >= 0.1


def test_profile_interpolates_and_refuses_bad_points():
    profile = ThicknessProfile([0.0, 10.0, 20.0], [3.0, 5.0, 4.0])
    assert profile.at(5.0) == 4.0 and profile.at(-3.0) == 3.0 and profile.at(99.0) == 4.0
    assert profile.flat() == [0.0, 3.0, 10.0, 5.0, 20.0, 4.0]
    again = ThicknessProfile.from_flat(profile.flat())
    assert again.x.tolist() == profile.x.tolist() and again.h.tolist() == profile.h.tolist()
    for x, h in (([0.0, 0.0], [3.0, 4.0]), ([0.0, 1.0], [3.0, 0.0]), ([0.0], [math.nan]),
                 ([], [])):
        with pytest.raises(ValueError):
            ThicknessProfile(x, h)


def test_each_new_plate_takes_the_thickness_at_its_edge():
    """After every crack the plate is the profile's ice at the crack: h, breaking length."""
    profile = ThicknessProfile([0.0, 20.0, 40.0, 400.0], [3.0, 3.0, 4.5, 4.5])
    sim = Simulator(Scenario(), profile)
    assert sim.plate_thickness == 3.0
    edges, events = [0.0], []
    while sim.time < 20.0 and len(events) < 4:
        for event in sim.advance(20, 0.0):
            events.append(event)
            edges.append(event.crack_x)
    assert len(events) >= 2
    for edge, event in zip(edges, events):
        h = profile.at(edge)
        assert event.floe_length == pytest.approx(breaking_length(h, 300e6, 1010.0, 9.8))
    assert sim.plate_thickness == pytest.approx(profile.at(edges[-1]))
    assert sim.data.plate[0] == pytest.approx(edges[-1])


def test_random_thickness_from_the_parameters_and_uniform_ice_unchanged():
    varied = Simulator(Scenario().with_values({'ice.thickness_sd': 0.5,
                                               'ice.thickness_seed': 2.0}))
    expected = varied_thickness(4.5, ThicknessVariation(0.5, 50.0, 2), 0.0)
    assert varied.plate_thickness == pytest.approx(expected)
    assert varied.model.stop_at_break == 1.0
    uniform = Simulator(Scenario())
    assert uniform.plate_thickness == 4.5 and uniform.model.stop_at_break == 0.0


def test_profile_csv_in_both_layouts(tmp_path):
    plain = tmp_path / 'profile.csv'
    plain.write_text('x [m],ice thickness [m]\n0,3.0\n50,4.0\n')
    assert read_thickness_profile(plain).at(25.0) == pytest.approx(3.5)
    monitoring = tmp_path / 'log.csv'
    monitoring.write_text(
        'time [s],position [m],speed over ground [kt],pitch [deg],roll [deg],thrust [kN],'
        'ice thickness [m]\n'
        '0.0,100.0,5.0,0.0,0.0,1000,0.0\n'       # open water: dropped
        '1.0,102.0,5.0,0.0,0.0,1000,3.0\n'
        '2.0,104.0,5.0,0.0,0.0,1000,3.5\n'
        '3.0,103.0,5.0,0.0,0.0,1000,9.0\n'       # backing: ice already read
        '4.0,106.0,5.0,0.0,0.0,1000,4.0\n')
    profile = read_thickness_profile(monitoring)
    assert profile.x.tolist() == [0.0, 2.0, 4.0] and profile.h.tolist() == [3.0, 3.5, 4.0]
    # the EM sensor reads snow + ice: the plate under 0.5 m of snow is the rest
    assert read_thickness_profile(monitoring, snow=0.5).h.tolist() == [2.5, 3.0, 3.5]
    assert read_thickness_profile(plain, snow=0.5).at(25.0) == pytest.approx(3.5)
    with pytest.raises(ProfileFormatError, match=r'an EM reading of 3 m \(snow \+ ice\) is not '
                                                 r'above the snow, ice.snow_thickness = 3 m'):
        read_thickness_profile(monitoring, snow=3.0)
    bad = tmp_path / 'bad.csv'
    bad.write_text('x [m],thickness\n0,3\n')
    with pytest.raises(ProfileFormatError, match='header'):
        read_thickness_profile(bad)


def test_set_ice_lays_the_plates_own_ice_beyond_the_next_crack_and_keeps_the_models():
    """The sim node applies ``ice.*`` at run time through :meth:`Simulator.set_ice`.

    The plate's own parameters (thickness, strength, modulus) go into the ice
    beyond the next crack; the model's constants (crushing strength, friction,
    density: what the plate being crushed and the floes afloat are made of)
    keep the simulator's values until a new simulator is built (``~/reset``).
    """
    from dataclasses import replace

    from ramming_sim.core import freeboard
    from ramming_sim.core.model import PLATE_BEARING, PLATE_THICKNESS, PLATE_TOP
    sim = Simulator(Scenario())
    before = (sim.model.compressive_strength, sim.model.hull_friction, sim.model.ice_density)
    plate = sim.data.plate.copy()
    thicker = replace(sim.scenario.ice, thickness=5.5, flexural_strength=0.6e6,
                      compressive_strength=7.0e6, friction=0.5, density=900.0)
    sim.set_ice(thicker)
    assert sim.data.next_plate[PLATE_THICKNESS] == 5.5
    # it floats as ice of the model's density, of which its floes will be made
    assert sim.data.next_plate[PLATE_TOP] == freeboard(5.5, 916.0, 1010.0, 0.0)
    assert sim.data.next_plate[PLATE_BEARING] > plate[PLATE_BEARING] * (5.5 / 4.5) ** 2
    np.testing.assert_array_equal(sim.data.plate, plate)
    assert (sim.model.compressive_strength, sim.model.hull_friction,
            sim.model.ice_density) == before
    rebuilt = Simulator(replace(sim.scenario, ice=thicker))
    assert rebuilt.model.compressive_strength == 7.0e6 and rebuilt.model.hull_friction == 0.5
