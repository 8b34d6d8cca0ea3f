"""``ramming-sim report LOG [--out DIR] [--measured]``: Table 3 and the figures of a run.

LOG is a bag (directory or .mcap) or a CSV in the ship-monitoring layout of
``ramming-sim export``. Prints the rams and the per-band table; with
``--measured`` the paper's measured Table 3 is set beside it. Writes the PNG
figures of :mod:`ramming_sim.logs.plots` into DIR (default ``<LOG>_report``)
and, for a bag, every ram's figures and GIF of :mod:`ramming_sim.logs.ram_figures`.
The log is only read. An unreadable log, a log without a completed ram or an
unwritable DIR exits 2 with one line (:func:`ramming_sim.cli.main.main`),
DIR before anything is printed or drawn; a damaged bag is reported as far
as it is readable, with a warning.
"""

import os
import sys

from ..logs import report
from ..user_error import UserError
from .outputs import writable_dir


def add_arguments(parser):
    parser.add_argument('log', help='bag directory, .mcap file or monitoring .csv')
    parser.add_argument('--out', metavar='DIR', help='directory for the PNG figures '
                        '(default: <LOG>_report)')
    parser.add_argument('--measured', action='store_true',
                        help="set the paper's measured Table 3 beside the simulated one")


def run(args):
    return write(report.load(args.log), args.log, args.out, args.measured)


def write(log, name, out=None, measured=False):
    """The report of ``log`` (a loaded ShipLog, read from path ``name``): print it, write DIR.

    :func:`run` reads the log. ``ramming-sim demo`` calls the same
    :mod:`ramming_sim.logs.report` functions on the log it loaded for the export.
    """
    damage = log.bag.damage if log.bag is not None else None
    ram_list = report.rams(log)
    if not ram_list:
        raise UserError(f'{name}: no completed ram in the log'
                        + (f' (damaged: {damage})' if damage else ''))
    out = out or os.path.normpath(name).rsplit('.', 1)[0] + '_report'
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
