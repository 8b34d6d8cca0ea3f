"""Cases of a sweep, and their expansion from the ``A:B:STEP`` / ``a,b,c`` notation.

A value list is either one number, a comma list or an inclusive range
``A:B:STEP`` (both ends included, so the step must divide ``B - A``). Lists
of different flags pair element-wise; a single value applies to every case.
"""

from dataclasses import dataclass, field
import math

from ..params import ParameterError, Scenario
from ..user_error import UserError

#: digits kept on the values of a range, so 3.0:5.0:0.1 gives 3.3 and not 3.3000000000000003
RANGE_DIGITS = 10


class BatchInputError(UserError):
    """A batch flag cannot be understood; the message names the flag."""


@dataclass(frozen=True)
class Case:
    """One campaign of a sweep: its scenario, thrust (kN per m of breadth) and rams.

    ``values`` are the parameters that vary between cases ({dotted name:
    value}), for the table; ``index`` orders the table whatever order the
    cases finish in. ``profile``: the ice's thickness along the track
    (:class:`~ramming_sim.core.profile.ThicknessProfile`), else the scenario's.
    """

    index: int
    scenario: Scenario
    thrust_kn: float
    rams: int
    values: dict = field(default_factory=dict)
    profile: object = None


#: the most values a range may give: each is a campaign of its own
MAX_VALUES = 10_000


def _number(flag, text):
    try:
        value = float(text)
    except ValueError:
        raise BatchInputError(f'{flag}: expected a number, got {text.strip()!r}') from None
    if not math.isfinite(value):
        raise BatchInputError(f'{flag}: expected a finite number, got {text.strip()!r}')
    return value


def _range(flag, text):
    parts = text.split(':')
    if len(parts) != 3:
        raise BatchInputError(f'{flag} {text}: a range is START:STOP:STEP')
    start, stop, step = (_number(flag, p) for p in parts)
    if step <= 0 or stop < start:
        raise BatchInputError(f'{flag} {text}: a range needs STEP > 0 and STOP >= START')
    count = (stop - start) / step
    if abs(count - round(count)) > 1e-9 * max(count, 1.0):
        raise BatchInputError(f'{flag} {text}: STEP does not divide STOP - START, '
                              'so the range cannot include both ends')
    if count + 1 > MAX_VALUES:
        raise BatchInputError(f'{flag} {text}: {count + 1:.3g} values, more than the '
                              f'{MAX_VALUES} a sweep takes; give a larger STEP')
    return [round(start + k * step, RANGE_DIGITS) for k in range(int(round(count)) + 1)]


def parse_values(flag, text):
    """``'3.0:5.0:0.5'`` -> [3.0, 3.5, ..., 5.0]; ``'35,40'`` -> [35.0, 40.0]; ``'4'`` -> [4.0]."""
    if ':' in text:
        return _range(flag, text)
    items = text.split(',')
    if any(not item.strip() for item in items):
        raise BatchInputError(f'{flag} {text}: empty item in the list')
    return [_number(flag, item) for item in items]


def pair(columns):
    """Pair value lists element-wise: ``{flag: [values]}`` -> list of ``{flag: value}``.

    Lists of length one apply to every row; the others must all have the same
    length, or the flag whose length disagrees is named.
    """
    lengths = {flag: len(values) for flag, values in columns.items()}
    rows = max(lengths.values(), default=1)
    for flag, length in lengths.items():
        if length not in (1, rows):
            longest = max(lengths, key=lengths.get)
            raise BatchInputError(f'{flag}: {length} values do not pair with the {rows} '
                                  f'of {longest} (give one value or {rows})')
    return [{flag: values[0 if len(values) == 1 else k] for flag, values in columns.items()}
            for k in range(rows)]


def scenario_with(base, flag, values):
    """``base.with_values(values)``; a refused value is reported under ``flag``."""
    try:
        return base.with_values(values)
    except ParameterError as error:
        raise BatchInputError(f'{flag}: {error}') from None


def grid_cases(base, thickness, thrust_kn, rams):
    """Cases of a sweep: thickness (m) and thrust (kN/m) lists paired element-wise.

    ``thickness`` is None to keep the thickness of ``base``. Every scenario
    is built here, so a value out of its allowed range stops the sweep
    before any work starts.
    """
    columns = {'--thrust': thrust_kn}
    if thickness is not None:
        columns['--thickness'] = thickness
    cases = []
    for index, row in enumerate(pair(columns)):
        values = {} if thickness is None else {'ice.thickness': row['--thickness']}
        cases.append(Case(index=index, scenario=scenario_with(base, '--thickness', values),
                          thrust_kn=row['--thrust'], rams=rams, values=values))
    return cases
