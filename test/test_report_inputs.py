"""What ``report`` and ``export`` say of a log they cannot read or cannot put in bands.

A path that exists but is neither a directory nor a regular file
(``/dev/null``, a FIFO) is named for what it is, not as a missing bag, in
one line with exit 2. A monitoring CSV whose EM column has no reading above
0 m during a ram (a simulated ship's sensor reads the open channel) leaves
that ram in no band of Table 3, and the report says so in one line; a
reading in the ram puts it in its band.
"""

import os

import pytest

from ramming_sim.cli.main import main
from ramming_sim.logs.monitoring import COLUMNS, KNOT

AHEAD, ASTERN = 2.0, 1.0        # m/s: 5 s ahead into the ice, then astern: the ram ends


def _one_line(capsys, argv):
    assert main([str(a) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


@pytest.mark.parametrize('command', ['report', 'export'])
def test_a_character_device_is_named_as_one(command, tmp_path, capsys):
    line = _one_line(capsys, [command, os.devnull, *(['--out', tmp_path / 'fig']
                                                     if command == 'report' else [])])
    allowed = ('a bag directory, an .mcap file nor a monitoring CSV (*.csv)'
               if command == 'report' else 'a bag directory nor an .mcap file')
    assert line == f'ramming-sim {command}: {os.devnull}: a character device, neither {allowed}'
    assert not (tmp_path / 'fig').exists()


def test_a_fifo_is_named_as_one(tmp_path, capsys):
    fifo = tmp_path / 'log'
    os.mkfifo(fifo)
    line = _one_line(capsys, ['report', fifo, '--out', tmp_path / 'fig'])
    assert line.startswith(f'ramming-sim report: {fifo}: a FIFO, neither a bag directory')


def _ram_csv(path, reading):
    """A one-ram monitoring CSV whose EM sensor reads ``reading`` every second."""
    lines, x = [','.join(COLUMNS)], 0.0
    for i in range(701):
        t = i / 100
        speed = AHEAD if t <= 5.0 else ASTERN
        x += (speed if t <= 5.0 else -speed) / 100
        lines.append(f'{t:.2f},{x:.4f},{speed / KNOT:.4f},0.5,0.0,1120.000,'
                     + (reading if i % 100 == 0 else ''))
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    return path


def test_a_ram_without_a_reading_above_0_m_is_said_to_be_in_no_band(tmp_path, capsys):
    path = _ram_csv(tmp_path / 'open.csv', '0.000')
    assert main(['report', str(path), '--out', str(tmp_path / 'fig')]) == 0
    printed = capsys.readouterr().out.splitlines()
    band_header = next(i for i, line in enumerate(printed) if line.lstrip().startswith('band'))
    assert printed[band_header + 1] == (
        'ram 1 in no band: the log has no ice thickness reading above 0 m during it and no '
        "scenario record to give the plate thickness (a simulated ship's EM sensor, behind "
        'the stem, reads 0 m: the open channel; the bag has the record)')


def test_a_ram_with_a_reading_is_in_its_band(tmp_path, capsys):
    path = _ram_csv(tmp_path / 'ice.csv', '4.100')
    assert main(['report', str(path), '--out', str(tmp_path / 'fig')]) == 0
    printed = capsys.readouterr().out
    assert ' 4.0-4.5   simulated     1 ' in printed and 'no band' not in printed
