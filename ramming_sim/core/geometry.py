"""Compiled 2D geometry: rigid transforms, polygon clipping, area and centroid.

Angles are counter-clockwise in the (x forward, z up) plane, so a positive
angle lifts the bow. Lists of points are (n, 2) arrays.
"""

import numpy as np

from .jit import njit


@njit(cache=True, inline='always')
def to_world(q, local, out):
    """Body-frame points ``local`` of a body at pose ``q`` into world ``out``."""
    c, s = np.cos(q[2]), np.sin(q[2])
    for i in range(local.shape[0]):
        out[i, 0] = q[0] + c * local[i, 0] - s * local[i, 1]
        out[i, 1] = q[1] + s * local[i, 0] + c * local[i, 1]


@njit(cache=True, inline='always')
def point_velocity(v, b, rx, rz):
    """Velocity of the point of body ``b`` at offset (rx, rz) from its centre of mass.

    ``v`` holds the velocities of all bodies (B, 3); indexing it here rather
    than passing a row spares the compiled code a reference-counted view.
    """
    return v[b, 0] - v[b, 2] * rz, v[b, 1] + v[b, 2] * rx


@njit(cache=True, inline='always')
def cross(ax, az, bx, bz):
    """Scalar 2D cross product a x b (positive counter-clockwise, i.e. bow-up)."""
    return ax * bz - az * bx


@njit(cache=True, inline='always')
def immersed_area_centroid(points, n, level):
    """Area and centroid of the part of a closed polygon with z <= level.

    Sutherland-Hodgman clipping against the still-water line, then the
    shoelace formula; this is the buoyancy of any floating body here.
    """
    area = 0.0
    sx = 0.0
    sz = 0.0
    have_first = False
    fx = fz = px = pz = 0.0
    for i in range(n):
        ax, az = points[i, 0], points[i, 1]
        bx, bz = points[(i + 1) % n, 0], points[(i + 1) % n, 1]
        a_in = az <= level
        b_in = bz <= level
        for k in range(2):
            emit = False
            if k == 0 and a_in:
                ex, ez, emit = ax, az, True
            elif k == 1 and a_in != b_in:
                s = (level - az) / (bz - az)
                ex, ez, emit = ax + s * (bx - ax), level, True
            if emit:
                if have_first:
                    c = px * ez - ex * pz
                    area += c
                    sx += (px + ex) * c
                    sz += (pz + ez) * c
                else:
                    fx, fz, have_first = ex, ez, True
                px, pz = ex, ez
    if not have_first:
        return 0.0, 0.0, 0.0
    c = px * fz - fx * pz
    area += c
    sx += (px + fx) * c
    sz += (pz + fz) * c
    if abs(area) < 1e-12:
        return 0.0, 0.0, 0.0
    return 0.5 * area, sx / (3.0 * area), sz / (3.0 * area)


@njit(cache=True, inline='always')
def box_distance(lx, lz, hx, hz):
    """Signed distance from a local point to a centred box, and the outward normal.

    Negative inside (depth to the nearest face). Outside, the largest
    per-axis gap, which is the distance except near corners.
    """
    dx = abs(lx) - hx
    dz = abs(lz) - hz
    if dx > dz:
        return dx, (1.0 if lx >= 0.0 else -1.0), 0.0
    return dz, 0.0, (1.0 if lz >= 0.0 else -1.0)


@njit(cache=True, inline='always')
def _box_reach(ux, uz, c, s, hx, hz):
    """Half-width of a box (half sides hx, hz, axes at cos ``c``, sin ``s``) along (ux, uz)."""
    return hx * abs(c * ux + s * uz) + hz * abs(c * uz - s * ux)


@njit(cache=True, inline='always')
def boxes_apart(x1, z1, c1, s1, hx1, hz1, x2, z2, c2, s2, hx2, hz2):
    """True when two rotated boxes are separated along one of their four axes.

    The separating-axis test of two rectangles: centres (x, z), axes at
    angles with cosine ``c`` and sine ``s``, half sides (hx, hz). False
    means they may overlap.
    """
    dx, dz = x2 - x1, z2 - z1
    for k in range(4):
        if k == 0:
            ux, uz = c1, s1
        elif k == 1:
            ux, uz = -s1, c1
        elif k == 2:
            ux, uz = c2, s2
        else:
            ux, uz = -s2, c2
        if abs(dx * ux + dz * uz) > (_box_reach(ux, uz, c1, s1, hx1, hz1)
                                     + _box_reach(ux, uz, c2, s2, hx2, hz2)):
            return True
    return False
