"""How ram outcomes depend on ``ship.bow_loaded_width`` (the model card's sensitivity table).

For each width and ice thickness (thrust 35, 35, 40, 40, 45 kN/m for 3.0 ... 5.0 m, as
the paper's scenarios), a 3-ram campaign with a 60 s ram limit; prints a Markdown table
of floes broken per ram, average penetration (rams 2-3) and average max pitch.

    .venv/bin/python scripts/loaded_width_study.py 2 3 4 6 10 28
"""

import sys

from ramming_sim.core.ram import run_campaign
from ramming_sim.params import Scenario

CASES = [(3.0, 35e3), (3.5, 35e3), (4.0, 40e3), (4.5, 40e3), (5.0, 45e3)]


def main(widths):
    print('| width w [m] | h [m] | floes broken per ram | timed out | '
          'avg penetration [m] | avg max pitch [deg] |')
    print('|---|---|---|---|---|---|')
    for width in widths:
        for thickness, thrust in CASES:
            scenario = Scenario().with_values({'ice.thickness': thickness,
                                               'ship.bow_loaded_width': width,
                                               'sim.ram_time_limit': 60.0})
            rams = run_campaign(scenario, thrust, 3).rams
            penetration = sum(r.penetration for r in rams[1:]) / (len(rams) - 1)
            pitch = sum(r.max_pitch_deg for r in rams) / len(rams)
            broken = ', '.join(str(r.floes_broken) for r in rams)
            timed_out = sum(r.timed_out for r in rams)
            print(f'| {width:g} | {thickness:g} | {broken} | {timed_out} | '
                  f'{penetration:.1f} | {pitch:.2f} |', flush=True)


if __name__ == '__main__':
    main([float(w) for w in sys.argv[1:]] or [2.0, 3.0, 4.0, 6.0, 10.0, 28.0])
