"""Table 3 of the paper from a log: rams split by the core's ram-end rule, then statistics.

A ram's samples run from its start to the sample at which
:class:`~ramming_sim.core.ram.RamEnd` ends it, fed with the along-track velocity
of the centre of gravity and whether ice loads the ship (nonzero ``ice_force``).
Where rams start, by what the log holds:

- a campaign bag: the ram start times of its campaign record, RamEnd from
  there, so the report reproduces the campaign's arrival points exactly;
- a live bag with the autopilot's phase: the switch to ``accelerating``; RamEnd
  from the first sample in contact after it that starts a ram by the autopilot's rule
  (:func:`~ramming_sim.control.autopilot.starts_ram`, with its default backing
  distance), as the autopilot starts and ends its rams;
- otherwise (a CSV, a bag without either): the first ram starts with the log,
  each next one at the first sample moving ahead faster than the ram-end speed
  after the previous end; a CSV has no ice loads, so every sample counts as
  in contact.

Arrival point (the furthest bow x) and maximum pitch are the core's
:class:`~ramming_sim.core.ledger.RamLedger`'s over the ram's samples, as the
campaign and the autopilot measure them; penetration(n) = arrival(n) -
arrival(n-1). A ram's ice thickness is the median of the positive readings of
the electromagnetic sensor in it; if the sensor saw no ice (in 2D the sensor
behind the stem looks at the open channel), the plate thickness of the
scenario record; for a CSV without readings, none: such a ram is in no band,
and the report says so under Table 3 (:func:`unbanded_line`). A CSV exported
from a simulated bag is such a CSV: its EM column holds the sensor's 0 m
readings, and the layout has no place for the scenario record.
"""

import csv
from dataclasses import dataclass
import math
from pathlib import Path

import numpy as np

from ..control.autopilot import AutopilotSettings, starts_ram
from ..core.ledger import RamLedger
from ..core.ram import SAMPLE_PERIOD, RamEnd
from .monitoring import KNOT
from .shiplog import NS

#: the autopilot's settings a live bag's rams are split with (its defaults)
AUTOPILOT = AutopilotSettings()
#: the paper's ice-thickness bands, m, half-open [lo, hi)
BANDS = ((1.8, 3.0), (3.0, 3.5), (3.5, 4.0), (4.0, 4.5), (4.5, 5.0), (5.0, 5.7))
#: Table 3 quantities: attribute of :class:`Ram`, column title
QUANTITIES = (('penetration', 'penetration [m]'), ('max_pitch_deg', 'max pitch [deg]'),
              ('max_speed_kt', 'max speed [kt]'), ('max_thrust_kn', 'max thrust [kN]'),
              ('thickness', 'ice thickness [m]'))
#: ns: a log's first ram starts one sample period before its first sample
SAMPLE_NS = round(SAMPLE_PERIOD * NS)
MEASURED_FILE = Path(__file__).resolve().parent.parent / 'data' / 'measured_table3.csv'


@dataclass
class Ram:
    """One ram found in a log."""

    index: int
    first: int              # sample index of the first sample of the ram
    last: int               # sample index of the ram's end
    start_ns: int           # stamp the ram's time counts from (the state before ``first``)
    arrival: float          # m, furthest bow x
    penetration: float      # m, nan for the first ram
    max_pitch_deg: float    # bow-up positive
    max_speed_kt: float
    max_thrust_kn: float
    thickness: float        # m, median of the positive sensor readings (see :func:`rams`)
    timed_out: bool


@dataclass
class Band:
    """Mean and SD of each quantity over the rams of one thickness band."""

    low: float
    high: float
    count: int
    mean: dict
    sd: dict


def _end(log, start, first):
    """(last index, timed out) of a ram whose RamEnd starts at ``start`` ns, sample ``first``."""
    end = RamEnd.for_scenario(log.scenario.sim, start / NS)
    touching = log.touching
    for i in range(first, len(log.t_ns)):
        if end.update(log.t_ns[i] / NS, log.vx[i], True if touching is None else touching[i]):
            return i, end.timed_out
    return None, False


def _after(t_ns, stamp):
    return int(np.searchsorted(t_ns, stamp, side='right'))


def split(log):
    """[(first, last, timed_out)] sample ranges of the completed rams of a log."""
    t_ns = log.t_ns
    ranges = []
    if log.ram_starts_ns is not None:
        for start in log.ram_starts_ns:
            first = _after(t_ns, start)
            last, timed_out = _end(log, start, first)
            if last is not None:
                ranges.append((first, last, timed_out))
        return ranges
    if log.run_ups_ns and log.touching is not None:
        bows, reference = log.bow_x(), 0.0
        for run_up in log.run_ups_ns:
            first = _after(t_ns, run_up)
            ramming = log.touching[first:] & starts_ram(bows[first:], reference, AUTOPILOT)
            contact = first + int(np.argmax(ramming)) if first < len(t_ns) else 0
            if first >= len(t_ns) or not ramming[contact - first]:
                break
            last, timed_out = _end(log, int(t_ns[contact]), contact)
            if last is not None:
                ranges.append((first, last, timed_out))
                reference = float(np.max(bows[contact:last + 1]))
        return ranges
    first, speed = 0, log.scenario.sim.ram_end_speed
    while first < len(t_ns):
        last, timed_out = _end(log, int(t_ns[first]), first)
        if last is None:
            break
        ranges.append((first, last, timed_out))
        ahead = np.flatnonzero(log.vx[last + 1:] > speed)
        if len(ahead) == 0:
            break
        first = last + 1 + int(ahead[0])
    return ranges


def _max(values, scale=1.0):
    return float(np.max(values)) * scale if len(values) else math.nan


def _ledger(log, bow, first, last):
    """The core's :class:`RamLedger` fed with samples ``first`` to ``last`` of the log.

    Only the ship's quantities: a log does not say what touches the ship
    (:mod:`ramming_sim.logs.ram_view` derives the events).
    """
    ledger = RamLedger(log.t_ns[first] / NS)
    touching = log.touching
    for i in range(first, last + 1):
        touch = True if touching is None else bool(touching[i])
        ledger.update(log.t_ns[i] / NS, float(bow[i]), float(log.pitch[i]), float(log.vx[i]),
                      touch, False)
    return ledger


def rams(log):
    """The :class:`Ram` list of a :class:`~ramming_sim.logs.shiplog.ShipLog`."""
    bow = log.bow_x()
    out = []
    previous = None
    for index, (first, last, timed_out) in enumerate(split(log), start=1):
        start_ns = int(log.t_ns[first - 1]) if first > 0 else int(log.t_ns[0]) - SAMPLE_NS
        end_ns = int(log.t_ns[last])
        ledger = _ledger(log, bow, first, last)
        arrival = ledger.arrival
        readings = log.thickness.between(start_ns, end_ns)
        readings = readings[readings > 0.0]
        out.append(Ram(
            index=index, first=first, last=last, start_ns=start_ns, arrival=arrival,
            penetration=math.nan if previous is None else arrival - previous,
            max_pitch_deg=math.degrees(ledger.max_pitch),
            max_speed_kt=float(np.max(log.speed[first:last + 1])) / KNOT,
            max_thrust_kn=_max(log.thrust.between(start_ns, end_ns), 1e-3),
            thickness=float(np.median(readings)) if len(readings) else log.plate_thickness,
            timed_out=timed_out))
        previous = arrival
    return out


def _mean_sd(values):
    values = np.array([v for v in values if not math.isnan(v)])
    if len(values) == 0:
        return math.nan, math.nan
    return float(values.mean()), float(values.std(ddof=1)) if len(values) > 1 else math.nan


def bands(ram_list):
    """:class:`Band` statistics of the rams in each thickness band that has any."""
    out = []
    for low, high in BANDS:
        members = [r for r in ram_list if low <= r.thickness < high]
        if not members:
            continue
        stats = {name: _mean_sd([getattr(r, name) for r in members]) for name, _ in QUANTITIES}
        out.append(Band(low, high, len(members), {k: v[0] for k, v in stats.items()},
                        {k: v[1] for k, v in stats.items()}))
    return out


def read_measured(path=MEASURED_FILE):
    """The paper's measured Table 3 (:class:`Band` list) from its data file."""
    with open(path, newline='', encoding='utf-8') as stream:
        rows = list(csv.DictReader(row for row in stream if not row.startswith('#')))
    return [Band(float(r['band_low_m']), float(r['band_high_m']), int(r['rams']),
                 {name: float(r[f'{name}_mean']) for name, _ in QUANTITIES},
                 {name: float(r[f'{name}_sd']) for name, _ in QUANTITIES}) for r in rows]


def _cell(value, digits):
    return '-' if math.isnan(value) else f'{value:.{digits}f}'


def ram_lines(ram_list, log):
    """Printable per-ram table."""
    lines = [f"{'ram':>4} {'start [s]':>10} {'end [s]':>9} {'arrival [m]':>12} "
             + ' '.join(f'{title:>17}' for _, title in QUANTITIES)]
    for r in ram_list:
        start = log.t_ns[r.first] / NS
        lines.append(f'{r.index:>4} {start:>10.2f} {log.t_ns[r.last] / NS:>9.2f} '
                     f'{r.arrival:>12.2f} ' + ' '.join(
                         f'{_cell(getattr(r, name), 2):>17}' for name, _ in QUANTITIES)
                     + (' timed out' if r.timed_out else ''))
    return lines


def band_lines(simulated, measured=None):
    """Printable Table 3: mean (SD) per band; the measured row under the simulated one."""
    lines = [f"{'band [m]':>10} {'source':>9} {'rams':>5} "
             + ' '.join(f'{title:>18}' for _, title in QUANTITIES)]
    rows = [(b, 'simulated') for b in simulated]
    if measured is not None:
        rows += [(b, 'measured') for b in measured]
        rows.sort(key=lambda row: (row[0].low, row[1] != 'simulated'))
    for band, source in rows:
        cells = ' '.join(f'{_cell(band.mean[n], 2) + " (" + _cell(band.sd[n], 2) + ")":>18}'
                         for n, _ in QUANTITIES)
        lines.append(f'{band.low:>4.1f}-{band.high:<5.1f} {source:>9} {band.count:>5} {cells}')
    return lines


def unbanded_line(ram_list):
    """Why rams without an ice thickness are in no band of Table 3, in one line, or None."""
    missing = [str(r.index) for r in ram_list if math.isnan(r.thickness)]
    if not missing:
        return None
    rams, them = ('ram', 'it') if len(missing) == 1 else ('rams', 'them')
    return (f'{rams} {", ".join(missing)} in no band: the log has no ice thickness reading '
            f'above 0 m during {them} and no scenario record to give the plate thickness (a '
            "simulated ship's EM sensor, behind the stem, reads 0 m: the open channel; the "
            'bag has the record)')


def ice_line(log):
    """The ice of a bag's scenario record in one line, or None for a log without one.

    The plate's thickness (or the profile, or the random variation), and the
    snow and melt water where there are any: what the run was, from the bag alone.
    """
    if not log.has_record:
        return None
    ice = log.scenario.ice
    if log.profile is not None:
        path, profile = log.profile
        text = (f'ice: thickness profile {path or "(no file named)"}, {len(profile.x)} points '
                f'over {profile.x[0]:.1f}-{profile.x[-1]:.1f} m, '
                f'{profile.h.min():.2f}-{profile.h.max():.2f} m thick')
    elif ice.thickness_sd > 0.0:
        text = (f'ice: {ice.thickness:.2f} m thick, varied with SD {ice.thickness_sd:.2f} m over '
                f'{ice.thickness_correlation_length:g} m (seed {ice.thickness_seed:g})')
    else:
        text = f'ice: {ice.thickness:.2f} m thick, uniform'
    if ice.snow_thickness > 0.0:
        text += (f'; snow {ice.snow_thickness:.2f} m ({ice.snow_density:g} kg/m^3, '
                 f'{ice.snow_compressive_strength / 1e6:g} MPa)')
    if ice.wet_fraction > 0.0:
        text += f'; wet {ice.wet_fraction:g} of the hull contact (friction {ice.wet_friction:g})'
    return text


def table(log, ram_list, measured=None):
    """The report's text as lines: the ice of the run, the per-ram table, Table 3 per band.

    Under Table 3, which rams it leaves out for want of an ice thickness, and why.
    """
    ice, unbanded = ice_line(log), unbanded_line(ram_list)
    return (([ice, ''] if ice else []) + ram_lines(ram_list, log) + ['']
            + band_lines(bands(ram_list), measured) + ([unbanded] if unbanded else []))


def figures(log, ram_list, out):
    """Write the run's figures into ``out`` and, for a bag, each ram's (Figs. 6-8, GIF); paths."""
    from . import plots, ram_figures
    from .ram_view import log_views
    return (list(plots.write_all(log, ram_list, out).values())
            + ram_figures.write_all(log_views(log, ram_list), out))


def autopilot_rams(log):
    """The autopilot's :class:`RamSummary` of each ram, as its ``autopilot/ram`` topic recorded.

    [] for a log without that topic (a CSV, an offline campaign's bag).
    """
    from ..ros import ram_result
    if log.bag is None:
        return []
    topic = next((name for name, t in log.bag.topics().items()
                  if name.endswith(ram_result.TOPIC) and t.type_name == ram_result.TYPE_NAME),
                 None)
    return [] if topic is None else [ram_result.summary(msg)
                                     for _, _, msg in log.bag.decoded([topic])]


def is_monitoring_csv(path):
    """Whether :func:`load` reads ``path`` as a monitoring CSV (else as a bag)."""
    return str(path).lower().endswith('.csv')


def load(path):
    """A ShipLog of a monitoring CSV (``*.csv``) or of a bag (directory or .mcap)."""
    from .bag_reader import BagError, special_file
    from .monitoring import read_csv
    from .shiplog import from_bag
    if is_monitoring_csv(path):
        return read_csv(path)
    special = special_file(path)
    if special:
        raise BagError(f'{path}: {special}, neither a bag directory, an .mcap file nor a '
                       'monitoring CSV (*.csv)')
    return from_bag(path)
