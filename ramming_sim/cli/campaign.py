"""``ramming-sim campaign``: consecutive rams under constant thrust, as in the paper.

Each ram starts level at design draft, ``sim.start_gap`` before the current
ice edge, at the initial speed; the floes of the previous ram are cleared.
The paper neglects open-water resistance, so the campaign sets
``ship.resistance_coefficient`` to 0 unless ``--resistance`` is given.
The outputs are checked before the first ram (:mod:`.outputs`): an existing
``--history`` file or ``--bag``, or in ``--figures DIR`` any ram's figure
(``ram<N>_speed_pitch.png``, ..., ``ram<N>.gif``, whatever N, as ``report``
counts them: another campaign's would be mixed with this one's), is refused
unless ``--overwrite``; other files in DIR are fine. A full disk under
``--bag`` ends the campaign with exit 2, the bag readable up to it. Ctrl-C
ends it with exit 130 and one line: the bag, closed as on a normal end, holds
the run up to it (``report`` finds the rams finished); the table, the history
and the figures are not written.

On a thickness profile (``--thickness-profile``, else the ``--config`` file's
``ice.thickness_profile``) the profile replaces ``ice.thickness``: a thickness
on the command line too (``--thickness``, ``--ice-thickness``, ``--set
ice.thickness``) is refused, a scenario file's is replaced, and the JSON and
the table name the profile (``thickness_profile``, its path) in place of
``thickness_m``.
"""

import csv
import json
import sys

from ..batch.cases import MAX_VALUES
from ..core import NumericalInstabilityError
from ..core.ram import HISTORY_FIELDS, campaign_summary, run_campaign
from ..params import check_ram_thrust, limit_of
from ..user_error import UserError
from .outputs import (
    add_overwrite_argument,
    distinct,
    new_file,
    new_files_in,
    writable_dir,
    writing,
)
from .paths import PathArgument
from .scenario_args import (
    add_resistance_argument,
    add_scenario_arguments,
    check_no_thickness_with,
    command_line_values,
    flag_of,
    input_files,
    named_on_command_line,
    read_profile_of,
    scenario_from_args,
    scenario_parameters,
    thickness_profile_of,
)


def add_arguments(parser):
    parser.add_argument('--thickness', type=float, help='ice thickness h [m]')
    parser.add_argument('--thrust', type=float, default=40.0,
                        help='constant thrust [kN per m of breadth] (default 40)')
    parser.add_argument('--initial-speed', type=float, help='speed at ram start [m/s]')
    parser.add_argument('--rams', type=int, default=5, help='number of rams (default 5)')
    add_resistance_argument(parser)
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--history', metavar='CSV', action=PathArgument,
                        help='write the sampled time history')
    parser.add_argument('--bag', metavar='DIR', action=PathArgument,
                        help='write a rosbag2 MCAP bag of the run')
    parser.add_argument('--figures', metavar='DIR', action=PathArgument,
                        help="write every ram's figures (Figs. 6-8 and an animated GIF) "
                        'into DIR')
    parser.add_argument('--thickness-profile', metavar='CSV', action=PathArgument,
                        help='ice thickness along the track: x [m], ice thickness [m], or a '
                        "monitoring CSV's EM column; replaces ice.thickness (docs/model.md); "
                        "default: the scenario file's ice.thickness_profile, if any")
    add_overwrite_argument(parser)
    add_scenario_arguments(parser)


#: a campaign's own flags, each with the parameter it sets, which no scenario flag may set too
OWN_FLAGS = (('thickness', '--thickness', 'ice.thickness'),
             ('initial_speed', '--initial-speed', 'sim.initial_speed'))
RESISTANCE = 'ship.resistance_coefficient'


def campaign_scenario(args, parameters=None):
    """The scenario of a campaign command line (``parameters``: its scenario file's, if read).

    A parameter given twice on the command line (``--thickness`` and
    ``--ice-thickness``), or a resistance coefficient other than 0 without
    ``--resistance`` (which the campaign would set to 0), is refused: one would
    be dropped unsaid.
    """
    extra, named = {}, named_on_command_line(args)
    for attribute, flag, name in OWN_FLAGS:
        value = getattr(args, attribute)
        if value is None:
            continue
        if name in named:
            raise UserError(f'{flag} and {flag_of(name)} (or --set {name}) both give {name}; '
                            'give one of the two')
        extra[name] = value
    if not args.resistance:
        given = command_line_values(args).get(RESISTANCE, 0.0)
        if limit_of(RESISTANCE).check(given, RESISTANCE):      # its range first, as before
            raise UserError(f'{flag_of(RESISTANCE)} (or --set {RESISTANCE}): the campaign '
                            'runs without open-water resistance, as the paper; add '
                            '--resistance to keep it')
        extra[RESISTANCE] = 0.0
    return scenario_from_args(args, extra, parameters)


def print_table(result, stream=None):
    """The campaign as text: its ice and thrust, one line per ram, the averages."""
    stream = sys.stdout if stream is None else stream     # the one of the call, not import
    ice = (f"ice thickness along the track: {result['thickness_profile']}"
           if 'thickness_profile' in result else f"h = {result['thickness_m']:g} m")
    print(f"{ice}, thrust = {result['thrust_kN_per_m']:g} kN/m, "
          f"initial speed = {result['initial_speed_m_s']:g} m/s", file=stream)
    print(f"{'ram':>4} {'arrival [m]':>12} {'penetration [m]':>16} {'max pitch [deg]':>16} "
          f"{'floes':>6} {'duration [s]':>13}", file=stream)
    for r in result['rams']:
        pen = '-' if r['penetration_m'] is None else f"{r['penetration_m']:.2f}"
        flag = ' timed out' if r['timed_out'] else ''
        print(f"{r['index']:>4} {r['arrival_point_m']:>12.2f} {pen:>16} "
              f"{r['max_pitch_deg']:>16.2f} {r['floes_broken']:>6} {r['duration_s']:>13.2f}"
              f'{flag}', file=stream)
    avg = result['avg_penetration_m']
    print(f"average penetration (rams 2..n): {'-' if avg is None else f'{avg:.2f}'} m, "
          f"average max pitch: {result['avg_max_pitch_deg']:.2f} deg", file=stream)


def write_history(path, history):
    with open(path, 'w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(HISTORY_FIELDS)
        writer.writerows(history)


def write_figures(out_dir, campaign, scenario):
    """Each ram's figures (:mod:`ramming_sim.logs.ram_figures`), the paths on stderr."""
    from ..logs import ram_figures
    from ..logs.ram_view import campaign_views
    for path in ram_figures.write_all(campaign_views(campaign, scenario), out_dir):
        print(f'wrote {path}', file=sys.stderr)


def run(args):
    if not 1 <= args.rams <= MAX_VALUES:
        print(f'ramming-sim campaign: --rams must be between 1 and {MAX_VALUES}',
              file=sys.stderr)
        return 2
    check_ram_thrust(args.thrust, '--thrust')
    parameters = scenario_parameters(args)
    scenario = campaign_scenario(args, parameters)
    profile, profile_path = None, thickness_profile_of(args, parameters)
    if profile_path:
        check_no_thickness_with(args, profile_path, None if args.thickness is None
                                else f'--thickness {args.thickness:g}')
    distinct(('--history', args.history), ('--bag', args.bag), ('--figures', args.figures))
    if profile_path:
        profile = read_profile_of(args, profile_path, scenario.ice.snow_thickness)
    inputs = input_files(args, profile_path)
    if args.history:
        new_file(args.history, '--history', args.overwrite, inputs)
    if args.figures:
        from ..logs.ram_figures import FILE_PATTERNS
        new_files_in(args.figures, '--figures', args.overwrite, patterns=FILE_PATTERNS,
                     inputs=inputs)
        writable_dir(args.figures, '--figures')
    recorder = None
    if args.bag:
        from ..logs.offline import CampaignBagRecorder
        recorder = CampaignBagRecorder(
            args.bag, scenario, overwrite=args.overwrite,
            profile=None if profile is None else (profile_path, profile))
    try:
        run = run_campaign if recorder is None else recorder.run
        campaign = run(scenario, args.thrust * 1e3, args.rams, keep_frames=bool(args.figures),
                       profile=profile)
    except NumericalInstabilityError as error:
        print(f'ramming-sim campaign: {error}', file=sys.stderr)
        return 3
    except KeyboardInterrupt:       # the bag is closed below, as on a normal end
        bag = '' if recorder is None else f'the bag {args.bag} holds the run up to it; '
        print(f'ramming-sim campaign: interrupted; {bag}no table, history or figures written',
              file=sys.stderr)
        return 130
    finally:
        if recorder is not None:
            recorder.close()        # whole, even if the Ctrl-C comes now
    result = campaign_summary(scenario, args.thrust, campaign)
    if profile_path:        # the ice was the profile's, not the ice.thickness it replaces
        del result['thickness_m']
        result = {'thickness_profile': profile_path, **result}
    if args.history:
        with writing('--history', args.history):
            write_history(args.history, campaign.history)
    if args.figures:
        write_figures(args.figures, campaign, scenario)
    if args.json:
        print(json.dumps(result))
    else:
        print_table(result)
    return 0
