"""Per-ram figures as the paper shows its ram, from a :class:`~ramming_sim.logs.ram_view.RamView`.

- :func:`speed_pitch`: speed and pitch against time since the ram's start
  (Fig. 7), a vertical line at every event;
- :func:`ice_force`: contact and friction force along the ship's x axis (Fig. 8),
  events marked the same way;
- :func:`sequence`: the scene (hull, plate with its crushed seat, floes, still
  water) at the ram's chief events, one panel each (Fig. 6);
- :func:`animate`: the same scene every 0.1 s as a GIF.

The scene follows the bow (a fixed window would shrink the ship in a long
ram). Matplotlib Agg; only the commands that draw import this module.
"""

import math
import os
import re

import matplotlib

matplotlib.use('Agg')
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402 - after the backend
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from ..core.ram import FRAME_PERIOD  # noqa: E402
from .plots import rectangle, rotate  # noqa: E402

#: event kind: (label, colour, marker), in the order of the rows of the events strip
EVENT_STYLE = {'first_contact': ('first contact', 'tab:orange', 'o'),
               'bending_failure': ('bending failure', 'tab:red', 'X'),
               'floe_hull_contact': ('floe-hull contact', 'tab:cyan', 's'),
               'plate_contact': ('plate contact', 'tab:green', '^'),
               'max_pitch': ('max pitch', 'tab:purple', 'v'),
               'ram_end': ('ram end', '0.3', 'D')}
#: the sequence shows the first of each of these kinds, and up to two bending failures
SEQUENCE_KINDS = ('first_contact', 'floe_hull_contact', 'plate_contact', 'max_pitch')
SEQUENCE_FAILURES = 2
#: scene window: m behind and ahead of the foremost hull point, z range (m)
BEHIND, AHEAD, Z_RANGE = 80.0, 35.0, (-16.0, 10.0)
#: m: the plate beyond the last seat point a frame holds is drawn level this far
PLATE_BEYOND = 200.0
#: the GIF: at most this many frames (longer rams are strided), dots per inch
MAX_GIF_FRAMES, GIF_DPI = 150, 60
FILES = {'speed_pitch': 'ram{}_speed_pitch.png', 'ice_force': 'ram{}_ice_force.png',
         'sequence': 'ram{}_sequence.png', 'animation': 'ram{}.gif'}
#: :data:`FILES` as regular expressions of a whole name, whatever the ram number: the
#: names ``report`` and ``campaign --figures`` refuse to replace in their directory
FILE_PATTERNS = tuple(re.escape(name).replace(re.escape('{}'), '[0-9]+')
                      for name in FILES.values())


def mark_events(ax, events):
    """A thin vertical line (gid = kind) at every event."""
    for event in events:
        ax.axvline(event.t_s, color=EVENT_STYLE[event.kind][1], linewidth=0.7, linestyle='--',
                   alpha=0.8, gid=event.kind)


def _event_strip(ax, events):
    """The events as markers in one labelled row per kind (gid = kind).

    Events a few hundredths of a second apart (a failure and the floe's
    first touch) hide each other's lines; their rows keep them apart.
    """
    kinds = list(EVENT_STYLE)
    for event in events:
        _, colour, marker = EVENT_STYLE[event.kind]
        ax.plot([event.t_s], [kinds.index(event.kind)], linestyle='none', marker=marker,
                color=colour, markersize=6, clip_on=False, gid=event.kind)
    ax.set_yticks(range(len(kinds)), [EVENT_STYLE[k][0] for k in kinds], fontsize='small')
    ax.set_ylim(len(kinds) - 0.5, -0.5)
    ax.tick_params(axis='x', labelbottom=False)
    ax.set_title('events', fontsize='small', loc='left')


def _time_axes(fig, rows, view):
    """The events strip and ``rows`` axes below it, all against time since the ram's start."""
    strip, *axes = fig.subplots(rows + 1, 1, sharex=True,
                                gridspec_kw={'height_ratios': [1.6] + [3.0] * rows})
    _event_strip(strip, view.events)
    for ax in [strip] + axes:
        mark_events(ax, view.events)
        ax.grid(alpha=0.3)
        ax.set_xlim(0.0, view.t[-1])
    axes[-1].set_xlabel('time since the ram started [s]')
    return axes


def speed_pitch(view):
    """Fig. 7: speed [m/s] and pitch [deg, bow up positive] of one ram, events marked."""
    fig = Figure(figsize=(9, 6.5), layout='constrained')
    top, bottom = _time_axes(fig, 2, view)
    top.plot(view.t, view.speed, color='tab:blue', linewidth=1.0)
    top.set_ylabel('speed [m/s]')
    bottom.plot(view.t, np.degrees(view.pitch), color='tab:red', linewidth=1.0)
    bottom.set_ylabel('pitch [deg] (bow up > 0)')
    fig.suptitle(f'Ram {view.index}: speed and pitch (cf. Fig. 7)')
    return fig


def ice_force(view):
    """Fig. 8: contact and friction force along the ship's x axis [MN], events marked."""
    fig = Figure(figsize=(9, 5.0), layout='constrained')
    (ax,) = _time_axes(fig, 1, view)
    ax.plot(view.t, view.friction_fx / 1e6, color='tab:green', linewidth=0.8, label='friction')
    ax.plot(view.t, view.contact_fx / 1e6, color='tab:blue', linewidth=0.8, label='contact')
    ax.set_ylabel('ice force x, ship axis [MN] (< 0 astern)')
    ax.legend(loc='lower right', fontsize='small')
    fig.suptitle(f'Ram {view.index}: ice contact and friction force in x (cf. Fig. 8)')
    return fig


class Scene:
    """Hull, plate with its seat, floes and still water in one axes, a window at the bow.

    The artists are made once and moved by :meth:`show`, so the animation
    redraws a frame without rebuilding the axes.
    """

    def __init__(self, ax, outline):
        self.ax, self.outline = ax, outline
        ax.axhspan(Z_RANGE[0], 0.0, color='aliceblue', zorder=0)
        ax.axhline(0.0, color='tab:blue', linewidth=0.6, zorder=0.5, label='still water')
        self.plate = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, facecolor='white',
                                          edgecolor='steelblue', linewidth=0.8, label='plate'))
        self.floes = ax.add_collection(PolyCollection(
            [], facecolor='lightcyan', edgecolor='steelblue', linewidth=0.8, label='floes'))
        self.hull = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, facecolor='indianred',
                                         alpha=0.85, edgecolor='none', label='ship'))
        ax.set_ylim(*Z_RANGE)
        ax.set_aspect('equal')
        ax.set_ylabel('z [m]')
        self.title = ax.set_title('', fontsize='medium', loc='left', y=1.01)

    def show(self, frame, title):
        """Move the artists to ``frame`` and the window to its bow."""
        hull = rotate(self.outline, *frame.pose)
        self.hull.set_xy(hull)
        seat = np.asarray(frame.seat, dtype=float)
        self.plate.set_xy(np.vstack([[frame.plate_edge, frame.plate_bottom], seat,
                                     [seat[-1, 0] + PLATE_BEYOND, seat[-1, 1]],
                                     [seat[-1, 0] + PLATE_BEYOND, frame.plate_bottom]]))
        self.floes.set_verts([rectangle(*floe) for floe in frame.floes])
        bow = float(hull[:, 0].max())
        self.ax.set_xlim(bow - BEHIND, bow + AHEAD)
        self.title.set_text(title)


def _pitch_text(frame):
    return f'pitch {math.degrees(frame.pose[2]):.2f} deg bow up'


def sequence_events(events):
    """The events the sequence shows: the first of each SEQUENCE_KINDS, up to two failures."""
    chosen, kinds, failures = [], set(), 0
    for event in events:
        if event.kind == 'bending_failure' and failures < SEQUENCE_FAILURES:
            failures += 1
            chosen.append(event)
        elif event.kind in SEQUENCE_KINDS and event.kind not in kinds:
            kinds.add(event.kind)
            chosen.append(event)
    return chosen


def panels(view):
    """[(frame, events)]: for each :func:`sequence_events` event, the first frame at or after it.

    At or after, so a failure's panel shows the floe it made. Events that
    share their frame (a failure and the floe's touch 0.01 s later) share
    its panel.
    """
    out = {}
    for event in sequence_events(view.events):
        frame = next((f for f in view.frames if f.t_s >= event.t_s - 1e-9), view.frames[-1])
        out.setdefault(frame.t_s, (frame, []))[1].append(event)
    return list(out.values())


def sequence(view):
    """Fig. 6: one scene panel per frame of :func:`panels`, in time order."""
    chosen = panels(view)
    fig = Figure(figsize=(10, 1.0 + 2.1 * max(len(chosen), 1)), layout='constrained')
    axes = fig.subplots(max(len(chosen), 1), 1, squeeze=False)[:, 0]
    for ax, (frame, events) in zip(axes, chosen):
        what = ', '.join(f'{EVENT_STYLE[e.kind][0]} at {e.t_s:.2f} s' for e in events)
        Scene(ax, view.outline).show(frame, f't = {frame.t_s:.1f} s: {what}; {_pitch_text(frame)}')
    if not chosen:
        axes[0].text(0.5, 0.5, 'no events to show', transform=axes[0].transAxes, ha='center')
    axes[-1].set_xlabel('x from the initial ice edge [m]')
    handles, labels = axes[0].get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    fig.legend(unique.values(), unique.keys(), loc='outside lower center', ncol=4,
               fontsize='small')
    fig.suptitle(f'Ram {view.index}: the ram at its events (cf. Fig. 6)')
    return fig


def gif_stride(count, max_frames=MAX_GIF_FRAMES):
    """Every how many frames the GIF takes one, so it has at most ``max_frames``."""
    return max(1, math.ceil(count / max_frames))


def animate(view, path, max_frames=MAX_GIF_FRAMES):
    """Write the ram's scene every 0.1 s (strided to ``max_frames``) as a GIF at 10 frames/s.

    Blitted: the water, the y axis and the labels are drawn once; a frame
    restores them and draws, in their z order, only what moves: plate, floes,
    hull, the x axis that follows the bow, the axes frame and the title (a
    full redraw per frame spent most of its time on text that does not change).
    """
    stride = gif_stride(len(view.frames), max_frames)
    note = '' if stride == 1 else f', one frame in {stride} ({stride}x speed)'
    fig = Figure(figsize=(10, 3.0), dpi=GIF_DPI)
    canvas = FigureCanvasAgg(fig)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.17, top=0.88)
    ax = fig.subplots()
    ax.set_xlabel('x from the initial ice edge [m]')
    scene = Scene(ax, view.outline)
    moving = sorted((scene.plate, scene.floes, scene.hull, ax.xaxis, scene.title,
                     *ax.spines.values()), key=lambda artist: artist.get_zorder())
    for artist in moving:
        artist.set_animated(True)
    frames = view.frames[::stride]
    # the equal aspect fixes the axes box at a full draw: with the window's width
    scene.show(frames[0], '')
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for frame in frames:
        scene.show(frame, f'Ram {view.index}: t = {frame.t_s:5.1f} s, '
                   f'{_pitch_text(frame)}{note}')
        canvas.restore_region(background)
        for artist in moving:
            fig.draw_artist(artist)
        # opaque: RGB, which Pillow turns into a better GIF palette than RGBA (as PillowWriter)
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy()))
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=round(1000 * FRAME_PERIOD), loop=0)


def write_all(views, out_dir):
    """:func:`write` for every view; the paths written, in order.

    When there are views, any other file of :data:`FILE_PATTERNS` in
    ``out_dir`` is then removed: a ram this run does not have (a longer run's
    ram 5, or the scenes of a ram drawn without frames) would otherwise sit
    beside this run's figures as if it were one of them. The commands refuse
    such files unless told to overwrite
    (:func:`~ramming_sim.cli.outputs.new_files_in`), and the removal comes
    after the new figures are written. No views (a monitoring CSV's report,
    which draws no ram's figures) leave the directory's alone.
    """
    paths = [path for view in views for path in write(view, out_dir).values()]
    if not paths:
        return paths
    written = {os.path.basename(path) for path in paths}
    for name in os.listdir(out_dir):
        if name not in written and any(re.fullmatch(p, name) for p in FILE_PATTERNS):
            path = os.path.join(out_dir, name)
            if os.path.isfile(path):
                os.remove(path)
    return paths


def write(view, out_dir, max_frames=MAX_GIF_FRAMES):
    """Save the ram's figures in ``out_dir`` (scenes only if it has frames); {name: path}."""
    os.makedirs(out_dir, exist_ok=True)
    paths = {name: os.path.join(out_dir, pattern.format(view.index))
             for name, pattern in FILES.items()}
    figures = {'speed_pitch': speed_pitch(view), 'ice_force': ice_force(view)}
    if view.frames:
        figures['sequence'] = sequence(view)
        animate(view, paths['animation'], max_frames)
    else:
        del paths['sequence'], paths['animation']
    for name, fig in figures.items():
        fig.savefig(paths[name], dpi=110)
    return paths
