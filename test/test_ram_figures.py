"""Per-ram figures (Figs. 6-8 and a GIF) from a campaign and, through ``report``, from its bag.

One short ram (6 s, the paper's 4.5 m ice and 40 kN/m) is run by
``ramming-sim campaign --bag --figures``; the files must be valid PNG and
GIF (one GIF frame per 0.1 s frame, or the capped count), the event lines
must stand at the events' times, the sequence must have one panel per
chosen frame, and the bag's figures through ``report`` must exist with
events derived from the bag that agree with the core's.
"""

import math

from PIL import Image
import pytest

from ramming_sim.cli.main import main
from ramming_sim.core.ram import run_campaign
from ramming_sim.logs import ram_figures, report
from ramming_sim.logs.ram_view import campaign_views, log_views
from ramming_sim.params import Scenario

pytestmark = pytest.mark.slow

VALUES = {'ice.thickness': 4.5, 'ship.resistance_coefficient': 0.0, 'sim.ram_time_limit': 6.0}
SCENARIO = Scenario().with_values(VALUES)


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    """(bag path, figures directory, the ram's RamView) of a one-ram campaign."""
    root = tmp_path_factory.mktemp('ram_figures')
    sets = [arg for name, value in VALUES.items() for arg in ('--set', f'{name}={value}')]
    assert main(['campaign', '--rams', '1', '--thrust', '40', '--bag', str(root / 'bag'),
                 '--figures', str(root / 'figures'), *sets]) == 0
    (view,) = campaign_views(run_campaign(SCENARIO, 40e3, 1, keep_frames=True), SCENARIO)
    return root / 'bag', root / 'figures', view


def _check_files(directory, view):
    for name, pattern in ram_figures.FILES.items():
        with Image.open(directory / pattern.format(1)) as image:
            assert image.format == ('GIF' if name == 'animation' else 'PNG')
            if name == 'animation':
                assert image.n_frames == len(view.frames)


def test_campaign_writes_valid_files(run):
    _, figures, view = run
    assert len(view.frames) == 61 and view.t[-1] == pytest.approx(6.0)
    _check_files(figures, view)


def test_gif_frames_are_capped_by_striding(run, tmp_path):
    _, _, view = run
    stride = ram_figures.gif_stride(len(view.frames), 20)
    assert stride == 4
    ram_figures.animate(view, tmp_path / 'capped.gif', max_frames=20)
    with Image.open(tmp_path / 'capped.gif') as image:
        assert image.n_frames == math.ceil(len(view.frames) / stride) <= 20


def _marks(ax):
    return sorted((line.get_xdata()[0], line.get_gid()) for line in ax.lines
                  if line.get_gid() in ram_figures.EVENT_STYLE)


def test_event_lines_stand_at_the_event_times(run):
    _, _, view = run
    kinds = [e.kind for e in view.events]
    assert kinds[:3] == ['first_contact', 'bending_failure', 'floe_hull_contact']
    assert kinds[-1] == 'ram_end' and 'max_pitch' in kinds
    expected = sorted((e.t_s, e.kind) for e in view.events)
    for figure in (ram_figures.speed_pitch(view), ram_figures.ice_force(view)):
        strip, *axes = figure.axes
        # the strip: a vertical line and a marker per event; the data axes: a line per event
        assert _marks(strip) == sorted(expected + expected)
        for ax in axes:
            assert _marks(ax) == expected
            assert '[' in ax.get_ylabel()
        assert '[s]' in axes[-1].get_xlabel()


def test_sequence_has_one_panel_per_chosen_frame(run):
    _, _, view = run
    chosen = ram_figures.panels(view)
    shown = [e for _, events in chosen for e in events]
    assert shown == ram_figures.sequence_events(view.events)
    assert [e.kind for e in shown][:2] == ['first_contact', 'bending_failure']
    figure = ram_figures.sequence(view)
    assert len(figure.axes) == len(chosen) <= 6
    for ax, (frame, events) in zip(figure.axes, chosen):
        assert ax.get_title(loc='left').startswith(f't = {frame.t_s:.1f} s')
        assert all(f'{e.t_s:.2f} s' in ax.get_title(loc='left') for e in events)
        lo, hi = ax.get_xlim()
        assert lo < frame.pose[0] + view.outline[:, 0].max() < hi     # the bow in the window


def test_report_of_the_bag_writes_the_ram_figures(run, tmp_path, capsys):
    bag, _, view = run
    assert main(['report', str(bag), '--out', str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert all(f'wrote {tmp_path / p.format(1)}' in printed for p in ram_figures.FILES.values())
    log = report.load(str(bag))
    (from_bag,) = log_views(log, report.rams(log))
    assert len(from_bag.frames) == len(view.frames) - 1      # the campaign's has t = 0 too
    _check_files(tmp_path, from_bag)
    assert from_bag.t == pytest.approx(view.t)
    assert from_bag.pitch == pytest.approx(view.pitch)
    assert from_bag.contact_fx == pytest.approx(view.contact_fx, rel=1e-6, abs=1.0)
    # the derived events: touches as the core's, failures at the next 0.1 s marker
    ours = [e.kind for e in from_bag.events]
    assert ours[:3] == [e.kind for e in view.events][:3]
    for theirs, mine in zip(view.events[:3], from_bag.events[:3]):
        assert theirs.t_s - 1e-6 <= mine.t_s <= theirs.t_s + 0.1 + 1e-6
    assert ours[-1] == 'ram_end' and from_bag.events[-1].t_s == pytest.approx(6.0)
