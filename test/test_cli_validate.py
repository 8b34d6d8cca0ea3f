"""``ramming-sim validate``: the JSON contract, the draws, the rams it reports, files and refusals.

The rams are kept short (2 per band, at most 4 s of simulated time, two
bands), so the whole file runs in well under a minute on two cores.
"""

import contextlib
import csv
import io
import json
import math
import statistics

from matplotlib.collections import PathCollection
import numpy as np
import pytest

from ramming_sim import scenario_file
from ramming_sim.batch.cases import BatchInputError
from ramming_sim.batch.validation import (
    PROPERTY_SPREADS,
    TABLE3_SNOW,
    band_result,
    draw_protocol,
    draw_rams,
    measured_bands,
    protocol_base,
    scenario_for_em_thickness,
    trends,
)
from ramming_sim.batch.validation_figures import figure
from ramming_sim.cli import scenario_args
from ramming_sim.cli.main import build_parser, main
from ramming_sim.cli.scenario_args import NODE_SETTINGS
from ramming_sim.cli.validate import CSV_FIELDS, CSV_FILE, JSON_FILE
from ramming_sim.cli.validate import validate as validate_command
from ramming_sim.core.hull import bow_x
from ramming_sim.core.ram import run_ram
from ramming_sim.core.simulator import Simulator
from ramming_sim.logs.monitoring import KNOT
from ramming_sim.logs.report import Band, read_measured
from ramming_sim.models import PRESETS, preset
from ramming_sim.params import Scenario
from ramming_sim.scenario_file import load_scenario

#: one ram of at most 1 s
QUICK = ['--samples', '1', '--bands', '4.5', '--set', 'sim.ram_time_limit=1', '--no-progress']
SHORT = ['--samples', '2', '--bands', '3.0,4.5', '--set', 'sim.ram_time_limit=4',
         '--model', 'paper', '--no-progress']
FOUR = {'penetration_mean_m', 'penetration_sd_m', 'max_pitch_mean_deg', 'max_pitch_sd_deg'}


def validate(*args):
    """Exit code, stdout and stderr of ``ramming-sim validate ARGS`` run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(['validate', *args])
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    """One short run with ``--json --out``: its JSON document, CSV rows and output dir."""
    out = tmp_path_factory.mktemp('validate')
    code, stdout, stderr = validate(*SHORT, '--seed', '3', '--json', '--out', str(out))
    assert code == 0, stderr
    with open(out / CSV_FILE, newline='', encoding='utf-8') as stream:
        rows = list(csv.DictReader(stream))
    return {'stdout': stdout, 'document': json.loads(stdout), 'rows': rows, 'out': out}


def test_json_has_exactly_the_documented_fields(run):
    document = run['document']
    assert set(document) == {'model', 'samples', 'seed', 'snow', 'bands', 'trends'}
    # the paper model took the whole EM reading as ice
    assert document['snow'] == {'fraction': None, 'thickness_m': 0.0, 'density_kg_m3': 350.0,
                                'compressive_strength_pa': 1e5}
    assert (document['model'], document['samples'], document['seed']) == ('paper', 2, 3)
    assert set(document['trends']) == {'penetration_falls_with_thickness',
                                       'max_pitch_rises_with_thickness'}
    table = {b.low: b for b in read_measured()}
    assert [b['band_low_m'] for b in document['bands']] == [3.0, 4.5]
    for band in document['bands']:
        assert set(band) == {'band_low_m', 'band_high_m', 'measured', 'simulated', 'targets'}
        assert set(band['measured']) == FOUR
        assert set(band['simulated']) == FOUR | {'rams'}
        assert set(band['targets']) == {'penetration_within_30_percent',
                                        'max_pitch_within_0_5_deg'}
        measured = table[band['band_low_m']]
        assert band['band_high_m'] == measured.high
        assert band['measured'] == {
            'penetration_mean_m': measured.mean['penetration'],
            'penetration_sd_m': measured.sd['penetration'],
            'max_pitch_mean_deg': measured.mean['max_pitch_deg'],
            'max_pitch_sd_deg': measured.sd['max_pitch_deg']}
        simulated, targets = band['simulated'], band['targets']
        assert simulated['rams'] == 2
        assert targets['penetration_within_30_percent'] == (
            abs(simulated['penetration_mean_m'] - measured.mean['penetration'])
            <= 0.3 * measured.mean['penetration'])
        assert targets['max_pitch_within_0_5_deg'] == (
            abs(simulated['max_pitch_mean_deg'] - measured.mean['max_pitch_deg']) <= 0.5)


def test_same_seed_gives_the_same_json_and_another_seed_other_draws(run):
    code, stdout, _ = validate(*SHORT, '--seed', '3', '--json')
    assert code == 0 and stdout == run['stdout']
    base = Scenario()
    bands = measured_bands([3.0, 4.5])
    first, again, other = (draw_protocol(bands, base, 5, seed) for seed in (3, 3, 4))
    assert [r.em_thickness for r in first] == [r.em_thickness for r in again]
    assert [r.properties for r in first] == [r.properties for r in again]
    assert all(a.em_thickness != b.em_thickness and a.thrust_kn != b.thrust_kn
               for a, b in zip(first, other))
    # a band's draws do not depend on which other bands run
    alone = draw_protocol(measured_bands([4.5]), base, 5, 3)
    assert [r.em_thickness for r in alone] == [r.em_thickness for r in first[5:]]


def test_local_pool_and_dask_give_the_in_process_json(run, dask_scheduler):
    for where in (['--jobs', '2'], ['--scheduler', dask_scheduler]):
        code, stdout, stderr = validate(*SHORT, '--seed', '3', '--json', *where)
        assert code == 0, stderr
        assert json.loads(stdout) == run['document']


def test_draws_follow_the_band_and_the_property_spreads():
    band = measured_bands([4.0])[0]
    base = Scenario()
    rams = draw_rams(band, base, 20000, np.random.default_rng(1))
    thickness = np.array([r.em_thickness for r in rams])
    speed_kt = np.array([r.scenario.sim.initial_speed for r in rams]) / KNOT
    thrust_kn = np.array([r.thrust_kn for r in rams]) * base.ship.breadth
    for values, name in ((thickness, 'thickness'), (speed_kt, 'max_speed_kt'),
                         (thrust_kn, 'max_thrust_kn')):
        assert values.mean() == pytest.approx(band.mean[name], abs=3 * band.sd[name] / 100)
        assert values.std(ddof=1) == pytest.approx(band.sd[name], rel=0.03)
    # every EM reading inside the band, as every measured ram of it was
    assert band.low <= thickness.min() and thickness.max() <= band.high
    # the EM reading is the ice thickness (no snow split yet)
    assert all(r.scenario.ice.thickness == r.em_thickness for r in rams)
    centres = base.flat()
    for spread in PROPERTY_SPREADS:
        values = np.array([r.properties[spread.name] for r in rams])
        centre = centres[spread.name]
        assert values.mean() == pytest.approx(centre, rel=0.01)
        if spread.kind == 'lognormal':
            assert values.min() > 0
            assert values.std(ddof=1) == pytest.approx(spread.size * centre, rel=0.03)
        else:
            assert values.min() >= centre - spread.size and values.max() <= centre + spread.size
        assert all(getattr(r.scenario.ice, spread.name.split('.')[1]) == v
                   for r, v in zip(rams[:50], values))


def test_draws_are_clipped_to_the_allowed_ranges():
    wide = Band(3.0, 3.5, 1, {'thickness': 3.1, 'max_speed_kt': 10.0, 'max_thrust_kn': 1200.0},
                {'thickness': 0.05, 'max_speed_kt': 200.0, 'max_thrust_kn': 1e5})
    rams = draw_rams(wide, Scenario(), 400, np.random.default_rng(2))
    thickness = [r.em_thickness for r in rams]
    speed = [r.scenario.sim.initial_speed for r in rams]
    thrust = [r.thrust_kn for r in rams]
    assert 3.0 <= min(thickness) and max(thickness) <= 3.5
    assert min(speed) == -20.0 and max(speed) == 20.0
    assert min(thrust) == 0.0 and max(thrust) == 200.0


def test_em_thickness_puts_the_whole_reading_into_the_ice_by_default():
    scenario = scenario_for_em_thickness(3.7, Scenario())
    assert scenario.ice.thickness == 3.7 and scenario.ice.snow_thickness == 0.0
    assert scenario.ice.flexural_strength == Scenario().ice.flexural_strength


def test_a_snow_fraction_splits_the_em_reading_into_snow_and_ice():
    scenario = scenario_for_em_thickness(4.0, Scenario(), snow_fraction=0.25)
    assert scenario.ice.thickness == pytest.approx(3.0, rel=1e-15)
    assert scenario.ice.snow_thickness == pytest.approx(1.0, rel=1e-15)
    rams = draw_rams(measured_bands([4.5])[0], Scenario(), 50, np.random.default_rng(3),
                     snow_fraction=0.1)
    for ram in rams:
        ice = ram.scenario.ice
        assert ice.thickness + ice.snow_thickness == pytest.approx(ram.em_thickness, rel=1e-12)
        assert ice.snow_thickness == pytest.approx(0.1 * ram.em_thickness, rel=1e-12)


def test_a_snow_depth_of_the_scenario_is_the_snow_of_every_em_reading():
    snowy = Scenario().with_values({'ice.snow_thickness': 0.6})
    scenario = scenario_for_em_thickness(4.0, snowy)
    assert scenario.ice.snow_thickness == 0.6
    assert scenario.ice.thickness == pytest.approx(3.4, rel=1e-15)
    with pytest.raises(BatchInputError, match='both give the snow'):
        scenario_for_em_thickness(4.0, snowy, snow_fraction=0.1)
    with pytest.raises(BatchInputError, match=r'ice.snow_thickness = 0.6 m is not below the '
                                              r'EM reading 0.5 m'):
        scenario_for_em_thickness(0.5, snowy)


def test_reported_ram_is_the_cores_ram_of_the_drawn_scenario(run):
    row = run['rows'][0]
    drawn = {s.name: float(row[s.name]) for s in PROPERTY_SPREADS}
    scenario = load_scenario(model='paper', overrides={
        **drawn, 'ice.thickness': float(row['ice_thickness_m']),
        'sim.initial_speed': float(row['initial_speed_m_s']),
        'ship.resistance_coefficient': 0.0, 'sim.ram_time_limit': 4.0},
        allowed_extra=NODE_SETTINGS)
    sim = Simulator(scenario)
    thrust = float(row['thrust_kN_per_m']) * 1e3
    history = []
    first = run_ram(sim, thrust, 1, sim.plate_edge, history)
    start = len(history)
    result = run_ram(sim, thrust, 2, first.arrival_point, history)
    history = history[start:]
    assert float(row['penetration_m']) == pytest.approx(result.penetration, rel=1e-12)
    assert float(row['max_pitch_deg']) == pytest.approx(result.max_pitch_deg, rel=1e-12)
    assert row['outcome'] == ('timed_out' if result.timed_out else 'stopped')
    # penetration as the paper measures it: the second ram's furthest stem x beyond the
    # first ram's (the first's from the initial edge at x = 0)
    furthest = max(bow_x((x, z, pitch), sim.hull.stem_waterline)
                   for _, x, z, pitch, *_ in history)
    assert result.penetration == pytest.approx(furthest - first.arrival_point, abs=1e-9)
    assert result.max_pitch_deg == pytest.approx(
        math.degrees(max(sample[3] for sample in history)), abs=1e-9)


def test_out_files_read_back(run):
    out, document, rows = run['out'], run['document'], run['rows']
    with open(out / JSON_FILE, encoding='utf-8') as stream:
        assert json.load(stream) == document
    assert list(rows[0]) == CSV_FIELDS
    assert len(rows) == 4 and [int(r['case']) for r in rows] == [0, 1, 2, 3]
    for band in document['bands']:
        members = [r for r in rows if float(r['band_low_m']) == band['band_low_m']]
        penetration = [float(r['penetration_m']) for r in members]
        pitch = [float(r['max_pitch_deg']) for r in members]
        assert band['simulated']['penetration_mean_m'] == pytest.approx(
            statistics.mean(penetration))
        assert band['simulated']['penetration_sd_m'] == pytest.approx(
            statistics.stdev(penetration))
        assert band['simulated']['max_pitch_mean_deg'] == pytest.approx(statistics.mean(pitch))
        assert all(r['outcome'] in ('stopped', 'timed_out') for r in members)
    for name in ('penetration.png', 'max_pitch.png'):
        assert (out / name).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_figure_shows_every_ram_and_each_band_mean(run):
    rows = [{key: (value if key == 'outcome' else float(value)) for key, value in r.items()}
            for r in run['rows']]
    ax = figure('penetration', run['document'], rows, measured_bands([3.0, 4.5])).axes[0]
    points = np.concatenate([c.get_offsets() for c in ax.collections
                             if c.get_offsets().shape[1:] == (2,) and len(c.get_offsets())
                             and c.get_label().startswith('simulated ram')])
    assert sorted(points[:, 1]) == pytest.approx(sorted(r['penetration_m'] for r in rows))
    means = {c.get_label().split(' ')[0]: c.lines[0] for c in ax.containers}
    assert list(means['measured'].get_ydata()) == [41.90, 10.04]
    assert list(means['simulated'].get_ydata()) == [
        b['simulated']['penetration_mean_m'] for b in run['document']['bands']]
    assert ax.get_xlabel().endswith('[m]') and ax.get_ylabel().endswith('[m]')


def test_an_sd_bar_below_a_log_axis_ends_at_its_bottom_in_an_arrowhead(run):
    """Penetrations over a factor 10 apart take a log axis; a mean - SD <= 0 cannot be
    drawn on it, so the bar stops at the axis' bottom and an arrowhead marks it."""
    document = json.loads(json.dumps(run['document']))
    spread = document['bands'][0]['simulated']
    spread['penetration_mean_m'], spread['penetration_sd_m'] = 40.0, 90.0
    rows = [{'em_thickness_m': 3.2, 'penetration_m': p, 'max_pitch_deg': 1.5,
             'outcome': 'stopped'} for p in (2.0, 40.0, 300.0)]
    ax = figure('penetration', document, rows, measured_bands([3.0, 4.5])).axes[0]
    assert ax.get_yscale() == 'log'
    bottom = ax.get_ylim()[0]
    assert 0.0 < bottom < 2.0
    bars = {c.get_label().split(' ')[0]: c for c in ax.containers}
    low_ends = bars['simulated'].lines[2][0].get_segments()[0][:, 1]
    assert min(low_ends) == pytest.approx(bottom)          # the first band's bar, clipped
    heads = [c for c in ax.collections if isinstance(c, PathCollection)
             and len(c.get_offsets()) and c.get_label().startswith('_')]
    assert [tuple(h.get_offsets()[0]) for h in heads] == [
        pytest.approx((bars['simulated'].lines[0].get_xdata()[0], bottom))]
    assert any(c.get_label().startswith('SD bar reaching below') for c in ax.collections)


def test_targets_and_trends():
    band = measured_bands([4.5])[0]     # measured 10.04 m, 2.60 deg

    def rows(pen, pitch):
        return [{'penetration_m': pen, 'max_pitch_deg': pitch, 'outcome': 'stopped'}] * 2

    inside = band_result(band, rows(10.04 * 1.29, 2.60 - 0.49))['targets']
    outside = band_result(band, rows(10.04 * 1.31, 2.60 + 0.51))['targets']
    assert inside == {'penetration_within_30_percent': True, 'max_pitch_within_0_5_deg': True}
    assert outside == {'penetration_within_30_percent': False,
                       'max_pitch_within_0_5_deg': False}
    none = band_result(band, [{'penetration_m': None, 'max_pitch_deg': None,
                               'outcome': 'unstable'}])
    assert none['simulated']['rams'] == 0 and not any(none['targets'].values())
    assert band_result(read_measured()[0], rows(80, 1))['targets'] is None  # 1.8-3.0
    falling = [band_result(b, rows(pen, pitch)) for b, pen, pitch in
               zip(measured_bands(), (40, 20, 15, 11, 9), (1.5, 2, 2.3, 2.6, 2.7))]
    assert trends(falling) == {'penetration_falls_with_thickness': True,
                               'max_pitch_rises_with_thickness': True}
    falling[2]['simulated']['max_pitch_mean_deg'] = 1.0
    assert trends(falling)['max_pitch_rises_with_thickness'] is False


def test_model_choices_come_from_the_presets():
    parser = build_parser('validate')
    sub = parser._subparsers._group_actions[0].choices['validate']
    model = next(a for a in sub._actions if a.dest == 'model')
    assert sorted(model.choices) == sorted(PRESETS)


@pytest.mark.parametrize('args, message', [
    (['--samples', '0'], '--samples 0: must be between 1 and 10000'),
    (['--samples', '-2'], '--samples -2: must be between 1 and 10000'),
    (['--seed', '-1'], '--seed -1: must be 0 or more'),
    (['--jobs', '0'], '--jobs 0: must be at least 1'),
    (['--snow-fraction', '1'], '--snow-fraction 1: must be in [0, 1)'),
    (['--snow-fraction', 'nan'], '--snow-fraction nan: must be in [0, 1)'),
    (['--snow-fraction', '0.1', '--set', 'ice.snow_thickness=0.5'],
     '--snow-fraction 0.1 and ice.snow_thickness = 0.5 m both give the snow'),
    (['--bands', '3.2'], '--bands 3.2: no band of Table 3 starts there (allowed: 1.8, 3, '),
    (['--bands', 'x'], "--bands: expected a number, got 'x'"),
    (['--set', 'ice.friction=5'], 'ice.friction = 5.0 is outside the allowed range [0, 1]'),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    code, stdout, stderr = validate(*args)
    assert code == 2 and stdout == ''
    assert stderr.startswith(f'ramming-sim validate: {message}')
    assert stderr.count('\n') == 1 and 'Traceback' not in stderr


def test_unwritable_out_is_refused_before_any_ram(tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('not a directory')
    code, stdout, stderr = validate('--out', str(blocker / 'figures'))
    assert code == 2 and stdout == ''
    assert stderr.startswith(f'ramming-sim validate: --out {blocker / "figures"}: cannot '
                             'create the directory')
    assert stderr.count('\n') == 1


def test_out_refuses_a_file_it_would_write_unless_overwrite_and_keeps_the_others(tmp_path):
    out = tmp_path / 'out'
    out.mkdir()
    (out / 'notes.txt').write_text('mine')
    (out / JSON_FILE).write_text('recorded before')
    code, stdout, stderr = validate(*QUICK, '--out', str(out))
    assert code == 2 and stdout == ''
    assert stderr == (f'ramming-sim validate: --out {out}: {JSON_FILE} exists in it; '
                      'refusing to overwrite it (--overwrite replaces it)\n')
    assert sorted(p.name for p in out.iterdir()) == ['notes.txt', JSON_FILE]
    assert (out / JSON_FILE).read_text() == 'recorded before'
    code, stdout, stderr = validate(*QUICK, '--out', str(out), '--overwrite')
    assert code == 0, stderr
    assert json.loads((out / JSON_FILE).read_text())['samples'] == 1
    assert (out / 'notes.txt').read_text() == 'mine'


def _scenario_file(path, ice):
    """A scenario file of the ``ice`` parameters ({name: YAML text}); its path."""
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n'
                    + ''.join(f'      {name}: {value}\n' for name, value in ice.items()),
                    encoding='utf-8')
    return path


def test_a_scenario_file_with_a_thickness_profile_is_refused(tmp_path):
    """Each ram's thickness is drawn from its band: a profile would be dropped unsaid."""
    profile = tmp_path / 'track.csv'
    profile.write_text('x [m],ice thickness [m]\n0,3.0\n100,5.0\n')
    config = _scenario_file(tmp_path / 'profile.yaml', {'thickness_profile': profile})
    code, stdout, stderr = validate(*QUICK, '--config', str(config))
    assert code == 2 and stdout == ''
    assert stderr == (f'ramming-sim validate: {config}: ice.thickness_profile {profile}: '
                      "validate draws each ram's thickness from its band of Table 3, so no "
                      'profile applies; give a scenario file without one\n')


def test_the_scenario_file_is_read_once(tmp_path, monkeypatch):
    config = _scenario_file(tmp_path / 'mine.yaml', {'snow_thickness': 0.3})
    reads, read = [], scenario_file.read_parameters

    def counted(path):
        reads.append(path)
        return read(path)

    for module in (scenario_args, scenario_file):
        monkeypatch.setattr(module, 'read_parameters', counted)
    args = build_parser('validate').parse_args(
        ['validate', *QUICK, '--model', 'extended', '--config', str(config)])
    document, rows, _ = validate_command(args)
    assert reads == [str(config)]
    assert document['model'] == 'extended' and rows[0]['snow_thickness_m'] == 0.3


def test_the_extended_model_takes_table_3s_snow_off_each_em_reading():
    extended = Scenario().with_values(preset('extended'))
    base = protocol_base(extended, 'extended')
    assert {name: base.flat()[name] for name in TABLE3_SNOW} == TABLE3_SNOW
    ram = scenario_for_em_thickness(4.73, base)
    assert ram.ice.snow_thickness == 0.5
    assert ram.ice.thickness == pytest.approx(4.23, rel=1e-12)
    assert ram.ice.snow_compressive_strength == 0.7e6 and ram.ice.snow_density == 450.0
    # the paper took the whole reading as ice; a snow fraction (0: bare ice) or the
    # scenario's own snow replaces Table 3's
    assert protocol_base(Scenario(), 'paper') == Scenario()
    assert protocol_base(extended, 'extended', snow_fraction=0.0) == extended
    snowy = extended.with_values({'ice.snow_thickness': 0.2})
    assert protocol_base(snowy, 'extended') == snowy


@pytest.mark.parametrize('extra, snow', [([], 0.5), (['--set', 'ice.snow_thickness=0'], 0.0),
                                         (['--ice-snow-thickness', '0.2'], 0.2),
                                         (['--snow-fraction', '0'], 0.0)])
def test_the_command_line_sets_the_snow_or_the_extended_model_takes_table_3s(extra, snow):
    args = build_parser('validate').parse_args(
        ['validate', *SHORT, '--model', 'extended', '--bands', '4.5', '--samples', '1', *extra])
    document, rows, _ = validate_command(args)
    assert [row['snow_thickness_m'] for row in rows] == [snow]
    fraction = 0.0 if '--snow-fraction' in extra else None
    assert document['snow']['fraction'] == fraction
    assert document['snow']['thickness_m'] == (None if fraction is not None else snow)


@pytest.mark.parametrize('file_snow, snow', [(None, 0.5), (0.0, 0.0), (0.3, 0.3)])
def test_a_scenario_file_of_the_users_own_sets_the_snow_a_zero_included(tmp_path, file_snow,
                                                                         snow):
    lines = ['/**/ramming_sim:', '  ros__parameters:', '    ship:', '      flare_angle_deg: 30.0']
    if file_snow is not None:
        lines += ['    ice:', f'      snow_thickness: {file_snow}']
    config = tmp_path / 'mine.yaml'
    config.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    args = build_parser('validate').parse_args(
        ['validate', *SHORT, '--model', 'extended', '--bands', '4.5', '--samples', '1',
         '--config', str(config)])
    document, rows, _ = validate_command(args)
    assert [row['snow_thickness_m'] for row in rows] == [snow]
    assert document['snow']['thickness_m'] == snow


def test_ice_that_varies_along_the_track_varies_differently_under_each_ram():
    band = measured_bands([4.5])[0]
    varied = Scenario().with_values({'ice.thickness_sd': 0.3})
    seeds = [r.scenario.ice.thickness_seed for r in
             draw_rams(band, varied, 50, np.random.default_rng(4))]
    assert len(set(seeds)) == 50 and all(s == int(s) and 0 <= s < 2 ** 31 for s in seeds)
    # uniform ice draws no seed: the other draws are those of before
    plain = draw_rams(band, Scenario(), 50, np.random.default_rng(4))
    assert {r.scenario.ice.thickness_seed for r in plain} == {0.0}


def test_the_table_names_the_snow_and_sets_measured_beside_simulated(run):
    code, stdout, stderr = validate(*SHORT, '--seed', '3')
    assert code == 0, stderr
    lines = stdout.splitlines()
    assert lines[0].startswith('model paper, 2 rams per band, seed 3, snow 0 m of each EM '
                               'reading; mean (SD)')
    for band in run['document']['bands']:
        row = next(line for line in lines
                   if line.startswith(f"{band['band_low_m']:>4.1f}-{band['band_high_m']:<4.1f}"))
        m, s = band['measured'], band['simulated']
        assert f"{m['penetration_mean_m']:.2f} ({m['penetration_sd_m']:.2f})" in row
        assert f"{s['max_pitch_mean_deg']:.2f} ({s['max_pitch_sd_deg']:.2f})" in row
