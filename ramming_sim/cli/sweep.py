"""``ramming-sim sweep``: campaigns over thickness and thrust, or a Monte Carlo, in parallel.

``--thickness 3.0:5.0:0.5 --thrust 35,35,40,40,45`` pairs the lists
element-wise (ranges include both ends, a single value applies to every
case); ``--vary NAME=normal:MEAN,SD --samples N --seed S`` draws the cases
instead. Cases run on ``--jobs`` local processes or, with ``--scheduler
tcp://HOST:PORT``, on a Dask cluster; the table is the same either way.
Each case is a campaign as ``ramming-sim campaign`` runs it (same scenario
rules, open-water resistance 0 unless ``--resistance``), on the thickness
profile the ``--config`` file's ``ice.thickness_profile`` names, if it names
one: the profile replaces ``ice.thickness``, so setting or drawing that too
is refused. ``--out PREFIX`` is checked before the first case: a directory
is refused (PREFIX names files; ``--out t.json`` is ``--out t``), existing
tables unless ``--overwrite``, and the scenario file or profile always.
"""

from dataclasses import replace
import json
import os
import sys

from ..batch.cases import MAX_VALUES, BatchInputError, grid_cases, parse_values, scenario_with
from ..batch.montecarlo import parse_vary, sample_cases
from ..batch.runner import run_cases
from ..batch.table import monte_carlo_spread, table_paths, write_table
from ..params import check_ram_thrust
from .campaign import campaign_scenario
from .outputs import add_overwrite_argument, new_file, writing
from .paths import PathArgument
from .scenario_args import (
    add_pool_arguments,
    add_resistance_argument,
    add_scenario_arguments,
    check_no_thickness_with,
    input_files,
    named_on_command_line,
    read_profile_of,
    scenario_parameters,
    thickness_profile_of,
)

PROG = 'ramming-sim sweep'


def add_arguments(parser):
    parser.add_argument('--thickness', dest='thickness_values', metavar='VALUES',
                        help='ice thickness h [m]: A:B:STEP (both ends included) or a,b,c')
    parser.add_argument('--thrust', dest='thrust_values', metavar='VALUES', default='40',
                        help='thrust [kN per m of breadth], range or list (default 40)')
    parser.add_argument('--initial-speed', type=float, help='speed at ram start [m/s]')
    parser.add_argument('--rams', type=int, default=5, help='rams per campaign (default 5)')
    add_resistance_argument(parser)
    add_pool_arguments(parser)
    parser.add_argument('--vary', metavar='NAME=DIST:A,B', action='append', default=[],
                        help='Monte Carlo: NAME=normal:MEAN,SD or NAME=uniform:LO,HI '
                             '(repeatable; out-of-range draws are drawn again)')
    parser.add_argument('--samples', type=int, help='Monte Carlo samples (with --vary)')
    parser.add_argument('--seed', type=int, default=0, help='Monte Carlo seed (default 0)')
    parser.add_argument('--out', metavar='PREFIX', action=PathArgument,
                        help='write PREFIX.json and PREFIX.csv')
    add_overwrite_argument(parser)
    parser.add_argument('--json', action='store_true', help='print the JSON table')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar on stderr')
    # the per-case thickness is an override on top of the campaign's base scenario
    parser.set_defaults(thickness=None)
    add_scenario_arguments(parser)


def _check(args):
    if args.rams < 1:
        raise BatchInputError('--rams must be at least 1')
    if args.jobs is not None and args.jobs < 1:
        raise BatchInputError('--jobs must be at least 1')
    if args.jobs is not None and args.scheduler is not None:
        raise BatchInputError('--jobs: the Dask cluster of --scheduler decides the workers')
    if args.vary and args.samples is None:
        raise BatchInputError('--vary needs --samples N')
    if args.samples is not None and not args.vary:
        raise BatchInputError('--samples needs at least one --vary')
    if args.samples is not None and not 1 <= args.samples <= MAX_VALUES:
        raise BatchInputError(f'--samples must be between 1 and {MAX_VALUES} (each sample '
                              'is a campaign of its own)')
    if args.seed < 0:
        raise BatchInputError(f'--seed {args.seed}: must be 0 or more')
    if args.out is not None and (args.out.endswith(os.sep) or os.path.isdir(args.out)):
        raise BatchInputError(f'--out {args.out}: a directory, not a file name; give PREFIX, '
                              'a file name (the sweep writes PREFIX.json and PREFIX.csv)')


def _check_varied(varied, fixed):
    """Refuse a parameter that ``--vary`` draws twice, or draws while ``fixed`` sets it.

    A drawn value replaces a set one, so one of the two would be dropped unsaid.
    """
    twice = [name for name in varied if varied.count(name) > 1]
    if twice:
        raise BatchInputError(f'--vary {twice[0]}: given twice; give one distribution')
    for name in varied:
        if name in fixed:
            raise BatchInputError(f'--vary {name}: the command line also sets {name} '
                                  '(--set, its flag or --thickness); give one of the two')


def _single(flag, values):
    if values is not None and len(values) != 1:
        raise BatchInputError(f'{flag}: a Monte Carlo (--vary) takes a single value')
    return None if values is None else values[0]


def _on_profile(args, path, cases):
    """``cases`` on the thickness profile ``path``, read once per snow depth among them (a
    monitoring CSV's EM readings are snow + ice: each case takes its own snow off)."""
    profiles = {}
    for case in cases:
        snow = case.scenario.ice.snow_thickness
        if snow not in profiles:
            profiles[snow] = read_profile_of(args, path, snow)
    return [replace(case, profile=profiles[case.scenario.ice.snow_thickness])
            for case in cases]


def build_cases(args):
    """The cases of a command line, the Monte Carlo description (None for a grid) and the
    thickness profile's path (None without one)."""
    _check(args)
    parameters = scenario_parameters(args)
    base = campaign_scenario(args, parameters)
    thickness = (None if args.thickness_values is None
                 else parse_values('--thickness', args.thickness_values))
    fixed = named_on_command_line(args)
    if thickness is not None and 'ice.thickness' in fixed:
        raise BatchInputError('--thickness: the command line also sets ice.thickness (--set or '
                              '--ice-thickness); give one of the two')
    thrust = [check_ram_thrust(value, '--thrust')
              for value in parse_values('--thrust', args.thrust_values)]
    distributions = [parse_vary(text) for text in args.vary]
    profile = thickness_profile_of(args, parameters)
    for path in table_paths(args.out) if args.out else ():
        new_file(path, '--out', args.overwrite, input_files(args, profile))
    if profile:
        given = ('--thickness' if thickness is not None
                 else '--vary ice.thickness' if 'ice.thickness' in [d.name for d in distributions]
                 else None)
        check_no_thickness_with(args, profile, given)
    if not distributions:
        cases, monte_carlo = grid_cases(base, thickness, thrust, args.rams), None
    else:
        _check_varied([d.name for d in distributions],
                      fixed | ({'ice.thickness'} if thickness is not None else set()))
        h = _single('--thickness', thickness)
        if h is not None:
            base = scenario_with(base, '--thickness', {'ice.thickness': h})
        cases = sample_cases(base, distributions, args.samples, args.seed,
                             _single('--thrust', thrust), args.rams)
        monte_carlo = {'seed': args.seed, 'samples': args.samples,
                       'vary': [f'{d.name}={d.kind}:{d.a:g},{d.b:g}' for d in distributions]}
    return (cases if profile is None else _on_profile(args, profile, cases)), monte_carlo, profile


def _number(value, spec):
    return '-' if value is None else format(value, spec)


def print_table(document, stream=None):
    """The table as text: one line per case, then the Monte Carlo spread if any."""
    stream = sys.stdout if stream is None else stream
    if 'thickness_profile' in document:
        print(f"ice thickness along the track: {document['thickness_profile']} (it replaces "
              "the scenario's ice.thickness: no h [m])", file=stream)
    rows = document['cases']
    varied = sorted({name for row in rows for name in row['values']} - {'ice.thickness'})
    print(f"{'case':>5} {'h [m]':>7} {'thrust':>7} "
          + ''.join(f'{name:>24}' for name in varied)
          + f" {'avg pen. [m]':>13} {'avg pitch [deg]':>16}", file=stream)
    for row in rows:
        note = f"  {row['error']}" if row['error'] else ''
        print(f"{row['case']:>5} {_number(row['thickness_m'], 'g'):>7} "
              f"{row['thrust_kN_per_m']:>7g} "
              + ''.join(f"{row['values'][name]:>24.6g}" for name in varied)
              + f" {_number(row['avg_penetration_m'], '.2f'):>13}"
              f" {_number(row['avg_max_pitch_deg'], '.2f'):>16}{note}", file=stream)
    if 'monte_carlo' in document:
        for key, stats in document['monte_carlo']['spread'].items():
            if stats['n'] == 0:
                print(f'{key}: no values (penetration needs --rams 2 or more)', file=stream)
                continue
            print(f"{key}: mean {stats['mean']:.3f}, sd {stats['sd']:.3f}, "
                  f"p5 {stats['p5']:.3f}, p50 {stats['p50']:.3f}, p95 {stats['p95']:.3f} "
                  f"(n = {stats['n']})", file=stream)


def run(args):
    cases, monte_carlo, profile = build_cases(args)
    rows = run_cases(cases, jobs=args.jobs or 1, scheduler=args.scheduler,
                     progress=not args.no_progress)
    document = {'rams': args.rams, 'cases': rows}
    if profile is not None:
        document['thickness_profile'] = profile
    if monte_carlo is not None:
        document['monte_carlo'] = {**monte_carlo, 'spread': monte_carlo_spread(rows)}
    if args.out:
        with writing('--out', args.out):
            paths = write_table(args.out, document, args.rams)
        for path in paths:
            print(f'{PROG}: wrote {path}', file=sys.stderr)
    if args.json:
        print(json.dumps(document))
    else:
        print_table(document)
    failed = sum(row['error'] is not None for row in rows)
    if failed:
        print(f'{PROG}: {failed} of {len(rows)} cases were numerically unstable', file=sys.stderr)
        return 3
    return 0
