"""The monitoring CSV reader and writer: times it can hold, empty readings, a BOM.

Times are read exactly into int64 nanoseconds: a time whose nanoseconds (or
their difference from another's) might not fit (epoch milliseconds), or
samples closer than 1 ns, is refused in one line naming the file, the line or
samples and the time column, with no numpy warning; epoch seconds read to the
nanosecond. An empty cell is no reading, written for a
missing one and read back as none (never 0). A file saved with a UTF-8 byte
order mark reads as one without.
"""

import math

import numpy as np
import pytest

from ramming_sim.cli.main import main
from ramming_sim.logs.monitoring import COLUMNS, read_csv, rows
from ramming_sim.logs.shiplog import NS, Series, ShipLog

HEADER = ','.join(COLUMNS)


def _csv(tmp_path, times, thickness=None, name='log.csv', prefix=''):
    """A monitoring CSV of samples at ``times`` (text), ``thickness`` cells by sample."""
    thickness = thickness or {}
    lines = [f'{t},{i * 0.05:.4f},1.0,0.5,0.0,1120.000,{thickness.get(i, "")}'
             for i, t in enumerate(times)]
    path = tmp_path / name
    path.write_text(prefix + '\n'.join([HEADER, *lines]) + '\n', encoding='utf-8')
    return path


def _refused(capsys, recwarn, path, tmp_path):
    """``report path``: exit 2, one line on stderr, no warning; the line."""
    assert main(['report', str(path), '--out', str(tmp_path / 'fig')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
    assert not (tmp_path / 'fig').exists()
    return err[0]


@pytest.mark.parametrize('first', ['1700000000000.01', '10000000000.0', '-4600000000.01'])
def test_a_time_whose_nanoseconds_do_not_fit_int64_is_refused(first, tmp_path, capsys,
                                                                recwarn):
    path = _csv(tmp_path, [first, '1e13'])
    line = _refused(capsys, recwarn, path, tmp_path)
    assert line == (f"ramming-sim report: {path}: line 2: time [s] = '{first}': expected a "
                    'finite number in [-4.6e+09, 4.6e+09]')


def test_samples_closer_than_a_nanosecond_are_refused(tmp_path, capsys, recwarn):
    path = _csv(tmp_path, ['0.0100000001', '0.0100000002', '0.03'])
    line = _refused(capsys, recwarn, path, tmp_path)
    assert line == (f'ramming-sim report: {path}: time [s] does not rise from sample 1 to '
                    'sample 2 of the file (by 1 ns or more)')


def test_epoch_seconds_read_to_the_nanosecond(tmp_path, recwarn):
    times = [f'{1700000000 + i / 100:.2f}' for i in range(200)]
    log = read_csv(_csv(tmp_path, times))
    assert np.array_equal(np.diff(log.t_ns), np.full(199, NS // 100))
    assert log.t_ns[0] == 1700000000 * NS
    assert np.all(log.vx > 0.0)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_the_whole_time_range_reads_with_no_wrap_around(tmp_path, recwarn):
    log = read_csv(_csv(tmp_path, ['-4.6e9', '0', '4600000000']))
    assert log.t_ns.tolist() == [-4_600_000_000 * NS, 0, 4_600_000_000 * NS]
    assert np.all(log.vx > 0.0)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_an_empty_reading_is_none_not_zero(tmp_path):
    log = read_csv(_csv(tmp_path, ['0', '0.01', '0.02', '0.03'], {1: '4.100', 3: '0.000'}))
    assert log.thickness.t_ns.tolist() == [NS // 100, 3 * NS // 100]
    assert log.thickness.values.tolist() == [4.1, 0.0]


def test_a_missing_reading_is_written_empty(tmp_path):
    t_ns = np.arange(4, dtype=np.int64) * (NS // 100)
    log = ShipLog(t_ns=t_ns, x=np.zeros(4), z=np.zeros(4), pitch=np.zeros(4), vx=np.ones(4),
                  speed=np.ones(4), thrust=Series(t_ns[:2], np.array([1.0e6, math.nan])),
                  thickness=Series(t_ns[1:3], np.array([math.nan, 3.5])))
    cells = [(row[5], row[6]) for row in rows(log)]
    assert cells == [('1000.000', ''), ('', ''), ('', '3.500'), ('', '')]


def test_a_csv_saved_with_a_byte_order_mark_reads(tmp_path):
    times = ['0', '0.01', '0.02']
    plain = read_csv(_csv(tmp_path, times, {1: '3.000'}))
    bom = read_csv(_csv(tmp_path, times, {1: '3.000'}, name='bom.csv', prefix='\ufeff'))
    assert bom.t_ns.tolist() == plain.t_ns.tolist()
    assert bom.thickness.values.tolist() == [3.0]
