"""``ramming-sim soak``, shortened: the JSON contract, determinism, goals and bad input.

Six simulated minutes take the autopilot through one whole cycle (backing,
full ahead, a ram to its end) and into the next; the long soak is
bench/bench_soak.py.
"""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ramming_sim.cli.soak import GROWTH_LIMIT_MB, failed_goals
from ramming_sim.control.voyage import ICE_SPREADS, draw_ice
from ramming_sim.params import IceParams

CLI = [sys.executable, '-m', 'ramming_sim.cli.main', 'soak']
HOURS = 0.1
KEYS = {'simulated_s': float, 'rams': int, 'floes_born': int, 'floes_retired': int,
        'max_floes_alive': int, 'rss_mb_after_first_hour': type(None), 'rss_mb_peak': float,
        'rss_mb_final': float, 'nonfinite': int, 'errors': list, 'real_time_factor': float}


def _soak(*args):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, timeout=300)


@pytest.fixture(scope='module')
def two_runs():
    """The same shortened soak in two processes, and its parsed JSON."""
    runs = [_soak('--hours', str(HOURS), '--seed', '7', '--json') for _ in range(2)]
    for done in runs:
        assert done.returncode == 0, done.stderr
    return [json.loads(done.stdout) for done in runs]


def test_json_has_exactly_the_documented_keys_and_types(two_runs):
    result = two_runs[0]
    assert set(result) == set(KEYS)
    for key, kind in KEYS.items():
        assert type(result[key]) is kind, key     # a soak under an hour has no baseline


def test_rams_without_fault_for_the_time_asked(two_runs):
    result = two_runs[0]
    assert result['simulated_s'] == pytest.approx(HOURS * 3600.0, abs=0.02)
    assert result['rams'] > 0
    assert result['floes_born'] >= result['floes_retired'] >= 0
    assert 0 < result['max_floes_alive'] <= result['floes_born']
    assert result['nonfinite'] == 0 and result['errors'] == []
    assert 0.0 < result['rss_mb_final'] <= result['rss_mb_peak']
    assert result['real_time_factor'] > 0.0


def test_same_seed_gives_the_same_counts(two_runs):
    counts = ('simulated_s', 'rams', 'floes_born', 'floes_retired', 'max_floes_alive')
    first, second = two_runs
    assert {k: first[k] for k in counts} == {k: second[k] for k in counts}


@pytest.mark.parametrize('hours', ['0', '-1', 'nan', 'inf'])
def test_bad_hours_exit_2_with_one_line(hours):
    done = _soak(f'--hours={hours}')
    assert done.returncode == 2 and done.stdout == ''
    assert done.stderr.count('\n') == 1 and 'Traceback' not in done.stderr
    assert '--hours' in done.stderr and '(0, 1000] h' in done.stderr


def test_goals_fail_on_memory_growth_non_finite_state_and_errors():
    sound = {'nonfinite': 0, 'errors': []}
    assert failed_goals(sound, None) == failed_goals(sound, GROWTH_LIMIT_MB - 0.1) == []
    assert len(failed_goals(sound, GROWTH_LIMIT_MB)) == 1
    assert len(failed_goals({'nonfinite': 3, 'errors': ['x']}, 0.0)) == 2


def test_ice_draws_stay_within_their_spreads_and_follow_the_seed():
    draws = [draw_ice(np.random.default_rng(3), IceParams()) for _ in range(2)]
    assert draws[0] == draws[1]
    rng = np.random.default_rng(4)
    for ice in (draw_ice(rng, IceParams()) for _ in range(50)):
        for name, (low, high) in ICE_SPREADS.items():
            assert low <= getattr(ice, name) <= high and math.isfinite(getattr(ice, name))
        assert ice.friction == IceParams().friction
