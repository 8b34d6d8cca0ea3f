"""``ramming-sim sweep``: case expansion, Monte Carlo draws, local and Dask runners, errors.

The campaigns are kept short (2 rams of at most 4 s of simulated time), so
the whole file runs in well under a minute on two cores.
"""

import csv
import json

import numpy as np
import pytest

from ramming_sim.batch.cases import BatchInputError, pair, parse_values
from ramming_sim.batch.montecarlo import parse_vary, sample_cases, spread
from ramming_sim.cli.main import build_parser, main
from ramming_sim.cli.sweep import build_cases
from ramming_sim.params import Scenario

SHORT = ['--rams', '2', '--set', 'sim.ram_time_limit=4', '--no-progress']
GRID = ['--thickness', '3.0:5.0:0.5', '--thrust', '35,35,40,40,45']
MONTE_CARLO = ['--vary', 'ice.flexural_strength=normal:0.5e6,0.1e6', '--samples', '3',
               '--seed', '1', '--thickness', '4.5']


def sweep(tmp_path, name, *args):
    """Run the command with ``--out``; its exit code and the JSON and CSV tables."""
    prefix = tmp_path / name
    code = main(['sweep', *args, *SHORT, '--out', str(prefix)])
    if code != 0:
        return code, None, None
    with open(f'{prefix}.csv', newline='', encoding='utf-8') as stream:
        rows = list(csv.DictReader(stream))
    with open(f'{prefix}.json', encoding='utf-8') as stream:
        return code, json.load(stream), rows


def test_ranges_include_both_ends_and_lists_pair_element_wise():
    assert parse_values('--thickness', '3.0:5.0:0.5') == [3.0, 3.5, 4.0, 4.5, 5.0]
    assert parse_values('--thickness', '3.0:3.3:0.1') == [3.0, 3.1, 3.2, 3.3]
    assert parse_values('--thrust', '35,35,40') == [35.0, 35.0, 40.0]
    assert parse_values('--thrust', '40') == [40.0]
    rows = pair({'--thrust': [35.0, 40.0], '--thickness': [4.0]})
    assert rows == [{'--thrust': 35.0, '--thickness': 4.0}, {'--thrust': 40.0, '--thickness': 4.0}]


@pytest.mark.parametrize('text', ['3:5:0.7', '3:5', '5:3:0.5', '3:5:0', '3,,4', 'x', 'nan'])
def test_bad_values_name_the_flag(text):
    with pytest.raises(BatchInputError, match='^--thickness'):
        parse_values('--thickness', text)


def test_unpaired_lists_name_the_flag():
    with pytest.raises(BatchInputError, match='^--thrust: 2 values .* 5 of --thickness'):
        pair({'--thrust': [1.0, 2.0], '--thickness': [1.0] * 5})


def test_monte_carlo_is_seeded_and_redraws_out_of_range_samples():
    friction = parse_vary('ice.friction=normal:0.05,0.2')
    first = sample_cases(Scenario(), [friction], 200, 7, 40.0, 1)
    again = sample_cases(Scenario(), [friction], 200, 7, 40.0, 1)
    values = [case.values['ice.friction'] for case in first]
    assert values == [case.values['ice.friction'] for case in again]
    assert all(0.0 <= v <= 1.0 for v in values)
    assert [case.scenario.ice.friction for case in first] == values
    assert min(values) < 0.02, 'the truncated normal keeps draws near its low limit'
    stats = spread([1.0, 2.0, None, 3.0])
    assert stats['n'] == 3 and stats['mean'] == 2.0 and stats['sd'] == 1.0
    assert stats['p50'] == 2.0


def test_sweep_pairs_cases_and_writes_json_and_csv(tmp_path):
    code, document, rows = sweep(tmp_path, 'grid', *GRID, '--jobs', '2')
    assert code == 0
    assert [(float(r['thickness_m']), float(r['thrust_kN_per_m'])) for r in rows] == [
        (3.0, 35.0), (3.5, 35.0), (4.0, 40.0), (4.5, 40.0), (5.0, 45.0)]
    assert [row['case'] for row in document['cases']] == list(range(5))
    for row, case in zip(rows, document['cases']):
        assert len(case['rams']) == 2 and case['error'] is None
        assert float(row['penetration_m_ram2']) == case['rams'][1]['penetration_m']
        assert float(row['avg_penetration_m']) == case['avg_penetration_m']
        assert float(row['avg_max_pitch_deg']) == case['avg_max_pitch_deg']
    _, in_process, _ = sweep(tmp_path, 'serial', *GRID, '--jobs', '1')
    assert in_process == document


@pytest.mark.parametrize('cases', [GRID, MONTE_CARLO], ids=['grid', 'monte-carlo'])
def test_dask_cluster_gives_the_local_table(tmp_path, dask_scheduler, cases):
    code, on_cluster, cluster_rows = sweep(tmp_path, 'dask', *cases,
                                           '--scheduler', dask_scheduler)
    assert code == 0
    _, local, local_rows = sweep(tmp_path, 'local', *cases, '--jobs', '2')
    assert on_cluster == local and cluster_rows == local_rows


def test_monte_carlo_reports_the_spread(tmp_path, capsys):
    code, document, rows = sweep(tmp_path, 'mc', *MONTE_CARLO)
    assert code == 0
    strengths = [float(r['ice.flexural_strength']) for r in rows]
    assert len(set(strengths)) == 3
    assert all(float(r['thickness_m']) == 4.5 for r in rows)
    mc = document['monte_carlo']
    assert mc['seed'] == 1 and mc['samples'] == 3
    pitch = [case['avg_max_pitch_deg'] for case in document['cases']]
    assert mc['spread']['avg_max_pitch_deg']['mean'] == pytest.approx(np.mean(pitch))
    assert mc['spread']['avg_max_pitch_deg']['sd'] == pytest.approx(np.std(pitch, ddof=1))
    assert 'avg_penetration_m: mean' in capsys.readouterr().out


@pytest.mark.parametrize('args, flag', [
    (['--thickness', '3:5:0.7'], '--thickness'),
    (['--thickness', '40'], '--thickness'),
    (['--thrust', '35,40', '--thickness', '3:5:0.5'], '--thrust'),
    (['--rams', '0'], '--rams'),
    (['--jobs', '0'], '--jobs'),
    (['--jobs', '2', '--scheduler', 'tcp://127.0.0.1:9'], '--jobs'),
    (['--vary', 'ice.nothing=normal:1,2', '--samples', '2'], '--vary'),
    (['--vary', 'ice.friction=gamma:1,2', '--samples', '2'], '--vary'),
    (['--vary', 'ice.friction=uniform:2,3', '--samples', '2'], '--vary'),
    (['--vary', 'ice.friction=normal:0.1,0.01'], '--vary'),
    (['--samples', '3'], '--samples'),
    (['--thickness', '3:5:1e-9'], '--thickness'),       # 2e9 cases, gigabytes, once
    (['--vary', 'ice.friction=normal:0.1,0.01', '--samples', '1000000000'], '--samples'),
    (['--vary', 'ice.friction=normal:0.1,0.01', '--samples', '2', '--seed', '-1'], '--seed'),
    # one value would be dropped unsaid: a drawn one replaces a set one
    (['--vary', 'ice.friction=normal:0.1,0.01', '--samples', '2', '--set', 'ice.friction=0.9'],
     '--vary ice.friction'),
    (['--vary', 'ice.thickness=normal:5,0.1', '--samples', '2', '--thickness', '3'],
     '--vary ice.thickness'),
    (['--vary', 'ice.friction=normal:0.1,0.01', '--vary', 'ice.friction=normal:0.2,0.01',
      '--samples', '2'], '--vary ice.friction'),
    (['--thickness', '3', '--ice-thickness', '5'], '--thickness'),
    (['--vary', 'ice.friction=normal:0.1,0.01', '--samples', '2', '--thrust', '30,40'],
     '--thrust'),
])
def test_bad_input_exits_2_with_one_line_naming_the_flag(args, flag, capsys):
    assert main(['sweep', '--rams', '1', *args, '--no-progress']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and flag in err, err


@pytest.mark.parametrize('out', ['table/', 'table', '.'])
def test_out_naming_a_directory_is_refused_asking_for_a_file_name(out, tmp_path, monkeypatch,
                                                                  capsys):
    """``--out dir/`` would write ``dir/.json`` and ``dir/.csv``, hidden files of no name."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / 'table').mkdir()
    assert main(['sweep', '--thickness', '4.5', '--rams', '1', '--no-progress',
                 '--out', out]) == 2
    err = capsys.readouterr().err
    assert err == (f'ramming-sim sweep: --out {out}: a directory, not a file name; give '
                   'PREFIX, a file name (the sweep writes PREFIX.json and PREFIX.csv)\n')
    assert sorted(p.name for p in tmp_path.rglob('*')) == ['table']


@pytest.fixture
def profile_config(tmp_path):
    """A scenario file whose ice.thickness_profile is a 3-5 m profile; its path."""
    profile = tmp_path / 'track.csv'
    profile.write_text('x [m],ice thickness [m]\n0,3.0\n100,5.0\n')
    config = tmp_path / 'scenario.yaml'
    config.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n'
                      f'      thickness_profile: {profile}\n')
    return config


def test_a_scenario_files_thickness_profile_is_the_ice_of_every_case(tmp_path, profile_config,
                                                                     capsys):
    """Each case is the campaign ``ramming-sim campaign --config`` runs on the same profile."""
    code, document, _ = sweep(tmp_path, 'profile', '--thrust', '35,45', '--config',
                              str(profile_config))
    assert code == 0
    assert document['thickness_profile'] == str(profile_config.parent / 'track.csv')
    capsys.readouterr()
    assert main(['campaign', '--thrust', '45', '--rams', '2', '--set', 'sim.ram_time_limit=4',
                 '--config', str(profile_config), '--json']) == 0
    campaign = json.loads(capsys.readouterr().out)
    # both name their ice by the profile: no thickness_m (the campaign), None (a case)
    assert campaign.pop('thickness_profile') == document['thickness_profile']
    case = document['cases'][1]
    assert 'thickness_m' not in campaign and case['thickness_m'] is None
    assert {key: case[key] for key in campaign} == campaign
    _, uniform, _ = sweep(tmp_path, 'uniform', '--thrust', '35,45')
    assert uniform['cases'][1]['rams'] != case['rams']
    assert 'thickness_profile' not in uniform
    args = build_parser('sweep').parse_args(
        ['sweep', *MONTE_CARLO[:-2], '--config', str(profile_config)])
    cases, _, _ = build_cases(args)
    assert [list(c.profile.h) for c in cases] == [[3.0, 5.0]] * 3


@pytest.mark.parametrize('args, flag', [
    (['--thickness', '4'], '--thickness'),
    (['--ice-thickness', '4'], '--set ice.thickness or --ice-thickness'),
    (['--set', 'ice.thickness=4'], '--set ice.thickness or --ice-thickness'),
    (['--vary', 'ice.thickness=normal:4,0.1', '--samples', '2'], '--vary ice.thickness'),
])
def test_a_thickness_with_a_scenario_files_profile_is_refused(args, flag, profile_config,
                                                              capsys):
    assert main(['sweep', '--rams', '1', '--no-progress', '--config', str(profile_config),
                 *args]) == 2
    err = capsys.readouterr().err
    assert err == (f'ramming-sim sweep: {flag}: {profile_config} names a thickness profile, '
                   f'{profile_config.parent / "track.csv"} (ice.thickness_profile), which '
                   'replaces ice.thickness; give one of the two\n')
