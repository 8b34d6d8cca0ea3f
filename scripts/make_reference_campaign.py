"""Regenerate test/data/reference_campaign.json: a deliberate act after a physics change.

The reference campaigns are the default model's results for two of the paper's
cases. test/test_reference_campaign.py holds the first ram of each exactly and
the later rams by their means, so a change of arithmetic that moves a chaotic
later ram does not fail it, while a change of physics does. Run this only when
the physics changed on purpose, and say why in ``--why`` (it is stored).

    .venv/bin/python scripts/make_reference_campaign.py --why "..."
"""

import argparse
import json
import pathlib

from ramming_sim.core.ram import campaign_summary, run_campaign
from ramming_sim.params import Scenario

CASES = ((3.5, 35.0), (4.5, 40.0))
RAMS = 5
PATH = pathlib.Path(__file__).resolve().parent.parent / 'test' / 'data' / 'reference_campaign.json'


def reference_values(thickness):
    """Overrides of a reference campaign: the default model, no open-water resistance."""
    return {'ice.thickness': thickness, 'ship.resistance_coefficient': 0.0}


def reference_campaign(thickness, thrust):
    """One reference campaign as its JSON object, with the overrides it was run with."""
    values = reference_values(thickness)
    scenario = Scenario().with_values(values)
    return {'scenario': values,
            **campaign_summary(scenario, thrust, run_campaign(scenario, thrust * 1e3, RAMS))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--why', required=True, help='the physics change behind this')
    args = parser.parse_args()
    campaigns = [reference_campaign(h, thrust) for h, thrust in CASES]
    PATH.write_text(json.dumps({'why': args.why,
                                'command': 'ramming-sim campaign --thickness H --thrust T '
                                           f'--rams {RAMS} --json',
                                'campaigns': campaigns}, indent=1) + '\n')
    print(f'wrote {PATH}')


if __name__ == '__main__':
    main()
