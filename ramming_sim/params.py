"""Scenario parameters: frozen, validated dataclasses (the model's constants).

Every value is SI unless its name says otherwise (``*_deg``). The defaults are
Shirase II (Table 1 of the paper) and the ice of Table 2. A parameter is
addressed by a dotted name ``group.field`` (``ice.thickness``), which is also
its ROS parameter name and its key in ``config/shirase_ii.yaml``.
"""

from dataclasses import asdict, dataclass, field, fields, replace
import math
import re


class ParameterError(ValueError):
    """A parameter is unknown, of the wrong type, or outside its allowed range."""


@dataclass(frozen=True)
class Limit:
    """Allowed range of one parameter, with its unit and meaning for users."""

    low: float
    high: float
    unit: str
    description: str
    low_open: bool = True
    whole: bool = False     # a count or a seed: a whole number, held as a double (ROS)

    def admits(self, value):
        above = value > self.low if self.low_open else value >= self.low
        return above and value <= self.high

    def text(self):
        left = '(' if self.low_open else '['
        return f'{left}{self.low:g}, {self.high:g}]'

    def text_with_unit(self):
        """:meth:`text` and the unit, none for a pure number (unit ``'1'``)."""
        return self.text() if self.unit == '1' else f'{self.text()} {self.unit}'

    def check(self, value, name):
        """``value`` if it is finite and admitted, else ParameterError naming ``name``."""
        if not math.isfinite(value) or not self.admits(value):
            raise ParameterError(f'{name} = {value!r} is outside the allowed range '
                                 f'{self.text_with_unit()} ({self.description})')
        if self.whole and value != math.floor(value):
            raise ParameterError(f'{name} = {value!r} must be a whole number in '
                                 f'{self.text()} ({self.description})')
        return value


def _p(default, low, high, unit, description, low_open=True, whole=False):
    """A dataclass field carrying its allowed range as metadata."""
    return field(default=default,
                 metadata={'limit': Limit(low, high, unit, description, low_open, whole)})


def _yaml_hint(value):
    """Why a number came as text: YAML 1.1 reads ``1e-3`` (no point) as a string, and a
    quoted number is a string too. Nothing for other values (``True``, a word)."""
    if not isinstance(value, str):
        return ''
    text = value.strip()
    if re.fullmatch(r'[-+]?[0-9]+[eE][-+]?[0-9]+', text):
        mantissa, _, exponent = text.lower().partition('e')
        return (' (YAML 1.1 reads an exponent without a decimal point as text: write '
                f'{mantissa}.0e{exponent})')
    try:
        float(text)
    except ValueError:
        return ''
    return f' (a quoted number is text: write {text} without the quotes)'


class _Validated:
    """Base of the parameter groups: check every field against its limit."""

    GROUP = ''

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            name = f'{self.GROUP}.{f.name}'
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f'{name}: expected a number, got {value!r}'
                                     + _yaml_hint(value))
            f.metadata['limit'].check(value, name)
            object.__setattr__(self, f.name, float(value))


@dataclass(frozen=True)
class ShipParams(_Validated):
    """Shirase II principal dimensions (Table 1) and the 2D hull model's choices."""

    GROUP = 'ship'
    length_waterline: float = _p(126.0, 10.0, 500.0, 'm', 'length of the design waterline')
    breadth: float = _p(28.0, 1.0, 100.0, 'm', 'maximum breadth; 2D forces are per metre of it')
    design_draft: float = _p(9.2, 0.5, 30.0, 'm', 'draft at which the ship floats level')
    depth: float = _p(16.0, 1.0, 50.0, 'm', 'moulded depth, keel to deck')
    stem_angle_deg: float = _p(19.0, 5.0, 80.0, 'deg', 'bow (stem) angle from the horizontal')
    stem_knuckle_height: float = _p(3.0, 0.5, 20.0, 'm',
                                    'height above the waterline to which the stem keeps '
                                    'its angle before the steeper upper bow')
    stern_run_length: float = _p(15.0, 0.0, 100.0, 'm',
                                 'horizontal length of the aft run from the keel up to the '
                                 'stern at the waterline', low_open=False)
    displacement: float = _p(20.0e6, 1.0e5, 1.0e9, 'kg', 'displacement of the whole ship')
    kg: float = _p(8.5, 0.0, 50.0, 'm', 'height of the centre of gravity above the keel')
    pitch_radius_of_gyration: float = _p(31.5, 1.0, 200.0, 'm',
                                         'radius of gyration in pitch (about 0.25 L)')
    heave_damping_ratio: float = _p(0.1, 0.0, 1.0, '1',
                                    'radiation damping in heave, fraction of critical',
                                    low_open=False)
    pitch_damping_ratio: float = _p(0.1, 0.0, 1.0, '1',
                                    'radiation damping in pitch, fraction of critical',
                                    low_open=False)
    resistance_coefficient: float = _p(0.0, 0.0, 1.0e5, 'N s^2/m^2 per m of breadth',
                                       "open-water resistance R = c v|v| (0 = the paper's "
                                       'no-resistance assumption)', low_open=False)
    waterline_entrance_angle_deg: float = _p(
        30.0, 5.0, 89.0, 'deg',
        'half-angle of the waterlines at the stem; with a parabolic waterline it sets the '
        'entrance length B / tan(angle) over which the bow widens to the full breadth')
    contact_width: float = _p(0.0, 0.0, 1.0, '1',
                              'which breadth carries the 2D contact force: 1 = the waterline '
                              "breadth of the bow at each contact column (3D-consistent), 0 = "
                              "the whole breadth (the paper's strip)", low_open=False)
    flank_crushing: float = _p(0.0, 0.0, 1.0, '1',
                               "1 = the bow's flared sides crush the ice beside the stem as "
                               'the waterlines widen aft (needs contact_width 1), 0 = the '
                               "paper's stem only", low_open=False)
    flare_angle_deg: float = _p(15.0, 0.0, 80.0, 'deg',
                                "flare of the bow's sides from the vertical in a transverse "
                                'section (flank_crushing)', low_open=False)
    surge_added_mass: float = _p(0.0, 0.0, 1.0, '1',
                                 "added mass of the water in surge, a fraction of the ship's "
                                 "mass (0 = none, the paper; 0.06 by Lamb's spheroid)",
                                 low_open=False)
    heave_added_mass: float = _p(0.0, 0.0, 5.0, '1',
                                 "added mass of the water in heave, a fraction of the ship's "
                                 "mass (0 = none, the paper; 0.9 by Lamb's spheroid)",
                                 low_open=False)
    pitch_added_inertia: float = _p(0.0, 0.0, 5.0, '1',
                                    "added moment of inertia of the water in pitch, a fraction "
                                    "of the ship's (0 = none, the paper; 0.7 by Lamb's spheroid)",
                                    low_open=False)

    def __post_init__(self):
        """Each field in its range, then the hull profile they draw must be a hull.

        The deck above the waterline, the stem's knuckle below the deck (else
        the upper bow has no length) and a flat keel between the aft run and
        the forefoot (:func:`~ramming_sim.core.hull.profile_vertices`).
        """
        super().__post_init__()
        deck = self.depth - self.design_draft
        if deck <= 0.0:
            raise ParameterError(f'ship.depth = {self.depth:g} m must exceed ship.design_draft '
                                 f'= {self.design_draft:g} m, or the deck is under water')
        if self.stem_knuckle_height >= deck:
            raise ParameterError(f'ship.stem_knuckle_height = {self.stem_knuckle_height:g} m '
                                 f'must be below the deck, ship.depth - ship.design_draft = '
                                 f'{deck:g} m above the waterline')
        forefoot = self.length_waterline - self.design_draft / math.tan(
            math.radians(self.stem_angle_deg))
        if forefoot <= self.stern_run_length:
            raise ParameterError(
                f'ship.stern_run_length = {self.stern_run_length:g} m must be shorter than '
                f'where the stem meets the keel, {forefoot:g} m from the stern (ship.'
                'length_waterline, ship.design_draft and ship.stem_angle_deg): no flat keel')

@dataclass(frozen=True)
class IceParams(_Validated):
    """Plate ice and its mechanical properties (Table 2)."""

    GROUP = 'ice'
    thickness: float = _p(4.5, 0.1, 30.0, 'm', 'thickness h of the plate ice (a model of thick '
                          'ice: 0.1 m at least)', low_open=False)
    density: float = _p(916.0, 0.0, 2000.0, 'kg/m^3', 'density of ice')
    youngs_modulus: float = _p(300.0e6, 0.0, 1.0e11, 'Pa', "Young's modulus E")
    flexural_strength: float = _p(0.5e6, 0.0, 1.0e8, 'Pa', 'flexural strength sigma_f')
    compressive_strength: float = _p(0.7e6, 0.0, 1.0e9, 'Pa', 'compressive strength sigma_c')
    friction: float = _p(0.1, 0.0, 1.0, '1', 'ship-ice friction coefficient f_i (Eq. 3)',
                         low_open=False)
    ice_friction: float = _p(0.1, 0.0, 1.0, '1',
                             'ice-ice friction coefficient (floe on floe, floe on plate): '
                             "Table 2's 0.1, the paper's one coefficient; sea ice on sea ice "
                             '0.05-0.5 (Sukhorukov & Loset 2013)',
                             low_open=False)
    restitution: float = _p(0.7, 0.0, 1.0, '1', 'coefficient of restitution epsilon (Eq. 6)',
                            low_open=False)
    drag_coefficient: float = _p(0.5, 0.0, 10.0, '1', 'floe drag coefficient C_D (Eq. 7)',
                                 low_open=False)
    capacity_rate: float = _p(1.5, 0.0, 10.0, '1',
                              'rate effect on the bearing capacity: P times 1 + c |v_n|^0.4 '
                              '(v_n in m/s, c = 1.5 in the Aalto level-ice code, 0 = none)',
                              low_open=False)
    edge_capacity_coefficient: float = _p(
        0.0, 0.0, 20.0, '1',
        "0 = Kashteljan's P spread over the contact width (the paper's plate); above 0 = "
        'C_f of the wedge-failure law C_f sigma_f h^2 for the straight edge (Su et al. 2010: '
        '3.1)', low_open=False)
    cusp_coefficient: float = _p(
        0.0, 0.0, 5.0, '1',
        "0 = the plate cracks at the breaking length of Eq. 5 (the paper's beam); above 0 = "
        "C_l of the wedge's cusp C_l l_c (1 + C_v |v_n|) (Su et al. 2010: 0.3)", low_open=False)
    cusp_speed_coefficient: float = _p(-0.14, -1.0, 1.0, 's/m',
                                       "C_v of that cusp's speed factor (Su et al. 2010: -0.14)",
                                       low_open=False)
    thickness_sd: float = _p(0.0, 0.0, 10.0, 'm',
                             'SD of a random along-track variation of the thickness about '
                             'ice.thickness (0 = uniform ice)', low_open=False)
    thickness_correlation_length: float = _p(
        50.0, 1.0, 1.0e4, 'm', 'correlation length of that variation (the plate resolves one '
        'thickness per floe, 5-25 m: a shorter one is the same ice, sampled ten times a '
        'length)', low_open=False)
    thickness_seed: float = _p(0.0, 0.0, 2.0 ** 31, '1',
                               'seed of that variation (an integer)', low_open=False, whole=True)
    plate_flexure: float = _p(0.0, 0.0, 1.0, '1',
                              '1 = the plate edge deflects under the load as a beam on an '
                              'elastic foundation (extended model), 0 = a rigid edge (the paper)',
                              low_open=False)
    snow_thickness: float = _p(0.0, 0.0, 5.0, 'm',
                               'snow layer on the plate: it loads the plate (lower freeboard) '
                               'and is crushed at its own strength before the ice (0 = bare '
                               "ice, the paper's plate)", low_open=False)
    snow_density: float = _p(350.0, 50.0, 917.0, 'kg/m^3',
                             'density of the snow (Antarctic sea-ice snow: 300-400)')
    snow_compressive_strength: float = _p(0.1e6, 0.0, 1.0e7, 'Pa',
                                          'crushing strength of the snow (0.01-1 MPa for '
                                          'densities 200-500 kg/m^3)')
    wet_fraction: float = _p(0.0, 0.0, 1.0, '1',
                             'fraction of the hull-ice contact wetted by melt water: the '
                             'ship-ice friction is wet_friction there (0 = dry ice)',
                             low_open=False)
    wet_friction: float = _p(0.05, 0.0, 1.0, '1', 'ship-ice friction coefficient of wet ice',
                             low_open=False)


@dataclass(frozen=True)
class WaterParams(_Validated):
    """Sea water and gravity."""

    GROUP = 'water'
    density: float = _p(1010.0, 0.0, 2000.0, 'kg/m^3', 'density of sea water')
    gravity: float = _p(9.8, 0.0, 100.0, 'm/s^2', 'gravitational acceleration')


@dataclass(frozen=True)
class SimParams(_Validated):
    """Numerics and the ram protocol."""

    GROUP = 'sim'
    dt: float = _p(0.0005, 1.0e-5, 0.01, 's', "fixed time step (the paper's 0.0005 s; 1e-5 s "
                   'at least: a ram of 100 s is then 1e7 steps)', low_open=False)
    impulse_duration: float = _p(0.0005, 0.0, 0.1, 's',
                                 'duration that turns an impulse into a peak force')
    initial_speed: float = _p(5.0, -20.0, 20.0, 'm/s', 'ship speed at the start of a ram',
                              low_open=False)
    start_gap: float = _p(7.0, 0.0, 1000.0, 'm',
                          'horizontal gap between the bow and the ice edge at the start of '
                          'a ram', low_open=False)
    ram_time_limit: float = _p(120.0, 0.0, 3600.0, 's', 'a ram longer than this is timed out')
    ram_end_speed: float = _p(0.05, 0.0, 5.0, 'm/s',
                              'astern speed of the centre of gravity that ends a ram')
    ram_end_duration: float = _p(1.0, 0.0, 60.0, 's',
                                 'time the astern speed must last to end a ram')
    ram_stuck_duration: float = _p(10.0, 0.0, 600.0, 's',
                                   'a ram also ends when the ship has stood still (below '
                                   'ram_end_speed) this long, pinned by its thrust (0 = never)',
                                   low_open=False)
    ice_column_spacing: float = _p(0.05, 0.001, 1.0, 'm',
                                   'spacing of the ice contact circles on the plate')
    contact_tolerance: float = _p(0.01, 0.0, 0.5, 'm',
                                  'radius of a contact circle: gap that still counts as '
                                  'touching', low_open=False)
    floe_circle_spacing: float = _p(0.5, 0.01, 5.0, 'm',
                                    'spacing of the contact circles on a floe outline')
    plate_window: float = _p(60.0, 1.0, 1000.0, 'm',
                             'length of plate whose crushing is tracked: a window from the '
                             'edge that rolls on over ice crushed through as the bow goes on')
    max_floes: float = _p(24, 1, 1000, '1', 'most floes alive at once (oldest retired first)',
                          whole=True)
    floe_retire_distance: float = _p(150.0, 1.0, 1.0e4, 'm',
                                     'floes farther than this from the ship are retired')


#: the constant thrust of a ram in the batch tools, kN per m of breadth (Shirase II's
#: largest thrust, 1.6 MN, is 57 kN/m)
RAM_THRUST = Limit(0.0, 200.0, 'kN per m of breadth', 'constant thrust of a ram', low_open=False)


def check_ram_thrust(value, name='thrust'):
    """``value`` (kN/m) if it is a finite thrust within :data:`RAM_THRUST`, else ParameterError."""
    return RAM_THRUST.check(value, name)


GROUPS = {'ship': ShipParams, 'ice': IceParams, 'water': WaterParams, 'sim': SimParams}


@dataclass(frozen=True)
class Scenario:
    """All constants of one simulation: ship, ice, water and numerics."""

    ship: ShipParams = field(default_factory=ShipParams)
    ice: IceParams = field(default_factory=IceParams)
    water: WaterParams = field(default_factory=WaterParams)
    sim: SimParams = field(default_factory=SimParams)

    def __post_init__(self):
        if self.ice.density >= self.water.density:
            raise ParameterError(
                f'ice.density = {self.ice.density:g} must be below water.density = '
                f'{self.water.density:g} kg/m^3, or the ice does not float')
        deck = self.ship.depth - self.ship.design_draft
        top = self.ice.thickness * (1.0 - self.ice.density / self.water.density)
        if top + self.ice.snow_thickness >= deck:
            raise ParameterError(
                f'ice.thickness = {self.ice.thickness:g} m (its freeboard {top:.3g} m) and '
                f'ice.snow_thickness = {self.ice.snow_thickness:g} m reach above the deck, '
                f'{deck:g} m above the waterline (ship.depth - ship.design_draft): the hull '
                'cannot meet such ice')

    def flat(self):
        """All parameters as ``{'group.field': value}``."""
        return {f'{g}.{k}': v for g in GROUPS for k, v in asdict(getattr(self, g)).items()}

    def with_values(self, values):
        """A copy with ``{'group.field': value}`` overrides; unknown names are refused."""
        groups = {g: {} for g in GROUPS}
        for name, value in values.items():
            group, _, key = name.partition('.')
            if group not in GROUPS or key not in _field_names(GROUPS[group]):
                raise ParameterError(f'{name}: unknown parameter (known: {", ".join(names())})')
            groups[group][key] = value
        return replace(self, **{g: replace(getattr(self, g), **kv)
                                for g, kv in groups.items() if kv})


def _field_names(cls):
    return [f.name for f in fields(cls)]


def names():
    """Every parameter's dotted name, in declaration order."""
    return [f'{g}.{k}' for g, cls in GROUPS.items() for k in _field_names(cls)]


def limit_of(name):
    """The :class:`Limit` of a dotted parameter name."""
    group, _, key = name.partition('.')
    return {f.name: f.metadata['limit'] for f in fields(GROUPS[group])}[key]
