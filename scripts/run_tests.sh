#!/bin/sh
# Run everything CI checks: lint, then the pytest suite on both cores (pytest-xdist: one
# test file per worker at a time, so a module's fixtures run once; each worker on a DDS
# domain of its own, test/conftest.py).
# DDS traffic stays on this machine and on a domain of its own for this run, so
# parallel runs (other checkouts, other users) do not see each other's topics.
set -eu
cd "$(dirname "$0")/.."

ROS_DOMAIN_ID=$(( $$ % 100 + 1 ))
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE
echo "run_tests: ROS_DOMAIN_ID=$ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST"

.venv/bin/ruff check ramming_sim test bench
.venv/bin/python -m pytest -q -n 2 --dist loadfile --durations=30 test
