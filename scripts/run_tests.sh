#!/bin/sh
# Run everything CI checks: lint, then the pytest suite on both cores (pytest-xdist, one
# worker per core, each test file on one worker: a file's module fixtures, such as the
# demo run, are made once). Each worker talks DDS on a domain of its own (test/conftest.py).
# DDS traffic stays on this machine and on a domain of its own for this run, so
# parallel runs (other checkouts, other users) do not see each other's topics.
set -eu
cd "$(dirname "$0")/.."

ROS_DOMAIN_ID=$(( $$ % 50 + 1 ))
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE
echo "run_tests: ROS_DOMAIN_ID=$ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST"

.venv/bin/ruff check ramming_sim test bench scripts
.venv/bin/python -m pytest -q -n 2 --dist loadfile --durations=30 test
