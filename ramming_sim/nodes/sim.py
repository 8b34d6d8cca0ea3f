"""ROS 2 node integrating the ship-in-ice physics and publishing the ship state.

Placeholder until the real node lands: parses arguments so --help works, then exits 1.
"""

import argparse
import sys


def main(argv=None):
    """Parse arguments (tolerating --ros-args ...) and report that the node is missing."""
    parser = argparse.ArgumentParser(prog='sim', description=__doc__.split('\n')[0])
    parser.parse_known_args(argv)
    print('sim: not implemented yet', file=sys.stderr)
    return 1
