"""Scenario parameters: validation names the field and range; the scenario file is the default."""

import pytest

from ramming_sim.models import DEFAULT_MODEL, PRESETS, preset
from ramming_sim.params import ParameterError, Scenario, limit_of, names
from ramming_sim.scenario_file import DEFAULT_FILE, load_scenario, read_parameters


def test_scenario_file_holds_every_physics_parameter_at_its_default():
    """Every parameter but the model preset's, which the file leaves to ``model``."""
    flat = read_parameters(DEFAULT_FILE)
    assert set(names()) - set(preset(DEFAULT_MODEL)) <= set(flat)
    assert not set(preset(DEFAULT_MODEL)) & set(flat)
    from_file = load_scenario(DEFAULT_FILE, allowed_extra=set(flat) - set(names()))
    assert from_file.with_values({'ship.resistance_coefficient': 0.0,
                                  'ice.thickness': 4.5}) == Scenario()


@pytest.mark.parametrize('name, value', [('ice.thickness', 0.0), ('ice.friction', 1.01),
                                         ('ice.restitution', -0.1), ('sim.dt', 0.0),
                                         ('water.gravity', -9.8), ('ship.breadth', 'wide')])
def test_out_of_range_values_are_refused_with_field_and_range(name, value):
    with pytest.raises(ParameterError) as error:
        Scenario().with_values({name: value})
    assert name in str(error.value)
    if not isinstance(value, str):
        assert limit_of(name).text() in str(error.value)


@pytest.mark.parametrize('name, value', [('sim.max_floes', 24.5), ('ice.thickness_seed', 0.5)])
def test_a_count_or_a_seed_must_be_a_whole_number(name, value):
    """They are doubles (ROS parameters) that the core truncates: 24.9 floes would be 24."""
    with pytest.raises(ParameterError, match=f'{name} = {value} must be a whole number'):
        Scenario().with_values({name: value})
    assert Scenario().with_values({name: 7.0}).flat()[name] == 7.0


def test_integer_accepted_where_a_double_is_declared():
    assert Scenario().with_values({'ice.thickness': 4}).ice.thickness == 4.0


def test_ice_must_be_lighter_than_water():
    with pytest.raises(ParameterError, match='ice.density'):
        Scenario().with_values({'ice.density': 1020.0})


@pytest.mark.parametrize('values, named', [
    ({'ship.depth': 9.0}, 'ship.depth = 9 m must exceed ship.design_draft'),
    ({'ship.stem_knuckle_height': 7.0}, 'ship.stem_knuckle_height = 7 m must be below the deck'),
    ({'ship.stern_run_length': 100.0}, 'ship.stern_run_length = 100 m must be shorter'),
    ({'ship.length_waterline': 40.0, 'ship.stem_angle_deg': 10.0}, 'no flat keel'),
    ({'ship.depth': 11.0, 'ship.stem_knuckle_height': 1.0, 'ice.thickness': 20.0},
     'ice.thickness = 20 m .* reach above the deck'),
    ({'ship.depth': 12.0, 'ship.stem_knuckle_height': 1.0, 'ice.snow_thickness': 3.0},
     'ice.snow_thickness = 3 m reach above the deck'),
])
def test_a_hull_that_is_no_hull_is_refused_naming_its_fields(values, named):
    """Values each in range that together draw no hull, or ice above the deck.

    The core would divide by a segment of no length, or place the ship at an
    infinite x: the parameters refuse them instead, with the fields named.
    """
    with pytest.raises(ParameterError, match=named):
        Scenario().with_values(values)


def test_a_knuckle_just_below_the_deck_still_draws_the_hull():
    from ramming_sim.core import Simulator
    sim = Simulator(Scenario().with_values({'ship.stem_knuckle_height': 6.7}))
    assert sim.advance(20, 0.0) == [] and sim.ship_pose[0] < 0.0


def test_model_preset_from_flag_or_file_and_explicit_values_win(tmp_path):
    node_settings = set(read_parameters(DEFAULT_FILE)) - set(names())
    for name, values in PRESETS.items():
        scenario = load_scenario(DEFAULT_FILE, allowed_extra=node_settings, model=name)
        assert all(scenario.flat()[k] == v for k, v in values.items())
    path = tmp_path / 'scenario.yaml'
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    model: paper\n'
                    '    ice:\n      capacity_rate: 0.5\n')
    assert load_scenario(str(path)).ice.capacity_rate == 0.5
    assert load_scenario(str(path), {'ice.capacity_rate': 2.0}).ice.capacity_rate == 2.0
    with pytest.raises(ParameterError, match="model = 'nope'.*known: paper"):
        load_scenario(DEFAULT_FILE, allowed_extra=node_settings, model='nope')
