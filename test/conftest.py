"""Shared pytest setup: a usable ament prefix, DDS isolated per xdist worker, a Dask cluster."""

import os

import pytest

from ramming_sim.ros_env import ensure_ament_prefix

ensure_ament_prefix()
# scripts/run_tests.sh picks the domain (1-50); a bare `pytest` run derives one from its PID.
os.environ.setdefault('ROS_DOMAIN_ID', str(os.getpid() % 50 + 1))
# pytest-xdist's workers (gw0, gw1) each take a domain of their own, 50 apart, so that
# their nodes never discover each other and both stay in ROS's safe range (0-101: the
# ports of higher domains fall among Linux's ephemeral ones)
WORKER = os.environ.get('PYTEST_XDIST_WORKER', 'gw0')
os.environ['ROS_DOMAIN_ID'] = str(int(os.environ['ROS_DOMAIN_ID']) + 50 * int(WORKER[2:]))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'


@pytest.fixture
def ros_env():
    """Environment for ROS subprocesses: this run's domain, localhost discovery, ament prefix."""
    env = dict(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    return env


@pytest.fixture
def probe(request):
    """A :class:`ros_helpers.Probe` named after the test module, closed after the test."""
    from ros_helpers import Probe
    probe = Probe(f'{request.module.__name__.rpartition(".")[2]}_probe')
    yield probe
    probe.close()


@pytest.fixture(scope='module')
def dask_scheduler():
    """Address of a two-worker Dask LocalCluster on the loopback interface."""
    distributed = pytest.importorskip('distributed')
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host='127.0.0.1',
                                  dashboard_address=None, processes=True) as cluster:
        yield cluster.scheduler_address
