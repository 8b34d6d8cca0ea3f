"""Body forces: thrust, gravity, buoyancy, radiation damping, resistance, floe drag."""

import numpy as np

from .geometry import immersed_area_centroid, to_world
from .jit import njit


@njit(cache=True, inline='always')
def ship_forces(m, q, v, thrust, world_hull):
    """Force (x, z) and pitch moment about the CG on the ship, per metre of breadth.

    Hydrostatic buoyancy of the immersed hull profile scaled by ``kappa``
    (also with the bow lifted onto the ice), gravity, the constant thrust at
    the CG along the ship's axis, linear radiation damping in heave and
    pitch, and open-water resistance R = c v|v| (zero by default, as in the
    paper).
    """
    to_world(q, m.hull, world_hull)
    area, cx, _ = immersed_area_centroid(world_hull, world_hull.shape[0], 0.0)
    buoyancy = m.kappa * m.water_density * m.gravity * area
    fx = thrust * np.cos(q[2]) - m.resistance * v[0] * abs(v[0])
    fz = buoyancy - m.ship_mass * m.gravity + thrust * np.sin(q[2]) - m.heave_damping * v[1]
    moment = buoyancy * (cx - q[0]) - m.pitch_damping * v[2]
    return fx, fz, moment


@njit(cache=True, inline='always')
def floe_mass(m, length, thickness):
    """Mass of a floe per metre of breadth: its ice and the snow it carries (kg/m).

    Written so that without snow it is the ice's rho_i L h to the last bit.
    """
    return m.ice_density * length * thickness + m.snow_load * length


@njit(cache=True, inline='always')
def floe_forces(m, q, v, length, thickness, c, s, corners):
    """Gravity, buoyancy and quadratic drag (Eq. 7) on one rectangular floe.

    ``c`` and ``s`` are the cosine and sine of its angle (the step takes them
    once for the forces and the contacts, in its first stage).

    Drag acts on the immersed part: the projected length of the rectangle
    across the velocity times the immersed fraction. Rotation is resisted by
    the same quadratic law integrated along the faces,
    M = -C_D rho_w w|w| (L^4 + h^4) / 64.
    """
    hx, hz = 0.5 * length, 0.5 * thickness
    corners[0, 0], corners[0, 1] = -hx, -hz
    corners[1, 0], corners[1, 1] = hx, -hz
    corners[2, 0], corners[2, 1] = hx, hz
    corners[3, 0], corners[3, 1] = -hx, hz
    for i in range(4):
        lx, lz = corners[i, 0], corners[i, 1]
        corners[i, 0] = q[0] + c * lx - s * lz
        corners[i, 1] = q[1] + s * lx + c * lz
    area, cx, _ = immersed_area_centroid(corners, 4, 0.0)
    rho_g = m.water_density * m.gravity
    mass = floe_mass(m, length, thickness)
    buoyancy = rho_g * area
    fx = 0.0
    fz = buoyancy - mass * m.gravity
    moment = buoyancy * (cx - q[0])
    fraction = area / (length * thickness)
    speed = np.hypot(v[0], v[1])
    if speed > 0.0:
        ux, uz = v[0] / speed, v[1] / speed
        # extent of the rectangle across the direction of motion
        projected = length * abs(s * ux - c * uz) + thickness * abs(c * ux + s * uz)
        drag = 0.5 * m.drag_coefficient * m.water_density * projected * fraction * speed
        fx -= drag * v[0]
        fz -= drag * v[1]
    moment -= (m.drag_coefficient * m.water_density * fraction * v[2] * abs(v[2])
               * (length ** 4 + thickness ** 4) / 64.0)
    return fx, fz, moment
