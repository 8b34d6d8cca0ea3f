"""The compiled entry points: one per argument layout, found again without typing."""

from collections import namedtuple

from numba import njit, typeof
import numpy as np

from ramming_sim.core import compiled
from ramming_sim.core.simulator import Simulator
from ramming_sim.models import preset
from ramming_sim.params import Scenario

Pair = namedtuple('Pair', 'a b')


@njit
def _total(pair, k):
    return pair.a.sum() + pair.b * k


def _numba_types(args):
    return tuple(typeof(a) for a in args)


def test_simulators_of_any_scenario_share_one_entry_point_of_their_numba_types():
    first = Simulator(Scenario())
    other = Simulator(Scenario().with_values({**preset('extended'), 'ice.thickness': 3.0,
                                              'ice.thickness_sd': 0.3}))
    args = [(s.model, s.data, 1.0, 5, s._mean) for s in (first, other)]
    assert compiled.layout(args[0]) == compiled.layout(args[1])
    assert _numba_types(args[0]) == _numba_types(args[1])


def test_a_layout_tells_apart_what_numba_types_apart():
    base = np.zeros((3, 2))
    variants = [base.astype(np.float32), np.asfortranarray(np.zeros((3, 4))), base[:, :1],
                base.reshape(6), np.zeros((3, 2), dtype=np.int64)]
    readonly = base.copy()
    readonly.flags.writeable = False
    variants.append(readonly)
    values = [Pair(base, 1.0), *(Pair(v, 1.0) for v in variants), Pair(base, 1),
              Pair(base, 2 ** 63), (base, 1.0), Pair(base, np.float64(1.0)), Pair(base, True)]
    layouts = [compiled.layout(v) for v in values]
    types = [typeof(v) for v in values]
    for i in range(len(values)):
        for j in range(i):
            if types[i] != types[j]:
                assert layouts[i] != layouts[j], (values[i], values[j])


def test_the_entry_point_is_found_again_and_computes_as_the_dispatcher():
    pair, k = Pair(np.arange(4.0), 0.5), 3.0
    entry = compiled.entry_point(_total, (pair, k))
    again = compiled.entry_point(_total, (Pair(np.ones(7), 2.0), 1.5))
    assert again is entry
    assert entry(pair, k) == _total.py_func(pair, k) == 7.5
    # another layout, another compiled version
    assert compiled.entry_point(_total, (Pair(np.arange(4.0), 2), 3.0)) is not entry


def test_values_numba_types_alike_have_one_layout():
    """The converse, which the native kernels rely on: one numba type, one layout."""
    alike = [(Pair(np.zeros((1, 4)), 1.0), Pair(np.zeros((5, 4)), np.float64(2.0))),
             (Pair(np.zeros(3), 1), Pair(np.ones(9), np.int64(7))),
             (Pair(np.zeros((4, 4)).T, True), Pair(np.asfortranarray(np.zeros((2, 3))),
                                                   np.bool_(False))),
             (Pair(np.zeros((4, 4))[::2], 0.5), Pair(np.zeros((6, 6))[:, 1:3], 0.25))]
    for a, b in alike:
        assert typeof(a) == typeof(b), (a, b)
        assert compiled.layout(a) == compiled.layout(b), (a, b)
