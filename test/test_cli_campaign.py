"""``ramming-sim campaign``: the JSON contract, determinism, and refusal of bad input."""

import json
import os
import subprocess
import sys

import pytest

from ramming_sim.cli.main import main
from ramming_sim.core.ledger import EVENT_KINDS

CLI = [sys.executable, '-m', 'ramming_sim.cli.main']
#: two rams of at most 30 s each (the paper model's run away to the time limit)
QUICK = ['campaign', '--thickness', '4.5', '--thrust', '40', '--rams', '2', '--json',
         '--sim-ram-time-limit', '30']


def _run(args, **kwargs):
    return subprocess.run(CLI + args, capture_output=True, text=True, timeout=600,
                          env={**os.environ, 'PYTHONHASHSEED': 'random'}, **kwargs)


@pytest.mark.slow
def test_campaign_json_has_the_documented_fields():
    done = _run(QUICK)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert set(result) >= {'thickness_m', 'thrust_kN_per_m', 'initial_speed_m_s', 'rams',
                           'avg_penetration_m', 'avg_max_pitch_deg'}
    assert result['thickness_m'] == 4.5 and result['thrust_kN_per_m'] == 40.0
    first, second = result['rams']
    assert set(first) >= {'index', 'arrival_point_m', 'penetration_m', 'max_pitch_deg',
                          'floes_broken', 'duration_s'}
    assert first['penetration_m'] is None
    assert second['penetration_m'] == pytest.approx(
        second['arrival_point_m'] - first['arrival_point_m'], abs=1e-3)
    assert result['avg_penetration_m'] == second['penetration_m']
    assert first['max_pitch_deg'] > 0  # bow-up positive, as the paper reports it
    for ram in result['rams']:
        events = ram['events']
        assert all(set(e) == {'t_s', 'kind', 'x_m'} for e in events)
        assert [e['t_s'] for e in events] == sorted(e['t_s'] for e in events)
        kinds = [e['kind'] for e in events]
        assert set(kinds) <= set(EVENT_KINDS) and kinds[-1] == 'ram_end'
        assert kinds.count('bending_failure') == ram['floes_broken']
        assert kinds.count('max_pitch') == kinds.count('first_contact') == 1


@pytest.mark.slow
def test_same_input_gives_byte_identical_json_in_two_processes():
    first, second = _run(QUICK), _run(QUICK)
    assert first.returncode == second.returncode == 0
    assert first.stdout == second.stdout


@pytest.mark.slow
def test_history_csv_has_the_time_history(tmp_path):
    path = tmp_path / 'h.csv'
    done = _run(['campaign', '--thickness', '5', '--rams', '1', '--history', str(path)])
    assert done.returncode == 0, done.stderr
    header, *rows = path.read_text().splitlines()
    assert header.split(',') == ['t', 'x', 'z', 'pitch', 'speed', 'contact_fx', 'contact_fz',
                                 'friction_fx', 'friction_fz', 'floes']
    times = [float(r.split(',')[0]) for r in rows]
    assert times[1] - times[0] == pytest.approx(0.01)
    assert 'h = 5 m' in done.stdout


@pytest.mark.parametrize('args, field', [
    (['--thickness', '0'], 'ice.thickness'),
    (['--thickness', '-1'], 'ice.thickness'),
    (['--ice-friction', '1.5'], 'ice.friction'),
    (['--ice-restitution', '-0.1'], 'ice.restitution'),
    (['--ice-youngs-modulus', '0'], 'ice.youngs_modulus'),
    (['--sim-dt', '0'], 'sim.dt'),
    (['--sim-dt', '1e-300'], 'sim.dt'),          # numba's "Int value is too large" once
    (['--sim-dt', '1e-7'], 'sim.dt'),            # 1e9 steps a ram once
    (['--thickness', '1e-300'], 'ice.thickness'),  # a ZeroDivisionError once
    (['--water-density', '-5'], 'water.density'),
    (['--set', 'ice.colour=3'], 'ice.colour'),
    (['--thrust', 'nan'], '--thrust'),
    (['--thrust', '1e12'], '--thrust'),
    (['--thrust', '-5'], '--thrust'),
    (['--model', 'nope'], '--model'),
])
def test_non_physical_values_are_refused_naming_the_field(args, field):
    done = _run(['campaign', '--rams', '1'] + args)
    assert done.returncode == 2
    assert field in done.stderr
    assert 'Traceback' not in done.stderr
    assert done.stdout == ''


def test_unknown_yaml_key_is_refused(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n      thicknes: 3.0\n')
    done = _run(['campaign', '--config', str(path), '--rams', '1'])
    assert done.returncode == 2
    assert 'ice.thicknes' in done.stderr and 'Traceback' not in done.stderr


def test_a_yaml_alias_that_holds_itself_is_refused(tmp_path):
    path = tmp_path / 'alias.yaml'
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice: &a {x: *a}\n')
    done = _run(['campaign', '--config', str(path), '--rams', '1'])
    assert done.returncode == 2 and 'Traceback' not in done.stderr
    assert str(path) in done.stderr and 'nest without end' in done.stderr


def test_a_number_yaml_reads_as_text_is_refused_saying_how_to_write_it(tmp_path):
    path = tmp_path / 'exponent.yaml'
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n      thickness: 3e0\n')
    done = _run(['campaign', '--config', str(path), '--rams', '1'])
    assert done.returncode == 2 and 'Traceback' not in done.stderr
    assert "ice.thickness: expected a number, got '3e0'" in done.stderr
    assert 'write 3.0' in done.stderr


@pytest.mark.parametrize('rows, said', [
    ('0,3.0\n0,4.0\n', 'rise strictly'),
    ('0,1000\n', 'a thickness of 1000 m'),
    ('0,3.0\n10,1e-300\n', 'a thickness of 1e-300 m'),
])
def test_a_thickness_profile_out_of_the_ice_thickness_range_is_refused(tmp_path, rows, said):
    path = tmp_path / 'profile.csv'
    path.write_text('x [m],ice thickness [m]\n' + rows)
    done = _run(['campaign', '--rams', '1', '--thickness-profile', str(path)])
    assert done.returncode == 2 and 'Traceback' not in done.stderr
    assert done.stderr.count('\n') == 1
    assert '--thickness-profile' in done.stderr and str(path) in done.stderr
    assert said in done.stderr


#: one ram of at most 4 s: it meets the ice (first contact at 1.4 s), run in-process
ONE_RAM = ['campaign', '--rams', '1', '--sim-ram-time-limit', '4']


def _campaign(capsys, *args):
    """``ramming-sim campaign`` in-process: (exit code, stdout, stderr)."""
    code = main([*ONE_RAM, *map(str, args)])
    return (code, *capsys.readouterr())


@pytest.fixture
def profile(tmp_path):
    """A profile of 3 m ice at the edge, 5 m 100 m on; its path."""
    path = tmp_path / 'track.csv'
    path.write_text('x [m],ice thickness [m]\n0,3.0\n100,5.0\n')
    return path


def _config(path, ice):
    """A scenario file of the ``ice`` parameters ({name: value}); its path."""
    path.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n'
                    + ''.join(f'      {name}: {value}\n' for name, value in ice.items()))
    return path


@pytest.mark.parametrize('thickness, flag', [
    (['--thickness', '2'], '--thickness 2'),
    (['--ice-thickness', '2'], '--set ice.thickness or --ice-thickness'),
    (['--set', 'ice.thickness=2'], '--set ice.thickness or --ice-thickness'),
])
@pytest.mark.parametrize('source', ['--thickness-profile', '--config'])
def test_a_thickness_on_the_command_line_with_a_profile_is_refused(
        source, thickness, flag, profile, tmp_path, capsys):
    """The profile replaces ice.thickness: one of the two would be dropped unsaid."""
    if source == '--config':
        given = ['--config', _config(tmp_path / 'scenario.yaml', {'thickness_profile': profile})]
        who = f'{given[1]} names a thickness profile, {profile} (ice.thickness_profile)'
    else:
        given = ['--thickness-profile', profile]
        who = f'the command line names a thickness profile, {profile} (--thickness-profile)'
    assert _campaign(capsys, *given, *thickness) == (
        2, '', f'ramming-sim campaign: {flag}: {who}, which replaces ice.thickness; give one '
        'of the two\n')


def test_on_a_profile_the_json_and_the_table_name_it_not_the_replaced_thickness(profile,
                                                                                capsys):
    code, out, err = _campaign(capsys, '--thickness-profile', profile, '--json')
    assert code == 0, err
    result = json.loads(out)
    assert result['thickness_profile'] == str(profile) and 'thickness_m' not in result
    code, out, err = _campaign(capsys, '--thickness-profile', profile)
    assert code == 0, err
    assert out.splitlines()[0] == (f'ice thickness along the track: {profile}, thrust = '
                                   '40 kN/m, initial speed = 5 m/s')


def test_a_scenario_files_thickness_gives_way_to_the_profile(profile, tmp_path, capsys):
    """Not refused, as in the sim node that reads the same file: the default file names an
    ice.thickness beside its (empty) ice.thickness_profile, so every copy of it does."""
    code, out, err = _campaign(capsys, '--thickness-profile', profile, '--json')
    assert code == 0, err
    both = _config(tmp_path / 'both.yaml', {'thickness': 2.0, 'thickness_profile': profile})
    thin = _config(tmp_path / 'thin.yaml', {'thickness': 2.0})
    assert _campaign(capsys, '--config', both, '--json') == (0, out, '')
    assert _campaign(capsys, '--config', thin, '--thickness-profile', profile,
                     '--json') == (0, out, '')
    # a campaign in uniform 2 m ice is another one
    assert _campaign(capsys, '--config', thin, '--json')[1].split('"rams"')[1] \
        != out.split('"rams"')[1]


@pytest.mark.slow
def test_a_campaign_bag_names_its_ice_and_the_report_prints_it(tmp_path):
    """Profile, snow and melt water of an offline campaign, from its bag alone."""
    path = tmp_path / 'track.csv'
    path.write_text('x [m],ice thickness [m]\n0,3.0\n100,4.0\n')
    bag = tmp_path / 'bag'
    done = _run(['campaign', '--model', 'extended', '--rams', '1', '--thrust', '40',
                 '--sim-ram-time-limit', '10', '--thickness-profile', str(path),
                 '--set', 'ice.snow_thickness=0.3', '--set', 'ice.wet_fraction=0.5',
                 '--bag', str(bag)])
    assert done.returncode == 0, done.stderr
    path.unlink()           # the bag describes the ice without the file
    shown = _run(['report', str(bag)])
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout.splitlines()[0] == (
        f'ice: thickness profile {path}, 2 points over 0.0-100.0 m, 3.00-4.00 m thick; '
        'snow 0.30 m (350 kg/m^3, 0.1 MPa); wet 0.5 of the hull contact (friction 0.05)')


def test_a_scenario_files_thickness_profile_is_read_and_a_bad_one_refused(tmp_path):
    config = tmp_path / 'scenario.yaml'
    config.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n'
                      f'      thickness_profile: {tmp_path / "missing.csv"}\n')
    done = _run(['campaign', '--rams', '1', '--config', str(config)])
    assert done.returncode == 2 and 'Traceback' not in done.stderr
    assert done.stderr.count('\n') == 1
    assert f'{config}: ice.thickness_profile: {tmp_path / "missing.csv"}: cannot read' \
        in done.stderr
