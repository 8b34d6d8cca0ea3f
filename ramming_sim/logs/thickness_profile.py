"""A thickness profile of the ice along the track, from a CSV file.

Two layouts: a profile (header ``x [m],ice thickness [m]``, x from the
initial ice edge), or the ship-monitoring CSV (:mod:`.monitoring`), whose
electromagnetic-sensor column becomes the profile: each reading above 0 m
(0 is open water) at the sensor's furthest position so far (a ship that
backs off re-reads ice it has seen; the positions are the centre of
gravity's, the sensor's offset is a constant shift), with x measured from
the first reading. The EM sensor reads snow + ice, so the scenario's snow
depth is taken off each reading (the ice is what the plate is made of). The
result is a :class:`~ramming_sim.core.profile.ThicknessProfile` of the ice
for the simulator. A file saved with a UTF-8 byte order mark (as spreadsheets
save CSV) reads as one without.
"""

import csv

import numpy as np

from ..core.profile import ThicknessProfile
from ..user_error import UserError
from .monitoring import COLUMNS, MonitoringFormatError, read_csv

PROFILE_COLUMNS = ('x [m]', 'ice thickness [m]')


class ProfileFormatError(UserError):
    """A CSV that gives no thickness profile; the message is one line."""


def read_thickness_profile(path, flag='--thickness-profile', snow=0.0):
    """The :class:`ThicknessProfile` of a profile CSV or of a monitoring CSV's EM column.

    ``snow``: the snow depth (m) on the plate, taken off each EM reading.
    Errors name ``flag`` and the file.
    """
    try:
        return _read(path, snow)
    except ProfileFormatError as error:
        raise ProfileFormatError(f'{flag} {error}') from None


def _read(path, snow):
    try:
        with open(path, newline='', encoding='utf-8-sig') as stream:
            rows = (row for row in csv.reader(stream) if row)
            header = tuple(c.strip() for c in next(rows, ()))
            monitoring = header[:len(COLUMNS)] == COLUMNS
            body = [] if monitoring else list(rows)    # the monitoring reader reads its own
    except (OSError, UnicodeDecodeError) as error:
        raise ProfileFormatError(f'{path}: cannot read: {error}') from None
    if monitoring:
        x, h = _monitoring_profile(path)
        if snow > 0.0 and h.min() <= snow:
            raise ProfileFormatError(f'{path}: an EM reading of {h.min():g} m (snow + ice) is '
                                     f'not above the snow, ice.snow_thickness = {snow:g} m')
        h = h - snow
    elif header[:2] == PROFILE_COLUMNS:
        try:
            x, h = np.array([[float(r[0]), float(r[1])] for r in body]).reshape(-1, 2).T
        except (ValueError, IndexError):
            raise ProfileFormatError(f'{path}: every row needs two numbers, '
                                     f'{", ".join(PROFILE_COLUMNS)}') from None
    else:
        raise ProfileFormatError(f'{path}: header is neither {",".join(PROFILE_COLUMNS)} nor '
                                 'the monitoring layout')
    try:
        return ThicknessProfile(x, h)
    except ValueError as error:
        raise ProfileFormatError(f'{path}: {error}') from None


def _monitoring_profile(path):
    try:
        log = read_csv(path)
    except MonitoringFormatError as error:
        raise ProfileFormatError(str(error)) from None
    ice = log.thickness.values > 0.0
    t_ns, h = log.thickness.t_ns[ice], log.thickness.values[ice]
    if len(t_ns) == 0:
        raise ProfileFormatError(f'{path}: no ice thickness reading above 0 m')
    x = np.interp(t_ns, log.t_ns, log.x)
    furthest = np.maximum.accumulate(x)
    new = np.concatenate([[True], x[1:] > furthest[:-1]])
    return x[new] - x[0], h[new]
