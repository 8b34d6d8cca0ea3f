"""``ramming-sim validate``: the model against the ship's measurements, by Table 3's protocol.

For each thickness band of the paper's Table 3 (default: the five from 3.0 to
5.7 m that issue 11's targets cover) it runs ``--samples`` single rams drawn
from the band's measured thickness, maximum speed and maximum thrust and from
literature spreads of the ice properties (:mod:`ramming_sim.batch.validation`),
on the sweep's path (``--jobs`` local processes or a Dask ``--scheduler``),
and prints measured and simulated mean and SD of penetration and max pitch
side by side with the targets: mean penetration within +-30 % of the
measured, mean max pitch within +-0.5 deg, penetration falling and pitch
rising with thickness. The scenario (``--model``, ``--config``, ``--set``,
flags) is the campaign's, open-water resistance 0 unless ``--resistance``;
the protocol sets the thickness, initial speed and thrust of each ram (so a
scenario file that names ``ice.thickness_profile`` is refused), and the ice
properties scatter about the scenario's values. ``--out DIR`` is checked
before any ram: one of :func:`out_files` in it is refused unless
``--overwrite``; other files are fine. The EM reading is
snow + ice: the extended model takes Table 3's snow off it
(:data:`~ramming_sim.batch.validation.TABLE3_SNOW`) unless ``--snow-fraction``
or ``ice.snow_thickness`` (on the command line or in the user's ``--config``
file) gives the snow; the JSON document says which snow it took (``snow``).
"""

import csv
import json
import os
import sys

from ..batch.cases import MAX_VALUES, BatchInputError, parse_values
from ..batch.runner import run_cases
from ..batch.validation import (
    PROPERTY_SPREADS,
    band_result,
    draw_protocol,
    measured_bands,
    protocol_base,
    run_band_ram,
    trends,
)
from .campaign import campaign_scenario
from .outputs import add_overwrite_argument, new_files_in, writable_dir, writing
from .paths import PathArgument
from .scenario_args import (
    add_pool_arguments,
    add_resistance_argument,
    add_scenario_arguments,
    flag_of,
    input_files,
    model_of,
    named_in_config_file,
    named_on_command_line,
    scenario_parameters,
    thickness_profile_of,
)

PROG = 'ramming-sim validate'
#: the CSV of ``--out``: one row per simulated ram
CSV_FIELDS = (['case', 'band_low_m', 'band_high_m', 'em_thickness_m', 'ice_thickness_m',
               'snow_thickness_m', 'initial_speed_m_s', 'thrust_kN_per_m']
              + [s.name for s in PROPERTY_SPREADS]
              + ['penetration_m', 'max_pitch_deg', 'outcome'])
#: file names in ``--out DIR``
JSON_FILE, CSV_FILE = 'validate.json', 'validate_rams.csv'


def add_arguments(parser):
    parser.add_argument('--samples', type=int, default=40,
                        help='rams per band, at least 1 (default 40)')
    parser.add_argument('--seed', type=int, default=0,
                        help='seed of the draws, 0 or more (default 0)')
    parser.add_argument('--bands', metavar='LOWS',
                        help='bands by their lower bound [m], e.g. 3.0,4.5 (default: the five '
                             'from 3.0 to 5.7 m; 1.8 adds the 1.8-3.0 band)')
    parser.add_argument('--snow-fraction', type=float, metavar='F',
                        help='share of each EM reading (snow + ice) that is snow, 0 <= F < 1 '
                             '(default: the snow is ice.snow_thickness if the command line '
                             'or your --config file sets it (a copy of the default file '
                             'does: 0), else for the '
                             "extended model Table 3's 0.5 m of compacted snow, calibrated, "
                             'for the paper model none: all ice, as the paper; docs/model.md, '
                             '"Snow"; 0, or --set ice.snow_thickness=0: bare ice)')
    add_resistance_argument(parser)
    add_pool_arguments(parser)
    parser.add_argument('--out', metavar='DIR', action=PathArgument,
                        help=f'write {JSON_FILE}, {CSV_FILE} and the PNG figures into DIR')
    add_overwrite_argument(parser)
    parser.add_argument('--json', action='store_true', help='print the JSON document')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar on stderr')
    # the protocol sets each ram's thickness and initial speed over the campaign's scenario
    parser.set_defaults(thickness=None, initial_speed=None)
    add_scenario_arguments(parser)


def out_files():
    """The names of the files ``--out DIR`` writes."""
    from ..batch.validation_figures import FIGURES
    return (JSON_FILE, CSV_FILE) + tuple(file_name for *_, file_name in FIGURES.values())


def _check_no_profile(args, parameters):
    """Refuse a scenario file that names ``ice.thickness_profile``: each ram's thickness is
    drawn from its band, so the profile would be dropped unsaid."""
    profile = thickness_profile_of(args, parameters)
    if profile:
        raise BatchInputError(f'{args.config or "the scenario file"}: ice.thickness_profile '
                              f"{profile}: validate draws each ram's thickness from its band "
                              'of Table 3, so no profile applies; give a scenario file '
                              'without one')


#: what the protocol sets itself for each ram, which the command line may not set too
PROTOCOL_SETS = ('ice.thickness', 'sim.initial_speed')


def _check(args):
    if not 1 <= args.samples <= MAX_VALUES:
        raise BatchInputError(f'--samples {args.samples}: must be between 1 and {MAX_VALUES} '
                              '(rams per band)')
    named = named_on_command_line(args)
    for name in PROTOCOL_SETS:
        if name in named:
            raise BatchInputError(f'{flag_of(name)} (or --set {name}): validate takes each '
                                  "ram's from its band of Table 3; leave it out")
    if args.seed < 0:
        raise BatchInputError(f'--seed {args.seed}: must be 0 or more')
    if args.snow_fraction is not None and not 0.0 <= args.snow_fraction < 1.0:
        raise BatchInputError(f'--snow-fraction {args.snow_fraction:g}: must be in [0, 1) '
                              '(the share of the EM reading that is snow)')
    if args.jobs is not None and args.jobs < 1:
        raise BatchInputError(f'--jobs {args.jobs}: must be at least 1')
    if args.jobs is not None and args.scheduler is not None:
        raise BatchInputError('--jobs: the Dask cluster of --scheduler decides the workers')


def validate(args):
    """The JSON document of a command line, the per-ram rows and the measured bands."""
    _check(args)
    bands = measured_bands(None if args.bands is None else parse_values('--bands', args.bands))
    parameters = scenario_parameters(args)      # the scenario file, read once
    _check_no_profile(args, parameters)
    chosen = named_on_command_line(args) | named_in_config_file(args, parameters)
    model = model_of(args, parameters)
    base = protocol_base(campaign_scenario(args, parameters), model, args.snow_fraction,
                         'ice.snow_thickness' in chosen)
    if args.out is not None:
        # before any ram: an --out that cannot be written, or holds a file of ours
        new_files_in(args.out, '--out', args.overwrite, names=out_files(),
                     inputs=input_files(args))
        writable_dir(args.out, '--out')
    rams = draw_protocol(bands, base, args.samples, args.seed, args.snow_fraction)
    rows = run_cases(rams, jobs=args.jobs or 1, scheduler=args.scheduler,
                     progress=not args.no_progress, worker=run_band_ram)
    results = [band_result(band, [r for r in rows if r['band_low_m'] == band.low])
               for band in bands]
    document = {'model': model, 'samples': args.samples, 'seed': args.seed,
                'snow': snow_record(base, args.snow_fraction), 'bands': results,
                'trends': trends(results)}
    return document, rows, bands


def snow_record(base, snow_fraction):
    """The snow the protocol took off each EM reading, for the JSON document.

    A share of each reading (``fraction``) or one depth for every ram
    (``thickness_m``); the other is None. Density and strength are the
    snow's (docs/model.md, "Snow").
    """
    return {'fraction': snow_fraction,
            'thickness_m': None if snow_fraction is not None else base.ice.snow_thickness,
            'density_kg_m3': base.ice.snow_density,
            'compressive_strength_pa': base.ice.snow_compressive_strength}


def _cell(mean, sd, digits):
    return '-' if mean is None else f'{mean:.{digits}f} ({sd:.{digits}f})'


def _verdict(targets, key):
    return '' if targets is None else ('yes' if targets[key] else 'no')


def print_table(document, rows, stream=None):
    """Per band: rams, measured and simulated mean (SD) of both quantities, the targets."""
    stream = sys.stdout if stream is None else stream
    snow = sorted({round(r['snow_thickness_m'], 3) for r in rows})
    snow_text = (f'snow {snow[0]:g} m' if len(snow) == 1
                 else f'snow {snow[0]:g}-{snow[-1]:g} m')
    print(f"model {document['model']}, {document['samples']} rams per band, "
          f"seed {document['seed']}, {snow_text} of each EM reading; mean (SD); "
          'timeout: rams that reached the time limit', file=stream)
    print(f"{'':>22} | {'penetration [m]':^38} | {'max pitch [deg]':^38}", file=stream)
    print(f"{'band [m]':>9} {'rams':>4} {'timeout':>4} | {'measured':>15} {'simulated':>15} "
          f"{'+-30 %':>6} | {'measured':>15} {'simulated':>15} {'+-0.5':>6}", file=stream)
    for band in document['bands']:
        m, s, t = band['measured'], band['simulated'], band['targets']
        timed_out = sum(r['outcome'] == 'timed_out' for r in rows
                        if r['band_low_m'] == band['band_low_m'])
        print(f"{band['band_low_m']:>4.1f}-{band['band_high_m']:<4.1f} {s['rams']:>4} "
              f"{timed_out:>7} | "
              f"{_cell(m['penetration_mean_m'], m['penetration_sd_m'], 2):>15} "
              f"{_cell(s['penetration_mean_m'], s['penetration_sd_m'], 2):>15} "
              f"{_verdict(t, 'penetration_within_30_percent'):>6} | "
              f"{_cell(m['max_pitch_mean_deg'], m['max_pitch_sd_deg'], 2):>15} "
              f"{_cell(s['max_pitch_mean_deg'], s['max_pitch_sd_deg'], 2):>15} "
              f"{_verdict(t, 'max_pitch_within_0_5_deg'):>6}", file=stream)
    for key, value in document['trends'].items():
        text = 'fewer than two target bands' if value is None else ('yes' if value else 'no')
        print(f"{key.replace('_', ' ')}: {text}", file=stream)


def write_out(out_dir, document, rows, bands):
    """JSON, CSV and the figures into ``out_dir``; returns the paths."""
    from ..batch.validation_figures import write_all
    json_path, csv_path = os.path.join(out_dir, JSON_FILE), os.path.join(out_dir, CSV_FILE)
    with open(json_path, 'w', encoding='utf-8') as stream:
        json.dump(document, stream, indent=1)
        stream.write('\n')
    with open(csv_path, 'w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_FIELDS)
        writer.writerows(['' if row[name] is None else row[name] for name in CSV_FIELDS]
                         for row in rows)
    return [json_path, csv_path] + write_all(document, rows, bands, out_dir)


def run(args):
    try:
        document, rows, bands = validate(args)
    except BatchInputError as error:
        print(f'{PROG}: {error}', file=sys.stderr)
        return 2
    if args.out:
        with writing('--out', args.out):
            paths = write_out(args.out, document, rows, bands)
        for path in paths:
            print(f'{PROG}: wrote {path}', file=sys.stderr)
    if args.json:
        print(json.dumps(document))
    else:
        print_table(document, rows)
    unstable = sum(row['outcome'] == 'unstable' for row in rows)
    if unstable:
        print(f'{PROG}: {unstable} of {len(rows)} rams were numerically unstable',
              file=sys.stderr)
        return 3
    return 0
