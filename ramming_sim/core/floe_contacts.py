"""Circle contacts of floes with the hull, the plate and each other.

Floes carry contact circles along their outline, in four evenly spaced runs,
one per side (:func:`~ramming_sim.core.births._fill_circles`); each circle is
tested against the surface of the other body (the hull's lower boundary, the
plate with its crushed seat, or another floe's box). Penetrating circles of
one pair are merged into one contact point and normal, which the impulses of
:mod:`~ramming_sim.core.impulse` resolve. Plate crushing on the hull is
:mod:`~ramming_sim.core.contact`.
"""

import numpy as np

from .circle_runs import add_run_against_line, indices_between, indices_in_box
from .geometry import box_distance, boxes_apart
from .jit import njit
from .model import (
    PLATE,
    PLATE_BOTTOM,
    PLATE_EDGE,
    PLATE_TOP,
    PLATE_WINDOW_OFFSET,
    SHIP,
)
from .seat import window_column

#: a circle deeper than this inside the hull is taken as not touching its lower surface (m)
HULL_DEPTH_LIMIT = 3.0
#: margin of the floe pairs' box test beyond the circle radius (m): rounding in the
#: circle test can never find a contact that the box test has ruled out
BOX_TEST_MARGIN = 1e-6


@njit(cache=True, inline='always')
def hull_normals(world_hull, normals):
    """Outward unit normal of each segment of the hull's lower boundary, into ``normals``."""
    for j in range(world_hull.shape[0] - 1):
        tx, tz = world_hull[j + 1, 0] - world_hull[j, 0], world_hull[j + 1, 1] - world_hull[j, 1]
        length = np.hypot(tx, tz)
        normals[j, 0], normals[j, 1] = tz / length, -tx / length


@njit(cache=True, inline='always')
def _hull_segment(world_hull, x):
    """Index of the segment of the hull's lower boundary over ``x`` (the last one beyond it)."""
    j = 0
    while j < world_hull.shape[0] - 2 and world_hull[j + 1, 0] < x:
        j += 1
    return j


@njit(cache=True, inline='always')
def plate_distance(cx, cz, edge, top, zbot):
    """Signed distance of a point from the plate, and the outward normal.

    ``top`` is the top of the ice column under the point (the crushed seat).
    Numbers only: an array taken here would cost the compiled code its
    reference counting once per contact circle.
    """
    front, below, above = edge - cx, zbot - cz, cz - top
    if front >= below and front >= above:
        return front, -1.0, 0.0
    if below >= above:
        return below, 0.0, -1.0
    return above, 0.0, 1.0


@njit(cache=True, inline='always')
def _add_contact(contacts, n_contacts, a, b, sx, sz, snx, snz, weight, deepest):
    """Store one merged contact: impulse on body ``a`` along n, from body ``b``."""
    if weight <= 0.0:
        return
    norm = np.hypot(snx, snz)
    if norm == 0.0:
        return
    k = n_contacts[0]
    if k >= contacts.shape[0]:
        return
    contacts[k, 0], contacts[k, 1] = a, b
    contacts[k, 2], contacts[k, 3] = sx / weight, sz / weight
    contacts[k, 4], contacts[k, 5] = snx / norm, snz / norm
    contacts[k, 6] = deepest
    n_contacts[0] = k + 1


@njit(cache=True, inline='always')
def _accumulate(acc, depth, wx, wz, nx, nz):
    """Add one penetrating circle to a pair's merged contact, weighted by its depth."""
    acc[0] += depth * wx
    acc[1] += depth * wz
    acc[2] += depth * nx
    acc[3] += depth * nz
    acc[4] += depth
    acc[5] = max(acc[5], depth)


@njit(cache=True, inline='always')
def _floe_circle(q, circles, a, i, c, s):
    """World position of circle ``i`` of floe ``a`` (cos ``c``, sin ``s`` of its angle)."""
    lx, lz = circles[a, i, 0], circles[a, i, 1]
    return q[a, 0] + c * lx - s * lz, q[a, 1] + s * lx + c * lz


@njit(cache=True, inline='always')
def _run_of_side(sides, a, side):
    """(first circle, number of circles) of the run on side ``side`` of floe ``a``.

    The runs are stored one after the other: bottom, right, top, left
    (:func:`~ramming_sim.core.births._fill_circles`).
    """
    first = 0
    for k in range(side):
        first += sides[a, k]
    return first, sides[a, side]


@njit(cache=True, inline='always')
def _spacing(px, pz, ex, ez, last):
    """Step from one circle to the next of a run whose first and last centres are given."""
    return ((ex - px) / last, (ez - pz) / last) if last > 0 else (0.0, 0.0)


@njit(cache=True, inline='always')
def _world_run(q, circles, a, first, last, c, s):
    """The run of circles ``first`` .. ``first + last`` of floe ``a`` in the world.

    A side of the floe's outline (:func:`~ramming_sim.core.births._fill_circles`):
    its first and last centres and the spacing from one circle to the next.
    """
    px, pz = _floe_circle(q, circles, a, first, c, s)
    ex, ez = _floe_circle(q, circles, a, first + last, c, s)
    dx, dz = _spacing(px, pz, ex, ez, last)
    return px, pz, ex, ez, dx, dz


@njit(cache=True, inline='always')
def _outline(q, turn, size, a, corners):
    """World corners of floe ``a``'s outline (4, 2), which holds every circle centre."""
    c, s = turn[a, 0], turn[a, 1]
    hx, hz = 0.5 * size[a, 0], 0.5 * size[a, 1]
    for k in range(4):
        lx = hx if k == 1 or k == 2 else -hx
        lz = hz if k >= 2 else -hz
        corners[k, 0] = q[a, 0] + c * lx - s * lz
        corners[k, 1] = q[a, 1] + s * lx + c * lz


@njit(cache=True, inline='always')
def _clear_of_hull(corners, x0, x1, r, world_hull, normals):
    """True when no circle of radius ``r`` within ``corners`` can touch the hull's lower boundary.

    A circle touches where its distance below the line of the segment over it
    is under ``r`` and over -HULL_DEPTH_LIMIT (:func:`_against_hull`). The
    distance is linear in the centre, so over the outline it lies between its
    values at the corners: for every segment the outline spans, either all of
    it is farther than ``r`` below, or all of it deeper than the limit.
    """
    for j in range(_hull_segment(world_hull, x0), _hull_segment(world_hull, x1) + 1):
        low, high = np.inf, -np.inf
        for k in range(4):
            dist = ((corners[k, 0] - world_hull[j, 0]) * normals[j, 0]
                    + (corners[k, 1] - world_hull[j, 1]) * normals[j, 1])
            low, high = min(low, dist), max(high, dist)
        if low < r + BOX_TEST_MARGIN and high > -HULL_DEPTH_LIMIT - BOX_TEST_MARGIN:
            return False
    return True


@njit(cache=True, inline='always')
def _against_hull(q, turn, circles, sides, a, r, world_hull, normals, acc):
    """Circles of floe ``a`` touching the hull's lower boundary, into ``acc``.

    A circle is tested against the segment of the lower boundary over it
    (``normals`` of :func:`hull_normals`): it touches where its distance below
    that segment's line is under ``r`` and over -HULL_DEPTH_LIMIT (deeper is
    taken as not touching the lower surface). Each side of the floe is a run of evenly
    spaced circles (``sides`` of them per side), so under one segment these
    are one interval of the run, summed in closed form
    (:mod:`~ramming_sim.core.circle_runs`). The distance is linear along a
    run, so a run whose end circles are both beyond the same bound has no
    circle between them that touches, and it is passed over before the
    interval's divisions.
    """
    c, s = turn[a, 0], turn[a, 1]
    n_segments = world_hull.shape[0] - 1
    for side in range(4):
        first, count = _run_of_side(sides, a, side)
        if count == 0:
            continue
        last = count - 1
        px, pz, ex, ez, dx, dz = _world_run(q, circles, a, first, last, c, s)
        x_low, x_high = min(px, ex), max(px, ex)
        for j in range(n_segments):
            left, right = world_hull[j, 0], world_hull[j + 1, 0]
            if right < x_low or left > x_high:
                continue
            ax, az, nx, nz = world_hull[j, 0], world_hull[j, 1], normals[j, 0], normals[j, 1]
            dist0 = (px - ax) * nx + (pz - az) * nz
            dist1 = (ex - ax) * nx + (ez - az) * nz
            if (min(dist0, dist1) > r + BOX_TEST_MARGIN
                    or max(dist0, dist1) < -HULL_DEPTH_LIMIT - BOX_TEST_MARGIN):
                continue
            if j == 0:
                left -= BOX_TEST_MARGIN
            if j == n_segments - 1:
                right += BOX_TEST_MARGIN
            i0, i1 = indices_between(px, dx, left, right, 0, last)
            i0, i1 = indices_between(dist0, dx * nx + dz * nz, -HULL_DEPTH_LIMIT, r, i0, i1)
            if i0 <= i1:
                add_run_against_line(px, pz, dx, dz, i0, i1, r, ax, az, nx, nz, acc)


@njit(cache=True, inline='always')
def _against_plate(m, q, turn, circles, sides, a, r, columns, edge, offset, top, bottom, acc):
    """Circles of floe ``a`` touching the plate, into ``acc``.

    ``columns`` is the seat's window, ``offset`` columns past the edge; the
    ice before it is crushed through (:mod:`~ramming_sim.core.seat`).

    ``top`` is the top of the intact plate's snow (the ice's top where there
    is none): no column top is above it, so a circle farther than ``r``
    ahead of the edge, above the top or below the bottom cannot touch
    (:func:`plate_distance`) and needs no column looked up. On each side's
    run of circles those that can touch are one interval
    (:func:`~ramming_sim.core.circle_runs.indices_in_box`, with a margin for
    rounding); only these are tested, each as before. A column crushed
    through (its top at the bottom) is open water, as for the hull
    (:func:`~ramming_sim.core.contact.crush_plate`): no ice to touch.
    """
    c, s = turn[a, 0], turn[a, 1]
    grow = r + 2.0 * BOX_TEST_MARGIN
    for side in range(4):
        first, count = _run_of_side(sides, a, side)
        if count == 0:
            continue
        px, pz, _, _, dx, dz = _world_run(q, circles, a, first, count - 1, c, s)
        i0, i1 = indices_in_box(px, pz, dx, dz, edge - grow, np.inf, bottom - grow, top + grow,
                                count - 1)
        for i in range(first + i0, first + i1 + 1):
            wx, wz = _floe_circle(q, circles, a, i, c, s)
            if (wx < edge - r - BOX_TEST_MARGIN or wz > top + r + BOX_TEST_MARGIN
                    or wz < bottom - r - BOX_TEST_MARGIN):
                continue
            column = window_column(wx, edge, offset, m.column_spacing)
            if 0 <= column < columns.shape[0]:
                top_here = columns[column]
            else:
                top_here = bottom if column < 0 and offset > 0 else top
            if top_here <= bottom:
                continue
            dist, nx, nz = plate_distance(wx, wz, edge, top_here, bottom)
            depth = r - dist
            if depth > 0.0:
                _accumulate(acc, depth, wx, wz, nx, nz)


@njit(cache=True, inline='always')
def _circles_against_floe(q, turn, size, circles, sides, circle_radius, a, b, sign, acc):
    """Circles of floe ``a`` inside floe ``b``; normals out of ``b`` times ``sign``.

    A circle can reach into ``b`` only with its centre in ``b``'s box grown
    by the radius; in ``a``'s own frame that box lies within a rectangle
    around ``b``'s centre (``reach_x``, ``reach_z``). On each side's run of
    circles those within it are one interval
    (:func:`~ramming_sim.core.circle_runs.indices_in_box`, with a margin for
    rounding); only these are put in world coordinates and tested. A run
    whose end circles both lie beyond one side of that rectangle is passed
    over before the interval's divisions.
    """
    ca, sa = turn[a, 0], turn[a, 1]
    cb, sb = turn[b, 0], turn[b, 1]
    hx, hz = 0.5 * size[b, 0], 0.5 * size[b, 1]
    r = circle_radius[a]
    dx, dz = q[b, 0] - q[a, 0], q[b, 1] - q[a, 1]
    bx, bz = ca * dx + sa * dz, -sa * dx + ca * dz
    cr, sr = abs(ca * cb + sa * sb), abs(ca * sb - sa * cb)
    reach_x = (hx + r) * cr + (hz + r) * sr + BOX_TEST_MARGIN
    reach_z = (hx + r) * sr + (hz + r) * cr + BOX_TEST_MARGIN
    grow_x, grow_z = reach_x + BOX_TEST_MARGIN, reach_z + BOX_TEST_MARGIN
    for side in range(4):
        first, count = _run_of_side(sides, a, side)
        if count == 0:
            continue
        last = count - 1
        px, pz = circles[a, first, 0], circles[a, first, 1]
        ex, ez = circles[a, first + last, 0], circles[a, first + last, 1]
        if (max(px, ex) < bx - grow_x or min(px, ex) > bx + grow_x
                or max(pz, ez) < bz - grow_z or min(pz, ez) > bz + grow_z):
            continue
        sx, sz = _spacing(px, pz, ex, ez, last)
        i0, i1 = indices_in_box(px, pz, sx, sz, bx - grow_x, bx + grow_x, bz - grow_z,
                                bz + grow_z, last)
        for i in range(first + i0, first + i1 + 1):
            if abs(circles[a, i, 0] - bx) > reach_x or abs(circles[a, i, 1] - bz) > reach_z:
                continue
            wx, wz = _floe_circle(q, circles, a, i, ca, sa)
            ex, ez = wx - q[b, 0], wz - q[b, 1]
            lx, lz = cb * ex + sb * ez, -sb * ex + cb * ez
            dist, nlx, nlz = box_distance(lx, lz, hx, hz)
            depth = r - dist
            if depth > 0.0:
                nx, nz = cb * nlx - sb * nlz, sb * nlx + cb * nlz
                _accumulate(acc, depth, wx, wz, nx * sign, nz * sign)


@njit(cache=True, inline='always')
def _floes_apart(q, turn, size, circle_radius, a, b):
    """True when no circle of floe ``a`` or ``b`` can reach into the other (a box test).

    Each floe's circles lie within its outline, and a circle touches the
    other floe only with its centre within that floe's box grown by the
    circle radius (:func:`~ramming_sim.core.geometry.box_distance`); so when
    the two outlines, each grown by the larger radius, are apart, every
    circle test of the pair would find nothing.
    """
    grow = max(circle_radius[a], circle_radius[b]) + BOX_TEST_MARGIN
    return boxes_apart(q[a, 0], q[a, 1], turn[a, 0], turn[a, 1], 0.5 * size[a, 0] + grow,
                       0.5 * size[a, 1] + grow, q[b, 0], q[b, 1], turn[b, 0], turn[b, 1],
                       0.5 * size[b, 0] + grow, 0.5 * size[b, 1] + grow)


@njit(cache=True, inline='always')
def _reach(size, a):
    """Radius of a circle around floe ``a`` that holds all of it (m)."""
    return 0.5 * np.hypot(size[a, 0], size[a, 1])


@njit(cache=True, inline='always')
def floe_contact_buffers(n_bodies, n_hull_points):
    """Work arrays of :func:`detect_floe_contacts`, made once per run of steps, not per step.

    The hull segments' normals, a floe outline's corners, one merged
    contact's sums and each floe's reach (:func:`_reach`).
    """
    return (np.empty((n_hull_points - 1, 2)), np.empty((4, 2)), np.zeros(6),
            np.zeros(n_bodies))


@njit(cache=True, inline='always')
def detect_floe_contacts(m, d, world_hull, turn, buffers):
    """Circle contacts of every live floe with the ship, the plate and other floes.

    They are appended to ``d.contacts``; the caller empties it first. The
    circle tests of a floe against the hull, the plate or another floe run only when a test
    on the outlines (:func:`_clear_of_hull`, the plate's bounds,
    :func:`_floes_apart`) leaves a contact possible: outlines hold every
    circle centre, so these tests never drop a contact the circles would
    find, and the contacts are those of testing every circle. The arrays of
    ``d`` are taken out once: handing ``d`` itself on costs the compiled
    code a reference count per array. ``turn`` holds the cosine and sine of
    each live floe's angle, taken in the step's first stage, once a step, not
    once per test. ``buffers`` are those of :func:`floe_contact_buffers`. Two
    floes farther apart than the sum of their reaches are not tested (squared
    distances: no square root a pair).
    """
    q, size, alive, columns = d.q, d.size, d.alive, d.columns
    edge, bottom = d.plate[PLATE_EDGE], d.plate[PLATE_BOTTOM]
    top = d.plate[PLATE_TOP] + m.snow_depth     # the intact plate's surface, snow and all
    offset = int(d.plate[PLATE_WINDOW_OFFSET])
    circles, circle_radius = d.circles, d.circle_radius
    sides, contacts, n_contacts = d.circle_sides, d.contacts, d.n_contacts
    normals, corners, acc, reach = buffers
    hull_normals(world_hull, normals)
    n = q.shape[0]
    for a in range(1, n):
        if alive[a]:
            reach[a] = _reach(size, a)
    for a in range(1, n):
        if not alive[a]:
            continue
        xa, za = q[a, 0], q[a, 1]
        r = circle_radius[a]
        _outline(q, turn, size, a, corners)
        x0 = min(min(corners[0, 0], corners[1, 0]), min(corners[2, 0], corners[3, 0]))
        x1 = max(max(corners[0, 0], corners[1, 0]), max(corners[2, 0], corners[3, 0]))
        if not _clear_of_hull(corners, x0, x1, r, world_hull, normals):
            acc[:] = 0.0
            _against_hull(q, turn, circles, sides, a, r, world_hull, normals, acc)
            _add_contact(contacts, n_contacts, a, SHIP, acc[0], acc[1], acc[2], acc[3], acc[4],
                         acc[5])
        if xa + reach[a] > edge and za - reach[a] < top:
            acc[:] = 0.0
            _against_plate(m, q, turn, circles, sides, a, r, columns, edge, offset, top, bottom,
                           acc)
            _add_contact(contacts, n_contacts, a, PLATE, acc[0], acc[1], acc[2], acc[3], acc[4],
                         acc[5])
        for b in range(a + 1, n):
            if not alive[b]:
                continue
            apart_x, apart_z, reaches = q[b, 0] - xa, q[b, 1] - za, reach[a] + reach[b]
            if apart_x * apart_x + apart_z * apart_z > reaches * reaches:
                continue
            if _floes_apart(q, turn, size, circle_radius, a, b):
                continue
            acc[:] = 0.0
            _circles_against_floe(q, turn, size, circles, sides, circle_radius, a, b, 1.0, acc)
            _circles_against_floe(q, turn, size, circles, sides, circle_radius, b, a, -1.0, acc)
            _add_contact(contacts, n_contacts, a, b, acc[0], acc[1], acc[2], acc[3], acc[4],
                         acc[5])
