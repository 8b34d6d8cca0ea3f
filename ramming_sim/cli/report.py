"""``ramming-sim report LOG [--out DIR] [--measured]``: Table 3 and the figures of a run.

LOG is a bag (directory or .mcap) or a CSV in the ship-monitoring layout of
``ramming-sim export``. Prints the rams and the per-band table (and which
rams are in no band for want of an ice thickness, and why); with
``--measured`` the paper's measured Table 3 is set beside it. Writes the PNG
figures of :mod:`ramming_sim.logs.plots` into DIR (default ``<LOG>_report``)
and, for a bag, every ram's figures and GIF of :mod:`ramming_sim.logs.ram_figures`.
The log is only read. An unreadable log, a log without a completed ram or an
unwritable DIR exits 2 with one line (:func:`ramming_sim.cli.main.main`),
DIR before anything is printed or drawn; a damaged bag is reported as far
as it is readable, with a warning.

A DIR that already holds a file the report would write is refused unless
``--overwrite``, before the log is read (:func:`out_files`): which rams a
bag holds is known only once it is read, so for a bag any per-ram figure
(``ram<N>_speed_pitch.png``, ..., ``ram<N>.gif``, whatever N) counts; a
CSV log has none. Other files in DIR are fine.
"""

import os
import sys

from ..logs import report
from ..user_error import UserError
from .outputs import add_overwrite_argument, new_files_in, writable_dir
from .paths import PathArgument


def add_arguments(parser):
    parser.add_argument('log', metavar='LOG', action=PathArgument,
                        help='bag directory, .mcap file or monitoring .csv')
    parser.add_argument('--out', metavar='DIR', action=PathArgument,
                        help='directory for the PNG figures (default: <LOG>_report)')
    parser.add_argument('--measured', action='store_true',
                        help="set the paper's measured Table 3 beside the simulated one")
    add_overwrite_argument(parser)


def out_files(log_path):
    """(names, patterns) of the files the report of ``log_path`` writes into DIR.

    The run's figures by name; for a bag, each ram's as a regular expression
    of the ram number, as they are known before the bag is read.
    """
    from ..logs import plots, ram_figures
    names = tuple(plots.FILES.values())
    return names, () if report.is_monitoring_csv(log_path) else ram_figures.FILE_PATTERNS


def run(args):
    out = args.out or os.path.normpath(args.log).rsplit('.', 1)[0] + '_report'
    names, patterns = out_files(args.log)
    new_files_in(out, '--out', args.overwrite, names, patterns)
    return write(report.load(args.log), args.log, out, args.measured)


def write(log, name, out, measured=False):
    """The report of ``log`` (a loaded ShipLog, read from path ``name``): print it, write ``out``.

    :func:`run` reads the log. ``ramming-sim demo`` calls the same
    :mod:`ramming_sim.logs.report` functions on the log it loaded for the export.
    """
    damage = log.bag.damage if log.bag is not None else None
    ram_list = report.rams(log)
    if not ram_list:
        raise UserError(f'{name}: no completed ram in the log'
                        + (f' (damaged: {damage})' if damage else ''))
    writable_dir(out, '--out')
    if damage:
        print(f'ramming-sim report: warning: {damage}', file=sys.stderr)
    measured = report.read_measured() if measured else None
    print('\n'.join(report.table(log, ram_list, measured)))
    paths = report.figures(log, ram_list, out)
    print()
    for path in paths:
        print(f'wrote {path}')
    return 0
