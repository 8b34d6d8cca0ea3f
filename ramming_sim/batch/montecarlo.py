"""Monte Carlo cases: parameters drawn from distributions, each sample one campaign.

``--vary NAME=normal:MEAN,SD`` or ``--vary NAME=uniform:LO,HI``; samples come
from ``numpy.random.default_rng(seed)``, so a seed gives the same cases on
any machine. A sample the scenario refuses (a value outside its parameter's
allowed range, or ice denser than water) is drawn again: the distributions
are truncated to what the model admits rather than clipped, which would pile
samples up on the limits. A count or a seed takes the nearest whole number of each draw.
"""

from dataclasses import dataclass

import numpy as np

from ..params import ParameterError, limit_of, names
from .cases import BatchInputError, Case

#: draws of one sample before the distribution is declared incompatible with the limits
MAX_REDRAWS = 1000
#: percentiles of the spread report
PERCENTILES = (5, 50, 95)


@dataclass(frozen=True)
class Distribution:
    """A parameter's distribution: ``normal`` (mean, sd) or ``uniform`` (low, high)."""

    name: str
    kind: str
    a: float
    b: float

    def draw(self, rng):
        """One value; the nearest whole number for a count or a seed (``Limit.whole``)."""
        if self.kind == 'normal':
            value = float(rng.normal(self.a, self.b))
        else:
            value = float(rng.uniform(self.a, self.b))
        return float(round(value)) if limit_of(self.name).whole else value


def parse_vary(text):
    """``'ice.flexural_strength=normal:0.5e6,0.1e6'`` -> :class:`Distribution`."""
    flag = f'--vary {text}'
    name, sep, spec = text.partition('=')
    kind, sep2, args = spec.partition(':')
    name, kind = name.strip(), kind.strip()
    if not (sep and sep2):
        raise BatchInputError(f'{flag}: expected NAME=normal:MEAN,SD or NAME=uniform:LO,HI')
    if name not in names():
        raise BatchInputError(f'{flag}: unknown parameter {name!r}')
    if kind not in ('normal', 'uniform'):
        raise BatchInputError(f'{flag}: unknown distribution {kind!r} (normal or uniform)')
    try:
        a, b = (float(v) for v in args.split(','))
    except ValueError:
        raise BatchInputError(f'{flag}: expected two numbers after {kind}:') from None
    if not (np.isfinite(a) and np.isfinite(b)):
        raise BatchInputError(f'{flag}: the numbers must be finite')
    if kind == 'normal' and b < 0:
        raise BatchInputError(f'{flag}: the standard deviation must not be negative')
    if kind == 'uniform' and b < a:
        raise BatchInputError(f'{flag}: uniform needs LO <= HI')
    if kind == 'uniform' and not np.isfinite(b - a):
        raise BatchInputError(f'{flag}: HI - LO is beyond the largest number; give a '
                              f'range within {limit_of(name).text_with_unit()}')
    return Distribution(name, kind, a, b)


def sample_cases(base, distributions, samples, seed, thrust_kn, rams):
    """``samples`` cases with values drawn from ``distributions`` (redrawn if refused)."""
    rng = np.random.default_rng(seed)
    cases = []
    for index in range(samples):
        for _ in range(MAX_REDRAWS):
            values = {dist.name: dist.draw(rng) for dist in distributions}
            try:
                scenario = base.with_values(values)
                break
            except ParameterError:
                continue
        else:
            ranges = ', '.join(f'{d.name} in {limit_of(d.name).text()}' for d in distributions)
            raise BatchInputError(f'--vary: {MAX_REDRAWS} draws in a row fell outside the '
                                  f'allowed ranges ({ranges}) or gave a scenario the model '
                                  'refuses; give distributions within them')
        cases.append(Case(index=index, scenario=scenario, thrust_kn=thrust_kn, rams=rams,
                          values=values))
    return cases


def spread(values):
    """Mean, sample SD and percentiles of the finite values (None entries skipped)."""
    data = np.array([v for v in values if v is not None], dtype=float)
    if data.size == 0:
        return {'n': 0}
    stats = {'n': int(data.size), 'mean': float(data.mean()),
             'sd': float(data.std(ddof=1)) if data.size > 1 else 0.0,
             'min': float(data.min()), 'max': float(data.max())}
    stats.update({f'p{p}': float(np.percentile(data, p)) for p in PERCENTILES})
    return stats
