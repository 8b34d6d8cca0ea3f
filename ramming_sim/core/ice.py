"""Plate-ice mechanics: freeboard, Eqs. 4-5, the capacity of a spread load, the bow waterline."""

import math

from .jit import njit


def freeboard(thickness, ice_density, water_density, snow_load=0.0):
    """Height of the ice top above still water for a floating plate (m).

    Archimedes for the plate and the snow on it; ``snow_load`` is the snow's
    mass per unit area (kg/m^2, :func:`snow_load`). A uniform load only sinks
    a plate on its water foundation, it does not bend it, so the snow changes
    neither the breaking length nor the capacity. Heavy snow floods the
    plate (a freeboard below 0).
    """
    return thickness * (1.0 - ice_density / water_density) - snow_load / water_density


def snow_load(ice):
    """Mass of the snow on the plate per unit area, rho_s h_s (kg/m^2)."""
    return ice.snow_density * ice.snow_thickness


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


#: largest bending moment of a semi-infinite beam on a Winkler foundation under an end
#: load Q per metre, in units of Q / lambda (Hetenyi 1946): e^(-pi/4) sin(pi/4)
EDGE_MOMENT = math.exp(-math.pi / 4.0) * math.sin(math.pi / 4.0)


def line_capacity(flexural_strength, thickness, characteristic):
    """End line load Q_f (N/m) that breaks a floating strip: 6 M_max / h^2 = sigma_f.

    M_max = EDGE_MOMENT Q / lambda with lambda = 1 / (sqrt(2) l_c), at the
    breaking length of Eq. 5; so Q_f = sigma_f h^2 / (6 sqrt(2) EDGE_MOMENT l_c).
    """
    return flexural_strength * thickness ** 2 / (6.0 * math.sqrt(2.0) * EDGE_MOMENT
                                                 * characteristic)


#: b0 / l_c of :func:`spread_width`: P / (Q_f l_c) = 0.518 * 6 sqrt(2) EDGE_MOMENT
SPREAD_RATIO = bearing_force(1.0, 1.0) / line_capacity(1.0, 1.0, 1.0)


def spread_width(thickness, youngs_modulus, water_density, gravity):
    """b0 (m) of the capacity P (1 + b / b0) of a plate edge loaded over a width b.

    The two published limits: Kashteljan's P (Eq. 4) for a load concentrated
    at the edge (b -> 0), and Q_f b of the beam on elastic foundation behind
    Eq. 5 for a load along a long edge (b >> l_c). The straight line through
    both, P + Q_f b, has b0 = P / Q_f = 0.518 * 6 sqrt(2) EDGE_MOMENT l_c =
    1.417 l_c, independent of sigma_f and h (docs/model.md, "Bending failure").
    """
    return SPREAD_RATIO * characteristic_length(thickness, youngs_modulus, water_density,
                                                gravity)


def edge_capacity(ice, water):
    """(capacity at zero width (N), spread width b0 (m)) of the plate edge, the plate row's pair.

    ``ice.edge_capacity_coefficient`` 0: Kashteljan's P (Eq. 4) spread by
    P (1 + b / b0) (:func:`spread_width`), the paper's plate. Above 0: the
    wedge-failure law of Su et al. (2010), C_f (theta / pi)^2 sigma_f h^2
    (C_f = 3.1 fitted to Lindqvist's 1989 tests), for the straight edge of
    the plate (theta = pi) that a bow loads along its whole contact:
    C_f sigma_f h^2 whatever the width (b0 infinite).
    """
    if ice.edge_capacity_coefficient > 0.0:
        return ice.edge_capacity_coefficient * ice.flexural_strength * ice.thickness ** 2, math.inf
    return (bearing_force(ice.flexural_strength, ice.thickness),
            spread_width(ice.thickness, ice.youngs_modulus, water.density, water.gravity))


#: l_c / breaking length (Eq. 5)
CHARACTERISTIC_PER_BREAKING = 4.0 / (math.pi * math.sqrt(2.0))
#: the cusp's speed factor 1 + C_v |v_n| is held at this least value (see :func:`crack_distance`)
LEAST_CUSP_SPEED_FACTOR = 0.5


@njit(cache=True)
def crack_distance(breaking, cusp_coefficient, cusp_speed_coefficient, normal_speed):
    """How far from the loaded edge the plate cracks (m): the length of the floe it sheds.

    ``cusp_coefficient`` 0: the breaking length of Eq. 5 (``breaking``), the
    largest moment of the beam on elastic foundation under an end load, the
    paper's plate. Above 0: the cusp of the wedge-failure model whose capacity
    the extended model takes (Su, Riska & Moan 2010), R = C_l l_c (1 + C_v |v_n|)
    with C_l = ``cusp_coefficient`` (0.3) and C_v = ``cusp_speed_coefficient``
    (-0.14 s/m) at the load's normal speed ``normal_speed`` (m/s); the speed
    factor is held at :data:`LEAST_CUSP_SPEED_FACTOR` beyond 3.6 m/s, so that
    no speed gives a crack at the edge (the law was fitted at lower speeds).
    """
    if cusp_coefficient <= 0.0:
        return breaking
    factor = max(1.0 + cusp_speed_coefficient * abs(normal_speed), LEAST_CUSP_SPEED_FACTOR)
    return cusp_coefficient * CHARACTERISTIC_PER_BREAKING * breaking * factor


@njit(cache=True, inline='always')
def edge_response_time(breaking, thickness, ice_density, water_density, gravity):
    """Time (s) in which the plate edge takes up its deflection: sqrt(m / k) per unit area.

    Per unit area the plate's mass is rho_i h and the water moving with it
    about rho_w l_c / pi (the added mass of a deflection of half-wavelength
    about pi l_c / 2; an order-of-magnitude estimate); the foundation's
    stiffness is rho_w g. So tau = sqrt((rho_i h / rho_w + l_c / pi) / g),
    whatever the loaded width: about 0.9 s for 3.25 m ice, 1.1 s for 4.73 m
    (derived, docs/model.md, "Plate flexure").
    """
    lc = breaking * CHARACTERISTIC_PER_BREAKING
    return math.sqrt((ice_density * thickness / water_density + lc / math.pi) / gravity)


@njit(cache=True, inline='always')
def bearing_capacity(bearing, spread, width, normal_speed=0.0, rate=0.0):
    """Capacity (N) of the plate edge under a load spread over ``width`` (m).

    ``bearing`` and ``spread`` are the plate row's pair of :func:`edge_capacity`
    (Kashteljan's P and the b0 of :func:`spread_width`, or the wedge law's
    capacity and an infinite b0); a rate effect 1 + rate |v_n|^0.4 (v_n in m/s, the
    normal speed of the hull into the ice) as in the Aalto level-ice code.
    """
    return bearing * (1.0 + width / spread) * (1.0 + rate * abs(normal_speed) ** 0.4)


def entrance_length(ship):
    """Length (m) behind the stem over which a parabolic waterline widens to the breadth.

    Half-breadth y(s) = (B/2) (1 - (1 - s/L_e)^2) has the slope tan(alpha)
    at the stem (s = 0) when L_e = B / tan(alpha).
    """
    return ship.breadth / math.tan(math.radians(ship.waterline_entrance_angle_deg))


@njit(cache=True, inline='always')
def waterline_breadth(s, breadth, entrance):
    """Breadth (m) of the parabolic bow waterline at ``s`` metres behind the stem."""
    if s <= 0.0:
        return 0.0
    if s >= entrance:
        return breadth
    u = 1.0 - s / entrance
    return breadth * (1.0 - u * u)


@njit(cache=True, inline='always')
def waterline_slope(s, breadth, entrance):
    """d(breadth)/ds of the parabolic bow waterline at ``s`` metres behind the stem (1)."""
    if s <= 0.0 or s >= entrance:
        return 0.0
    return 2.0 * breadth * (1.0 - s / entrance) / entrance
