"""The report and the monitoring export: Table 3 and figures that match the log.

A two-ram campaign is written as a bag offline; the report, from that bag,
must give the campaign's own arrival points and penetrations, and its
figures must plot the log's data (the plotted pitch peaks at the table's
maximum pitch) with axes labelled in units. The monitoring CSV has units in
every header, 100 Hz rows and 1 Hz thickness, and goes through the same report.
"""

import csv
import math

import numpy as np
import pytest

from ramming_sim.cli.main import main
from ramming_sim.logs import plots, report
from ramming_sim.logs.monitoring import COLUMNS
from ramming_sim.logs.offline import CampaignBagRecorder
from ramming_sim.logs.shiplog import from_bag
from ramming_sim.params import Scenario

pytestmark = pytest.mark.slow

#: five times Table 2's flexural strength: the plate breaks once per ram, when the ship
#: has climbed it and stopped, and the ship slides back: rams that end as the report's
#: splitting of a CSV log expects (the paper model in Table 2's ice breaks floe after floe)
SCENARIO = Scenario().with_values({'ice.thickness': 4.2, 'ship.resistance_coefficient': 0.0,
                                   'ice.flexural_strength': 2.5e6})


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    """(bag path, campaign, ShipLog, rams) of a two-ram campaign."""
    path = tmp_path_factory.mktemp('report') / 'run'
    recorder = CampaignBagRecorder(str(path), SCENARIO)
    try:
        campaign = recorder.run(SCENARIO, 40.0e3, 2)
    finally:
        recorder.close()
    log = from_bag(str(path))
    return path, campaign, log, report.rams(log)


def test_rams_reproduce_the_campaign(run):
    _, campaign, _, rams = run
    assert len(rams) == len(campaign.rams)
    for mine, theirs in zip(rams, campaign.rams):
        assert mine.arrival == pytest.approx(theirs.arrival_point, abs=1e-9)
        assert mine.max_pitch_deg == pytest.approx(theirs.max_pitch_deg, abs=1e-9)
        assert mine.timed_out == theirs.timed_out
    assert math.isnan(rams[0].penetration)
    assert rams[1].penetration == pytest.approx(campaign.rams[1].penetration, abs=1e-9)
    assert all(r.thickness == 4.2 and r.max_thrust_kn == pytest.approx(40.0 * 28.0)
               for r in rams)


def test_band_statistics_and_measured_table(run):
    _, campaign, _, rams = run
    (band,) = report.bands(rams)
    assert (band.low, band.high, band.count) == (4.0, 4.5, 2)
    assert band.mean['penetration'] == pytest.approx(campaign.rams[1].penetration)
    measured = report.read_measured()
    assert [b.count for b in measured] == [78, 88, 94, 103, 80, 16]
    assert measured[0].mean['penetration'] == 82.35 and measured[-1].sd['max_thrust_kn'] == 73
    lines = report.band_lines([band], measured)
    assert sum('simulated' in line for line in lines) == 1
    assert sum('measured' in line for line in lines) == 6


def test_figures_plot_the_logs_data_with_units(run):
    _, _, log, rams = run
    figure = plots.speed_pitch(log, rams)
    speed_ax, pitch_ax = figure.axes
    pitch = pitch_ax.lines[0].get_ydata()
    assert -np.min(pitch) == pytest.approx(max(r.max_pitch_deg for r in rams), abs=1e-9)
    assert np.max(speed_ax.lines[0].get_ydata()) == pytest.approx(
        max(r.max_speed_kt for r in rams), abs=1e-9)
    (force_ax,) = plots.ice_force(log).axes
    assert [line.get_label() for line in force_ax.lines] == ['contact', 'friction']
    assert np.array_equal(force_ax.lines[0].get_ydata(), log.contact_fx.values / 1e3)
    (scene_ax,) = plots.scene(log).axes
    assert 'deg bow up' in scene_ax.get_title()
    assert f'{max(r.max_pitch_deg for r in rams):.2f}' in scene_ax.get_title()
    markers = plots.markers_near(log, int(log.t_ns[plots.max_pitch_index(log)])).markers
    drawn = [p.get_label() for p in scene_ax.patches]
    for ns in ('floes', 'plate'):
        assert drawn.count(ns) == sum(m.ns == ns and m.type == plots.CUBE for m in markers)
    assert 'plate' in drawn
    for ax in (speed_ax, pitch_ax, force_ax, scene_ax):
        assert '[' in ax.get_ylabel()
    assert '[s]' in pitch_ax.get_xlabel() and '[m]' in scene_ax.get_xlabel()


def test_report_command_writes_pngs(run, tmp_path, capsys):
    path, campaign, _, _ = run
    assert main(['report', str(path), '--out', str(tmp_path / 'out'), '--measured']) == 0
    printed = capsys.readouterr().out
    assert f'{campaign.rams[1].penetration:.2f}' in printed and 'measured' in printed
    for name in plots.FILES.values():
        assert (tmp_path / 'out' / name).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_export_layout_and_csv_report(run, tmp_path, capsys):
    path, campaign, log, rams = run
    out = tmp_path / 'log.csv'
    assert main(['export', str(path), '-o', str(out)]) == 0
    with open(out, newline='') as stream:
        table = list(csv.reader(stream))
    assert tuple(table[0]) == COLUMNS and all('[' in c for c in table[0])
    times = np.array([float(r[0]) for r in table[1:]])
    assert np.allclose(np.diff(times), 0.01) and len(times) == len(log.t_ns)
    thickness_rows = [r for r in table[1:] if r[6]]
    assert len(thickness_rows) == math.floor(times[-1])
    assert all(float(r[0]) % 1.0 == pytest.approx(0.0, abs=1e-9) for r in thickness_rows)
    assert {r[4] for r in table[1:]} == {'0.0'}
    pitch = np.array([float(r[3]) for r in table[1:]])
    assert -pitch.min() == pytest.approx(max(r.max_pitch_deg for r in rams), abs=1e-4)
    capsys.readouterr()
    # a CSV log has no per-ram figures: a bag report's in the directory are not in the way
    (tmp_path / 'csv_report').mkdir()
    (tmp_path / 'csv_report' / 'ram1.gif').write_text('of a bag report')
    assert main(['report', str(out), '--out', str(tmp_path / 'csv_report')]) == 0
    assert (tmp_path / 'csv_report' / 'ram1.gif').read_text() == 'of a bag report'
    from_csv = report.rams(report.load(str(out)))
    assert len(from_csv) == 2
    assert from_csv[1].penetration == pytest.approx(campaign.rams[1].penetration, abs=0.05)


def test_bad_input_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / 'bad.csv'
    bad.write_text('a,b\n1,2\n')
    for args in (['report', str(bad)], ['report', str(tmp_path / 'missing')],
                 ['export', str(tmp_path / 'missing')]):
        assert main(args) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1


def test_csv_round_trip_keeps_the_readings_and_says_why_no_band(run, tmp_path, capsys):
    """The export writes the bag's EM readings as they are, empty between them: a simulated
    ship's sensor, behind the stem, reads 0 m (the open channel), so the CSV's report, which
    has no scenario record for the plate thickness the bag's report takes, says why its rams
    are in no band of Table 3."""
    path, _, log, _ = run
    out = tmp_path / 'log.csv'
    assert main(['export', str(path), '-o', str(out)]) == 0
    with open(out, newline='') as stream:
        written = [r[6] for r in list(csv.reader(stream))[1:]]
    assert [float(c) for c in written if c] == log.thickness.values.tolist()
    assert set(written) == {'', '0.000'}
    capsys.readouterr()
    assert main(['report', str(path), '--out', str(tmp_path / 'bag_report')]) == 0
    from_bag_lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith(' 4.0-4.5   simulated     2 ') for line in from_bag_lines)
    assert not any('no band' in line for line in from_bag_lines)
    assert main(['report', str(out), '--out', str(tmp_path / 'csv_report')]) == 0
    printed = capsys.readouterr().out.splitlines()
    band_header = next(i for i, line in enumerate(printed) if line.lstrip().startswith('band'))
    assert printed[band_header + 1].startswith(
        'rams 1, 2 in no band: the log has no ice thickness reading above 0 m during them and '
        'no scenario record to give the plate thickness')
