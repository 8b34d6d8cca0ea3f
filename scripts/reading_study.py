"""The paper's open readings, side by side (the model card's study tables).

For each reading (a set of parameter values): the first ram's event times in the
paper's 4.5 m case (40 kN/m, 5.0 m/s; first contact, failure, floe on the hull, new
edge, its failure, floes broken), then a
campaign per ice thickness of the paper's protocol (thrust 35, 35, 40, 40, 45 kN/m
for 3.0 ... 5.0 m) with floes broken per ram, rams timed out, average penetration
(rams 2..n) and average max pitch, as Markdown tables.

    .venv/bin/python scripts/reading_study.py [--rams 3] [--time-limit 60]
"""

import argparse

from ramming_sim.core.ram import run_campaign
from ramming_sim.params import Scenario

CASES = [(3.0, 35e3), (3.5, 35e3), (4.0, 40e3), (4.5, 40e3), (5.0, 45e3)]
#: reading name -> parameter values
READINGS = {
    'strip, static': {'ship.contact_width': 0.0, 'ice.capacity_rate': 0.0},
    'strip, rate': {'ship.contact_width': 0.0, 'ice.capacity_rate': 1.5},
    'waterline, static': {'ship.contact_width': 1.0, 'ice.capacity_rate': 0.0},
    'waterline, rate': {'ship.contact_width': 1.0, 'ice.capacity_rate': 1.5},
    'strip, rate, floes removed': {'ship.contact_width': 0.0, 'ice.capacity_rate': 1.5,
                                   'sim.floe_retire_distance': 2.0},
}


def events_row(ram):
    """First contact, first failure, first floe on the hull, the new edge, its failure (s)."""
    def first(kind, after=-1.0):
        return next((e.t_s for e in ram.events if e.kind == kind and e.t_s > after), None)
    contact = first('first_contact')
    failure = first('bending_failure')
    floe = first('floe_hull_contact')
    edge = first('plate_contact')
    second = None if edge is None else first('bending_failure', edge)
    cells = [contact, failure, floe, edge, second]
    return ' | '.join('-' if t is None else f'{t:.2f}' for t in cells) + f' | {ram.floes_broken}'


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--rams', type=int, default=3)
    parser.add_argument('--time-limit', type=float, default=60.0)
    args = parser.parse_args()
    limit = {'sim.ram_time_limit': args.time_limit, 'ship.resistance_coefficient': 0.0}
    print('| reading | first contact [s] | failure [s] | floe on hull [s] | new edge [s] | '
          'its failure [s] | floes in the ram |')
    print('|---|---|---|---|---|---|---|')
    for name, values in READINGS.items():
        scenario = Scenario().with_values({**values, **limit, 'ice.thickness': 4.5})
        ram = run_campaign(scenario, 40e3, 1).rams[0]
        print(f'| {name} | {events_row(ram)} |', flush=True)
    print()
    print('| reading | h [m] | floes broken per ram | timed out | avg penetration [m] | '
          'avg max pitch [deg] |')
    print('|---|---|---|---|---|---|')
    for name, values in READINGS.items():
        for thickness, thrust in CASES:
            scenario = Scenario().with_values({**values, **limit, 'ice.thickness': thickness})
            rams = run_campaign(scenario, thrust, args.rams).rams
            later = [r.penetration for r in rams[1:]]
            penetration = sum(later) / len(later) if later else float('nan')
            pitch = sum(r.max_pitch_deg for r in rams) / len(rams)
            broken = ', '.join(str(r.floes_broken) for r in rams)
            print(f'| {name} | {thickness:g} | {broken} | {sum(r.timed_out for r in rams)} | '
                  f'{penetration:.1f} | {pitch:.2f} |', flush=True)


if __name__ == '__main__':
    main()
