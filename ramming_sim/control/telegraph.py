"""Engine-order telegraph: the orders, their thrust table, and what an operator types.

Seven orders, as on a ship's bridge telegraph. Each maps to a whole-ship
thrust in N through a table (the ``telegraph`` node's parameters, one per
order, defaulting to :data:`DEFAULT_THRUST`). :func:`parse_order` accepts
the order's words in any case and separator (``full ahead``, ``Full-Ahead``,
``full_ahead``), its initials (``fa``, ``ha``, ``sa``, ``st``, ``sas``,
``has``, ``fas``) or ``0`` for stop.
"""

import re

ORDERS = ('full_ahead', 'half_ahead', 'slow_ahead', 'stop',
          'slow_astern', 'half_astern', 'full_astern')

#: N, whole ship: full = the sim's thrust limits, half and slow = 1/2 and 1/4 of them
DEFAULT_THRUST = {
    'full_ahead': 1.6e6, 'half_ahead': 0.8e6, 'slow_ahead': 0.4e6, 'stop': 0.0,
    'slow_astern': -0.3e6, 'half_astern': -0.6e6, 'full_astern': -1.2e6,
}

_ALIASES = {'fa': 'full_ahead', 'ha': 'half_ahead', 'sa': 'slow_ahead', 'st': 'stop',
            '0': 'stop', 'sas': 'slow_astern', 'has': 'half_astern', 'fas': 'full_astern'}


class UnknownOrderError(ValueError):
    """The text names no telegraph order."""


def parse_order(text):
    """The order named by ``text`` (one of :data:`ORDERS`)."""
    key = '_'.join(re.split(r'[\s_\-]+', text.strip().lower())).strip('_')
    order = _ALIASES.get(key, key)
    if order not in ORDERS:
        names = ', '.join(o.replace('_', ' ') for o in ORDERS)
        raise UnknownOrderError(f'{text.strip()!r} is no order; orders: {names} '
                                f'(or {", ".join(_ALIASES)})')
    return order


def thrust_table(values):
    """``{order: thrust N}`` from ``values``, checked: ahead orders >= 0, astern <= 0, stop 0.

    ``values`` must hold every order; raises ValueError naming the first bad one.
    """
    table = {order: float(values[order]) for order in ORDERS}
    for order, thrust in table.items():
        wrong = ((order.endswith('ahead') and thrust < 0.0)
                 or (order.endswith('astern') and thrust > 0.0)
                 or (order == 'stop' and thrust != 0.0))
        if wrong:
            raise ValueError(f'{order} = {thrust:g} N has the wrong sign for that order')
    return table
