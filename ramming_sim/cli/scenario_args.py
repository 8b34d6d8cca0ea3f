"""Command-line flags for every scenario parameter, shared by the batch commands."""

from .. import node_settings
from ..models import DEFAULT_MODEL, PRESETS
from ..params import GROUPS, ParameterError, limit_of, names
from ..scenario_file import DEFAULT_FILE, load_scenario, read_parameters
from ..user_error import UserError
from .paths import AddressArgument, PathArgument


def flag_of(name):
    """``ice.youngs_modulus`` -> ``--ice-youngs-modulus``."""
    return '--' + name.replace('.', '-').replace('_', '-')


def add_scenario_arguments(parser):
    """``--config FILE``, ``--set NAME=VALUE`` and one flag per parameter."""
    group = parser.add_argument_group('scenario (defaults: config/shirase_ii.yaml)')
    group.add_argument('--config', metavar='FILE', action=PathArgument,
                       help='scenario file in the ros__parameters form, in place of '
                       "config/shirase_ii.yaml: what it leaves out takes the built-in default "
                       "(ramming_sim/params.py; it differs from that file's in ice.thickness, "
                       '4.5 m against 4.0, and ship.resistance_coefficient, 0 against 1460)')
    group.add_argument('--model', choices=sorted(PRESETS), default=None,
                       help="model preset (docs/model.md); default: the file's model: key, "
                       f'else {DEFAULT_MODEL}')
    group.add_argument('--set', metavar='NAME=VALUE', action='append', default=[],
                       help='override a parameter by its dotted name, e.g. ice.friction=0.05')
    for name in names():
        if name.split('.')[0] not in GROUPS:
            continue
        limit = limit_of(name)
        group.add_argument(flag_of(name), dest=name, type=float, default=None,
                           metavar=limit.unit.split(' ')[0].upper() if limit.unit != '1'
                           else 'X', help=f'{limit.description} [{limit.unit}]')


def scenario_parameters(args):
    """The parameters of a command line's scenario file (``--config``, else the default).

    A command that needs them more than once reads them once with this and
    passes them to the functions below (``parameters``); without, each reads the file.
    """
    return read_parameters(args.config or DEFAULT_FILE)


def _parameters(args, parameters):
    return scenario_parameters(args) if parameters is None else parameters


def scenario_from_args(args, extra=None, parameters=None):
    """The scenario of a command: file, then ``--set``, then explicit flags, then ``extra``.

    ``parameters``: the file's, if :func:`scenario_parameters` has read them.
    """
    overrides = command_line_values(args)
    overrides.update(extra or {})
    return load_scenario(args.config, overrides, allowed_extra=NODE_SETTINGS,
                         model=getattr(args, 'model', None), parameters=parameters)


def command_line_values(args):
    """{dotted name: value} of the parameters the command line sets: ``--set``, then the
    flags; a parameter given by both is refused (one of the two would be dropped)."""
    overrides = {}
    for item in args.set:
        name, sep, value = item.partition('=')
        if not sep:
            raise ParameterError(f'--set {item}: expected NAME=VALUE')
        overrides[name.strip()] = _number_of_set(name.strip(), value)
    for name in names():
        value = getattr(args, name, None)
        if value is not None:
            if name in overrides:
                raise ParameterError(f'{flag_of(name)} and --set {name} both give {name}; '
                                     'give one of the two')
            overrides[name] = value
    return overrides


#: the scenario file's keys that are not numbers, and how a command line gives each instead
TEXT_KEYS = {'model': 'give --model NAME',
             node_settings.PROFILE: "give campaign's --thickness-profile CSV, or name it in "
                                    'a --config file'}


def _number_of_set(name, value):
    """The number of ``--set NAME=VALUE``; a key that takes text has a flag of its own."""
    try:
        return float(value)
    except ValueError:
        if name in TEXT_KEYS:
            raise ParameterError(f'--set {name}={value}: --set takes numbers; '
                                 f'{TEXT_KEYS[name]}') from None
        raise ParameterError(f'{name}: expected a number, got {value!r}') from None


def named_on_command_line(args):
    """The dotted parameter names a command line sets itself (``--set`` and the flags).

    A scenario file's values are not among them: the default file names every
    parameter, so only the command line tells a choice from a default.
    """
    named = {item.partition('=')[0].strip() for item in args.set}
    return named | {name for name in names() if getattr(args, name, None) is not None}


def named_in_config_file(args, parameters=None):
    """The dotted parameter names the user's own ``--config`` file sets (none without one).

    Unlike the default file, which names every parameter, a file the user gave
    says what its author chose, a 0 included.
    """
    if not getattr(args, 'config', None):
        return set()
    return set(_parameters(args, parameters)) - {'model'}


def thickness_profile_of(args, parameters=None):
    """The profile file of a command line: ``--thickness-profile``, else the scenario
    file's ``ice.thickness_profile`` (the sim node's parameter), else None."""
    if getattr(args, 'thickness_profile', None):
        return args.thickness_profile
    named = _parameters(args, parameters).get('ice.thickness_profile')
    return named if isinstance(named, str) and named else None


def read_profile_of(args, path, snow):
    """The :class:`~ramming_sim.core.profile.ThicknessProfile` of :func:`thickness_profile_of`'s
    ``path``, ``snow`` m of snow taken off a monitoring CSV's EM readings; an error names
    ``--thickness-profile`` or the scenario file's ``ice.thickness_profile``, whichever gave it."""
    from ..logs.thickness_profile import read_thickness_profile
    return read_thickness_profile(
        path, '--thickness-profile' if getattr(args, 'thickness_profile', None)
        else f'{args.config or "the scenario file"}: ice.thickness_profile:', snow)


def input_files(args, profile=None):
    """The files a command line's scenario is read from: its scenario file (the default one
    without ``--config``) and the thickness profile ``profile``, if any. No output may be one."""
    return [path for path in (args.config or DEFAULT_FILE, profile) if path]


def check_no_thickness_with(args, path, flag=None):
    """Refuse an ice thickness the command line gives beside the thickness profile ``path``
    (:func:`thickness_profile_of`), which replaces ``ice.thickness``: one of the two would be
    dropped unsaid. ``flag`` names the command's own way of giving one (``--thickness``,
    ``--vary ice.thickness``), if it gave one; ``--set ice.thickness`` and
    ``--ice-thickness`` are looked for here. A scenario file's ``ice.thickness`` is not
    refused: the profile replaces it, as in the sim node that reads the same file (which
    names both: the default file's ``thickness: 4.0`` beside ``thickness_profile: ''``).
    """
    if flag is None and 'ice.thickness' in named_on_command_line(args):
        flag = '--set ice.thickness or --ice-thickness'
    if flag is not None:
        who, name = (('the command line', '--thickness-profile')
                     if getattr(args, 'thickness_profile', None)
                     else (args.config or 'the scenario file', 'ice.thickness_profile'))
        raise UserError(f'{flag}: {who} names a thickness profile, {path} ({name}), which '
                        'replaces ice.thickness; give one of the two')


def model_of(args, parameters=None):
    """The model preset a command line runs: ``--model``, else the file's ``model:``, else
    the default (as :func:`~ramming_sim.scenario_file.load_scenario` picks it)."""
    if getattr(args, 'model', None):
        return args.model
    return _parameters(args, parameters).get('model', DEFAULT_MODEL)


#: keys of the scenario file that configure the ROS node, not the physics
NODE_SETTINGS = tuple(name for name in node_settings.NODE_SETTINGS if name != 'model')


def add_resistance_argument(parser):
    """``--resistance``: the batch commands drop the open-water resistance, as the paper does."""
    parser.add_argument('--resistance', action='store_true',
                        help='keep the open-water resistance of the scenario file')


def add_pool_arguments(parser):
    """``--jobs`` and ``--scheduler`` of the commands that run many rams (batch/runner.py)."""
    parser.add_argument('--jobs', type=int, help='local worker processes (default 1)')
    parser.add_argument('--scheduler', metavar='ADDRESS', action=AddressArgument,
                        help='run on the Dask cluster of this scheduler, e.g. tcp://HOST:8786')
