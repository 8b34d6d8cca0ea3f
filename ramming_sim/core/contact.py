"""Ice-edge crushing of the plate on the ship (Eqs. 1-3).

The plate ahead of its edge is a row of columns of width ``column_spacing``
(a window that rolls on with the bow: :mod:`~ramming_sim.core.seat`); each
column keeps the height of its top, so the ice that the hull has crushed is
removed and stays removed (a crushed seat). A column is in contact where
the hull's lower boundary lies within ``contact_tolerance`` of its top; the
crushed area A_c (m^2 per m of breadth) is the length of hull surface over the
columns in contact. The floes' circle contacts are
:mod:`~ramming_sim.core.floe_contacts`.
"""

import numpy as np

from .flank import flank_load
from .geometry import cross, point_velocity
from .ice import waterline_breadth
from .jit import njit
from .model import (
    OUT_CONTACT_M,
    OUT_CONTACT_WIDTH,
    OUT_CONTACT_X,
    OUT_CONTACT_Z,
    OUT_CRUSH_LENGTH,
    OUT_FRICTION_M,
    OUT_FRICTION_X,
    OUT_FRICTION_Z,
    OUT_NORMAL_SPEED,
    OUT_PLATE_LOAD,
    OUT_PLATE_TOUCHING,
    OUT_PLATE_VERTICAL,
    OUT_TOUCHING,
    PLATE_BOTTOM,
    PLATE_EDGE,
    PLATE_TOP,
    PLATE_WINDOW_OFFSET,
    SHIP,
)
from .seat import window_column


@njit(cache=True, inline='always')
def _column_load(m, tx, tz):
    """Load of one column in contact with the hull segment along (tx, tz), Eqs. 1-2.

    Returns the unit tangent, the normal out of the hull into the ice, the
    crushed length s / cos(theta), the crushing force -n F_nom with
    F_nom = sigma_c s / cos(theta), and -f_i F_nom, which times the sliding
    direction is the friction force. The same for every column under one
    segment, so :func:`crush_plate` works it out once per segment.
    """
    length = np.hypot(tx, tz)
    ux, uz = tx / length, tz / length
    nx, nz = uz, -ux
    f_nom = m.compressive_strength * m.column_spacing / ux
    friction = -m.hull_friction * f_nom
    return ux, uz, nx, nz, m.column_spacing / ux, -nx * f_nom, -nz * f_nom, friction


@njit(cache=True, inline='always')
def add_ship_load(out, rx, rz, cx, cz, gx, gz):
    """Add a contact force (cx, cz) and a friction force (gx, gz) at lever arm (rx, rz).

    Into the ship's outputs: forces per metre of breadth and their pitch
    moments about the centre of gravity (bow-up positive).
    """
    out[OUT_CONTACT_X] += cx
    out[OUT_CONTACT_Z] += cz
    out[OUT_CONTACT_M] += cross(rx, rz, cx, cz)
    out[OUT_FRICTION_X] += gx
    out[OUT_FRICTION_Z] += gz
    out[OUT_FRICTION_M] += cross(rx, rz, gx, gz)


@njit(cache=True, inline='always')
def front_at_height(world_hull, z):
    """World x of the foremost point of the hull's lower boundary at height ``z``.

    Where the bow's waterline at that height starts: the stem, or the upper
    bow when the bow is pitched down. -inf if the hull does not reach ``z``.
    """
    front = -np.inf
    for j in range(world_hull.shape[0] - 1):
        az, bz = world_hull[j, 1], world_hull[j + 1, 1]
        if az != bz and min(az, bz) <= z <= max(az, bz):
            ax, bx = world_hull[j, 0], world_hull[j + 1, 0]
            front = max(front, ax + (z - az) * (bx - ax) / (bz - az))
    return front


@njit(cache=True, inline='always')
def _add_flank_load(m, out, channel, col, u, width, rx, z_hull, z_ship, z_top, z_bottom, vx,
                    vz):
    """Add the flanks' load of one station (:mod:`~ramming_sim.core.flank`); its bottom breadth.

    Per metre of breadth into the ship's outputs; the vertical part also
    into the plate's load (Newton's third law). Where the sides crush, the
    column's channel widens to the station's breadth.
    """
    fx, fz, gx, gz, z_centre, bottom, area = flank_load(m, u, width, channel[col], z_hull,
                                                        z_top, z_bottom, vx, vz)
    if area > 0.0:
        channel[col] = width
        per = 1.0 / m.breadth
        add_ship_load(out, rx, z_centre - z_ship, fx * per, fz * per, gx * per, gz * per)
        out[OUT_PLATE_VERTICAL] += (fz + gz) * per
        out[OUT_CRUSH_LENGTH] += area * per
    return bottom


@njit(cache=True, inline='always')
def crush_plate(m, q, v, plate, columns, channel, world_hull, out):
    """Crushing force of the plate ice on the ship (Eqs. 1-3), and ice consumption.

    For each column under the hull's lower boundary: where the hull has gone
    below the column top, the ice is crushed down to the hull (consumed).
    Where the hull touches the column and presses into it (normal speed into
    the ice >= 0; crushing is plastic and never pulls or pushes off), the
    column carries F_nom = sigma_c * ds along the inward hull normal (Eq. 1)
    and Coulomb friction f_i F_nom against the sliding speed (Eq. 2). For a
    stem at angle theta this is F_nom (-sin t - f cos t, cos t - f sin t)
    on a ship sliding forward and up (Eq. 3, corrected).

    The 2D force of a column acts over the breadth b of the bow's waterline
    at the ice top, s metres behind the bow's front at that height (a
    parabolic waterline, :func:`~ramming_sim.core.ice.waterline_breadth`);
    with ``contact_width`` 0, over the whole breadth B as in the paper's strip.
    For a bow whose waterlines are the design waterline shifted along the
    stem, this is the exact 3D crushing force: its vertical part is sigma_c
    times the planform area in contact, its horizontal part tan(theta) times
    that (docs/model.md). With ``flank_crushing``, the bow's flared sides
    crush the ice beside it too (:mod:`~ramming_sim.core.flank`): the bottom
    keeps its flat breadth and the sides add a horizontal load.
    The ship's equations take it per metre of breadth (times b / B); the
    plate takes the whole of it (``OUT_PLATE_LOAD``, N): Newton's third law.
    ``OUT_CONTACT_WIDTH`` is the widest b in contact, ``OUT_NORMAL_SPEED``
    the load-weighted speed of the hull into the ice. ``q`` and ``v`` are
    the poses and velocities of the bodies, ``columns`` the column tops; the
    forces on the ship are added to ``out``.
    """
    edge, zbot = plate[PLATE_EDGE], plate[PLATE_BOTTOM]
    offset = int(plate[PLATE_WINDOW_OFFSET])
    s = m.column_spacing
    n_lower = world_hull.shape[0]
    i0 = max(window_column(world_hull[0, 0], edge, offset, s), 0)
    i1 = min(window_column(world_hull[n_lower - 1, 0], edge, offset, s) + 1, columns.shape[0])
    # no column top is above the intact plate's snow; a rising hull segment above this
    # ceiling stays clear of the ice up to its end, so its columns are skipped
    ice_top = plate[PLATE_TOP]
    ceiling = ice_top + m.snow_depth + m.contact_tolerance + 1e-6
    front = front_at_height(world_hull, ice_top)
    # the snow's planform in contact is the bow's waterline at the snow's top, ahead of
    # that at the ice top by the stem's run over the snow's depth
    front_snow = front_at_height(world_hull, ice_top + m.snow_depth) if m.snow_depth > 0.0 \
        else front
    j = 0
    loaded = -1  # the segment whose column load is in ux ... friction_force
    ux = uz = nx = nz = crushed = fx = fz = friction_force = 0.0
    pressing = 0.0
    i = i0
    while i < i1:
        col = i
        i += 1
        x = edge + (col + offset + 0.5) * s
        while j < n_lower - 2 and world_hull[j + 1, 0] < x:
            j += 1
        ax, az = world_hull[j, 0], world_hull[j, 1]
        tx, tz = world_hull[j + 1, 0] - ax, world_hull[j + 1, 1] - az
        if tx <= 0.0 or x < ax or x > ax + tx:
            continue
        z_hull = az + (x - ax) * tz / tx
        if z_hull > ceiling and tz >= 0.0:
            i = max(int((ax + tx - edge) / s - 0.5) - offset, i)
            continue
        top = columns[col]
        if top <= zbot or z_hull - top > m.contact_tolerance:
            continue
        if z_hull <= zbot:
            columns[col] = zbot
            continue
        if z_hull < top:
            columns[col] = z_hull
        if j != loaded:
            ux, uz, nx, nz, crushed, fx, fz, friction_force = _column_load(m, tx, tz)
            loaded = j
        rx, rz = x - q[SHIP, 0], z_hull - q[SHIP, 1]
        vx, vz = point_velocity(v, SHIP, rx, rz)
        out[OUT_TOUCHING] = 1.0
        out[OUT_PLATE_TOUCHING] = 1.0
        # crushing goes top down, so a column whose top is still above the ice's has
        # snow where the hull is: crushed at the snow's strength, over the snow's planform
        in_snow = m.snow_depth > 0.0 and columns[col] > ice_top
        bottom = width = m.breadth
        if m.contact_width > 0.0:
            width = waterline_breadth(front - x, m.breadth, m.entrance_length)
            bottom = width
            if m.flank_crushing > 0.0:
                bottom = _add_flank_load(m, out, channel, col, front - x, width, rx, z_hull,
                                         q[SHIP, 1], plate[PLATE_TOP], zbot, vx, vz)
            if in_snow:
                bottom = width = waterline_breadth(front_snow - x, m.breadth,
                                                   m.entrance_length)
        v_n = vx * nx + vz * nz
        if v_n < 0.0:
            continue
        share, share_bottom = width / m.breadth, bottom / m.breadth
        pressure = share_bottom * m.snow_strength if in_snow else share_bottom
        out[OUT_CONTACT_WIDTH] = max(out[OUT_CONTACT_WIDTH], width)
        slide = vx * ux + vz * uz
        scale = min(abs(slide) / m.friction_speed, 1.0) * (1.0 if slide > 0.0 else -1.0)
        cx, cz = pressure * fx, pressure * fz
        gx = pressure * friction_force * scale * ux
        gz = pressure * friction_force * scale * uz
        out[OUT_CRUSH_LENGTH] += share_bottom * crushed
        add_ship_load(out, rx, rz, cx, cz, gx, gz)
        out[OUT_PLATE_VERTICAL] += cz + gz
        out[OUT_NORMAL_SPEED] += v_n * share
        pressing += share
    out[OUT_PLATE_LOAD] = out[OUT_PLATE_VERTICAL] * m.breadth
    if pressing > 0.0:
        out[OUT_NORMAL_SPEED] /= pressing
