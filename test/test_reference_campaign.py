"""Speed must not change the physics: the reference campaigns still come out the same."""

import json
import pathlib

import pytest

from ramming_sim.cli.campaign import summary
from ramming_sim.core.ram import run_campaign
from ramming_sim.params import Scenario

REFERENCE = json.loads((pathlib.Path(__file__).parent / 'data' /
                        'reference_campaign.json').read_text())


@pytest.mark.slow
@pytest.mark.parametrize('reference', REFERENCE['campaigns'],
                         ids=lambda c: f"{c['thickness_m']}m")
def test_reference_campaign_is_reproduced(reference):
    scenario = Scenario().with_values({'ice.thickness': reference['thickness_m'],
                                       'ship.resistance_coefficient': 0.0})
    thrust = reference['thrust_kN_per_m']
    result = summary(scenario, thrust, run_campaign(scenario, thrust * 1e3,
                                                    len(reference['rams'])))
    for now, then in zip(result['rams'], reference['rams']):
        assert (now['floes_broken'] > 0) == (then['floes_broken'] > 0), now['index']
        assert now['arrival_point_m'] == pytest.approx(then['arrival_point_m'], rel=5e-3)
        assert now['max_pitch_deg'] == pytest.approx(then['max_pitch_deg'], rel=5e-3)
