"""Speed of one ram: simulated seconds per wall second, cost per step and where it goes.

One 4.5 m ram at dt = 0.0005 s with floe dynamics, 40 kN/m, 5 m/s, as the
campaign runs it (open-water resistance 0). The stage costs come from
running the prefixes of the compiled step (forces; forces + contacts; ...;
the whole step) many times from states saved along the ram, each time
restoring the state first, and taking differences: every stage sees the
inputs it has in a real step. First-call cost (numba cache load, or
compilation with ``--cold``) is printed separately and excluded. Usage::

    .venv/bin/python bench/bench_ram.py [--cold] [--config FILE] [--model NAME]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

from numba import njit
import numpy as np

from ramming_sim.cli.scenario_args import NODE_SETTINGS
from ramming_sim.core.floe_contacts import detect_floe_contacts, floe_contact_buffers
from ramming_sim.core.ram import SAMPLE, SAMPLE_PERIOD, campaign_steps, run_campaign
from ramming_sim.core.simulator import Simulator
from ramming_sim.core.step import _contacts, _failure, _forces, _impulses, _integrate
from ramming_sim.models import PRESETS
from ramming_sim.scenario_file import load_scenario

THRUST = 40e3  # N per m of breadth
OVERRIDES = {'ice.thickness': 4.5, 'sim.dt': 0.0005, 'sim.initial_speed': 5.0,
             'ship.resistance_coefficient': 0.0}
#: stages in step order; prefix k of the step runs the first k
STAGES = ('forces: hydrostatics, thrust, damping, floe buoyancy and drag',
          'contacts: plate crushing, floe circle detection',
          'impulses: Eq. 6 with friction, iterated',
          'integrate: positions, floe overlap correction',
          'failure test (Eq. 4)')
#: states saved along the ram, one per this many samples (0.1 s)
SNAPSHOT_SAMPLES = 10
#: repetitions of each prefix per saved state; the best of ROUNDS is kept
REPEATS, ROUNDS = 100, 5


@njit(cache=True)
def _restore(d, saved):
    d.time[:] = saved.time
    d.q[:] = saved.q
    d.v[:] = saved.v
    d.plate[:] = saved.plate
    d.columns[:] = saved.columns
    d.channel[:] = saved.channel
    d.out[:] = saved.out


@njit(cache=True)
def _run_prefix(prefix, repeats, m, d, saved, thrust, world_hull, forces, corners, turn):
    """``repeats`` times: restore ``saved``, then run the first ``prefix`` stages."""
    contact_buffers = floe_contact_buffers(d.q.shape[0], m.hull.shape[0])
    for _ in range(repeats):
        _restore(d, saved)
        if prefix >= 1:
            _forces(m, d.q, d.v, d.alive, d.size, thrust, world_hull, forces, corners, turn)
        if prefix >= 2:
            _contacts(m, d.q, d.v, d.plate, d.columns, d.channel, d.out, world_hull, forces)
            d.n_contacts[0] = 0
            if d.alive[1:].any():
                detect_floe_contacts(m, d, world_hull, turn, contact_buffers)
        if prefix >= 3:
            _impulses(m, d.q, d.v, d.alive, d.inv_mass, d.inv_inertia, forces, d.contacts,
                      d.n_contacts[0], d.out)
        if prefix >= 4:
            _integrate(m, d.q, d.v, d.alive, d.inv_mass, d.contacts, d.n_contacts[0], d.time)
        if prefix >= 5:
            _failure(m, d.out, d.plate)


def copy_data(d):
    return type(d)(*(np.copy(a) for a in d))


def snapshots(scenario):
    """(model, a copy of the state every SNAPSHOT_SAMPLES samples) of a one-ram campaign."""
    sim = Simulator(scenario)
    states, samples = [], 0
    for kind, _ in campaign_steps(sim, THRUST, 1):
        if kind == SAMPLE:
            samples += 1
            if samples % SNAPSHOT_SAMPLES == 0:
                states.append(copy_data(sim.data))
    return sim.model, states


def prefix_costs(model, states):
    """CPU time (s) of each step prefix 0..len(STAGES) from each saved state, (states, prefixes).

    The work copy is taken afresh per state: :func:`_restore` only resets
    what the stages write, not the floe slots.
    """
    costs = np.zeros((len(states), len(STAGES) + 1))
    for row, saved in enumerate(states):
        work = copy_data(saved)
        buffers = (np.empty_like(model.hull), np.zeros((work.q.shape[0], 3)), np.zeros((4, 2)),
                   np.zeros((work.q.shape[0], 2)))
        # a throw-away call compiles (or loads) this file's timing loop outside the timings
        _run_prefix(len(STAGES), 1, model, work, saved, THRUST, *buffers)
        for prefix in range(len(STAGES) + 1):
            _, cpu = best_time(lambda: _run_prefix(prefix, REPEATS, model, work, saved, THRUST,
                                                   *buffers), ROUNDS)
            costs[row, prefix] = cpu / REPEATS
    return costs


def cold_compile_seconds(config):
    """First-call time in a fresh process with an empty numba cache (full compilation)."""
    code = ('import time, sys; t = time.perf_counter(); '
            'from ramming_sim.core.simulator import Simulator; '
            'from ramming_sim.scenario_file import load_scenario; '
            f'Simulator(load_scenario({config!r}, {OVERRIDES!r}, {NODE_SETTINGS!r}))'
            f'.advance(1, {THRUST}); '
            'print(time.perf_counter() - t)')
    with tempfile.TemporaryDirectory() as cache:
        done = subprocess.run([sys.executable, '-c', code], check=True, capture_output=True,
                              text=True, env={**os.environ, 'NUMBA_CACHE_DIR': cache})
    return float(done.stdout)


def best_time(function, rounds):
    """(wall, CPU) seconds of the fastest of ``rounds`` calls.

    Other work on the machine only ever adds time, so the minimum is the
    estimate; the CPU time of this process is also immune to being descheduled.
    """
    wall = cpu = np.inf
    for _ in range(rounds):
        start, start_cpu = time.perf_counter(), time.process_time()
        function()
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


def print_stages(costs, states, per_step):
    """Stage costs per step over the whole ram, and apart for states without and with floes."""
    with_floes = np.array([state.alive[1:].any() for state in states])
    groups = [('whole ram', np.ones(len(states), bool)), ('no floe', ~with_floes),
              ('with floes', with_floes)]
    groups = [(name, mask) for name, mask in groups if mask.any()]
    stage_costs = {name: np.diff(costs[mask].mean(axis=0)) for name, mask in groups}
    period = SNAPSHOT_SAMPLES * SAMPLE_PERIOD
    print(f'CPU per step [us], mean over states saved every {period:g} s '
          f"({', '.join(f'{name}: {mask.sum()}' for name, mask in groups)}):")
    print(f"  {'stage':<58}" + ''.join(f'{name:>12}' for name, _ in groups) + '  share')
    for k, stage in enumerate(STAGES):
        share = stage_costs['whole ram'][k] / per_step
        print(f'  {stage:<58}' + ''.join(f'{stage_costs[name][k] * 1e6:12.2f}'
                                          for name, _ in groups) + f'  {100 * share:4.0f} %')
    print(f"  {'compiled step (sum)':<58}" + ''.join(f'{stage_costs[name].sum() * 1e6:12.2f}'
                                                     for name, _ in groups))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--config', help='scenario file (default config/shirase_ii.yaml)')
    parser.add_argument('--cold', action='store_true',
                        help='also time compilation from an empty numba cache (~20-40 s)')
    parser.add_argument('--rounds', type=int, default=3, help='timed rams, fastest kept')
    parser.add_argument('--model', choices=sorted(PRESETS), help='model preset (default the '
                        "scenario file's)")
    args = parser.parse_args()
    scenario = load_scenario(args.config, OVERRIDES, NODE_SETTINGS, model=args.model)
    print(f'one ram: h = {scenario.ice.thickness:g} m, {THRUST / 1e3:g} kN/m, '
          f'{scenario.sim.initial_speed:g} m/s, dt = {scenario.sim.dt:g} s, floes on '
          f'(up to {int(scenario.sim.max_floes)}); {os.cpu_count()} CPUs, '
          f'load average {os.getloadavg()[0]:.2f}')

    first_call, _ = best_time(lambda: Simulator(scenario).advance(1, THRUST), 1)
    print(f'first call (numba cache load, or compilation if the cache is empty): '
          f'{first_call:.2f} s')
    if args.cold:
        print(f'first call with an empty numba cache (compilation): '
              f'{cold_compile_seconds(args.config):.1f} s')

    ram = run_campaign(scenario, THRUST, 1).rams[0]
    steps = int(round(ram.duration / scenario.sim.dt))
    timings = {'campaign': best_time(lambda: run_campaign(scenario, THRUST, 1), args.rounds),
               'one advance() call': best_time(lambda: Simulator(scenario).advance(steps, THRUST),
                                               args.rounds)}
    print(f'ram: {ram.duration:.2f} s simulated, {steps} steps, {ram.floes_broken} floe(s) broken;'
          f' fastest of {args.rounds}:')
    for name, (wall, cpu) in timings.items():
        print(f'  {name:<20} wall {wall:.3f} s = {ram.duration / wall:5.0f}x real time, '
              f'{wall / steps * 1e6:5.1f} us/step; CPU {cpu:.3f} s = '
              f'{ram.duration / cpu:5.0f}x, {cpu / steps * 1e6:5.1f} us/step')
    python = timings['campaign'][1] - timings['one advance() call'][1]
    print(f'  the ram protocol in Python (a sample every {SAMPLE_PERIOD:g} s, ram end, history) '
          f'costs {python / steps * 1e6:.1f} us/step (CPU)')
    per_step = timings['campaign'][1] / steps

    model, states = snapshots(scenario)
    print_stages(prefix_costs(model, states), states, per_step)
    return 0


if __name__ == '__main__':
    sys.exit(main())
