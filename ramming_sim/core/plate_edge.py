"""The elastic edge of a floating plate: how far it sinks under a load spread along it.

The plate of Eq. 5 (flexural rigidity D = E h^3 / 12, on the water's Winkler
foundation k = rho_w g, l_c = (D / k)^(1/4)) is a semi-infinite plate with a
free straight edge. A load P spread evenly over a width b of that edge sinks
the edge under its middle by c(b / l_c) P / (k l_c^2). The compliance c is
the plate's exact solution by a Fourier transform along the edge
(:func:`edge_compliance`):

- per wavenumber a (in 1 / l_c) the deflection is A e^(-r1 y) + B e^(-r2 y)
  into the plate, r^2 = a^2 +- i (the decaying roots of (r^2 - a^2)^2 + 1 = 0),
  with no bending moment and the load as the Kirchhoff shear at the edge;
  C(a) is the edge's deflection per unit line load of that wavenumber;
- C(0) = sqrt(2) is Hetenyi's semi-infinite beam under an end load
  (w0 = sqrt(2) Q / (k l_c)), the strip behind Eq. 5;
- a point load: c(0) = (1 / pi) int C(a) da = 0.408 for Poisson's ratio 0,
  Westergaard's edge deflection 0.408 P / (k l^2) (1926);
- a wide load tends to the strip, c -> sqrt(2) / (b / l_c).

The plate spreads a narrow load sideways over about two characteristic
lengths, so it is 2.4 times stiffer than a strip of the loaded width plus
Kashteljan's spread (the reading used before): docs/model.md, "Plate flexure".
Poisson's ratio is 0, as in Eq. 5's rigidity; 0.3 would make a point load's
edge 13 % softer at the same l_c.
"""

from functools import lru_cache
import math

import numpy as np

from .ice import CHARACTERISTIC_PER_BREAKING
from .jit import njit

#: Poisson's ratio of the plate: 0, the rigidity E h^3 / 12 of Eq. 5
POISSON = 0.0
#: the compliance table runs over b / l_c = 0, STEP, ..., WIDEST (Shirase II's 28 m breadth
#: is under 2 l_c in ice over 2 m thick); beyond it sqrt(2) / (b / l_c + offset), the
#: offset making it continuous: the strip's compliance as b grows
COMPLIANCE_STEP, WIDEST = 0.05, 4.0
#: wavenumbers of the Fourier integral (1 / l_c), finer where C(a) turns: it falls as
#: a^-3, and what lies beyond the last is below 1e-5 of the integral
_WAVENUMBERS = np.concatenate([np.linspace(0.0, 10.0, 2001), np.linspace(10.0, 200.0, 9501)[1:]])


def line_load_compliance(a, poisson=POISSON):
    """C(a): edge deflection per unit line load cos(a x) (units 1 / (k l_c)), a in 1 / l_c."""
    a2 = np.asarray(a, float) ** 2
    r1, r2 = np.sqrt(a2 + 1j), np.sqrt(a2 - 1j)
    # free edge: no moment (W'' - nu a^2 W = 0), the load as Kirchhoff shear
    m11, m12 = r1 ** 2 - poisson * a2, r2 ** 2 - poisson * a2
    m21 = -r1 ** 3 + (2.0 - poisson) * a2 * r1
    m22 = -r2 ** 3 + (2.0 - poisson) * a2 * r2
    det = m11 * m22 - m12 * m21
    return ((m11 - m12) / det).real


def edge_compliance(width_ratios, poisson=POISSON):
    """c(b / l_c) for each ratio: the edge sinks c P / (k l_c^2) under a load P over width b."""
    a = _WAVENUMBERS
    half = 0.5 * np.outer(width_ratios, a)
    spread = np.divide(np.sin(half), half, out=np.ones_like(half), where=half != 0.0)
    step = np.diff(a)           # the trapezoidal rule's weights
    weights = np.concatenate([[0.0], 0.5 * step]) + np.concatenate([0.5 * step, [0.0]])
    return spread @ (line_load_compliance(a, poisson) * weights) / np.pi  # spread: load / P


#: the table of a rigid plate (``ice.plate_flexure`` 0), which never asks for it
NO_TABLE = np.zeros(0)
NO_TABLE.flags.writeable = False


def table_for(plate_flexure):
    """The model's compliance table: :func:`compliance_table`, built only for a flexing plate.

    Its 0.07 s would otherwise be paid at the start of every process of the paper model.
    """
    return compliance_table() if plate_flexure > 0.0 else NO_TABLE


@lru_cache(maxsize=None)
def compliance_table(poisson=POISSON):
    """c at b / l_c = 0, COMPLIANCE_STEP, ..., WIDEST (a read-only array, once per process)."""
    count = int(round(WIDEST / COMPLIANCE_STEP)) + 1
    table = edge_compliance(COMPLIANCE_STEP * np.arange(count), poisson)
    table.flags.writeable = False
    return table


@njit(cache=True, inline='always')
def edge_stiffness(breaking, width, water_density, gravity, table):
    """Vertical stiffness (N/m) of the plate edge under a load spread over ``width`` (m).

    k l_c^2 / c(b / l_c), c interpolated in ``table`` (:func:`compliance_table`);
    wider than the table, c = sqrt(2) / (b / l_c + offset), continuous at its
    end and the strip's k l_c b / sqrt(2) in the limit. ``breaking`` is the
    breaking length, which gives l_c (Eq. 5).
    """
    lc = breaking * CHARACTERISTIC_PER_BREAKING
    k = water_density * gravity
    ratio = width / lc
    position = ratio / COMPLIANCE_STEP
    last = table.shape[0] - 1
    if position >= last:
        offset = math.sqrt(2.0) / table[last] - last * COMPLIANCE_STEP
        return k * lc * (ratio + offset) * lc / math.sqrt(2.0)
    i = int(position)
    compliance = table[i] + (position - i) * (table[i + 1] - table[i])
    return k * lc * lc / compliance
