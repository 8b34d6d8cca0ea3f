"""Shirase II hull profile in the vertical longitudinal plane, and its hydrostatics.

The 2D model carries every mass, force and inertia per metre of breadth.
The immersed profile of a real hull at its design draft is larger than
displacement / (rho_w * breadth), because the ship narrows towards bow and
stern. So the buoyancy of the immersed profile area is scaled by one
coefficient ``kappa`` (the ratio of the block coefficient to the profile-area
coefficient) chosen so that the ship floats level at its design draft. The
same ``kappa`` scales the waterplane, which gives a heave stiffness
kappa * rho_w * g * L (per metre of breadth), close to that of a real
waterplane coefficient of 0.7-0.8 (see docs/model.md).

Hull frame: x forward from the stern at the design waterline, z up from the
design waterline. Body frame: the same axes with the origin at the centre of
gravity.
"""

from dataclasses import dataclass
import math

import numpy as np

#: angle of the upper bow above the stem knuckle, from the horizontal (deg)
UPPER_BOW_ANGLE_DEG = 70.0
#: overhang of the stern above the waterline behind the aft waterline end (m)
STERN_OVERHANG = 2.0


@dataclass(frozen=True)
class HullGeometry:
    """Derived hull constants (per metre of breadth unless noted)."""

    outline: np.ndarray        # (n, 2) closed profile, body frame, counter-clockwise
    lower: np.ndarray          # (k, 2) lower boundary, body frame, x increasing
    stem_waterline: np.ndarray  # (2,) stem at the design waterline, body frame (the 'bow')
    bow_shoulder: np.ndarray   # (2,) where the EM ice-thickness sensor looks, body frame
    cg_hull: np.ndarray        # (2,) centre of gravity in the hull frame
    kappa: float               # buoyancy scale of the immersed profile area (1)
    mass: float                # kg per m of breadth
    inertia: float             # kg m^2 per m of breadth, pitch, about the CG
    heave_stiffness: float     # N/m per m of breadth at design draft
    pitch_stiffness: float     # N m/rad per m of breadth at design draft, about the CG
    immersed_area: float       # m^2, profile area below the design waterline


def bow_x(pose, stem):
    """World x of the body-frame point ``stem`` (x, z; the stem at the design waterline
    for the arrival point) for a pose (x, z, bow-up pitch), scalars or arrays alike.

    The one definition of where the bow is: the campaign, the autopilot, the
    report and the sim all measure arrival points with it.
    """
    x, _, pitch = pose
    # one sample: math is ten times quicker than numpy
    cos, sin = (math.cos, math.sin) if isinstance(pitch, float) else (np.cos, np.sin)
    return x + cos(pitch) * stem[0] - sin(pitch) * stem[1]


def profile_vertices(ship):
    """Closed hull profile in the hull frame, counter-clockwise, starting at the stern top.

    Stern overhang, aft run from the waterline down to the keel, flat keel,
    the stem at ``stem_angle_deg`` from the forefoot up through the waterline
    to the knuckle, a steeper upper bow to the deck, and the deck.
    """
    draft, length = ship.design_draft, ship.length_waterline
    deck = ship.depth - draft
    tan_stem = math.tan(math.radians(ship.stem_angle_deg))
    knuckle = ship.stem_knuckle_height     # below the deck, a flat keel: ShipParams checks
    forefoot_x = length - draft / tan_stem
    knuckle_x = length + knuckle / tan_stem
    bow_top_x = knuckle_x + (deck - knuckle) / math.tan(math.radians(UPPER_BOW_ANGLE_DEG))
    return np.array([
        (-STERN_OVERHANG, deck),
        (0.0, 0.0),
        (ship.stern_run_length, -draft),
        (forefoot_x, -draft),
        (length, 0.0),
        (knuckle_x, knuckle),
        (bow_top_x, deck),
    ])


def polygon_area_centroid(points):
    """Signed area and centroid of a closed polygon (shoelace formula)."""
    x, z = points[:, 0], points[:, 1]
    xn, zn = np.roll(x, -1), np.roll(z, -1)
    cross = x * zn - xn * z
    area = 0.5 * cross.sum()
    if area == 0.0:
        return 0.0, np.zeros(2)
    cx = ((x + xn) * cross).sum() / (6.0 * area)
    cz = ((z + zn) * cross).sum() / (6.0 * area)
    return area, np.array([cx, cz])


def clip_below(points, level=0.0):
    """The part of a closed polygon with z <= level (Sutherland-Hodgman)."""
    out = []
    n = len(points)
    for i in range(n):
        p, q = points[i], points[(i + 1) % n]
        p_in, q_in = p[1] <= level, q[1] <= level
        if p_in:
            out.append(p)
        if p_in != q_in:
            s = (level - p[1]) / (q[1] - p[1])
            out.append(p + s * (q - p))
    return np.array(out) if out else np.zeros((0, 2))


def build_hull(ship, water):
    """Hull geometry, mass properties and hydrostatic stiffness from ship parameters."""
    hull = profile_vertices(ship)
    immersed = clip_below(hull)
    area, centre_b = polygon_area_centroid(immersed)
    mass = ship.displacement / ship.breadth
    kappa = mass / (water.density * area)
    cg = np.array([centre_b[0], -ship.design_draft + ship.kg])
    inertia = mass * ship.pitch_radius_of_gyration ** 2
    length = ship.length_waterline
    rho_g = water.density * water.gravity
    heave_stiffness = kappa * rho_g * length
    # waterplane second moment about the CG, plus the B-G term (m g (z_B - z_G))
    x_f = 0.5 * length - cg[0]
    second_moment = length ** 3 / 12.0 + length * x_f ** 2
    pitch_stiffness = kappa * rho_g * second_moment + mass * water.gravity * (centre_b[1] - cg[1])
    body = hull - cg
    stem = np.array([length, 0.0]) - cg
    shoulder = np.array([length - 0.25 * length, 0.0]) - cg
    return HullGeometry(outline=body, lower=body.copy(), stem_waterline=stem,
                        bow_shoulder=shoulder, cg_hull=cg, kappa=kappa, mass=mass,
                        inertia=inertia, heave_stiffness=heave_stiffness,
                        pitch_stiffness=pitch_stiffness, immersed_area=area)
