"""The core's numba cache is dropped as a whole when any core source changes."""

from ramming_sim.core.kernel_cache import STAMP, drop_stale_kernels, sources_digest


def make_core(tmp_path):
    core = tmp_path / 'core'
    (core / '__pycache__').mkdir(parents=True)
    (core / 'step.py').write_text('def run_steps(): pass\n')
    (core / 'contact.py').write_text('def crush_plate(): pass\n')
    return core


def kernels(core):
    return sorted(p.name for p in (core / '__pycache__').iterdir() if p.name != STAMP)


def test_an_edit_of_any_core_file_drops_every_cached_kernel(tmp_path):
    core = make_core(tmp_path)
    (core / '__pycache__' / 'step.run_steps-90.py311.nbi').write_text('old')
    assert drop_stale_kernels(core)                 # no stamp yet: nothing is trusted
    assert kernels(core) == []
    for name in ('step.run_steps-90.py311.nbi', 'step.run_steps-90.py311.1.nbc'):
        (core / '__pycache__' / name).write_text('new')
    assert not drop_stale_kernels(core)             # unchanged sources keep the cache
    assert len(kernels(core)) == 2
    (core / 'contact.py').write_text('def crush_plate(): return 1\n')   # an inlined kernel
    assert drop_stale_kernels(core)
    assert kernels(core) == []
    assert (core / '__pycache__' / STAMP).read_text() == sources_digest(core)


def test_other_cache_files_are_left_alone(tmp_path):
    core = make_core(tmp_path)
    (core / '__pycache__' / 'step.cpython-311.pyc').write_text('bytecode')
    drop_stale_kernels(core)
    assert kernels(core) == ['step.cpython-311.pyc']
