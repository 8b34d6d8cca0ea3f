"""The Table 3 protocol of ``ramming-sim validate``: rams drawn per measured band, and their score.

For each thickness band of the paper's Table 3
(``ramming_sim/data/measured_table3.csv``) :func:`draw_rams` draws ``samples``
rams: the electromagnetic (EM) thickness inside the band, with the band's
measured mean and SD (:func:`~ramming_sim.batch.band_thickness.band_distribution`:
the band is where the EM reading put a ram), the initial speed and the thrust
from normal distributions with the band's measured mean and SD (speed is the
band's maximum speed, kt -> m/s; thrust the maximum thrust of the whole ship,
kN, divided by the breadth -> kN/m), the ice properties from the literature
spreads of :data:`PROPERTY_SPREADS` about the scenario's values. Every draw but
the thickness is **clipped** to its allowed range (:mod:`ramming_sim.params`, and
:data:`~ramming_sim.params.RAM_THRUST` for the thrust; an open lower bound to
the next float above it). The limits are eight or more measured SDs away and
the properties' spreads stay positive, so clipping is a guard, not a reshaping.

Each drawn ram is measured as the ship's were: the paper defines penetration
as the distance between the arrival points of a ram and the one before it,
so a sample is two consecutive rams of a campaign in the drawn ice (the
core's :func:`~ramming_sim.core.ram.run_ram`, as
:func:`~ramming_sim.core.ram.run_campaign` runs them) and the second is the
one reported: it meets the crushed seat, or the new edge, that the first
left, as every measured ram after the first did. Its penetration (arrival
minus the first's) and max pitch are the ledger's.
:func:`band_result` sets the simulated mean and SD beside the measured ones
and checks issue 11's targets.
"""

from dataclasses import dataclass, field

import numpy as np

from ..core import NumericalInstabilityError
from ..core.ram import run_ram
from ..core.simulator import Simulator
from ..logs.monitoring import KNOT
from ..logs.report import read_measured
from ..params import RAM_THRUST, limit_of
from .band_thickness import band_distribution
from .cases import BatchInputError
from .montecarlo import spread

#: the bands the targets cover: the five from 3.0 to 5.7 m (issue 11, item 3)
TARGET_LOW, TARGET_HIGH = 3.0, 5.7
#: targets: simulated mean penetration within this fraction of the measured mean ...
PENETRATION_TOLERANCE = 0.30
#: ... and mean max pitch within this many degrees of the measured mean
PITCH_TOLERANCE_DEG = 0.5


@dataclass(frozen=True)
class Spread:
    """How one ice property scatters about the scenario's value, and the reason.

    ``kind`` 'lognormal': mean the scenario's value, SD ``size`` times it (a
    strength or modulus is positive: a normal with a CoV of 0.3 would put one
    draw in 2000 at or below zero); 'half_range': uniform within the
    scenario's value +- ``size``.
    """

    name: str
    kind: str
    size: float
    reason: str

    def draw(self, rng, centre, count):
        if self.kind == 'lognormal':
            sigma = np.sqrt(np.log1p(self.size ** 2))
            return rng.lognormal(np.log(centre) - sigma ** 2 / 2, sigma, count)
        return rng.uniform(centre - self.size, centre + self.size, count)


#: the snow on the ice of Table 3's rams, as the extended model takes it (docs/model.md,
#: "Calibrated a third time"): compacted snow (Mellor 1975: 0.5-0.7 MPa at 450 kg/m^3)
#: whose depth was calibrated with the bow's flare on the 4.5-5.0 m band alone; the EM
#: reading is snow + ice, and the multi-year ice of Lützow-Holm Bay carries a metre or
#: more of it away from the shore (ISOPE-I-11-067), less near it (Uto et al. 2006)
TABLE3_SNOW = {'ice.snow_thickness': 0.5, 'ice.snow_density': 450.0,
               'ice.snow_compressive_strength': 0.7e6}


def protocol_base(base, model, snow_fraction=None, snow_set=False):
    """The scenario the protocol draws about: for the extended model, with Table 3's snow.

    Where neither ``snow_fraction`` nor the scenario's ``ice.snow_thickness``
    gives the snow (``snow_set``: the command line or the user's own scenario
    file set it, 0 included), the extended model takes :data:`TABLE3_SNOW` off
    each EM reading; the paper model none (it took the reading as ice).
    ``--snow-fraction 0`` or ``--set ice.snow_thickness=0`` runs the extended
    model on bare ice.
    """
    if (model == 'extended' and snow_fraction is None and not snow_set
            and base.ice.snow_thickness == 0.0):
        return base.with_values(TABLE3_SNOW)
    return base


#: the spreads of the ice properties between rams, each from the literature
PROPERTY_SPREADS = (
    Spread('ice.flexural_strength', 'lognormal', 0.25,
           "Timco & O'Brien (1994), Flexural strength equation for sea ice, Cold Reg. Sci. "
           'Technol. 22: 939 tests; the scatter about the brine-volume fit is 20-30 % of '
           'the strength'),
    Spread('ice.compressive_strength', 'lognormal', 0.30,
           'Timco & Frederking (1990), Compressive strength of sea ice sheets, Cold Reg. '
           'Sci. Technol. 17, and Timco & Weeks (2010), A review of the engineering '
           'properties of sea ice, Cold Reg. Sci. Technol. 60: at a given porosity and '
           'strain rate the crushing strength scatters by about 30 %'),
    Spread('ice.youngs_modulus', 'lognormal', 0.30,
           "Timco & Weeks (2010): the effective Young's modulus of sea ice from flexure and "
           'in-situ tests scatters by 30 % or more at a given brine volume'),
    Spread('ice.friction', 'half_range', 0.05,
           'Frederking & Barker (2002), Friction of sea ice on steel for condition of '
           'varying speeds, ISOPE: kinetic friction of sea ice on painted steel 0.05-0.15 '
           "(the paper's 0.1 +- 0.05), wet and clean to snow-covered and dry; the ship-ice "
           'friction only: ice on ice (ice.ice_friction) is not what they measured'),
)


def scenario_for_em_thickness(em_thickness, scenario, snow_fraction=None):
    """The scenario of a ram whose EM sensor read ``em_thickness`` m (snow + ice).

    The snow is either a share of the reading, ``snow_fraction`` f (snow f
    times it, ice the rest), or, without one, the scenario's own
    ``ice.snow_thickness`` (0 by default: the whole reading is ice, the plate
    bare, as the paper took it) with the ice the rest of the reading.
    """
    snow = scenario.ice.snow_thickness
    if snow_fraction is not None:
        if snow > 0.0:
            raise BatchInputError(f'--snow-fraction {snow_fraction:g} and ice.snow_thickness = '
                                  f'{snow:g} m both give the snow; give one of them')
        snow = snow_fraction * em_thickness
    if snow >= em_thickness:
        raise BatchInputError(f'ice.snow_thickness = {snow:g} m is not below the EM reading '
                              f'{em_thickness:g} m (snow + ice) of a drawn ram; give less snow')
    ice = limit_of('ice.thickness')
    if snow_fraction is not None and not ice.admits(em_thickness - snow):
        raise BatchInputError(f'--snow-fraction {snow_fraction:g} leaves {em_thickness - snow:.3g}'
                              f' m of ice of the EM reading {em_thickness:g} m of a drawn ram, '
                              f'outside the ice thickness range {ice.text()} m; give less snow')
    return scenario.with_values({'ice.thickness': em_thickness - snow,
                                 'ice.snow_thickness': snow})


def _clip(values, limit):
    low = np.nextafter(limit.low, np.inf) if limit.low_open else limit.low
    return np.clip(values, low, limit.high)


@dataclass(frozen=True)
class BandRam:
    """One drawn ram of the protocol: what was drawn and the scenario it makes."""

    index: int                  # over all bands: orders the table and names the ram
    band: tuple                 # (low, high) of its Table 3 band, m
    em_thickness: float         # m, snow + ice as the EM sensor reads it
    thrust_kn: float            # kN per m of breadth
    scenario: object            # Scenario: thickness, initial speed and the drawn properties
    properties: dict = field(default_factory=dict)   # {dotted name: drawn value}


def draw_rams(band, base, samples, rng, first_index=0, snow_fraction=None):
    """``samples`` :class:`BandRam` of a measured band (see the module docstring).

    ``snow_fraction`` splits each EM reading (:func:`scenario_for_em_thickness`).
    Ice that varies along the track (``ice.thickness_sd`` > 0) varies
    differently under each ram: each draws its own ``ice.thickness_seed``.
    """
    thickness = band_distribution(band.low, band.high, band.mean['thickness'],
                                  band.sd['thickness']).draw(rng, samples)
    speed = _clip(rng.normal(band.mean['max_speed_kt'], band.sd['max_speed_kt'], samples)
                  * KNOT, limit_of('sim.initial_speed'))
    thrust = _clip(rng.normal(band.mean['max_thrust_kn'], band.sd['max_thrust_kn'], samples)
                   / base.ship.breadth, RAM_THRUST)
    centres = base.flat()
    drawn = {s.name: _clip(s.draw(rng, centres[s.name], samples), limit_of(s.name))
             for s in PROPERTY_SPREADS}
    varies = base.ice.thickness_sd > 0.0
    seeds = rng.integers(0, 2 ** 31, samples) if varies else None
    rams = []
    for k in range(samples):
        properties = {name: float(values[k]) for name, values in drawn.items()}
        values = {**properties, 'sim.initial_speed': float(speed[k])}
        if varies:
            values['ice.thickness_seed'] = float(seeds[k])
        scenario = scenario_for_em_thickness(float(thickness[k]), base.with_values(values),
                                             snow_fraction)
        rams.append(BandRam(index=first_index + k, band=(band.low, band.high),
                            em_thickness=float(thickness[k]), thrust_kn=float(thrust[k]),
                            scenario=scenario, properties=properties))
    return rams


def measured_bands(lows=None):
    """Table 3's bands whose lower bounds are in ``lows`` (default: the five targets)."""
    table = read_measured()
    if lows is None:
        return [b for b in table if is_target(b)]
    known = [b.low for b in table]
    for low in lows:
        if low not in known:
            raise BatchInputError(f'--bands {low:g}: no band of Table 3 starts there '
                                  f"(allowed: {', '.join(f'{v:g}' for v in known)})")
    return [b for b in table if b.low in lows]


def is_target(band):
    """Whether the targets cover this band (the five from 3.0 to 5.7 m)."""
    return TARGET_LOW <= band.low and band.high <= TARGET_HIGH


def draw_protocol(bands, base, samples, seed, snow_fraction=None):
    """Every band's rams; each band draws from its own stream of ``seed``.

    The stream is keyed by the band's row in Table 3, so a band's rams do not
    change with the other bands chosen.
    """
    rows = [b.low for b in read_measured()]
    rams = []
    for band in bands:
        rng = np.random.default_rng([seed, rows.index(band.low)])
        rams += draw_rams(band, base, samples, rng, first_index=len(rams),
                          snow_fraction=snow_fraction)
    return rams


def run_band_ram(ram):
    """One drawn ram -> its row (what was drawn, penetration, max pitch, outcome).

    The second of two consecutive rams (module docstring). Outcome
    'stopped', 'timed_out' (the measured ram reached ``sim.ram_time_limit``)
    or 'unstable' (the core's NumericalInstabilityError: no result).
    Top-level, so it pickles to a pool or Dask worker.
    """
    scenario = ram.scenario
    row = {'case': ram.index, 'band_low_m': ram.band[0], 'band_high_m': ram.band[1],
           'em_thickness_m': ram.em_thickness, 'ice_thickness_m': scenario.ice.thickness,
           'snow_thickness_m': scenario.ice.snow_thickness,
           'initial_speed_m_s': scenario.sim.initial_speed,
           'thrust_kN_per_m': ram.thrust_kn, **ram.properties}
    sim = Simulator(scenario)
    thrust = ram.thrust_kn * 1e3
    try:
        first = run_ram(sim, thrust, 1, sim.plate_edge, [])
        result = run_ram(sim, thrust, 2, first.arrival_point, [])
    except NumericalInstabilityError:
        return {**row, 'penetration_m': None, 'max_pitch_deg': None, 'outcome': 'unstable'}
    return {**row, 'penetration_m': result.penetration, 'max_pitch_deg': result.max_pitch_deg,
            'outcome': 'timed_out' if result.timed_out else 'stopped'}


def _four(penetration, pitch):
    return {'penetration_mean_m': penetration[0], 'penetration_sd_m': penetration[1],
            'max_pitch_mean_deg': pitch[0], 'max_pitch_sd_deg': pitch[1]}


def _mean_sd(values):
    stats = spread(values)
    return (stats['mean'], stats['sd']) if stats['n'] else (None, None)


def band_result(band, rows):
    """One band of the JSON: measured and simulated statistics and its targets.

    ``targets`` is None for a band the targets do not cover; a target is
    False when no ram of the band has a result.
    """
    done = [r for r in rows if r['outcome'] != 'unstable']
    pen = _mean_sd([r['penetration_m'] for r in done])
    pitch = _mean_sd([r['max_pitch_deg'] for r in done])
    measured = _four((band.mean['penetration'], band.sd['penetration']),
                     (band.mean['max_pitch_deg'], band.sd['max_pitch_deg']))
    targets = None
    if is_target(band):
        targets = {
            'penetration_within_30_percent': pen[0] is not None and abs(
                pen[0] - band.mean['penetration'])
            <= PENETRATION_TOLERANCE * band.mean['penetration'],
            'max_pitch_within_0_5_deg': pitch[0] is not None and abs(
                pitch[0] - band.mean['max_pitch_deg']) <= PITCH_TOLERANCE_DEG}
    return {'band_low_m': band.low, 'band_high_m': band.high, 'measured': measured,
            'simulated': {**_four(pen, pitch), 'rams': len(done)}, 'targets': targets}


def trends(band_results):
    """Whether simulated penetration falls and max pitch rises across the target bands.

    Strictly, band to band in thickness order; None with fewer than two target
    bands, or when a band has no result.
    """
    means = [b['simulated'] for b in band_results if b['targets'] is not None]
    pen = [m['penetration_mean_m'] for m in means]
    pitch = [m['max_pitch_mean_deg'] for m in means]
    if len(means) < 2 or None in pen:
        return {'penetration_falls_with_thickness': None, 'max_pitch_rises_with_thickness': None}
    return {'penetration_falls_with_thickness': all(a > b for a, b in zip(pen, pen[1:])),
            'max_pitch_rises_with_thickness': all(a < b for a, b in zip(pitch, pitch[1:]))}
