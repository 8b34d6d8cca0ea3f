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

Ctrl-C (SIGINT) ends any command the same way: ``ramming-sim COMMAND:
interrupted`` (or the command's own line saying what it leaves, as
``campaign --bag`` does), exit code 130 (128 + SIGINT, as a shell reports a
command a signal ended), no traceback. The first SIGINT raises
KeyboardInterrupt; any later one is ignored, so that it cannot cut short what
the first set going (a pool's workers stopped, a bag closed, the interpreter's
shutdown) into a traceback.
The handler is set even over an inherited SIG_IGN, which Python keeps (a
command a non-interactive shell starts in the background ignores SIGINT).
"""

import argparse
import importlib
import signal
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


#: exit code of a command ended by Ctrl-C
EXIT_INTERRUPTED = 130


def _interrupt(number, frame):
    """The first SIGINT: KeyboardInterrupt, and every later one ignored."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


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
    previous = signal.signal(signal.SIGINT, _interrupt)
    try:
        return _run(argv, command)
    except KeyboardInterrupt:
        program = 'ramming-sim' if command is None else f'ramming-sim {command}'
        print(f'{program}: interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        # main() called in-process: the handler as it was; after an interrupt SIGINT stays
        # ignored, up to the exit (a traceback of the interpreter's shutdown else)
        if signal.getsignal(signal.SIGINT) is _interrupt:
            signal.signal(signal.SIGINT, previous)


def _run(argv, command):
    """The command of ``argv`` (named ``command``): its exit code, bad input refused."""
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
