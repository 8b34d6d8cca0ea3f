"""The reference campaigns: the first ram exactly, the later rams by their means.

The model is chaotic where a ram breaks several floes: which later ram breaks
one floe more depends on the last bit of the arithmetic. So the first ram of
each reference campaign (deterministic up to its first failures) must come out
the same, event by event, and the later rams must agree in their mean
penetration and mean maximum pitch. A physics change regenerates the reference
on purpose (scripts/make_reference_campaign.py, with its reason).
"""

import json
import pathlib
import statistics

import pytest

from ramming_sim.core.ram import campaign_summary, run_campaign
from ramming_sim.params import Scenario

REFERENCE = json.loads((pathlib.Path(__file__).parent / 'data' /
                        'reference_campaign.json').read_text())


@pytest.fixture(scope='module', params=REFERENCE['campaigns'],
                ids=lambda c: f"{c['thickness_m']}m")
def pair(request):
    reference = request.param
    scenario = Scenario().with_values(reference['scenario'])
    thrust = reference['thrust_kN_per_m']
    now = campaign_summary(scenario, thrust,
                           run_campaign(scenario, thrust * 1e3, len(reference['rams'])))
    return now, reference


@pytest.mark.slow
def test_first_ram_is_reproduced_event_by_event(pair):
    now, then = pair[0]['rams'][0], pair[1]['rams'][0]
    assert now['floes_broken'] == then['floes_broken']
    assert now['timed_out'] == then['timed_out']
    assert now['arrival_point_m'] == pytest.approx(then['arrival_point_m'], abs=1e-3)
    assert now['max_pitch_deg'] == pytest.approx(then['max_pitch_deg'], abs=1e-3)
    assert [e['kind'] for e in now['events']] == [e['kind'] for e in then['events']]
    for a, b in zip(now['events'], then['events']):
        assert a['t_s'] == pytest.approx(b['t_s'], abs=0.011), a
        assert a['x_m'] == pytest.approx(b['x_m'], abs=0.05), a


@pytest.mark.slow
def test_later_rams_agree_in_the_mean(pair):
    now, then = pair[0]['rams'][1:], pair[1]['rams'][1:]
    for key, tolerance in (('penetration_m', 0.15), ('max_pitch_deg', 0.10)):
        mean_now = statistics.mean(r[key] for r in now)
        mean_then = statistics.mean(r[key] for r in then)
        assert mean_now == pytest.approx(mean_then, rel=tolerance), key
