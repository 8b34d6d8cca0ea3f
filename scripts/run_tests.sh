#!/bin/sh
# Run everything CI checks: lint, then the pytest suite, one test at a time: on both
# cores (pytest-xdist -n 2, as make test-fast runs) the timing-bound ROS tests failed in
# a fresh-clone CI run (a queue of 10 diagnostics overrun at factor 6, a 2 s wall timeout
# measured as 1.998 s).
# DDS traffic stays on this machine and on a domain of its own for this run, so
# parallel runs (other checkouts, other users) do not see each other's topics.
set -eu
cd "$(dirname "$0")/.."

ROS_DOMAIN_ID=$(( $$ % 100 + 1 ))
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE
echo "run_tests: ROS_DOMAIN_ID=$ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST"

.venv/bin/ruff check ramming_sim test bench
.venv/bin/python -m pytest -q --durations=30 test
