"""The core's numba cache is dropped as a whole when any core source changes, wherever it is."""

import os
from pathlib import Path
import subprocess
import sys

from ramming_sim.core.kernel_cache import STAMP, drop_stale_kernels
from ramming_sim.core.sources import sources_digest


def make_core(tmp_path):
    core = tmp_path / 'core'
    (core / '__pycache__').mkdir(parents=True)
    (core / 'step.py').write_text('def run_steps(): pass\n')
    (core / 'contact.py').write_text('def crush_plate(): pass\n')
    return core


def drop(core):
    """Check the in-tree cache of ``core``, as numba keeps it for a writable checkout."""
    return drop_stale_kernels(core / '__pycache__', core)


def kernels(core):
    return sorted(p.name for p in (core / '__pycache__').iterdir() if p.name != STAMP)


def test_an_edit_of_any_core_file_drops_every_cached_kernel(tmp_path):
    core = make_core(tmp_path)
    (core / '__pycache__' / 'step.run_steps-90.py311.nbi').write_text('old')
    assert drop(core)                 # no stamp yet: nothing is trusted
    assert kernels(core) == []
    for name in ('step.run_steps-90.py311.nbi', 'step.run_steps-90.py311.1.nbc'):
        (core / '__pycache__' / name).write_text('new')
    assert not drop(core)             # unchanged sources keep the cache
    assert len(kernels(core)) == 2
    (core / 'contact.py').write_text('def crush_plate(): return 1\n')   # an inlined kernel
    assert drop(core)
    assert kernels(core) == []
    assert (core / '__pycache__' / STAMP).read_text() == sources_digest(core)


def test_other_cache_files_are_left_alone(tmp_path):
    core = make_core(tmp_path)
    (core / '__pycache__' / 'step.cpython-311.pyc').write_text('bytecode')
    drop(core)
    assert kernels(core) == ['step.cpython-311.pyc']


def test_a_cache_directory_that_does_not_exist_yet_is_made(tmp_path):
    core = make_core(tmp_path)
    cache = tmp_path / 'numba' / 'core_0123'
    assert drop_stale_kernels(cache, core)
    assert (cache / STAMP).read_text() == sources_digest(core)


def test_numba_cache_dir_is_where_the_kernels_and_the_digest_go(tmp_path):
    """With NUMBA_CACHE_DIR set, numba caches there, and so the digest lives there too."""
    code = ('import ramming_sim.core\n'
            'from ramming_sim.core.kernel_cache import cache_directory\n'
            'from ramming_sim.core.step import run_steps\n'
            'print(cache_directory(run_steps))\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True, timeout=120,
                            env={**os.environ, 'NUMBA_CACHE_DIR': str(tmp_path)})
    cache = Path(result.stdout.strip())
    assert cache.parent == tmp_path
    assert (cache / STAMP).read_text() == sources_digest()
