"""What each extended-model mechanism costs: one 4.5 m ram's first 10.5 s, each switched off.

Times one ``Simulator.advance`` call of 21 000 steps (40 kN/m, open-water
resistance 0) for the extended model, without its flanks, without plate
flexure, without both, and the paper model, after a first call that loads
the compiled kernels. Prints real-time factor and cost per step of each;
the ratios are the figures to read on a busy machine. Usage::

    .venv/bin/python bench/bench_mechanisms.py
"""

import os
import time

from ramming_sim.core.simulator import Simulator
from ramming_sim.models import preset
from ramming_sim.params import Scenario

STEPS = 21000
THRUST = 40e3   # N per m of breadth
BASE = {**preset('extended'), 'ice.thickness': 4.5, 'ship.resistance_coefficient': 0.0}
READINGS = {'extended': {}, 'no flanks': {'ship.flank_crushing': 0.0},
            'no flexure': {'ice.plate_flexure': 0.0},
            'neither': {'ship.flank_crushing': 0.0, 'ice.plate_flexure': 0.0},
            'paper': preset('paper')}


def main():
    print(f'load average {os.getloadavg()[0]:.2f}; {STEPS} steps of one 4.5 m ram')
    for name, change in READINGS.items():
        scenario = Scenario().with_values({**BASE, **change})
        Simulator(scenario).advance(1, THRUST)
        sim = Simulator(scenario)
        start = time.perf_counter()
        sim.advance(STEPS, THRUST)
        wall = time.perf_counter() - start
        simulated = STEPS * scenario.sim.dt
        print(f'  {name:<12} {simulated / wall:7.0f}x real time, '
              f'{wall / STEPS * 1e6:6.1f} us/step')


if __name__ == '__main__':
    main()
