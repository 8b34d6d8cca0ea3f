"""Numba's on-disk cache of the core: where numba keeps it, dropped when a core source changes.

Numba keeps the cache in ``NUMBA_CACHE_DIR`` if that is set, else in the
core's ``__pycache__``, else, when the install is read-only, in a per-user
directory (``~/.cache/numba/core_<hash>``); :func:`cache_directory` asks
numba which, so every rule here applies wherever the cache is.

Numba keys each cached function on its own source file only, but the step
inlines kernels from other files (``contact.py`` into ``step.py``): after an
edit of ``contact.py`` alone, ``run_steps`` would load the code compiled from
the old ``contact.py``, silently. So the core keeps a digest of all its
sources next to the cache; on import, if the digest differs, every cached
kernel is deleted and compiled again on first use. Failing to write is
ignored (numba then compiles without caching).

Installing the package compiles the kernels (:mod:`ramming_sim.core.precompile`);
a compile that still happens at run time (a changed source, a read-only install whose
per-user cache is empty, a new ``NUMBA_CACHE_DIR``, another CPU) takes about 15 s, so
:func:`announce_compiles` says so on stderr before it starts.
"""

import hashlib
from pathlib import Path
import sys

from numba.core import event

CORE = Path(__file__).resolve().parent
STAMP = 'core_sources.sha256'
KERNEL_FILES = ('*.nbi', '*.nbc')     # numba's index and data files
NOTICE = 'ramming_sim: compiling the physics kernels, about 15 s, once (numba cache: {})'


def sources_digest(core=CORE):
    """SHA-256 over the names and contents of the core's Python sources."""
    digest = hashlib.sha256()
    for path in sorted(core.glob('*.py')):
        digest.update(path.name.encode() + b'\0' + path.read_bytes())
    return digest.hexdigest()


def cache_directory():
    """The directory numba caches the core's kernels in (all core files share one)."""
    from .step import run_steps
    return Path(run_steps.stats.cache_path)


def drop_stale_kernels(cache, core=CORE):
    """Delete the kernels in ``cache`` if the sources changed since they were cached; True if so.

    ``cache`` is :func:`cache_directory`; the digest of the sources is kept in it.
    """
    digest = sources_digest(core)
    try:
        if (cache / STAMP).read_text() == digest:
            return False
    except OSError:
        pass
    try:
        for pattern in KERNEL_FILES:
            for path in cache.glob(pattern):
                path.unlink(missing_ok=True)
        cache.mkdir(parents=True, exist_ok=True)
        (cache / STAMP).write_text(digest)
    except OSError:
        pass
    return True


class _Notice(event.Listener):
    """Prints :data:`NOTICE` when numba starts compiling the first core kernel of the process."""

    said = False

    def on_start(self, ev):
        module = ev.data['dispatcher'].py_func.__module__
        if not self.said and module.startswith(__package__ + '.'):
            self.said = True
            print(NOTICE.format(cache_directory()), file=sys.stderr, flush=True)

    def on_end(self, ev):
        pass


def announce_compiles():
    """Say on stderr, once, before numba compiles a core kernel in this process.

    numba broadcasts ``numba:compile`` only for a kernel that is not in its
    cache, so a process that loads every kernel prints nothing.
    """
    event.register('numba:compile', _Notice())
