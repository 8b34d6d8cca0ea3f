"""``ramming-sim export BAG -o log.csv``: a bag as Shirase II's ship-monitoring CSV.

See :mod:`ramming_sim.logs.monitoring` for the columns. A damaged bag is
exported as far as it is readable, with a warning; an unreadable one exits 2.
"""

import sys

from mcap.exceptions import McapError

from ..logs.bag_reader import BagError
from ..logs.monitoring import write_csv
from ..logs.shiplog import from_bag


def add_arguments(parser):
    parser.add_argument('bag', help='bag directory or .mcap file')
    parser.add_argument('-o', '--output', default='-', metavar='CSV',
                        help='CSV file to write (default: standard output)')


def run(args):
    try:
        log = from_bag(args.bag)
    except (BagError, McapError) as error:
        print(f'ramming-sim export: {error}', file=sys.stderr)
        return 2
    if log.bag.damage:
        print(f'ramming-sim export: warning: {log.bag.damage}', file=sys.stderr)
    if args.output == '-':
        write_csv(log, sys.stdout)
        return 0
    try:
        with open(args.output, 'w', newline='', encoding='utf-8') as stream:
            write_csv(log, stream)
    except OSError as error:
        print(f'ramming-sim export: {args.output}: {error.strerror}', file=sys.stderr)
        return 2
    return 0
