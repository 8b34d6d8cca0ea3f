"""``ramming-sim``: one command with a subcommand per batch task.

Each subcommand lives in its own module ``ramming_sim.cli.<name>`` with
``add_arguments(parser)`` and ``run(args) -> exit code``. Only the module
of the command given is imported (the others pull in matplotlib, dask,
rclpy or the compiled core), so ``--help`` and each command start fast.
Bad input and unusable files exit with code 2 and a one-line reason, never a
traceback: a :class:`~ramming_sim.params.ParameterError`, a
:class:`~ramming_sim.user_error.UserError` (unreadable bag or CSV, bad flag,
unwritable output, empty path, full disk) or an ``OSError`` of a
file, all turned into that line here, the parser's own included.
"""

import argparse
import importlib
import sys

#: subcommand name -> one-line help
COMMANDS = {
    'campaign': 'consecutive rams under constant thrust, as the paper computes them',
    'sweep': 'campaigns over ranges of thickness and thrust, in parallel',
    'validate': "the model against the ship's measured Table 3, band by band, in parallel",
    'export': 'a bag as the ship-monitoring CSV',
    'report': 'Table 3 and the figures from a bag or a monitoring CSV',
    'demo': 'the main job: sim, autopilot and recorder as ROS processes, then the report',
    'soak': 'hours of ramming in-process under the autopilot: memory, non-finite state, errors',
}


def _module(name):
    return importlib.import_module(f'{__package__}.{name}')


def build_parser(command=None):
    """The parser of every command name, with the arguments of ``command`` only."""
    parser = argparse.ArgumentParser(prog='ramming-sim', description=__doc__.split('\n')[0])
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    for name, help_text in COMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text, description=help_text)
        if name == command:
            _module(name).add_arguments(sub)
    return parser


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    # the top-level parser has no option with a value: the first word is the command
    command = next((arg for arg in argv if not arg.startswith('-')), None)
    parser = build_parser(command)
    from ..nodes.command_line import refuse
    from ..user_error import UserError
    try:
        args = parser.parse_args(argv)
    except UserError as error:      # an argument's own check (paths.PathArgument)
        return refuse(f'ramming-sim {command}', error)
    if args.command is None:
        parser.print_help()
        return 0
    from ..params import ParameterError
    try:
        return _module(args.command).run(args)
    except (ParameterError, UserError) as error:
        return refuse(f'ramming-sim {args.command}', error)
    except OSError as error:
        where = f'{error.filename}: ' if error.filename else ''
        return refuse(f'ramming-sim {args.command}', f'{where}{error.strerror or error}')


if __name__ == '__main__':
    sys.exit(main())
