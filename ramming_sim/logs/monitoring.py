"""The ship-monitoring CSV: what Shirase II's monitoring system records, from a log.

Every 0.01 s: time, position along track (the centre of gravity, as GPS gives
it), speed over ground, pitch (bow-up negative, as in the paper's Figs. 3-4),
roll (0 in this 2D model, kept for the layout) and applied thrust; every 1.0 s
the ice thickness of the electromagnetic sensor. An empty cell is no reading
(a sensor between readings), never 0: 0 m is a reading, of open water (a
simulated ship's sensor, behind the stem, reads the channel the bow broke).
Every header names its unit. :func:`read_csv` reads the layout back, so a
measured log and a simulated one go through the same report. Times are
seconds from any origin, read exactly as written to the nanosecond into
int64 (as a bag's stamps; through a float, epoch seconds would lose 256 ns):
within +-4.6e9 s, which epoch seconds are and epoch milliseconds are not, and
rising by 1 ns or more from sample to sample. A file saved with a UTF-8 byte
order mark (as spreadsheets save CSV) reads as one without.
"""

import csv
from decimal import Decimal
import math

import numpy as np

from ..user_error import UserError
from .shiplog import NS, Series, ShipLog

KNOT = 1852.0 / 3600.0          # m/s
COLUMNS = ('time [s]', 'position [m]', 'speed over ground [kt]', 'pitch [deg]',
           'roll [deg]', 'thrust [kN]', 'ice thickness [m]')


class MonitoringFormatError(UserError):
    """A CSV is not in the monitoring layout; the message is one line."""


def _at_samples(series, t_ns):
    """{sample index: value} of a series, each value at the sample nearest its stamp."""
    if len(series.t_ns) == 0:
        return {}
    index = np.clip(np.searchsorted(t_ns, series.t_ns), 0, len(t_ns) - 1)
    before = np.clip(index - 1, 0, len(t_ns) - 1)
    nearer = np.where(np.abs(t_ns[before] - series.t_ns) < np.abs(t_ns[index] - series.t_ns),
                      before, index)
    return dict(zip(nearer.tolist(), series.values.tolist()))


def _reading(readings, i, scale=1.0):
    """The cell of sample ``i`` of {sample index: value}: '' where there is no reading."""
    value = readings.get(i, math.nan)
    return '' if math.isnan(value) else f'{value * scale:.3f}'


def rows(log):
    """The CSV rows (without header) of a :class:`ShipLog`."""
    thrust = _at_samples(log.thrust, log.t_ns)
    thickness = _at_samples(log.thickness, log.t_ns)
    for i, t_ns in enumerate(log.t_ns.tolist()):
        yield (f'{t_ns / NS:.2f}', f'{log.x[i]:.4f}', f'{log.speed[i] / KNOT:.4f}',
               f'{-math.degrees(log.pitch[i]):.5f}', '0.0', _reading(thrust, i, 1e-3),
               _reading(thickness, i))


def write_csv(log, stream):
    writer = csv.writer(stream, lineterminator='\n')
    writer.writerow(COLUMNS)
    writer.writerows(rows(log))


#: columns every sample must give (the others may be empty: a sensor between readings)
REQUIRED = COLUMNS[:4]
#: s: the largest |time| read: the nanoseconds of any two times and of their difference fit
#: int64 (2**63 ns is 9.22e9 s)
TIME_LIMIT = 4.6e9
#: the range a value of a column must lie in, where it has one
BOUNDS = {'time [s]': (-TIME_LIMIT, TIME_LIMIT), 'speed over ground [kt]': (0.0, math.inf),
          'pitch [deg]': (-90.0, 90.0), 'ice thickness [m]': (0.0, math.inf)}


def _number(path, text, line, column):
    if not text.strip():
        if column in REQUIRED:
            raise MonitoringFormatError(f'{path}: line {line}: {column} is empty (every sample '
                                        f'gives {", ".join(REQUIRED)})')
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise MonitoringFormatError(f'{path}: line {line}: {column} = {text!r} is not a number'
                                    ) from None
    low, high = BOUNDS.get(column, (-math.inf, math.inf))
    if not (math.isfinite(value) and low <= value <= high):
        allowed = 'a finite number' + (f' in [{low:g}, {high:g}]' if column in BOUNDS else '')
        raise MonitoringFormatError(f'{path}: line {line}: {column} = {text!r}: expected '
                                    f'{allowed}')
    return value


def _check_header(path, table):
    """Refuse a CSV whose first row is not :data:`COLUMNS`, naming what is missing."""
    header = tuple(c.strip() for c in table[0][:len(COLUMNS)]) if table else ()
    if header == COLUMNS:
        return
    missing = [c for c in COLUMNS if c not in header]
    what = f'missing column(s) {", ".join(missing)}' if missing else 'columns out of order'
    raise MonitoringFormatError(f'{path}: {what}; the monitoring layout is '
                                f'{",".join(COLUMNS)}')


def _row(path, row, line):
    if len(row) < len(COLUMNS):
        raise MonitoringFormatError(f'{path}: line {line}: {len(row)} cells, the monitoring '
                                    f'layout has {len(COLUMNS)} ({",".join(COLUMNS)})')
    return [_number(path, v, line, c) for v, c in zip(row, COLUMNS)]


def _ns(text):
    """The int ns of a time cell :func:`_number` accepted, exactly as written."""
    return round(Decimal(text.strip()) * NS)


def read_csv(path):
    """A :class:`ShipLog` of a monitoring CSV.

    The along-track velocity is the speed over ground, signed by the direction
    of the position track (GPS speed has no sign; positions are too coarse to
    differentiate for the 0.05 m/s of the ram-end rule).
    """
    try:
        with open(path, newline='', encoding='utf-8-sig') as stream:
            table = list(csv.reader(stream))
    except (OSError, UnicodeDecodeError) as error:
        raise MonitoringFormatError(f'{path}: cannot read: {error}') from None
    _check_header(path, table)
    body = [(n, r) for n, r in enumerate(table[1:], start=2) if r]
    data = np.array([_row(path, r, n) for n, r in body], dtype=float)
    if len(data) < 2:
        raise MonitoringFormatError(f'{path}: fewer than two samples')
    t_ns = np.array([_ns(r[0]) for _, r in body], dtype=np.int64)
    back = np.flatnonzero(np.diff(t_ns) <= 0)
    if len(back):
        raise MonitoringFormatError(f'{path}: time [s] does not rise from sample {back[0] + 1} '
                                    f'to sample {back[0] + 2} of the file (by 1 ns or more)')
    x = data[:, 1]
    thrust_ok = ~np.isnan(data[:, 5])
    thick_ok = ~np.isnan(data[:, 6])
    # from the first sample: int64 ns as float64 s lose the ns steps past 2**53 ns
    seconds = (t_ns - t_ns[0]) / NS
    return ShipLog(t_ns=t_ns, x=x, z=np.zeros(len(x)), pitch=-np.radians(data[:, 3]),
                   vx=np.sign(np.gradient(x, seconds)) * data[:, 2] * KNOT,
                   speed=data[:, 2] * KNOT,
                   thrust=Series(t_ns[thrust_ok], data[thrust_ok, 5] * 1e3),
                   thickness=Series(t_ns[thick_ok], data[thick_ok, 6]))
