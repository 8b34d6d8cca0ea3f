"""Bad input, a matrix (issue 14, item 3): the file inputs and outputs of the offline tools.

Every cell is one refusal: exit status 2, exactly one line on stderr that
names the file or flag, no traceback; a bag given as input is byte-identical
afterwards. The ``ramming-sim`` cells run in-process through
:func:`ramming_sim.cli.main.main` (the place that turns every refusal into
that line) and stop before any simulation; the read-only-directory and
full-disk cells need a process of their own: a bind mount made read-only, or
a 200 kB tmpfs, in a private mount namespace (``unshare -m``, root), else
a directory without write permission (not root). The ``replay`` cells refuse
before rclpy starts, so they need no DDS; the ``recorder`` creates its bag
after joining the graph, so its cells are marked ``ros``.
"""

import hashlib
import json
import os
from pathlib import Path
import re
import shlex
import shutil
import struct
import subprocess
import sys

from mcap.writer import Writer
import pytest
from ros_helpers import run_node

from ramming_sim.cli.main import main
from ramming_sim.logs.bag_reader import Bag
from ramming_sim.logs.offline import CampaignBagRecorder
from ramming_sim.logs.scene import SCENARIO_RECORD
from ramming_sim.params import Scenario

CLI = [sys.executable, '-m', 'ramming_sim.cli.main']
ROOT = os.geteuid() == 0
#: a 2 s ram in 4.5 m ice: a real bag of about 70 kB, written in a second or two
SCENARIO = Scenario().with_values({'ice.thickness': 4.5, 'sim.ram_time_limit': 2.0})
#: flags that make a campaign, a sweep or a validation as small as they come
QUICK = {'campaign': ['--rams', '1', '--sim-ram-time-limit', '1'],
         'sweep': ['--thickness', '4.5', '--rams', '1', '--sim-ram-time-limit', '1',
                   '--no-progress'],
         'validate': ['--samples', '1', '--bands', '4.5', '--sim-ram-time-limit', '1',
                      '--no-progress']}
SCENARIO_FILES = {
    'missing': None,
    'malformed': '/**/ramming_sim:\n  ros__parameters:\n    ice: [thickness: 3\n',
    'not_a_mapping': '- 1\n- 2\n',
    'no_section': 'other_node:\n  ros__parameters:\n    x: 1\n',
    'parameters_not_a_mapping': '/**/ramming_sim:\n  ros__parameters: 5\n',
    'wrong_type': '/**/ramming_sim:\n  ros__parameters:\n    ice:\n      thickness: thick\n',
    'binary': b'\xff\xfe\x00\x01',
}


def digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def one_line(err, *names):
    """The one stderr line of a refusal, checked to name every one of ``names``."""
    assert 'Traceback' not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for name in names:
        assert str(name) in lines[0], (name, lines[0])
    return lines[0]


def refused(capsys, argv, *names):
    """Run ``ramming-sim argv`` in-process; it must refuse naming ``names``."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert code == 2, err
    return one_line(err, *names)


# --- inputs ---------------------------------------------------------------------------


@pytest.fixture(scope='module')
def real_bag(tmp_path_factory):
    """The .mcap of a real campaign bag (one 2 s ram)."""
    path = tmp_path_factory.mktemp('real') / 'run'
    recorder = CampaignBagRecorder(str(path), SCENARIO)
    try:
        recorder.run(SCENARIO, 40.0e3, 1)
    finally:
        recorder.close()
    return path / 'run_0.mcap'


def foreign(path, profile, topic, type_name, encoding, schema_encoding, schema, data):
    """A valid MCAP written with the ``mcap`` package, ten messages on one channel."""
    with open(path, 'wb') as stream:
        writer = Writer(stream)
        writer.start(profile=profile, library='test_bad_input')
        schema_id = writer.register_schema(type_name, schema_encoding, schema)
        channel = writer.register_channel(topic, encoding, schema_id)
        for i in range(10):
            writer.add_message(channel, log_time=i * 10**7, publish_time=i * 10**7, data=data)
        writer.finish()
    return path


def _string_cdr(text):
    raw = text.encode() + b'\x00'
    return b'\x00\x01\x00\x00' + struct.pack('<I', len(raw)) + raw


#: name -> how to make it from (directory, real bag); what the line must name besides the file
BAGS = {
    'random_bytes': (lambda d, real: d.joinpath('random.mcap').write_bytes(os.urandom(4096)),
                     'not an MCAP file'),
    'empty_file': (lambda d, real: d.joinpath('empty.mcap').write_bytes(b''),
                   'not an MCAP file'),
    'truncated_in_header': (
        lambda d, real: d.joinpath('cut.mcap').write_bytes(real.read_bytes()[:200]),
        'no readable channels'),
    'foreign_ros2_topics': (
        lambda d, real: foreign(d / 'chatter.mcap', 'ros2', '/chatter', 'std_msgs/msg/String',
                                'cdr', 'ros2msg', b'string data', _string_cdr('hi')),
        '/chatter'),
    'foreign_json_profile': (
        lambda d, real: foreign(d / 'json.mcap', '', '/odom', 'nav_msgs/msg/Odometry', 'json',
                                'jsonschema', b'{"type": "object"}', json.dumps({}).encode()),
        "'cdr'"),
    'directory_without_mcap': (lambda d, real: d.joinpath('nobag').mkdir(),
                               'needs one .mcap file'),
    'missing': (lambda d, real: None, 'no such bag'),
}
BAG_FILES = {'random_bytes': 'random.mcap', 'empty_file': 'empty.mcap',
             'truncated_in_header': 'cut.mcap', 'foreign_ros2_topics': 'chatter.mcap',
             'foreign_json_profile': 'json.mcap', 'directory_without_mcap': 'nobag',
             'missing': 'missing.mcap'}


@pytest.fixture
def bad_bag(request, tmp_path, real_bag):
    """(path, expected words) of the bag of ``request.param``."""
    make, words = BAGS[request.param]
    make(tmp_path, real_bag)
    return tmp_path / BAG_FILES[request.param], words


def _unchanged(path, before):
    if before is not None:
        assert digest(path) == before


def _digest_if_file(path):
    return digest(path) if path.is_file() else None


@pytest.mark.parametrize('bad_bag', sorted(BAGS), indirect=True)
@pytest.mark.parametrize('command', ['export', 'report'])
def test_bag_input_is_refused_and_left_alone(command, bad_bag, tmp_path, capsys):
    path, words = bad_bag
    before = _digest_if_file(path)
    out = ['-o', tmp_path / 'out.csv'] if command == 'export' else ['--out', tmp_path / 'fig']
    refused(capsys, [command, path, *out], path.name, words)
    _unchanged(path, before)
    assert not (tmp_path / 'out.csv').exists() and not (tmp_path / 'fig').exists()


@pytest.mark.parametrize('bad_bag', sorted(set(BAGS) - {'foreign_ros2_topics'}), indirect=True)
def test_replay_refuses_the_bag_before_ros(bad_bag, ros_env):
    path, words = bad_bag
    before = _digest_if_file(path)
    result = run_node('replay', [str(path), '--delay', '0'], ros_env)
    assert result.returncode == 2, result.stderr
    one_line(result.stderr, path.name, words)
    _unchanged(path, before)


def test_replay_of_a_foreign_topic_not_in_the_bag(tmp_path, real_bag, ros_env):
    """A valid ros2 bag of other topics replays (as ``ros2 bag play``); asking it for the
    sim's topic is refused, naming the topics it has."""
    path = foreign(tmp_path / 'chatter.mcap', 'ros2', '/chatter', 'std_msgs/msg/String', 'cdr',
                   'ros2msg', b'string data', _string_cdr('hi'))
    before = digest(path)
    result = run_node('replay', [str(path), '--topics', '/odom', '--delay', '0'], ros_env)
    assert result.returncode == 2
    one_line(result.stderr, '/odom', '/chatter')
    assert digest(path) == before


def test_truncated_real_bag_is_exported_up_to_the_cut(tmp_path, real_bag, capsys):
    """Half a bag is a record, not bad input: exported as far as readable, one warning line."""
    cut = tmp_path / 'half.mcap'
    cut.write_bytes(real_bag.read_bytes()[:real_bag.stat().st_size // 2])
    before = digest(cut)
    assert main(['export', str(cut), '-o', str(tmp_path / 'half.csv')]) == 0
    one_line(capsys.readouterr().err, 'warning', 'up to the damage')
    assert len((tmp_path / 'half.csv').read_text().splitlines()) > 10
    assert digest(cut) == before


def test_truncated_real_bag_without_a_ram_is_one_report_line(tmp_path, real_bag, capsys):
    cut = tmp_path / 'half.mcap'
    cut.write_bytes(real_bag.read_bytes()[:real_bag.stat().st_size // 2])
    before = digest(cut)
    refused(capsys, ['report', cut, '--out', tmp_path / 'fig'], 'half.mcap',
            'no completed ram', 'damaged')
    assert digest(cut) == before and not (tmp_path / 'fig').exists()


MONITORING_HEADER = ('time [s],position [m],speed over ground [kt],pitch [deg],roll [deg],'
                     'thrust [kN],ice thickness [m]')
CSVS = {
    'missing_columns': ('time [s],position [m],speed over ground [kt]\n0,1,2\n0.01,1,2\n',
                        'missing column(s) pitch [deg], roll [deg], thrust [kN]'),
    'short_row': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,2\n', 'line 3: 3 cells'),
    'not_a_number': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,x,3,0,4,5\n',
                     "speed over ground [kt] = 'x'"),
    'one_sample': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n', 'fewer than two samples'),
    'nan_pitch': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,2,nan,0,4,5\n',
                  "line 3: pitch [deg] = 'nan': expected a finite number in [-90, 90]"),
    'inf_position': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,inf,2,3,0,4,5\n',
                     "position [m] = 'inf': expected a finite number"),
    'negative_thickness': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,2,3,0,4,-5\n',
                           "ice thickness [m] = '-5': expected a finite number in [0, inf]"),
    'no_pitch': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,2,,0,4,5\n',
                 'line 3: pitch [deg] is empty'),
    'time_back': (f'{MONITORING_HEADER}\n0,1,2,3,0,4,5\n0.01,1,2,3,0,4,5\n0.01,1,2,3,0,4,5\n',
                  'time [s] does not rise from sample 2 to sample 3'),
    'empty': ('', 'missing column(s) time [s]'),
    'not_utf8': (b'\xff\xfe\x00', 'cannot read'),
}


@pytest.mark.parametrize('case', sorted(CSVS))
def test_monitoring_csv_is_refused_naming_what_is_wrong(case, tmp_path, capsys):
    text, words = CSVS[case]
    path = tmp_path / f'{case}.csv'
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    before = digest(path)
    refused(capsys, ['report', path, '--out', tmp_path / 'fig'], path.name, words)
    assert digest(path) == before and not (tmp_path / 'fig').exists()


@pytest.mark.parametrize('case', sorted(SCENARIO_FILES))
@pytest.mark.parametrize('command', sorted(QUICK))
def test_scenario_file_is_refused_naming_the_file(command, case, tmp_path, capsys):
    path = tmp_path / f'{case}.yaml'
    content = SCENARIO_FILES[case]
    if content is not None:
        (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    line = refused(capsys, [command, *QUICK[command], '--config', path],
                   'ice.thickness' if case == 'wrong_type' else path.name)
    if case not in ('wrong_type',):
        assert 'ros__parameters' in line    # what a scenario file must be


# --- outputs --------------------------------------------------------------------------

#: command -> (flag, what the flag writes: 'file', 'dir' or 'bag', arguments before the flag)
OUTPUTS = {
    'campaign --bag': ('--bag', 'bag', ['campaign', *QUICK['campaign']]),
    'campaign --history': ('--history', 'file', ['campaign', *QUICK['campaign']]),
    'campaign --figures': ('--figures', 'dir', ['campaign', *QUICK['campaign']]),
    'sweep --out': ('--out', 'prefix', ['sweep', *QUICK['sweep']]),
    'validate --out': ('--out', 'dir', ['validate', *QUICK['validate']]),
    'export -o': ('-o', 'file', ['export', None]),
    'report --out': ('--out', 'dir', ['report', None]),
}


def _argv(name, real_bag, target):
    flag, _, head = OUTPUTS[name]
    return [real_bag.parent if a is None else a for a in head] + [flag, target]


@pytest.mark.parametrize('name', sorted(OUTPUTS))
def test_output_under_a_regular_file_is_refused_before_any_work(name, tmp_path, real_bag,
                                                                capsys):
    blocker = tmp_path / 'file'
    blocker.write_text('x')
    target = blocker / 'out'
    refused(capsys, _argv(name, real_bag, target), 'file', 'Not a directory')
    assert blocker.read_text() == 'x'


@pytest.mark.parametrize('name', [n for n, (_, kind, _) in OUTPUTS.items() if kind != 'dir'])
def test_existing_output_is_refused_and_kept(name, tmp_path, real_bag, capsys):
    _, kind, _ = OUTPUTS[name]
    target = tmp_path / 'old'
    if kind == 'bag':
        shutil.copytree(real_bag.parent, target)
        kept = target / 'run_0.mcap'
    else:
        kept = tmp_path / 'old.json' if kind == 'prefix' else target
        kept.write_text('recorded before')
    before = digest(kept)
    refused(capsys, _argv(name, real_bag, target), 'old', 'exists')
    assert digest(kept) == before


@pytest.mark.parametrize('name', sorted(OUTPUTS) + ['demo --runs'])
def test_an_empty_output_path_is_refused(name, real_bag, capsys, monkeypatch):
    """``--out ''`` is no name at all, not "no output" nor the default place."""
    from ramming_sim.cli import demo
    # were it let through, the demo would start its ROS processes in the working directory
    monkeypatch.setattr(demo, 'run', lambda args: pytest.fail('the demo ran'))
    argv = ['demo', '--runs', ''] if name == 'demo --runs' else _argv(name, real_bag, '')
    refused(capsys, argv, name.split()[1], 'an empty path')


@pytest.mark.parametrize('first, second', [('--history', '--bag'), ('--history', '--figures'),
                                           ('--bag', '--figures')])
def test_two_campaign_outputs_on_one_path_are_refused_before_any_ram(first, second, tmp_path,
                                                                     capsys):
    """A history CSV where the bag goes, or figures inside the bag, would spoil both."""
    same = tmp_path / 'out'
    refused(capsys, ['campaign', *QUICK['campaign'], first, same, second, tmp_path / '.' / 'out'],
            first, second, 'give two paths')
    assert not same.exists()


def test_an_empty_scheduler_address_is_refused(capsys):
    """``--scheduler ''`` is no address: it may not start a local Dask cluster instead."""
    for command in ('sweep', 'validate'):
        refused(capsys, [command, *QUICK[command], '--scheduler', ''], '--scheduler',
                'an empty address')


#: input paths -> the command line with '' for it (an option, or a positional by its metavar)
EMPTY_INPUTS = {
    'campaign --config': ['campaign', *QUICK['campaign'], '--config', ''],
    'campaign --thickness-profile': ['campaign', *QUICK['campaign'], '--thickness-profile', ''],
    'sweep --config': ['sweep', *QUICK['sweep'], '--config', ''],
    'validate --config': ['validate', *QUICK['validate'], '--config', ''],
    'export BAG': ['export', ''],
    'report LOG': ['report', ''],
}


@pytest.mark.parametrize('name', sorted(EMPTY_INPUTS))
def test_an_empty_input_path_is_refused(name, tmp_path, monkeypatch, capsys):
    """``--config ''`` is no file, not the default scenario file nor no profile; ``report ''``
    no log: before, campaign, sweep and validate ran on the default, export and report
    said ": no such bag". Nothing is written (report would make ``_report``)."""
    monkeypatch.chdir(tmp_path)
    line = refused(capsys, EMPTY_INPUTS[name], name.split()[1], 'an empty path')
    assert line == (f'ramming-sim {name.split()[0]}: {name.split()[1]}: an empty path; give a '
                    'file or directory name')
    assert os.listdir(tmp_path) == []


#: the per-ram figures of a bag's report and of campaign --figures: any ram number counts
RAM_FIGURES = ['ram1_speed_pitch.png', 'ram1_ice_force.png', 'ram1_sequence.png', 'ram1.gif',
               'ram12_speed_pitch.png', 'ram12.gif']
#: directory outputs -> the files each writes into its directory (report: run and per ram)
WRITTEN_IN_DIR = {
    'campaign --figures': RAM_FIGURES,
    'validate --out': ['validate.json', 'validate_rams.csv', 'penetration.png',
                       'max_pitch.png'],
    'report --out': ['speed_pitch.png', 'ice_force.png', 'max_pitch_scene.png',
                     *RAM_FIGURES],
}


@pytest.mark.parametrize('name, file', [(name, file) for name, files in WRITTEN_IN_DIR.items()
                                        for file in files])
def test_a_file_the_command_would_write_into_its_directory_is_refused_and_kept(
        name, file, tmp_path, real_bag, capsys):
    """Before any ram runs or the log is read: nothing else appears in the directory."""
    out = tmp_path / 'out'
    out.mkdir()
    kept = out / file
    kept.write_text('recorded before')
    refused(capsys, _argv(name, real_bag, out), out, file, 'exists', '--overwrite replaces')
    assert kept.read_text() == 'recorded before'
    assert os.listdir(out) == [file]


def test_report_keeps_other_files_and_overwrites_only_when_asked(tmp_path, real_bag, capsys):
    out = tmp_path / 'out'
    out.mkdir()
    (out / 'notes.txt').write_text('mine')
    (out / 'ram2.gif.txt').write_text('not a figure')
    assert main(['report', str(real_bag.parent), '--out', str(out)]) == 0
    written = sorted(os.listdir(out))
    assert 'speed_pitch.png' in written and 'ram1.gif' in written
    capsys.readouterr()
    refused(capsys, ['report', real_bag.parent, '--out', out], 'exists in it')
    (out / 'speed_pitch.png').write_text('old')
    (out / 'ram9_ice_force.png').write_text('a ram the bag does not have')
    assert main(['report', str(real_bag.parent), '--out', str(out), '--overwrite']) == 0
    assert (out / 'speed_pitch.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert sorted(os.listdir(out)) == written
    assert (out / 'notes.txt').read_text() == 'mine'


def test_campaign_figures_keep_other_files_and_overwrite_only_when_asked(tmp_path, capsys):
    out = tmp_path / 'figures'
    out.mkdir()
    (out / 'notes.txt').write_text('mine')
    argv = ['campaign', *QUICK['campaign'], '--figures', str(out)]
    assert main(argv) == 0
    written = sorted(os.listdir(out))
    assert written == ['notes.txt', 'ram1.gif', 'ram1_ice_force.png', 'ram1_sequence.png',
                       'ram1_speed_pitch.png']
    capsys.readouterr()
    refused(capsys, argv, out, 'ram1.gif exists in it')
    (out / 'ram1.gif').write_text('old')
    # a longer run's ram 7 is not this run's: --overwrite leaves only this run's figures
    (out / 'ram7_speed_pitch.png').write_text('old')
    (out / 'ram7.gif').write_text('old')
    assert main([*argv, '--overwrite']) == 0
    assert (out / 'ram1.gif').read_bytes()[:6] == b'GIF89a'
    assert sorted(os.listdir(out)) == written and (out / 'notes.txt').read_text() == 'mine'


def test_export_overwrites_only_when_asked_and_never_its_bag(tmp_path, real_bag, capsys):
    out = tmp_path / 'log.csv'
    out.write_text('old')
    assert main(['export', str(real_bag.parent), '-o', str(out), '--overwrite']) == 0
    assert out.read_text().startswith('time [s]')
    before = digest(real_bag)
    for target in (real_bag, real_bag.parent / 'metadata.yaml'):
        refused(capsys, ['export', real_bag.parent, '-o', target, '--overwrite'],
                target.name, 'input')
    assert digest(real_bag) == before


def _in_readonly_dir(directory, argv):
    """Run ``argv`` with ``directory`` read-only (a read-only bind mount as root)."""
    if not ROOT:
        directory.chmod(0o555)
        return subprocess.run(argv, capture_output=True, text=True, timeout=120)
    d = shlex.quote(str(directory))
    script = (f'mount --bind {d} {d} && mount -o remount,bind,ro {d} && exec '
              + ' '.join(shlex.quote(str(a)) for a in argv))
    return subprocess.run(['unshare', '-m', 'sh', '-c', script], capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize('name', ['campaign --bag', 'campaign --history', 'sweep --out',
                                  'export -o', 'report --out'])
def test_output_in_a_read_only_directory_is_refused(name, tmp_path, real_bag):
    if ROOT and shutil.which('unshare') is None:
        pytest.skip('root without unshare: no read-only directory to try')
    readonly = tmp_path / 'ro'
    readonly.mkdir()
    result = _in_readonly_dir(readonly, CLI + _argv(name, real_bag, readonly / 'out'))
    readonly.chmod(0o755)
    assert result.returncode == 2, result.stderr
    one_line(result.stderr, 'ro/out', 'Read-only file system' if ROOT else 'Permission denied')
    assert list(readonly.iterdir()) == []


@pytest.mark.ros
@pytest.mark.parametrize('where', ['under_a_file', 'read_only'])
def test_recorder_output_that_cannot_be_created(where, tmp_path, ros_env):
    if where == 'read_only' and ROOT and shutil.which('unshare') is None:
        pytest.skip('root without unshare: no read-only directory to try')
    parent = tmp_path / 'parent'
    if where == 'under_a_file':
        parent.write_text('x')
    else:
        parent.mkdir()
    args = ['--ros-args', '-p', f'output:={parent / "run"}']
    if where == 'under_a_file':
        result = run_node('recorder', args, ros_env)
    else:
        result = _in_readonly_dir(parent, [str(Path(sys.executable).parent / 'recorder'), *args])
        parent.chmod(0o755)
    assert result.returncode == 2, result.stderr
    one_line(result.stderr, 'output', 'parent/run', 'cannot create the bag directory')


# --- a full disk ----------------------------------------------------------------------


@pytest.mark.skipif(not ROOT or shutil.which('unshare') is None,
                    reason='a tmpfs in a private mount namespace needs root and unshare')
def test_full_disk_under_campaign_bag_keeps_what_was_written(tmp_path):
    """A 200 kB tmpfs fills after a few simulated seconds: exit 2, one line saying how many
    messages the bag holds, and the cut bag reads back exactly those, scenario record first."""
    disk, kept = tmp_path / 'disk', tmp_path / 'kept.mcap'
    disk.mkdir()
    campaign = CLI + ['campaign', '--thickness', '4.5', '--rams', '1',
                      '--sim-ram-time-limit', '20', '--bag', str(disk / 'run')]
    script = (f'mount -t tmpfs -o size=200k tmpfs {shlex.quote(str(disk))} && '
              + ' '.join(shlex.quote(a) for a in campaign)
              + f'; code=$?; cp {shlex.quote(str(disk / "run" / "run_0.mcap"))} '
              f'{shlex.quote(str(kept))}; exit $code')
    result = subprocess.run(['unshare', '-m', 'sh', '-c', script], capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 2, result.stderr
    line = one_line(result.stderr, 'no space left on device writing', 'run/run_0.mcap')
    held = int(re.search(r'holds the (\d+) messages', line).group(1))
    bag = Bag(str(kept))
    assert bag.damage and held > 1000
    assert sum(1 for _ in bag.messages()) == held
    assert SCENARIO_RECORD in bag.metadata


# --- an output on an input ------------------------------------------------------------

PROFILE_ROWS = 'x [m],ice thickness [m]\n0,4.0\n500,4.2\n'


def _profile_named_by(tmp_path):
    """A thickness profile and a scenario file that names it (both inputs of a command)."""
    profile, config = tmp_path / 'profile.csv', tmp_path / 'scenario.yaml'
    profile.write_text(PROFILE_ROWS)
    config.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n'
                      f'      thickness_profile: {profile}\n')
    return profile, config


@pytest.mark.parametrize('which', ['profile', 'config', 'default config'])
def test_campaign_history_on_an_input_is_refused_with_overwrite(which, tmp_path, capsys):
    """``--overwrite`` replaces old outputs, never the file the scenario is read from."""
    from ramming_sim.scenario_file import DEFAULT_FILE
    profile, config = _profile_named_by(tmp_path)
    target = {'profile': profile, 'config': config, 'default config': Path(DEFAULT_FILE)}[which]
    scenario = [] if which == 'default config' else ['--config', config]
    before = digest(target)
    refused(capsys, ['campaign', *QUICK['campaign'], *scenario, '--history', target,
                     '--overwrite'], '--history', target, 'is or is inside the input')
    assert digest(target) == before


def test_sweep_out_on_the_profile_its_config_names_is_refused(tmp_path, capsys):
    profile, config = _profile_named_by(tmp_path)
    before = digest(profile)
    refused(capsys, ['sweep', '--rams', '1', '--no-progress', '--config', config,
                     '--out', tmp_path / 'profile', '--overwrite'], '--out', 'profile.csv')
    assert digest(profile) == before


def test_validate_out_holding_its_config_under_a_name_it_writes_is_refused(tmp_path, capsys):
    config = tmp_path / 'validate.json'     # a scenario file (YAML) by a name validate writes
    config.write_text('/**/ramming_sim:\n  ros__parameters:\n    ice:\n      friction: 0.1\n')
    before = digest(config)
    refused(capsys, ['validate', *QUICK['validate'], '--config', config, '--out', tmp_path,
                     '--overwrite'], '--out', 'validate.json', 'an input of the command')
    assert digest(config) == before


def test_a_failed_write_names_the_flag_and_the_path(capsys):
    line = refused(capsys, ['campaign', *QUICK['campaign'], '--history', '/dev/full',
                            '--overwrite'], '--history', '/dev/full')
    assert 'No space left on device' in line


def test_sweep_out_with_a_table_suffix_names_the_pair(tmp_path, capsys):
    assert main(['sweep', *QUICK['sweep'], '--out', str(tmp_path / 't.json')]) == 0
    capsys.readouterr()
    assert sorted(p.name for p in tmp_path.iterdir()) == ['t.csv', 't.json']


# --- one value given twice, or given and dropped ---------------------------------------

@pytest.mark.parametrize('argv, names', [
    (['--thickness', '5', '--ice-thickness', '3'], ['--thickness', '--ice-thickness']),
    (['--initial-speed', '4', '--sim-initial-speed', '2'],
     ['--initial-speed', '--sim-initial-speed']),
    (['--ice-thickness', '3', '--set', 'ice.thickness=5'], ['--ice-thickness', '--set']),
    (['--sim-ram-time-limit', '3', '--set', 'sim.ram_time_limit=30'],
     ['--sim-ram-time-limit', '--set']),
    (['--ship-resistance-coefficient', '1e5'], ['--ship-resistance-coefficient', '--resistance']),
    (['--set', 'model=extended'], ['--set model=extended', '--model']),
    (['--set', 'ice.thickness_profile=/x.csv'], ['ice.thickness_profile', '--thickness-profile']),
    (['--rams', '100000'], ['--rams', '10000']),
])
def test_campaign_refuses_a_value_it_would_drop(argv, names, capsys):
    refused(capsys, ['campaign', '--rams', '1', *argv], *names)


def test_campaign_keeps_a_resistance_coefficient_with_resistance(capsys):
    """With ``--resistance`` the coefficient is the user's, and it slows the ram down; without,
    a 0 is what the campaign sets anyway."""
    def arrival(*extra):
        assert main(['campaign', '--rams', '1', '--sim-ram-time-limit', '3', '--json',
                     *extra]) == 0
        return json.loads(capsys.readouterr().out)['rams'][0]['arrival_point_m']
    assert arrival('--resistance', '--ship-resistance-coefficient', '1e5') < arrival()
    assert arrival('--set', 'ship.resistance_coefficient=0') == arrival()    # as the campaign's


@pytest.mark.parametrize('argv, names', [
    (['--set', 'ice.thickness=3'], ['ice.thickness', 'Table 3']),
    (['--ice-thickness', '3'], ['--ice-thickness', 'Table 3']),
    (['--sim-initial-speed', '3'], ['--sim-initial-speed', 'Table 3']),
    (['--samples', '100000'], ['--samples', '10000']),
    (['--snow-fraction', '0.99'], ['--snow-fraction 0.99', 'ice thickness range [0.1, 30] m']),
])
def test_validate_refuses_what_its_protocol_sets_or_cannot_take(argv, names, capsys):
    refused(capsys, ['validate', '--samples', '1', '--bands', '4.5', '--no-progress', *argv],
            *names)


@pytest.mark.parametrize('vary, names', [
    ('ice.friction=uniform:-1e308,1e308', ['HI - LO', '[0, 1]']),
    ('ice.friction=uniform:5,6', ['ice.friction in [0, 1]']),
])
def test_sweep_vary_out_of_reach_is_refused_with_the_range(vary, names, capsys):
    line = refused(capsys, ['sweep', *QUICK['sweep'][2:], '--samples', '2', '--vary', vary],
                   *names)
    assert '] 1' not in line      # a pure number has no unit to print


def test_vary_draws_a_count_as_whole_numbers():
    from ramming_sim.batch.montecarlo import parse_vary, sample_cases
    cases = sample_cases(SCENARIO, [parse_vary('sim.max_floes=uniform:10,20')], 20, 0, 40, 1)
    drawn = [case.values['sim.max_floes'] for case in cases]
    assert all(value == int(value) and 10 <= value <= 20 for value in drawn)
    assert len(set(drawn)) > 3


@pytest.mark.parametrize('value, hint', [
    ('true', None), ('"4"', 'write 4 without the quotes'), ('5e-1', 'write 5.0e-1'),
    ('thick', None),
])
def test_a_scenario_value_that_is_not_a_number_gets_the_right_hint(value, hint, tmp_path,
                                                                   capsys):
    path = tmp_path / 'scenario.yaml'
    path.write_text(f'/**/ramming_sim:\n  ros__parameters:\n    ice:\n      thickness: {value}\n')
    line = refused(capsys, ['campaign', *QUICK['campaign'], '--config', path],
                   'ice.thickness: expected a number')
    assert (hint in line) if hint else '(' not in line


def test_the_config_help_states_the_defaults_a_partial_file_gets():
    """``--config``'s help says where the built-in defaults differ from the default file."""
    import dataclasses

    from ramming_sim.cli.main import build_parser
    from ramming_sim.scenario_file import DEFAULT_FILE, read_parameters
    parser = build_parser('campaign')
    sub = next(a for a in parser._actions if a.dest == 'command').choices['campaign']
    text = next(a.help for a in sub._actions if a.dest == 'config')
    in_file, built_in = read_parameters(DEFAULT_FILE), Scenario()
    differ = sorted(f'{group}.{f.name}' for group in ('ship', 'ice', 'water', 'sim')
                    for f in dataclasses.fields(getattr(built_in, group))
                    if in_file.get(f'{group}.{f.name}') not in
                    (None, getattr(getattr(built_in, group), f.name)))
    assert differ == ['ice.thickness', 'ship.resistance_coefficient']
    for name in differ:
        group, field = name.split('.')
        assert (f'{name}, {getattr(getattr(built_in, group), field):g}' in text
                and f'against {in_file[name]:g}' in text), name
