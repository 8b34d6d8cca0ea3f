"""ROS 2 node recording simulation topics to an MCAP bag.

Placeholder until the real node lands: parses arguments so --help works, then exits 1.
"""

import argparse
import sys


def main(argv=None):
    """Parse arguments (tolerating --ros-args ...) and report that the node is missing."""
    parser = argparse.ArgumentParser(prog='recorder', description=__doc__.split('\n')[0])
    parser.parse_known_args(argv)
    print('recorder: not implemented yet', file=sys.stderr)
    return 1
