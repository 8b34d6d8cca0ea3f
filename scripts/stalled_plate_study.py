"""How far from breaking the plate is while a stopped ship waits at the end of a ram.

For ``validate``'s rams of one Table 3 band (the extended model, Table 3's
snow, the same draws as ``validate --model extended --bands LOW --samples N
--seed S``), the second ram of each is run sample by sample and, over its
last 10 s, the plate's load (the vertical force the ship feels from it) is
divided by its capacity (the wedge law times the rate factor, Eq. 4's
stage) where the bow bears on it: the median of that ratio says how much
weaker the plate would have to be for the stopped bow to break it. Prints
one row per ram (sorted by penetration) and the quartiles of the median
ratio. The figures are in docs/model.md, "Known limits".

    .venv/bin/python scripts/stalled_plate_study.py [--band 3.0] [--samples 40] [--seed 0]
"""

import argparse

import numpy as np

from ramming_sim.batch.validation import draw_protocol, measured_bands, protocol_base
from ramming_sim.core.model import OUT_CAPACITY, OUT_PLATE_LOAD
from ramming_sim.core.ram import SAMPLE, ram_steps, run_ram
from ramming_sim.core.simulator import Simulator
from ramming_sim.models import preset
from ramming_sim.params import Scenario

#: s at the end of a ram over which the load is compared with the capacity: the
#: stand-still that ends a pinned ram (sim.ram_stuck_duration)
TAIL = 10.0


def stalled_ratios(ram):
    """(penetration, floes broken, median and largest load/capacity over the last TAIL s)."""
    sim = Simulator(ram.scenario)
    thrust = ram.thrust_kn * 1e3
    first = run_ram(sim, thrust, 1, sim.plate_edge, [])
    samples = []
    steps = ram_steps(sim, thrust, 2, first.arrival_point, [])
    while True:
        try:
            kind, _ = next(steps)
        except StopIteration as stop:
            result = stop.value
            break
        if kind == SAMPLE:
            out = sim.data.out
            samples.append((sim.time, out[OUT_PLATE_LOAD], out[OUT_CAPACITY]))
    times, loads, capacities = np.array(samples).T
    # the capacity is taken where the bow bears on the plate (a few per cent of the tail
    # samples it does not)
    loaded = (times > times[-1] - TAIL) & (capacities > 0.0)
    ratios = loads[loaded] / capacities[loaded]
    return result.penetration, result.floes_broken, float(np.median(ratios)), float(ratios.max())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--band', type=float, default=3.0, help='lower bound of the band [m]')
    parser.add_argument('--samples', type=int, default=40, help='rams of the band')
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args()
    base = protocol_base(Scenario().with_values({**preset('extended'),
                                                 'ship.resistance_coefficient': 0.0}),
                         'extended')
    rams = draw_protocol(measured_bands([args.band]), base, args.samples, args.seed)
    rows = sorted(stalled_ratios(ram) for ram in rams)
    print('penetration [m]  floes  median load/capacity, last 10 s  largest')
    for penetration, floes, median, largest in rows:
        print(f'{penetration:15.1f} {floes:6d} {median:31.2f} {largest:8.2f}')
    medians = [row[2] for row in rows]
    print(f"mean penetration {np.mean([row[0] for row in rows]):.2f} m; the median ratio's "
          f'quartiles {", ".join(f"{q:.2f}" for q in np.percentile(medians, [25, 50, 75]))}')


if __name__ == '__main__':
    main()
