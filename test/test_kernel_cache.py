"""The core's numba cache: dropped as a whole when any core source changes, wherever it is,
and never taking code compiled from sources other than those a process imported."""

import os
from pathlib import Path
import subprocess
import sys

import pytest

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


TOY_KERNEL = ('from numba import njit\n'
              'from .helper import helper\n\n\n'
              '@njit(cache=True)\n'
              'def kernel(x):\n'
              '    return helper(x)\n')
TOY_HELPER = ('from numba import njit\n\n\n'
              "@njit(inline='always')\n"
              'def helper(x):\n'
              '    return x + {}\n')
#: a process of the toy core: the digest in its stamps or not, then wait for a line, then
#: call the kernel (compiled, or loaded from the cache, at that call)
TOY_RUN = ('import sys\n'
           'from pathlib import Path\n'
           'sys.path.insert(0, sys.argv[1])\n'
           'from ramming_sim.core.kernel_cache import stamp_with_digest\n'
           'from ramming_sim.core.sources import sources_digest\n'
           "core = Path(sys.argv[1]) / 'toycore'\n"
           "if sys.argv[2] == 'digest':\n"
           '    stamp_with_digest(core, sources_digest(core))\n'
           'from toycore.kernel import kernel\n'
           "print('imported', flush=True)\n"
           'sys.stdin.readline()\n'
           'print(kernel(1), flush=True)\n')


@pytest.mark.parametrize('stamps, later', [('digest', 3), ('numba', 2)])
def test_code_compiled_from_sources_edited_since_import_is_not_taken_later(tmp_path, stamps,
                                                                          later):
    """A process that imported the sources before an edit of an inlined file and compiles
    after it stores old code; with the digest in the stamps no later process takes it.

    With numba's stamps alone (its own file's contents) the later process, on the new
    sources, gets the old helper's answer: the race the digest closes.
    """
    core = tmp_path / 'toycore'
    core.mkdir()
    (core / '__init__.py').write_text('')
    (core / 'kernel.py').write_text(TOY_KERNEL)
    (core / 'helper.py').write_text(TOY_HELPER.format(1))
    command = [sys.executable, '-c', TOY_RUN, str(tmp_path), stamps]
    old = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert old.stdout.readline() == 'imported\n'
    (core / 'helper.py').write_text(TOY_HELPER.format(2))    # an edit of the inlined file
    out, _ = old.communicate('\n', timeout=120)
    assert out == '2\n'                       # compiled from the sources it had imported
    assert list((core / '__pycache__').glob('kernel.kernel-*.nbi'))    # and stored
    new = subprocess.run(command, input='\n', capture_output=True, text=True, timeout=120)
    assert new.stdout.splitlines()[-1] == str(later)
