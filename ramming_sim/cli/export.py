"""``ramming-sim export BAG -o log.csv``: a bag as Shirase II's ship-monitoring CSV.

See :mod:`ramming_sim.logs.monitoring` for the columns. The EM column holds
the bag's ``ice_thickness`` readings as they are (0 m is a reading of open
water; a simulated ship's sensor, behind the stem, reads 0 m throughout) and
is empty between them. The bag's scenario record has no place in the layout,
so the report of the CSV has no plate thickness to put its rams in bands by,
as the report of the bag has (it says so). A damaged bag is
exported as far as it is readable, with a warning; an unreadable one exits 2
(:func:`ramming_sim.cli.main.main`). ``-o`` never replaces an existing file
unless ``--overwrite`` is given, and never the bag itself.
"""

import sys

from ..logs.bag_reader import mcap_path
from ..logs.monitoring import write_csv
from ..logs.shiplog import from_bag
from .outputs import add_overwrite_argument, new_file
from .paths import PathArgument


def add_arguments(parser):
    parser.add_argument('bag', metavar='BAG', action=PathArgument,
                        help='bag directory or .mcap file')
    parser.add_argument('-o', '--output', default='-', metavar='CSV', action=PathArgument,
                        help='CSV file to write (default: standard output)')
    add_overwrite_argument(parser)


def run(args):
    if args.output != '-':
        new_file(args.output, '-o', args.overwrite, inputs=[args.bag, mcap_path(args.bag)])
    log = from_bag(args.bag)
    if log.bag.damage:
        print(f'ramming-sim export: warning: {log.bag.damage}', file=sys.stderr)
    if args.output == '-':
        write_csv(log, sys.stdout)
        return 0
    with open(args.output, 'w', newline='', encoding='utf-8') as stream:
        write_csv(log, stream)
    return 0
