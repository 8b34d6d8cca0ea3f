"""The report's figures, drawn from a :class:`~ramming_sim.logs.shiplog.ShipLog` (matplotlib Agg).

- :func:`speed_pitch`: speed over ground and pitch against time (the paper's
  Figs. 3, 4 and 7; pitch bow-up negative as there), ram ends marked;
- :func:`ice_force`: ice contact and friction force in x against time (Fig. 8);
- :func:`scene`: ship, plate and floes at the moment of maximum pitch (Fig. 6),
  the ship from the hull of the scenario record at the logged pose, plate and
  floes from the nearest ``floes`` markers.

Each function returns the Figure, so tests read back the plotted data;
:func:`write_all` saves them as PNG.
"""

import math
import os

import matplotlib

matplotlib.use('Agg')
from matplotlib.figure import Figure  # noqa: E402 - after selecting the backend
from matplotlib.patches import Polygon  # noqa: E402
import numpy as np  # noqa: E402

from .monitoring import KNOT  # noqa: E402
from .shiplog import CUBE, NS  # noqa: E402

FILES = {'speed_pitch': 'speed_pitch.png', 'ice_force': 'ice_force.png',
         'scene': 'max_pitch_scene.png'}


def _mark_rams(ax, log, ram_list):
    for r in ram_list:
        ax.axvline(log.t_ns[r.last] / NS, color='0.6', linewidth=0.6, linestyle=':')


def speed_pitch(log, ram_list):
    fig = Figure(figsize=(9, 5.5))
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(log.t, log.speed / KNOT, color='tab:blue', linewidth=0.8)
    top.set_ylabel('speed over ground [kt]')
    bottom.plot(log.t, -np.degrees(log.pitch), color='tab:red', linewidth=0.8)
    bottom.set_ylabel('pitch [deg] (bow up < 0)')
    bottom.set_xlabel('time [s]')
    for ax in (top, bottom):
        _mark_rams(ax, log, ram_list)
        ax.grid(alpha=0.3)
    fig.suptitle('Speed and pitch (ram ends dotted)')
    return fig


def ice_force(log):
    fig = Figure(figsize=(9, 4))
    ax = fig.subplots()
    for series, label, colour in ((log.contact_fx, 'contact', 'tab:purple'),
                                  (log.friction_fx, 'friction', 'tab:green')):
        if series is not None and len(series.t_ns):
            ax.plot(series.t, series.values / 1e3, label=label, color=colour, linewidth=0.8)
    ax.set_xlabel('time [s]')
    ax.set_ylabel('ice force x, base_link [kN]')
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend()
    else:
        ax.text(0.5, 0.5, 'no ice force in this log', transform=ax.transAxes, ha='center')
    fig.suptitle('Ice contact and friction force in x')
    return fig


def rotate(points, x, z, angle):
    """Body-frame points (n, 2) turned by ``angle`` (rad, counter-clockwise), placed at (x, z)."""
    points = np.asarray(points, dtype=float)
    c, s = math.cos(angle), math.sin(angle)
    return np.column_stack([x + c * points[:, 0] - s * points[:, 1],
                            z + s * points[:, 0] + c * points[:, 1]])


def rectangle(x, z, angle, length, height):
    """Corners (world x, z) of a length x height box centred at (x, z), turned by ``angle``."""
    hx, hz = 0.5 * length, 0.5 * height
    return rotate([(-hx, -hz), (hx, -hz), (hx, hz), (-hx, hz)], x, z, angle)


def _box(marker):
    """Corners (world x, z) of a CUBE marker: length scale.x, height scale.z, about y."""
    q = marker.pose.orientation
    return rectangle(marker.pose.position.x, marker.pose.position.z,
                     -2.0 * math.atan2(q.y, q.w), marker.scale.x, marker.scale.z)


def markers_near(log, t_ns):
    """The ``floes`` MarkerArray nearest in time to ``t_ns``, or None."""
    topic = log.floes_topic()
    if topic is None:
        return None
    best = min(log.bag.messages([topic]), key=lambda m: abs(m.log_time - t_ns), default=None)
    return None if best is None else log.bag.decode(best)


def max_pitch_index(log):
    return int(np.argmax(log.pitch))


def scene(log):
    i = max_pitch_index(log)
    t_ns = int(log.t_ns[i])
    fig = Figure(figsize=(10, 4.5))
    ax = fig.subplots()
    markers = markers_near(log, t_ns)
    for marker in [] if markers is None else markers.markers:
        if marker.ns in ('floes', 'plate') and marker.type == CUBE:
            ax.add_patch(Polygon(_box(marker), closed=True, linewidth=0.6,
                                 facecolor='lightcyan' if marker.ns == 'floes' else 'aliceblue',
                                 edgecolor='steelblue', label=marker.ns))
    hull = rotate(log.outline, log.x[i], log.z[i], log.pitch[i])
    ax.fill(hull[:, 0], hull[:, 1], color='indianred', alpha=0.8, label='ship')
    bow = log.bow_x()[i]
    ax.axhline(0.0, color='tab:blue', linewidth=0.6, label='still water')
    ax.set_xlim(bow - 140.0, bow + 60.0)
    ax.set_ylim(-25.0, 15.0)
    ax.set_aspect('equal')
    ax.set_xlabel('x along track [m]')
    ax.set_ylabel('z above still water [m]')
    ax.set_title(f'At maximum pitch: t = {t_ns / NS:.2f} s, '
                 f'pitch = {math.degrees(log.pitch[i]):.2f} deg bow up'
                 + ('' if markers is not None else ' (no floe markers in this log)'))
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys(), loc='lower left', fontsize='small')
    return fig


def write_all(log, ram_list, out_dir):
    """Save every figure as PNG in ``out_dir``; return {name: path}."""
    os.makedirs(out_dir, exist_ok=True)
    figures = {'speed_pitch': speed_pitch(log, ram_list), 'ice_force': ice_force(log),
               'scene': scene(log)}
    paths = {}
    for name, fig in figures.items():
        paths[name] = os.path.join(out_dir, FILES[name])
        fig.savefig(paths[name], dpi=110, bbox_inches='tight')
    return paths
