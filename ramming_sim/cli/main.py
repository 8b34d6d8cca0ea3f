"""``ramming-sim``: one command with a subcommand per batch task.

Each subcommand lives in its own module ``ramming_sim.cli.<name>`` with
``add_arguments(parser)`` and ``run(args) -> exit code``. Parameter errors
exit with code 2 and a one-line reason, never a traceback.
"""

import argparse
import importlib
import importlib.util
import sys

from ..params import ParameterError

#: subcommand name -> one-line help
COMMANDS = {
    'campaign': 'consecutive rams under constant thrust, as the paper computes them',
    'sweep': 'campaigns over ranges of thickness and thrust, in parallel',
    'export': 'a bag as the ship-monitoring CSV',
    'report': 'Table 3 and the figures from a bag or a monitoring CSV',
    'demo': 'the main job: sim, autopilot and recorder as ROS processes, then the report',
}


def _module(name):
    full = f'{__package__}.{name}'
    return importlib.import_module(full) if importlib.util.find_spec(full) else None


def build_parser():
    parser = argparse.ArgumentParser(prog='ramming-sim', description=__doc__.split('\n')[0])
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    for name, help_text in COMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text, description=help_text)
        module = _module(name)
        if module is not None:
            module.add_arguments(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    module = _module(args.command)
    if module is None:
        print(f'ramming-sim {args.command}: not implemented yet', file=sys.stderr)
        return 1
    try:
        return module.run(args)
    except ParameterError as error:
        print(f'ramming-sim {args.command}: {error}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
