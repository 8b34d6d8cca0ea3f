"""Flank crushing: the ice the bow's sides crush as the waterlines widen aft (extended model).

The 2D profile is the bow's centreline (stem and keel). A real bow is a
solid whose transverse sections widen upward and aft. Here a section at a
station ``u`` metres behind the bow's front at the ice top is a trapezoid:
top breadth b(u) (the parabolic waterline, :func:`~ramming_sim.core.ice.
waterline_breadth`), sides flared at psi from the vertical, flat bottom on the
centreline profile. Under a uniform crushing pressure sigma_c (the paper's
Eq. 1), the force on the hull is sigma_c times the projections of the wetted
surface in contact (divergence theorem, docs/model.md, "Flank crushing"):

- horizontal, per station of length s: sigma_c s b'(u) h_f, aft, where h_f
  is the height of the sides in contact: the sides widen aft, so they crush
  the ice beside the bow as it advances. The stem alone gives tan(theta)
  times the vertical force; the flanks add this, which does not lift the
  ship: the horizontal energy sink of a real bow (Lindqvist 1989, Riska
  1997, Su et al. 2010 load every waterline point, not the stem only);
- vertical: sigma_c s (b - b_bottom) with b_bottom = b - 2 h_f tan(psi); with
  the bottom's sigma_c s b_bottom, the vertical load is sigma_c s b as in the
  waterline reading, so the plate's load and capacity are unchanged;
- friction f N along the sliding, N the normal force on both sides:
  sigma_c 2 s h_f / (cos(alpha) cos(psi)), alpha the waterline angle.

The sides press while the hull moves into the ice beside it: v . n > 0 for
the outward side normal n = (sin(alpha) cos(psi), -sin(psi)) in the
vertical plane (forward and down); crushing is plastic and never pulls.
With snow on the plate (``ice.snow_thickness``) the sides crush the snow
beside the stem too, at the snow's strength, above the ice they crush.
They crush only ice that is there: each column keeps the breadth of the
channel the flanks have cut over it (``Data.channel``), and sides within it
carry nothing, as the crushed seat keeps the stem's cut (a second ram runs
in its first ram's channel until its waterlines grow wider).
"""

import math

from .ice import waterline_slope
from .jit import njit


@njit(cache=True, inline='always')
def flank_load(m, u, breadth, cut, z_hull, z_top, z_bottom, vx, vz):
    """Forces of one station's flanks on the ship, whole ship (N), and its bottom breadth.

    ``u``: station behind the front at the ice top (m); ``breadth``: the
    waterline breadth there; ``cut``: the breadth of the channel the flanks
    have already crushed there (0 in intact ice); ``z_hull``: the centreline
    bottom; ``z_top`` and ``z_bottom``: the ice; (vx, vz) the hull's velocity
    there. Returns (fx, fz, gx, gz, z_centre, bottom breadth, contact area):
    crushing and friction force, the height where they act, the breadth of
    the flat bottom and the sides' area in contact (m^2). Sides that do not
    press, or lie within the channel (the ice there is gone, as the seat's
    is), carry nothing, and the whole section counts as bottom (the
    waterline reading).
    """
    wet = z_top - max(z_hull, z_bottom)
    snow = z_top + m.snow_depth - max(z_hull, z_top)
    if (wet <= 0.0 and snow <= 0.0) or breadth <= cut:
        return 0.0, 0.0, 0.0, 0.0, z_top, breadth, 0.0
    slope = waterline_slope(u, m.breadth, m.entrance_length)
    half = 0.5 * slope
    norm = math.sqrt(1.0 + half * half)
    sin_a, cos_a = half / norm, 1.0 / norm
    if vx * sin_a * m.flare_cos - vz * m.flare_sin <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, z_top, breadth, 0.0
    height = max(wet, 0.0)
    if m.flare_tan > 0.0:
        height = min(height, 0.5 * breadth / m.flare_tan)
    bottom = breadth - 2.0 * height * m.flare_tan
    s, sigma = m.column_spacing, m.compressive_strength
    fx = -sigma * s * slope * height
    fz = sigma * s * 2.0 * height * m.flare_tan
    area = 2.0 * s * height / (cos_a * m.flare_cos)
    z_centre = z_top - 0.5 * height
    normal = m.hull_friction * sigma * area   # f N
    if snow > 0.0:
        # the snow beside the stem, on the intact ice, at its own strength: the sides'
        # horizontal load and friction; its vertical load is the waterline reading's, borne
        # by the columns (docs/model.md, "Snow")
        sigma_s = sigma * m.snow_strength
        fx_s = -sigma_s * s * slope * snow
        if fx + fx_s != 0.0:
            z_centre = (fx * z_centre + fx_s * (z_top + 0.5 * snow)) / (fx + fx_s)
        fx += fx_s
        area_s = 2.0 * s * snow / (cos_a * m.flare_cos)
        area += area_s
        normal += m.hull_friction * sigma_s * area_s
    speed = math.hypot(vx, vz)
    gx = gz = 0.0
    if speed > 0.0:
        friction = normal * min(speed / m.friction_speed, 1.0) / speed
        gx, gz = -friction * vx, -friction * vz
    return fx, fz, gx, gz, z_centre, bottom, area
