"""Shared pytest setup: a usable ament prefix, DDS isolated on a per-run domain, a Dask cluster."""

import os

import pytest

from ramming_sim.ros_env import ensure_ament_prefix

ensure_ament_prefix()
# scripts/run_tests.sh picks the domain; a bare `pytest` run derives one from its PID.
os.environ.setdefault('ROS_DOMAIN_ID', str(os.getpid() % 100 + 1))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'


@pytest.fixture
def ros_env():
    """Environment for ROS subprocesses: this run's domain, localhost discovery, ament prefix."""
    env = dict(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    return env


@pytest.fixture(scope='module')
def dask_scheduler():
    """Address of a two-worker Dask LocalCluster on the loopback interface."""
    distributed = pytest.importorskip('distributed')
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                  dashboard_address=None, processes=True) as cluster:
        yield cluster.scheduler_address
