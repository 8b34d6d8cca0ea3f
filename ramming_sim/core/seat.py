"""The crushed seat's window of columns: re-based at a crack, rolled on over ice crushed through.

``Data.columns`` and ``Data.channel`` cover ``sim.plate_window`` of the plate,
starting ``PLATE_WINDOW_OFFSET`` column spacings s past its edge: column i
lies over [edge + (offset + i) s, edge + (offset + i + 1) s). The ice between
the edge and the window's start has been crushed through to the plate's
bottom: open water at the plate's level. A bow that crushes on without
breaking the plate reached the window's end and met no ice beyond it (a
3.3 m ram of ``validate`` sailed 640 m into the plate so, touching nothing
past 80 m); :func:`roll_window` drops the crushed-through columns at the
window's start once the hull's front is in the window's last quarter, and
the window goes on with intact ice. Positions are computed from the edge and
the integer offset, so a rolled window puts every column where a window long
enough not to roll would, to the bit.
"""

from .jit import njit
from .model import PLATE_BOTTOM, PLATE_EDGE, PLATE_TOP, PLATE_WINDOW_OFFSET

#: m of ice left in a column that counts as crushed through (rounding of the bottom)
CRUSHED_THROUGH = 1e-6
#: the window rolls once the hull's front is past this fraction of it
ROLL_AT = 0.75


@njit(cache=True, inline='always')
def window_column(x, edge, offset, spacing):
    """Index in the window of the column over world ``x`` (negative: before the window).

    The one rule by which every user of the columns finds one: from the edge,
    less the window's ``offset``.
    """
    return int((x - edge) / spacing) - offset


@njit(cache=True)
def shift_columns(columns, channel, shift, lift, surface):
    """Column i takes column i + ``shift``: its top raised by ``lift`` (at most ``surface``).

    The channel moves with it; the columns that come in at the far end are
    intact (top at ``surface``, no channel).
    """
    n = columns.shape[0]
    for i in range(n):
        if i + shift < n:
            columns[i] = min(columns[i + shift] + lift, surface)
            channel[i] = channel[i + shift]
        else:
            columns[i] = surface
            channel[i] = 0.0


@njit(cache=True)
def roll_window(m, plate, columns, channel, front_x):
    """Drop the crushed-through columns at the window's start once ``front_x`` nears its end.

    ``front_x`` is the hull's front. The plate's edge, and with it Eq. 5's
    breaking length and the edge's flexure, stay where they are: the plate
    breaks where it would have.
    """
    s = m.column_spacing
    n = columns.shape[0]
    offset = int(plate[PLATE_WINDOW_OFFSET])
    if window_column(front_x, plate[PLATE_EDGE], offset, s) < ROLL_AT * n:
        return
    bottom = plate[PLATE_BOTTOM]
    k = 0
    while k < n and columns[k] - bottom <= CRUSHED_THROUGH:
        k += 1
    if k:
        shift_columns(columns, channel, k, 0.0, plate[PLATE_TOP] + m.snow_depth)
        plate[PLATE_WINDOW_OFFSET] = offset + k
