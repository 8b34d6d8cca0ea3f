"""The native kernels: a run takes every kernel from them, loads no numba, and computes as numba.

The module is built by ``make venv`` (``python -m ramming_sim.core.precompile``);
these tests fail when it is missing or stale, as a run would then load numba.
"""

import json
import os
import subprocess
import sys

from numba import njit
import numpy as np
import pytest

from ramming_sim.core import compiled, native
from ramming_sim.core.births import retire
from ramming_sim.core.jit import Deferred
from ramming_sim.core.simulator import Simulator
from ramming_sim.core.step import run_steps
from ramming_sim.params import Scenario

#: a paper-model ram with floes (every exported kernel), in a fresh process: its final state,
#: and which kernels served; printed as JSON
RAM = """
import json, sys
import numpy as np
from ramming_sim.core import native
from ramming_sim.core.samples import REC_FIELDS
from ramming_sim.core.simulator import Simulator
from ramming_sim.params import Scenario
sim = Simulator(Scenario().with_values({'ice.thickness': 4.5}))
sim.add_floe(float(sim.data.q[0, 0]) + 60.0, -1.0, 8.0, 4.5)
sim.advance(4000, 40e3)
recorded, _ = sim.advance_samples(300, 20, 40e3, np.empty((300, REC_FIELDS)))
sim.clear_floes()
sim.advance(2000, 40e3)
native_entries = sorted(k.__name__ for k, e in sim._entries.items()
                        if native.NATIVE is not None and e is getattr(native.NATIVE, k.__name__))
print(json.dumps({'q': sim.data.q.tolist(), 'v': sim.data.v.tolist(), 'recorded': recorded,
                  'ids': sim.next_floe_id, 'native': native_entries,
                  'numba': any(m == 'numba' or m.startswith('numba.') for m in sys.modules)}))
"""


def run_ram(**env):
    environment = {k: v for k, v in os.environ.items() if k != native.SWITCH}
    result = subprocess.run([sys.executable, '-c', RAM], capture_output=True, text=True,
                            timeout=600, env={**environment, **env})
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope='module')
def rams():
    return run_ram(), run_ram(**{native.SWITCH: '0'})


def test_the_native_module_is_built_for_these_sources():
    assert native.NATIVE is not None, ('no native kernels for these sources on this machine: '
                                       'run make venv (python -m ramming_sim.core.precompile)')
    assert set(native.LAYOUTS) == set(native.EXPORTS)


def test_a_run_takes_every_kernel_from_the_native_module_and_loads_no_numba(rams):
    with_native, _ = rams
    assert with_native['native'] == ['retire', 'run_samples', 'run_steps', 'spawn_floe']
    assert not with_native['numba']


def test_native_and_numba_kernels_compute_the_same_ram_bit_for_bit(rams):
    with_native, with_numba = rams
    assert with_numba['native'] == [] and with_numba['numba']
    for key in ('q', 'v', 'recorded', 'ids'):
        assert with_native[key] == with_numba[key], key
    assert with_native['recorded'] == 300


def test_a_record_of_other_sources_or_another_machine_is_refused(tmp_path):
    good = native.expected_record(dict(native.LAYOUTS))
    record = tmp_path / 'record.json'
    for bad in ({**good, 'digest': '0' * 64}, {**good, 'machine': {**good['machine'], 'cpu': 'x'}},
                {**good, 'machine': {**good['machine'], 'numpy': '1.0'}}, {'digest': 1}):
        record.write_text(json.dumps(bad))
        assert native.load(record) == (None, {})
    record.write_text('{not json')
    assert native.load(record) == (None, {})
    record.write_text(json.dumps(good))
    module, layouts = native.load(record)
    assert module is native.NATIVE and layouts == native.LAYOUTS
    assert native.load(tmp_path / 'missing.json') == (None, {})


def test_the_switch_keeps_a_process_on_numba(tmp_path, monkeypatch):
    record = tmp_path / 'record.json'
    record.write_text(json.dumps(native.expected_record(dict(native.LAYOUTS))))
    monkeypatch.setenv(native.SWITCH, '0')
    assert native.load(record) == (None, {})


def test_arguments_of_another_layout_take_numbas_kernel():
    sim = Simulator(Scenario())
    assert compiled.entry_point(run_steps, (sim.model, sim.data, 0.0, 1, sim._mean)) is (
        native.NATIVE.run_steps)
    sim.add_floe(10.0, -1.0, 5.0, 2.0)
    slot = 1                                    # the first free one
    assert sim.data.alive[slot]
    assert compiled.entry_point(retire, (sim.data, slot)) is native.NATIVE.retire
    other = compiled.entry_point(retire, (sim.data, np.int32(slot)))    # numba types it int32
    assert other is not native.NATIVE.retire
    other(sim.data, np.int32(slot))
    assert not sim.data.alive[slot] and sim.data.inv_mass[slot].tolist() == [0.0, 0.0]
    assert native.kernel('step.run_steps', 'another layout') is None
    assert native.kernel('step.no_such_kernel', native.LAYOUTS['step.run_steps']) is None


def _twice(x):
    return 2.0 * x


def test_a_deferred_kernel_compiles_at_its_first_call_and_numba_code_may_call_it():
    twice = Deferred(_twice, {'cache': False})
    assert twice.py_func is _twice and twice.__name__ == '_twice'
    assert twice._dispatcher is None            # nothing compiled before the first use
    assert twice(1.5) == 3.0

    @njit
    def twice_plus_one(x):
        return twice(x) + 1.0
    assert twice_plus_one(2.0) == 5.0
