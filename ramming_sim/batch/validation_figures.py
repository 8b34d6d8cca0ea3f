"""The figures of ``ramming-sim validate --out``: penetration and max pitch against thickness.

Each is Table 3 and the paper's Fig. 2 on one plot: every simulated ram as a
point at its EM thickness (stopped rams filled, rams that reached the time
limit hollow), the measured band means with SD bars in both directions, the
simulated band means with SD bars beside them, and the target range of each
target band shaded. Penetration has a logarithmic axis when simulated and
measured differ by more than a factor 10, so both stay readable; an SD bar that
reaches below the axis (mean - SD under its bottom) ends at it in an arrowhead.
"""

import os

import matplotlib

matplotlib.use('Agg')
from matplotlib.figure import Figure  # noqa: E402 - after selecting the backend
from matplotlib.ticker import ScalarFormatter  # noqa: E402

from .validation import PENETRATION_TOLERANCE, PITCH_TOLERANCE_DEG  # noqa: E402

#: figure name -> (row key, simulated-statistics keys, axis label, file)
FIGURES = {
    'penetration': ('penetration_m', ('penetration_mean_m', 'penetration_sd_m'),
                    'penetration [m]', 'penetration.png'),
    'max_pitch': ('max_pitch_deg', ('max_pitch_mean_deg', 'max_pitch_sd_deg'),
                  'max pitch [deg, bow up]', 'max_pitch.png'),
}
#: the targets as the legend states them
TARGETS = {'penetration': f'measured mean +- {PENETRATION_TOLERANCE:.0%}',
           'max_pitch': f'measured mean +- {PITCH_TOLERANCE_DEG:g} deg'}
#: ratio of the largest to the smallest plotted penetration above which its axis is logarithmic
LOG_RATIO = 10.0
#: a log axis starts this factor below the smallest plotted penetration
FLOOR_MARGIN = 1.5


def _mean_and_sd(ax, x, means, sds, floor, **style):
    """Means with SD bars; on a log axis (``floor`` its bottom) a bar whose mean - SD is
    below the axis ends there in a downward arrowhead, rather than running out of the plot."""
    clipped = [floor is not None and mean - sd <= floor for mean, sd in zip(means, sds)]
    low = [mean - floor if clip else sd for mean, sd, clip in zip(means, sds, clipped)]
    ax.errorbar(x, means, yerr=[low, sds], capsize=4, **style)
    cut = [(xi, floor) for xi, clip in zip(x, clipped) if clip]
    if cut:
        ax.scatter(*zip(*cut), marker='v', s=30, color=style['color'], clip_on=False,
                   zorder=3)
    return bool(cut)


def figure(name, document, rows, measured):
    """One Figure; ``measured`` are Table 3's :class:`~ramming_sim.logs.report.Band` of the run."""
    key, (mean_key, sd_key), label, _ = FIGURES[name]
    fig = Figure(figsize=(10.5, 5))
    ax = fig.subplots()
    for outcome, face, text in (('stopped', 'tab:blue', 'simulated ram (stopped)'),
                                ('timed_out', 'none', 'simulated ram (reached the time limit)')):
        points = [(r['em_thickness_m'], r[key]) for r in rows if r['outcome'] == outcome]
        if points:
            ax.scatter(*zip(*points), s=14, facecolors=face, edgecolors='tab:blue',
                       linewidths=0.7, alpha=0.6, label=f'{text}, n = {len(points)}')
    by_low = {b.low: b for b in measured}
    bands = document['bands']
    values = [r[key] for r in rows if r[key] is not None and r[key] > 0]
    values += [b['measured'][mean_key] for b in bands]
    floor = None
    if name == 'penetration' and max(values) > LOG_RATIO * min(values):
        ax.set_yscale('log')
        ax.yaxis.set_major_formatter(ScalarFormatter())
        label = label.replace(' [', ', log scale [')
        floor = min(values) / FLOOR_MARGIN
        ax.set_ylim(bottom=floor)
    m_x = [by_low[b['band_low_m']].mean['thickness'] for b in bands]
    m_xerr = [by_low[b['band_low_m']].sd['thickness'] for b in bands]
    cut = _mean_and_sd(ax, m_x, [b['measured'][mean_key] for b in bands],
                 [b['measured'][sd_key] for b in bands], floor, xerr=m_xerr, fmt='s',
                 color='black', label='measured band mean +- SD (Table 3)')
    simulated = [(x, b['simulated']) for x, b in zip(m_x, bands)
                 if b['simulated'][mean_key] is not None]
    if simulated:
        cut |= _mean_and_sd(ax, [x + 0.04 for x, _ in simulated],
                            [s[mean_key] for _, s in simulated],
                            [s[sd_key] for _, s in simulated], floor, fmt='D',
                            color='tab:red', label='simulated band mean +- SD')
    if cut:
        ax.scatter([], [], marker='v', s=30, color='0.3',
                   label='SD bar reaching below the axis (mean - SD < its bottom)')
    for k, b in enumerate(bands):
        if k % 2:
            ax.axvspan(b['band_low_m'], b['band_high_m'], color='0.5', alpha=0.06)
    targets = [(b, b['measured'][mean_key]) for b in bands if b['targets'] is not None]
    for k, (b, mean) in enumerate(targets):
        low, high = ((mean * (1 - PENETRATION_TOLERANCE), mean * (1 + PENETRATION_TOLERANCE))
                     if name == 'penetration' else
                     (mean - PITCH_TOLERANCE_DEG, mean + PITCH_TOLERANCE_DEG))
        ax.fill_between([b['band_low_m'], b['band_high_m']], low, high, color='tab:green',
                        alpha=0.15, linewidth=0, label=None if k else f'target: {TARGETS[name]}')
    ax.set_xlabel('ice thickness, EM sensor (snow + ice) [m]')
    ax.set_ylabel(label)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(f"{FIGURES[name][2].split(' [')[0].capitalize()} against thickness: model "
                 f"{document['model']}, {document['samples']} rams per band, "
                 f"seed {document['seed']}")
    return fig


def write_all(document, rows, measured, out_dir):
    """Both PNGs in ``out_dir``; returns their paths."""
    paths = []
    for name, (*_, file_name) in FIGURES.items():
        path = os.path.join(out_dir, file_name)
        figure(name, document, rows, measured).savefig(path, dpi=110, bbox_inches='tight')
        paths.append(path)
    return paths
