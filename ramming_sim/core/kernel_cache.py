"""Numba's on-disk cache of the core: where numba keeps it, dropped when a core source changes.

Numba keeps the cache in ``NUMBA_CACHE_DIR`` if that is set, else in the
core's ``__pycache__``, else, when the install is read-only, in a per-user
directory (``~/.cache/numba/core_<hash>``); :func:`cache_directory` asks
numba which, so every rule here applies wherever the cache is.

Numba stamps each cached function with its own source file only, but the step
inlines kernels from other files (``contact.py`` into ``step.py``): after an
edit of ``contact.py`` alone, ``run_steps`` would load the code compiled from
the old ``contact.py``, silently. So each core kernel's stamp also carries the
digest of all the core's sources as the process imported them
(:func:`stamp_with_digest`): numba takes no code compiled from other sources,
not even code that a process which imported the sources before an edit
compiles and stores after it. And the core keeps that digest next to the
cache; before numba first loads a kernel (:func:`prepare`), if it differs,
every cached kernel is deleted (files that no process of these sources would
take). Failing to write is ignored (numba then compiles without caching).

Installing the package compiles the kernels (:mod:`ramming_sim.core.precompile`),
and a run takes them from the native module (:mod:`~ramming_sim.core.native`)
where it can. A compile of numba's that still happens at run time (a changed
source, a read-only install whose per-user cache is empty, a new
``NUMBA_CACHE_DIR``, another CPU) takes a minute or two, so
:func:`announce_compiles` says so on stderr before it starts.
"""

from pathlib import Path
import sys

from .sources import CORE, IMPORTED, sources_digest

STAMP = 'core_sources.sha256'
KERNEL_FILES = ('*.nbi', '*.nbc')     # numba's index and data files
NOTICE = ('ramming_sim: compiling the physics kernels, a minute or two, once '
          '(numba cache: {})')


#: numba's locators of a source file's cache that :func:`_add_locators` extends, in its order
LOCATORS = ('UserProvidedCacheLocator', 'InTreeCacheLocator', 'UserWideCacheLocator')
#: {core directory: the digest that its kernels' source stamps carry in this process}
_DIGESTS = {}


def stamp_with_digest(core=CORE, digest=IMPORTED):
    """Put ``digest`` (that of the sources this process imported) into the source stamp of
    every kernel of ``core`` that numba caches or loads from now on.

    Called before the first of the core's kernels is made a numba dispatcher
    (:mod:`~ramming_sim.core.jit`): numba takes a kernel's stamp when it
    makes the dispatcher, and loads cached code only where the stored stamp
    is equal. Where the cache is does not change.
    """
    if not _DIGESTS:
        _add_locators()
    _DIGESTS[Path(core).resolve()] = digest


def _add_locators():
    """numba's locators of the cache of a source file, for the files of :data:`_DIGESTS`
    with the digest in their stamp, ahead of numba's own (which serve every other file).

    They extend numba's internals (0.68); a numba without them keeps its own stamps
    and the digest check of :func:`prepare` (``test_kernel_cache.py`` fails then).
    """
    from numba.core import caching
    classes = getattr(getattr(caching, 'CacheImpl', None), '_locator_classes', None)
    if classes is None or not all(hasattr(caching, name) for name in LOCATORS):
        return

    class DigestStamp:
        @classmethod
        def from_function(cls, py_func, py_file):
            if Path(py_file).resolve().parent not in _DIGESTS:
                return None
            return super().from_function(py_func, py_file)

        def get_source_stamp(self):
            return super().get_source_stamp(), _DIGESTS[Path(self._py_file).resolve().parent]

    classes[:0] = [type(f'Digest{name}', (DigestStamp, getattr(caching, name)), {})
                   for name in LOCATORS]


def cache_directory(kernel):
    """The directory numba caches the core's kernels in, asked of one kernel's dispatcher
    (all core files share one)."""
    return Path(kernel.stats.cache_path)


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


def announce_compiles():
    """Say on stderr, once, before numba compiles a core kernel in this process.

    numba broadcasts ``numba:compile`` only for a kernel that is not in its
    cache, so a process that loads every kernel prints nothing.
    """
    from numba.core import event

    class Notice(event.Listener):
        said = False

        def on_start(self, ev):
            module = ev.data['dispatcher'].py_func.__module__
            if not self.said and module.startswith(__package__ + '.'):
                self.said = True
                print(NOTICE.format(cache_directory(ev.data['dispatcher'])), file=sys.stderr,
                      flush=True)

        def on_end(self, ev):
            pass

    event.register('numba:compile', Notice())


def prepare(kernel):
    """Before numba loads or compiles any core kernel: drop stale ones, announce compiles.

    ``kernel`` is any core kernel's numba dispatcher (:func:`cache_directory`).

    numba loads cached kernels at their first call, not at import, so this
    runs when the core is imported, or, where the native kernels serve
    (:mod:`~ramming_sim.core.jit`), when numba is first needed.
    """
    drop_stale_kernels(cache_directory(kernel))
    announce_compiles()
