"""Stage 6 of the step: floe births at a bending failure, and retirements.

Compiled like the other stages, so that a whole ram runs in one call; the
breaks are returned as event rows in ``Data.events``, never as callbacks.
"""

import numpy as np

from .hydro import floe_mass
from .ice import crack_distance
from .jit import njit
from .model import (
    MAX_CIRCLES,
    OUT_CAPACITY,
    OUT_CONTACT_WIDTH,
    OUT_NORMAL_SPEED,
    OUT_PLATE_LOAD,
    PLATE_BOTTOM,
    PLATE_BREAKING,
    PLATE_EDGE,
    PLATE_TOP,
    PLATE_WINDOW_OFFSET,
    SHIP,
)
from .seat import shift_columns


@njit(cache=True, inline='always')
def _spaced(low, high, i, n):
    """Point ``i`` of ``n + 1`` evenly spaced from ``low`` to ``high`` (as numpy.linspace)."""
    return high if i == n else low + i * ((high - low) / n)


@njit(cache=True)
def _fill_circles(circles, sides, length, thickness, spacing):
    """Contact circles on a floe outline (body frame); returns (count, radius).

    Centres lie on the rectangle inset by the radius, so the circles just fill
    the outline; the spacing grows if MAX_CIRCLES would not suffice. They come
    in four evenly spaced runs, bottom, right side, top and left side; ``sides``
    receives the number of circles in each.
    """
    spacing = max(spacing, 2.0 * (length + thickness) / (MAX_CIRCLES - 8))
    radius = min(0.5 * spacing, 0.25 * min(length, thickness))
    hx, hz = 0.5 * length - radius, 0.5 * thickness - radius
    nx = max(int(np.ceil(2.0 * hx / spacing)), 1)
    nz = max(int(np.ceil(2.0 * hz / spacing)), 1)
    k = 0
    for i in range(nx + 1):  # bottom, left to right
        circles[k, 0], circles[k, 1] = _spaced(-hx, hx, i, nx), -hz
        k += 1
    for i in range(1, nz):  # right side, upwards
        circles[k, 0], circles[k, 1] = hx, _spaced(-hz, hz, i, nz)
        k += 1
    for i in range(nx + 1):  # top, right to left
        circles[k, 0], circles[k, 1] = _spaced(-hx, hx, nx - i, nx), hz
        k += 1
    for i in range(1, nz):  # left side, downwards
        circles[k, 0], circles[k, 1] = -hx, _spaced(-hz, hz, nz - i, nz)
        k += 1
    sides[0], sides[1], sides[2], sides[3] = nx + 1, nz - 1, nx + 1, nz - 1
    return k, radius


@njit(cache=True)
def retire(d, b):
    """Free floe slot ``b``."""
    d.alive[b] = False
    d.inv_mass[b, :] = 0.0
    d.inv_inertia[b] = 0.0


@njit(cache=True)
def _free_slot(d):
    """A free floe slot; when all are taken, the oldest floe is retired for it."""
    oldest = -1
    for b in range(1, d.q.shape[0]):
        if not d.alive[b]:
            return b
        if oldest < 0 or d.floe_id[b] < d.floe_id[oldest]:
            oldest = b
    retire(d, oldest)
    return oldest


@njit(cache=True)
def spawn_floe(m, d, x, z, length, thickness, angle):
    """A rectangular floe at rest at (x, z), rotated by ``angle``; returns its id."""
    b = _free_slot(d)
    mass = floe_mass(m, length, thickness)
    d.q[b, 0], d.q[b, 1], d.q[b, 2] = x, z, angle
    d.v[b, :] = 0.0
    d.size[b, 0], d.size[b, 1] = length, thickness
    d.inv_mass[b, :] = 1.0 / mass
    d.inv_inertia[b] = 12.0 / (mass * (length ** 2 + thickness ** 2))
    d.n_circles[b], d.circle_radius[b] = _fill_circles(d.circles[b], d.circle_sides[b], length,
                                                       thickness, m.floe_circle_spacing)
    d.alive[b] = True
    d.floe_id[b] = d.next_id[0]
    d.next_id[0] += 1
    return d.floe_id[b]


@njit(cache=True)
def break_plate(m, d):
    """The plate up to the crack becomes a floe; a new vertical edge (Eq. 5, or the cusp).

    The new plate is of the ice not yet reached (``next_plate``); crushing
    beyond the crack, if any, is kept (the seat's columns and the flanks' channel, the
    window re-based on the new edge: :mod:`~ramming_sim.core.seat`). The
    break is recorded in ``events``.
    """
    plate, columns, channel = d.plate, d.columns, d.channel
    edge, top, bottom = plate[PLATE_EDGE], plate[PLATE_TOP], plate[PLATE_BOTTOM]
    length = crack_distance(plate[PLATE_BREAKING], m.cusp_coefficient, m.cusp_speed_coefficient,
                            d.out[OUT_NORMAL_SPEED])
    floe = spawn_floe(m, d, edge + 0.5 * length, 0.5 * (top + bottom), length, top - bottom,
                      0.0)
    k = d.n_events[0]
    e = d.events[k]
    e[0], e[1], e[2] = d.time[0], d.out[OUT_PLATE_LOAD], d.out[OUT_CAPACITY]
    e[3], e[4], e[5], e[6] = edge + length, length, floe, d.out[OUT_CONTACT_WIDTH]
    d.n_events[0] = k + 1
    offset = int(plate[PLATE_WINDOW_OFFSET])
    plate[:] = d.next_plate
    plate[PLATE_EDGE] = edge + length
    new_top = plate[PLATE_TOP]
    shift = int(round(length / m.column_spacing))
    plate[PLATE_WINDOW_OFFSET] = max(offset - shift, 0)
    shift_columns(columns, channel, max(shift - offset, 0), new_top - top,
                  new_top + m.snow_depth)


@njit(cache=True)
def retire_far_floes(m, d):
    """Floes farther than ``retire_distance`` from the ship leave the region of interest."""
    x = d.q[SHIP, 0]
    for b in range(1, d.q.shape[0]):
        if d.alive[b] and (abs(d.q[b, 0] - x) > m.retire_distance
                           or abs(d.q[b, 1]) > m.retire_distance):
            retire(d, b)
