"""Plate-ice mechanics of the paper: freeboard, Eq. 4 and Eq. 5."""

import math


def freeboard(thickness, ice_density, water_density):
    """Height of the ice top above still water for a floating plate (m)."""
    return thickness * (1.0 - ice_density / water_density)


def characteristic_length(thickness, youngs_modulus, water_density, gravity):
    """l_c = (E h^3 / (12 rho_w g))^(1/4), Eq. 5 (m)."""
    return (youngs_modulus * thickness ** 3 / (12.0 * water_density * gravity)) ** 0.25


def breaking_length(thickness, youngs_modulus, water_density, gravity):
    """Distance of the crack from the loaded edge, x = (pi/4) sqrt(2) l_c, Eq. 5 (m).

    Maximum bending moment of a semi-infinite beam on an elastic (Winkler)
    foundation under an edge load.
    """
    lc = characteristic_length(thickness, youngs_modulus, water_density, gravity)
    return math.pi / 4.0 * math.sqrt(2.0) * lc


def bearing_force(flexural_strength, thickness):
    """Kashteljan's bearing capacity P = 0.518 sigma_f h^2, Eq. 4 (N, a whole force)."""
    return 0.518 * flexural_strength * thickness ** 2
