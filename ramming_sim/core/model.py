"""Model (constants) and Data (mutable state) of the simulation, as arrays.

As MuJoCo separates mjModel and mjData: :class:`Model` is built once from a
:class:`~ramming_sim.params.Scenario` and never changes during a run;
:class:`Data` holds every mutable array the step writes. Both are
NamedTuples of floats and numpy arrays so the compiled step takes them as
they are.

Bodies: index 0 is the ship, 1..max_floes are floe slots. The intact plate
is not a body: it has no motion and an infinite mass.
"""

import math
from typing import NamedTuple

import numpy as np

from .hull import build_hull
from .ice import breaking_length, edge_capacity, entrance_length, freeboard, snow_load
from .plate_edge import table_for

SHIP = 0
#: index of the plate as the second body of a contact
PLATE = -1
#: most contact circles on one floe outline
MAX_CIRCLES = 512
#: step outputs (per-step force on the ship, N per m of breadth, N m per m)
OUT_CONTACT_X, OUT_CONTACT_Z, OUT_CONTACT_M = 0, 1, 2
OUT_FRICTION_X, OUT_FRICTION_Z, OUT_FRICTION_M = 3, 4, 5
OUT_PLATE_VERTICAL, OUT_CRUSH_LENGTH, OUT_TOUCHING = 6, 7, 8
#: whole-ship vertical load on the plate (N), the waterline breadth at the contact (m),
#: the load-weighted normal speed into the ice (m/s), plate and floe contact flags
OUT_PLATE_LOAD, OUT_CONTACT_WIDTH, OUT_NORMAL_SPEED = 9, 10, 11
OUT_PLATE_TOUCHING, OUT_FLOE_TOUCHING = 12, 13
#: the plate's capacity (N) for the contact of the step, set by the failure stage
OUT_CAPACITY = 14
N_OUT = 15


class Model(NamedTuple):
    """Constants of one run (SI, per metre of breadth)."""

    dt: float
    gravity: float
    water_density: float
    # ship
    ship_mass: float            # kg, the hull's own (its weight)
    ship_inertia: float         # kg m^2, the hull's own
    kappa: float
    hull: np.ndarray            # (n, 2) closed outline, body frame
    heave_damping: float        # N s/m
    pitch_damping: float        # N m s
    resistance: float           # N s^2/m^2
    breadth: float              # m, whole breadth B (2D forces are per metre of it)
    entrance_length: float      # m, length over which the waterline widens to B
    contact_width: float        # 1: forces over the waterline breadth at the contact, 0: over B
    capacity_rate: float        # c of the rate factor 1 + c |v_n|^0.4 on the capacity
    cusp_coefficient: float     # C_l of the cusp C_l l_c (1 + C_v |v_n|); 0: Eq. 5's length
    cusp_speed_coefficient: float   # C_v, s/m
    flank_crushing: float       # 1: the bow's flared sides crush the ice beside it, 0: off
    flare_tan: float            # tan, cos, sin of the sides' flare from the vertical
    flare_cos: float
    flare_sin: float
    plate_flexure: float        # 1: the plate edge deflects under its load, 0: rigid
    edge_compliance: np.ndarray  # the edge's c(b / l_c), plate_edge.table_for
    stop_at_break: float        # 1: the compiled loop returns after each break (a profile)
    # ice material
    ice_density: float
    compressive_strength: float
    friction: float             # ice-ice friction coefficient
    hull_friction: float        # ship-ice friction coefficient, dry and wet parts weighted
    snow_depth: float           # m of snow on the plate's top
    snow_strength: float        # its crushing strength over the ice's, sigma_s / sigma_c
    snow_load: float            # kg/m^2 of snow, carried by the plate and by its floes
    restitution: float
    drag_coefficient: float
    impulse_duration: float
    # numerics
    column_spacing: float
    contact_tolerance: float
    friction_speed: float       # m/s below which friction is proportional to sliding speed
    position_correction: float  # fraction of penetration removed per step
    impulse_iterations: int     # passes over the contacts per step (jammed floes)
    separation_speed: float     # m/s, largest speed used to push overlapping bodies apart
    floe_circle_spacing: float  # m
    retire_distance: float      # m from the ship beyond which floes are retired
    penetration_slop: float     # m of penetration left uncorrected


class Data(NamedTuple):
    """Mutable state: bodies, plate and per-step outputs."""

    time: np.ndarray        # (1,) s
    q: np.ndarray           # (B, 3) x, z, pitch angle (rad, bow-up positive)
    v: np.ndarray           # (B, 3) vx, vz, angular rate (rad/s)
    inv_mass: np.ndarray    # (B, 2) 1/kg per m of breadth along x and z (the ship's with
    #                         its added masses); 0 for empty slots
    inv_inertia: np.ndarray  # (B,)
    size: np.ndarray        # (B, 2) floe length and thickness (m)
    alive: np.ndarray       # (B,) bool
    circles: np.ndarray     # (B, MAX_CIRCLES, 2) floe contact circles, body frame
    n_circles: np.ndarray   # (B,) int
    circle_sides: np.ndarray  # (B, 4) int, circles on each side: bottom, right, top, left
    circle_radius: np.ndarray  # (B,) m
    floe_id: np.ndarray     # (B,) int, stable id of the floe in each slot
    next_id: np.ndarray     # (1,) int, id of the next floe born
    plate: np.ndarray       # (9,) edge x, top z, bottom z, thickness, P (N), breaking length,
    #                         spread width b0 (m) of the capacity P (1 + b / b0), deflection,
    #                         the window's offset (columns)
    next_plate: np.ndarray  # (9,) the same for ice not yet reached (after the next crack)
    columns: np.ndarray     # (N,) top z of each column of the window ahead of the edge: of
    #                         its snow, or of its ice where the snow is gone (a crushed seat)
    channel: np.ndarray     # (N,) breadth (m) at the ice top of the channel the bow's flanks
    #                         have crushed over each column: 0 where they have not been
    events: np.ndarray      # (E, 7) breaks: time, load (N), capacity (N), crack x, floe length,
    #                         floe id, contact width (m)
    n_events: np.ndarray    # (1,) int
    out: np.ndarray         # (N_OUT,) outputs of the last step
    contacts: np.ndarray    # (C, 12) a, b, px, pz, nx, nz, depth, j_n, j_t, target v_n, k_n, k_t
    n_contacts: np.ndarray  # (1,) int


PLATE_EDGE, PLATE_TOP, PLATE_BOTTOM, PLATE_THICKNESS, PLATE_BEARING, PLATE_BREAKING = range(6)
PLATE_SPREAD = 6
#: how far the edge is deflected down by the plate's load (m, extended model's flexure)
PLATE_DEFLECTION = 7
#: column spacings from the edge to the first column of the seat's window (core/seat.py)
PLATE_WINDOW_OFFSET = 8
PLATE_FIELDS = 9
#: most break events held between two calls of the compiled loop
MAX_EVENTS = 16


def build_model(scenario):
    """The constant :class:`Model` and the :class:`HullGeometry` of a scenario."""
    ship, ice, water, sim = scenario.ship, scenario.ice, scenario.water, scenario.sim
    hull = build_hull(ship, water)
    _, heave_mass, pitch_inertia = effective_masses(ship, hull.mass, hull.inertia)
    model = Model(
        dt=sim.dt, gravity=water.gravity, water_density=water.density,
        ship_mass=hull.mass, ship_inertia=hull.inertia, kappa=hull.kappa,
        hull=np.ascontiguousarray(hull.outline),
        heave_damping=2.0 * ship.heave_damping_ratio * math.sqrt(hull.heave_stiffness
                                                                 * heave_mass),
        pitch_damping=2.0 * ship.pitch_damping_ratio * math.sqrt(
            max(hull.pitch_stiffness, 0.0) * pitch_inertia),
        resistance=ship.resistance_coefficient, breadth=ship.breadth,
        entrance_length=entrance_length(ship), contact_width=ship.contact_width,
        capacity_rate=ice.capacity_rate, cusp_coefficient=ice.cusp_coefficient,
        cusp_speed_coefficient=ice.cusp_speed_coefficient, flank_crushing=ship.flank_crushing,
        flare_tan=math.tan(math.radians(ship.flare_angle_deg)),
        flare_cos=math.cos(math.radians(ship.flare_angle_deg)),
        flare_sin=math.sin(math.radians(ship.flare_angle_deg)),
        plate_flexure=ice.plate_flexure, edge_compliance=table_for(ice.plate_flexure),
        stop_at_break=0.0,
        ice_density=ice.density, compressive_strength=ice.compressive_strength,
        friction=ice.ice_friction,
        hull_friction=(1.0 - ice.wet_fraction) * ice.friction
        + ice.wet_fraction * ice.wet_friction,
        snow_depth=ice.snow_thickness,
        snow_strength=ice.snow_compressive_strength / ice.compressive_strength,
        snow_load=snow_load(ice), restitution=ice.restitution,
        drag_coefficient=ice.drag_coefficient, impulse_duration=sim.impulse_duration,
        column_spacing=sim.ice_column_spacing, contact_tolerance=sim.contact_tolerance,
        friction_speed=0.01, position_correction=0.2, impulse_iterations=8,
        separation_speed=0.2, penetration_slop=0.005,
        floe_circle_spacing=sim.floe_circle_spacing, retire_distance=sim.floe_retire_distance)
    return model, hull


def new_data(scenario, model):
    """Fresh state: no floes, an intact plate whose edge is at x = 0, the ship at rest."""
    n_bodies = 1 + int(scenario.sim.max_floes)
    n_columns = int(math.ceil(scenario.sim.plate_window / scenario.sim.ice_column_spacing))
    data = Data(
        time=np.zeros(1), q=np.zeros((n_bodies, 3)), v=np.zeros((n_bodies, 3)),
        inv_mass=np.zeros((n_bodies, 2)), inv_inertia=np.zeros(n_bodies),
        size=np.zeros((n_bodies, 2)), alive=np.zeros(n_bodies, dtype=np.bool_),
        circles=np.zeros((n_bodies, MAX_CIRCLES, 2)),
        n_circles=np.zeros(n_bodies, dtype=np.int64),
        circle_sides=np.zeros((n_bodies, 4), dtype=np.int64), circle_radius=np.zeros(n_bodies),
        floe_id=np.zeros(n_bodies, dtype=np.int64), next_id=np.ones(1, dtype=np.int64),
        plate=np.zeros(PLATE_FIELDS), next_plate=np.zeros(PLATE_FIELDS),
        columns=np.zeros(n_columns), channel=np.zeros(n_columns),
        events=np.zeros((MAX_EVENTS, 7)), n_events=np.zeros(1, dtype=np.int64),
        out=np.zeros(N_OUT),
        contacts=np.zeros((4 * n_bodies * n_bodies, 12)), n_contacts=np.zeros(1, np.int64))
    data.alive[SHIP] = True
    surge_mass, heave_mass, pitch_inertia = effective_masses(scenario.ship, model.ship_mass,
                                                             model.ship_inertia)
    data.inv_mass[SHIP] = 1.0 / surge_mass, 1.0 / heave_mass
    data.inv_inertia[SHIP] = 1.0 / pitch_inertia
    data.plate[:] = plate_row(scenario.ice, scenario.water, 0.0)
    data.next_plate[:] = data.plate
    data.columns[:] = data.plate[PLATE_TOP] + model.snow_depth
    return data


def plate_row(ice, water, edge_x):
    """The ``plate`` row of an intact plate of the given ice with its edge at ``edge_x``."""
    top = freeboard(ice.thickness, ice.density, water.density, snow_load(ice))
    capacity, spread = edge_capacity(ice, water)
    return (edge_x, top, top - ice.thickness, ice.thickness, capacity,
            breaking_length(ice.thickness, ice.youngs_modulus, water.density, water.gravity),
            spread, 0.0, 0.0)


def effective_masses(ship, mass, inertia):
    """m + a_11, m + a_33, I + a_55: the ship's ``mass`` and ``inertia`` with the water it moves.

    The added masses are fractions of the hull's own mass and inertia
    (``ship.surge_added_mass``, ``ship.heave_added_mass``,
    ``ship.pitch_added_inertia``), constant (the impact's high-frequency
    limit) and along the world axes (the ship pitches by a few degrees at
    most; the surge-pitch coupling terms are left out). They resist
    acceleration only: the weight is the hull's own. The integration and the
    impulses use their inverses, the damping ratios are of them.
    """
    return (mass * (1.0 + ship.surge_added_mass), mass * (1.0 + ship.heave_added_mass),
            inertia * (1.0 + ship.pitch_added_inertia))
