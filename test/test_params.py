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


def test_integer_accepted_where_a_double_is_declared():
    assert Scenario().with_values({'ice.thickness': 4}).ice.thickness == 4.0


def test_ice_must_be_lighter_than_water():
    with pytest.raises(ParameterError, match='ice.density'):
        Scenario().with_values({'ice.density': 1020.0})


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
