"""ROS 2 node relaying engine-order telegraph commands to the ship.

Placeholder until the real node lands: parses arguments so --help works, then exits 1.
"""

import argparse
import sys


def main(argv=None):
    """Parse arguments (tolerating --ros-args ...) and report that the node is missing."""
    parser = argparse.ArgumentParser(prog='telegraph', description=__doc__.split('\n')[0])
    parser.parse_known_args(argv)
    print('telegraph: not implemented yet', file=sys.stderr)
    return 1
