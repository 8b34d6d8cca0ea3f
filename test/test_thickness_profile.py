"""A thickness-profile CSV saved with a UTF-8 byte order mark, as spreadsheets save it.

Both layouts (``x [m],ice thickness [m]`` and the monitoring CSV's EM column)
give the same profile with the mark as without it, through the reader and
through ``ramming-sim campaign --thickness-profile``.
"""

import pytest

from ramming_sim.cli.main import main
from ramming_sim.logs.monitoring import COLUMNS
from ramming_sim.logs.thickness_profile import read_thickness_profile

BOM = '\ufeff'
PROFILE = 'x [m],ice thickness [m]\n0,3.0\n50,4.0\n'
MONITORING = (','.join(COLUMNS) + '\n'
              '0.0,100.0,5.0,0.0,0.0,1000,0.0\n'
              '1.0,102.0,5.0,0.0,0.0,1000,3.0\n'
              '2.0,104.0,5.0,0.0,0.0,1000,\n'
              '3.0,106.0,5.0,0.0,0.0,1000,4.0\n')


@pytest.mark.parametrize('text', [PROFILE, MONITORING], ids=['profile', 'monitoring'])
def test_a_byte_order_mark_gives_the_same_profile(text, tmp_path):
    plain, marked = tmp_path / 'plain.csv', tmp_path / 'marked.csv'
    plain.write_text(text, encoding='utf-8')
    marked.write_text(BOM + text, encoding='utf-8')
    assert marked.read_bytes()[:3] == b'\xef\xbb\xbf'
    expected = read_thickness_profile(plain)
    profile = read_thickness_profile(marked)
    assert profile.x.tolist() == expected.x.tolist()
    assert profile.h.tolist() == expected.h.tolist()


def test_campaign_runs_on_a_profile_saved_with_a_byte_order_mark(tmp_path, capsys):
    marked = tmp_path / 'marked.csv'
    marked.write_text(BOM + PROFILE, encoding='utf-8')
    assert main(['campaign', '--rams', '1', '--thickness-profile', str(marked)]) == 0
    assert f'ice thickness along the track: {marked}' in capsys.readouterr().out
