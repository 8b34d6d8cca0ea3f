"""Contact detection: ice-edge crushing (Eqs. 1-3) and circle contacts of floes.

The plate ahead of its edge is a row of ice contact circles, one per column
of width ``column_spacing``; each column keeps the height of its top, so the
ice that the hull has crushed is removed and stays removed (a crushed seat).
The hull carries contact circles along its lower boundary. A column is in
contact where the hull's lower boundary lies within ``contact_tolerance`` of
its top; the crushed area A_c (m^2 per m of breadth) is the length of hull
surface over the columns in contact.

Floes carry contact circles along their outline; each circle is tested
against the surface of the other body (hull, plate or floe). Penetrating
circles of one pair are merged into one contact point and normal.
"""

from numba import njit
import numpy as np

from .geometry import box_distance, cross, point_velocity
from .model import (
    OUT_CONTACT_M,
    OUT_CONTACT_X,
    OUT_CONTACT_Z,
    OUT_CRUSH_LENGTH,
    OUT_FRICTION_M,
    OUT_FRICTION_X,
    OUT_FRICTION_Z,
    OUT_PLATE_VERTICAL,
    OUT_TOUCHING,
    PLATE,
    PLATE_BOTTOM,
    PLATE_EDGE,
    PLATE_TOP,
    SHIP,
)

#: a circle deeper than this inside the hull is taken as not touching its lower surface (m)
HULL_DEPTH_LIMIT = 3.0


@njit(cache=True)
def crush_plate(m, d, world_hull):
    """Crushing force of the plate ice on the ship (Eqs. 1-3), and ice consumption.

    For each column under the hull's lower boundary: where the hull has gone
    below the column top, the ice is crushed down to the hull (consumed).
    Where the hull touches the column and presses into it (normal speed into
    the ice >= 0; crushing is plastic and never pulls or pushes off), the
    column carries F_nom = sigma_c * ds along the inward hull normal (Eq. 1)
    and Coulomb friction f_i F_nom against the sliding speed (Eq. 2). For a
    stem at angle theta this is F_nom (-sin t - f cos t, cos t - f sin t)
    on a ship sliding forward and up (Eq. 3, corrected).
    """
    q, v, out = d.q[SHIP], d.v[SHIP], d.out
    edge, zbot = d.plate[PLATE_EDGE], d.plate[PLATE_BOTTOM]
    s, cols = m.column_spacing, d.columns
    n_lower = world_hull.shape[0]
    first = int((world_hull[0, 0] - edge) / s)
    i0 = max(first, 0)
    i1 = min(int((world_hull[n_lower - 1, 0] - edge) / s) + 1, cols.shape[0])
    # no column top is above the intact plate's; a rising hull segment above this
    # ceiling stays clear of the ice up to its end, so its columns are skipped
    ceiling = d.plate[PLATE_TOP] + m.contact_tolerance + 1e-6
    j = 0
    skip_to = i0
    for i in range(i0, i1):
        if i < skip_to:
            continue
        x = edge + (i + 0.5) * s
        while j < n_lower - 2 and world_hull[j + 1, 0] < x:
            j += 1
        ax, az = world_hull[j, 0], world_hull[j, 1]
        tx, tz = world_hull[j + 1, 0] - ax, world_hull[j + 1, 1] - az
        if tx <= 0.0 or x < ax or x > ax + tx:
            continue
        z_hull = az + (x - ax) * tz / tx
        if z_hull > ceiling and tz >= 0.0:
            skip_to = int((ax + tx - edge) / s - 0.5)
            continue
        top = cols[i]
        if top <= zbot or z_hull - top > m.contact_tolerance:
            continue
        if z_hull <= zbot:
            cols[i] = zbot
            continue
        if z_hull < top:
            cols[i] = z_hull
        length = np.hypot(tx, tz)
        tx, tz = tx / length, tz / length
        nx, nz = tz, -tx  # outward from the hull, into the ice
        rx, rz = x - q[0], z_hull - q[1]
        vx, vz = point_velocity(v, rx, rz)
        out[OUT_TOUCHING] = 1.0
        if vx * nx + vz * nz < 0.0:
            continue
        f_nom = m.compressive_strength * s / tx
        out[OUT_CRUSH_LENGTH] += s / tx
        fx, fz = -nx * f_nom, -nz * f_nom
        out[OUT_CONTACT_X] += fx
        out[OUT_CONTACT_Z] += fz
        out[OUT_CONTACT_M] += cross(rx, rz, fx, fz)
        slide = vx * tx + vz * tz
        scale = min(abs(slide) / m.friction_speed, 1.0) * (1.0 if slide > 0.0 else -1.0)
        gx, gz = -m.friction * f_nom * scale * tx, -m.friction * f_nom * scale * tz
        out[OUT_FRICTION_X] += gx
        out[OUT_FRICTION_Z] += gz
        out[OUT_FRICTION_M] += cross(rx, rz, gx, gz)
        out[OUT_PLATE_VERTICAL] += fz + gz


@njit(cache=True, inline='always')
def hull_distance(cx, cz, world_hull):
    """Signed distance of a point below the hull's lower boundary, and the outward normal."""
    n = world_hull.shape[0]
    if cx < world_hull[0, 0] or cx > world_hull[n - 1, 0]:
        return 1e9, 0.0, 0.0
    j = 0
    while j < n - 2 and world_hull[j + 1, 0] < cx:
        j += 1
    ax, az = world_hull[j, 0], world_hull[j, 1]
    tx, tz = world_hull[j + 1, 0] - ax, world_hull[j + 1, 1] - az
    length = np.hypot(tx, tz)
    nx, nz = tz / length, -tx / length
    return (cx - ax) * nx + (cz - az) * nz, nx, nz


@njit(cache=True, inline='always')
def plate_distance(cx, cz, plate, columns, spacing):
    """Signed distance of a point from the plate (crushed seat included), outward normal."""
    edge, zbot = plate[PLATE_EDGE], plate[PLATE_BOTTOM]
    i = int((cx - edge) / spacing)
    top = plate[PLATE_TOP]
    if 0 <= i < columns.shape[0]:
        top = columns[i]
    front, below, above = edge - cx, zbot - cz, cz - top
    if front >= below and front >= above:
        return front, -1.0, 0.0
    if below >= above:
        return below, 0.0, -1.0
    return above, 0.0, 1.0


@njit(cache=True)
def _add_contact(d, a, b, sx, sz, snx, snz, weight, deepest):
    """Store one merged contact: impulse on body ``a`` along n, from body ``b``."""
    if weight <= 0.0:
        return
    norm = np.hypot(snx, snz)
    if norm == 0.0:
        return
    k = d.n_contacts[0]
    if k >= d.contacts.shape[0]:
        return
    c = d.contacts[k]
    c[0], c[1] = a, b
    c[2], c[3] = sx / weight, sz / weight
    c[4], c[5] = snx / norm, snz / norm
    c[6] = deepest
    d.n_contacts[0] = k + 1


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
def _floe_circle(q, circles, i, c, s):
    """World position of circle ``i`` of a floe at ``q`` (cos ``c``, sin ``s`` of its angle)."""
    lx, lz = circles[i, 0], circles[i, 1]
    return q[0] + c * lx - s * lz, q[1] + s * lx + c * lz


@njit(cache=True)
def _circles_against_floe(d, a, b, sign, acc):
    """Circles of floe ``a`` inside floe ``b``; normals out of ``b`` times ``sign``."""
    ca, sa = np.cos(d.q[a, 2]), np.sin(d.q[a, 2])
    cb, sb = np.cos(d.q[b, 2]), np.sin(d.q[b, 2])
    hx, hz = 0.5 * d.size[b, 0], 0.5 * d.size[b, 1]
    r = d.circle_radius[a]
    for i in range(d.n_circles[a]):
        wx, wz = _floe_circle(d.q[a], d.circles[a], i, ca, sa)
        dx, dz = wx - d.q[b, 0], wz - d.q[b, 1]
        lx, lz = cb * dx + sb * dz, -sb * dx + cb * dz
        dist, nlx, nlz = box_distance(lx, lz, hx, hz)
        depth = r - dist
        if depth > 0.0:
            nx, nz = cb * nlx - sb * nlz, sb * nlx + cb * nlz
            _accumulate(acc, depth, wx, wz, nx * sign, nz * sign)


@njit(cache=True, inline='always')
def _reach(d, a):
    """Radius of a circle around floe ``a`` that holds all of it (m)."""
    return 0.5 * np.hypot(d.size[a, 0], d.size[a, 1])


@njit(cache=True)
def detect_floe_contacts(m, d, world_hull, hull_box):
    """Circle contacts of every live floe with the ship, the plate and other floes."""
    d.n_contacts[0] = 0
    n = d.q.shape[0]
    acc = np.zeros(6)
    for a in range(1, n):
        if not d.alive[a]:
            continue
        reach = _reach(d, a)
        xa, za = d.q[a, 0], d.q[a, 1]
        ca, sa = np.cos(d.q[a, 2]), np.sin(d.q[a, 2])
        r = d.circle_radius[a]
        if (xa + reach > hull_box[0] and xa - reach < hull_box[1]
                and za + reach > hull_box[2] and za - reach < hull_box[3]):
            acc[:] = 0.0
            for i in range(d.n_circles[a]):
                wx, wz = _floe_circle(d.q[a], d.circles[a], i, ca, sa)
                dist, nx, nz = hull_distance(wx, wz, world_hull)
                depth = r - dist
                if depth > 0.0 and dist > -HULL_DEPTH_LIMIT:
                    _accumulate(acc, depth, wx, wz, nx, nz)
            _add_contact(d, a, SHIP, acc[0], acc[1], acc[2], acc[3], acc[4], acc[5])
        if xa + reach > d.plate[PLATE_EDGE] and za - reach < d.plate[PLATE_TOP]:
            acc[:] = 0.0
            for i in range(d.n_circles[a]):
                wx, wz = _floe_circle(d.q[a], d.circles[a], i, ca, sa)
                dist, nx, nz = plate_distance(wx, wz, d.plate, d.columns, m.column_spacing)
                depth = r - dist
                if depth > 0.0:
                    _accumulate(acc, depth, wx, wz, nx, nz)
            _add_contact(d, a, PLATE, acc[0], acc[1], acc[2], acc[3], acc[4], acc[5])
        for b in range(a + 1, n):
            if not d.alive[b]:
                continue
            if np.hypot(d.q[b, 0] - xa, d.q[b, 1] - za) > reach + _reach(d, b):
                continue
            acc[:] = 0.0
            _circles_against_floe(d, a, b, 1.0, acc)
            _circles_against_floe(d, b, a, -1.0, acc)
            _add_contact(d, a, b, acc[0], acc[1], acc[2], acc[3], acc[4], acc[5])
