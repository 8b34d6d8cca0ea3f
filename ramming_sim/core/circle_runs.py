"""Runs of evenly spaced contact circles against a straight line, summed in closed form.

A floe's circles lie in four runs, one per side of its outline, evenly spaced
along a straight line (:func:`~ramming_sim.core.births._fill_circles`). Against
a straight surface, such as one segment of the hull's lower boundary, the
signed distance of circle i of a run is linear in i, so the circles that
penetrate form one interval of i and their depth-weighted sums (the merged
contact of :func:`~ramming_sim.core.floe_contacts._accumulate`) are sums of i and
i^2: the same contact as testing each circle, for a few operations per run
instead of a few per circle.
"""

import math

from .jit import njit


@njit(cache=True, inline='always')
def _holds(start, step, low, high, i):
    value = start + i * step
    return low < value < high


@njit(cache=True, inline='always')
def indices_between(start, step, low, high, first, last):
    """The i in [first, last] with low < start + i * step < high, as (i0, i1); empty if i1 < i0.

    The values are linear in i, so these i form one interval; its ends come
    from a division and are then checked against the values themselves.
    """
    if first > last:
        return first, last
    if step == 0.0:
        return (first, last) if low < start < high else (first, first - 1)
    a, b = (low - start) / step, (high - start) / step
    if step < 0.0:
        a, b = b, a
    lo = int(math.floor(min(max(a, first - 1.0), last + 1.0))) + 1
    hi = int(math.ceil(min(max(b, first - 1.0), last + 1.0))) - 1
    lo, hi = max(lo, first), min(hi, last)
    while lo <= hi and not _holds(start, step, low, high, lo):
        lo += 1
    while lo > first and lo <= hi + 1 and _holds(start, step, low, high, lo - 1):
        lo -= 1
    while hi >= lo and not _holds(start, step, low, high, hi):
        hi -= 1
    while hi < last and hi >= lo - 1 and _holds(start, step, low, high, hi + 1):
        hi += 1
    return lo, hi


@njit(cache=True, inline='always')
def indices_in_box(px, pz, dx, dz, x_low, x_high, z_low, z_high, last):
    """The i in [0, last] with (px, pz) + i (dx, dz) strictly inside a box, as (i0, i1).

    Both coordinates are linear in i, so these i are one interval (empty if
    i1 < i0): the intersection of :func:`indices_between` along each axis.
    A bound may be infinite.
    """
    i0, i1 = indices_between(px, dx, x_low, x_high, 0, last)
    return indices_between(pz, dz, z_low, z_high, i0, i1)


@njit(cache=True, inline='always')
def _squares_to(n):
    """0^2 + 1^2 + ... + n^2."""
    return n * (n + 1) * (2 * n + 1) / 6.0


@njit(cache=True, inline='always')
def add_run_against_line(px, pz, dx, dz, i0, i1, r, ax, az, nx, nz, acc):
    """Circles i0..i1 of a run against a line, added to a merged contact ``acc``.

    The run's circle i has its centre at (px, pz) + i (dx, dz) and radius
    ``r``; the line passes through (ax, az) with the unit normal (nx, nz)
    pointing away from the body the circles press into. Each circle adds its
    depth r - dist times its centre, times the normal, and its depth, as
    :func:`~ramming_sim.core.floe_contacts._accumulate` does one circle at a time.
    """
    px, pz = px + i0 * dx, pz + i0 * dz
    n = i1 - i0
    depth0 = r - ((px - ax) * nx + (pz - az) * nz)
    delta = dx * nx + dz * nz
    count = n + 1.0
    sum_i = 0.5 * n * count
    sum_ii = _squares_to(n)
    depth = count * depth0 - delta * sum_i
    moment = depth0 * sum_i - delta * sum_ii     # sum of i * depth_i
    acc[0] += depth * px + dx * moment
    acc[1] += depth * pz + dz * moment
    acc[2] += depth * nx
    acc[3] += depth * nz
    acc[4] += depth
    acc[5] = max(acc[5], max(depth0, depth0 - n * delta))
