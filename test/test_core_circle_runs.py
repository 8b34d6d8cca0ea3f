"""Circle runs in closed form: the interval of a linear sequence, and the merged contact.

:mod:`ramming_sim.core.circle_runs` replaces a loop over evenly spaced
circles by sums of i and i^2; here both are held against the loop they
replace, on random runs and on the corner cases of the interval.
"""

import numpy as np
import pytest

from ramming_sim.core.circle_runs import add_run_against_line, indices_between, indices_in_box


def _brute_interval(start, step, low, high, first, last):
    inside = [i for i in range(first, last + 1) if low < start + i * step < high]
    return (inside[0], inside[-1]) if inside else None


@pytest.mark.parametrize('seed', range(5))
def test_interval_is_that_of_testing_every_index(seed):
    rng = np.random.default_rng(seed)
    for _ in range(2000):
        start, step = rng.uniform(-5, 5), rng.choice([rng.uniform(-1, 1), 0.0, 1e-12])
        low = rng.uniform(-6, 4)
        high = low + rng.uniform(0, 5)
        first = int(rng.integers(0, 30))
        last = first + int(rng.integers(-1, 60))
        i0, i1 = indices_between(start, step, low, high, first, last)
        expected = _brute_interval(start, step, low, high, first, last)
        if expected is None:
            assert i1 < i0
        else:
            assert (i0, i1) == expected


def test_interval_ends_on_the_bounds_are_excluded():
    # values 0, 1, ..., 10: strictly between 2 and 5 are 3 and 4
    assert indices_between(0.0, 1.0, 2.0, 5.0, 0, 10) == (3, 4)
    assert indices_between(10.0, -1.0, 2.0, 5.0, 0, 10) == (6, 7)
    lo, hi = indices_between(0.0, 1.0, 20.0, 30.0, 0, 10)
    assert hi < lo


@pytest.mark.parametrize('seed', range(3))
def test_box_interval_is_that_of_testing_every_point(seed):
    rng = np.random.default_rng(seed)
    for _ in range(1000):
        px, pz = rng.uniform(-10, 10, 2)
        dx, dz = rng.uniform(-1, 1, 2) * rng.choice([1.0, 0.0], 2)
        x_low, z_low = rng.uniform(-12, 8, 2)
        x_high, z_high = x_low + rng.uniform(0, 10), z_low + rng.uniform(0, 10)
        if rng.uniform() < 0.3:
            x_high = np.inf
        last = int(rng.integers(-1, 60))
        inside = [i for i in range(last + 1)
                  if x_low < px + i * dx < x_high and z_low < pz + i * dz < z_high]
        i0, i1 = indices_in_box(px, pz, dx, dz, x_low, x_high, z_low, z_high, last)
        if inside:
            assert (i0, i1) == (inside[0], inside[-1])
        else:
            assert i1 < i0


def _accumulated(px, pz, dx, dz, i0, i1, r, ax, az, nx, nz):
    """The merged-contact sums of the circles one at a time, as floe_contacts._accumulate does."""
    acc = np.zeros(6)
    for i in range(i0, i1 + 1):
        wx, wz = px + i * dx, pz + i * dz
        depth = r - ((wx - ax) * nx + (wz - az) * nz)
        acc[:5] += depth * np.array([wx, wz, nx, nz, 1.0])
        acc[5] = max(acc[5], depth)
    return acc


@pytest.mark.parametrize('seed', range(5))
def test_run_sums_are_those_of_adding_each_circle(seed):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        angle = rng.uniform(0, 2 * np.pi)
        nx, nz = np.cos(angle), np.sin(angle)
        px, pz = rng.uniform(-150, 150, 2)
        dx, dz = rng.uniform(-0.5, 0.5, 2)
        i0 = int(rng.integers(0, 50))
        i1 = i0 + int(rng.integers(0, 100))
        r = rng.uniform(0.05, 0.5)
        ax, az = px + rng.uniform(-20, 20), pz + rng.uniform(-20, 20)
        got = np.zeros(6)
        add_run_against_line(px, pz, dx, dz, i0, i1, r, ax, az, nx, nz, got)
        expected = _accumulated(px, pz, dx, dz, i0, i1, r, ax, az, nx, nz)
        scale = np.abs(expected).max() + 1.0
        assert got == pytest.approx(expected, abs=1e-11 * scale)
