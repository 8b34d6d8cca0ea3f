"""Ice that varies along the track: a thickness profile h(x) for the plate ahead.

The model's plate has one thickness from its edge to the next crack (a floe
is one piece of ice). With a profile, each new plate takes the thickness at
its edge: the plate the bow meets after a crack is the ice at the crack, and
its breaking length (Eq. 5) and capacity (Eq. 4, or the wedge law) follow
that thickness. The resolution is therefore one breaking length (17-25 m in
3-5 m ice).

Two sources: measured points (x from the initial edge, h), interpolated
linearly and held beyond their ends (:class:`ThicknessProfile`), or a random
variation about ``ice.thickness`` with an SD and a correlation length
(:class:`ThicknessVariation`: a stationary Ornstein-Uhlenbeck process, whose
covariance sd^2 exp(-|dx| / L) is the simplest model of a correlated
thickness record), drawn from a seed and extended in fixed blocks as the
ship advances, so the same seed gives the same ice.
"""

from dataclasses import dataclass

import numpy as np

from ..params import limit_of

#: no drawn thickness below this fraction of the mean (a plate needs a thickness)
MIN_FRACTION = 0.1


@dataclass(frozen=True)
class ThicknessProfile:
    """Measured thickness ``h`` (m) at along-track ``x`` (m from the initial edge, rising)."""

    x: np.ndarray
    h: np.ndarray

    def __post_init__(self):
        x, h = np.asarray(self.x, dtype=float), np.asarray(self.h, dtype=float)
        if x.ndim != 1 or x.shape != h.shape or len(x) == 0:
            raise ValueError('a thickness profile needs as many x as h values, at least one')
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(h))):
            raise ValueError('a thickness profile holds only finite numbers')
        if np.any(np.diff(x) <= 0.0):
            raise ValueError('the x of a thickness profile must rise strictly')
        limit = limit_of('ice.thickness')
        outside = [v for v in h if not limit.admits(v)]
        if outside:
            raise ValueError(f'a thickness of {outside[0]:g} m: every thickness of a profile '
                             f'must be in {limit.text()} m, the range of ice.thickness')
        object.__setattr__(self, 'x', x)
        object.__setattr__(self, 'h', h)

    def flat(self):
        """The points as one list x0, h0, x1, h1, ... (a ROS double-array parameter)."""
        return [float(v) for point in zip(self.x, self.h) for v in point]

    @classmethod
    def from_flat(cls, values):
        """The profile of :meth:`flat`'s list."""
        return cls(values[0::2], values[1::2])

    def at(self, x):
        """Thickness (m) at ``x``: linear between points, the end values beyond them."""
        return float(np.interp(x, self.x, self.h))


class ThicknessVariation:
    """An Ornstein-Uhlenbeck deviation (m) of SD ``sd`` and correlation length ``length`` (m).

    Sampled every ``length / 10`` m with the exact AR(1) step
    d_i = a d_(i-1) + sd sqrt(1 - a^2) e_i, a = exp(-dx / L), starting from the
    stationary distribution, and interpolated linearly between samples.
    """

    BLOCK = 1024

    def __init__(self, sd, length, seed):
        self.sd, self.length = float(sd), float(length)
        self.step = self.length / 10.0
        self._rng = np.random.default_rng(int(seed))
        self._a = float(np.exp(-self.step / self.length))
        self._values = np.array([self._rng.standard_normal() * self.sd])

    def _extend(self):
        noise = self._rng.standard_normal(self.BLOCK) * self.sd * np.sqrt(1.0 - self._a ** 2)
        out = np.empty(self.BLOCK)
        last = self._values[-1]
        for i in range(self.BLOCK):
            last = self._a * last + noise[i]
            out[i] = last
        self._values = np.concatenate([self._values, out])

    def at(self, x):
        """Deviation (m) at ``x`` >= 0 (x < 0 is taken as 0)."""
        position = max(float(x), 0.0) / self.step
        while position + 1 >= len(self._values):
            self._extend()
        i = int(position)
        frac = position - i
        return (1.0 - frac) * self._values[i] + frac * self._values[i + 1]


def varied_thickness(mean, variation, x):
    """``mean`` plus the variation at ``x``, never below ``MIN_FRACTION`` of the mean (m)."""
    return max(mean + variation.at(x), MIN_FRACTION * mean)
