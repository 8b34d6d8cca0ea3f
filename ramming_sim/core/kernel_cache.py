"""Numba's on-disk cache of the core, dropped as a whole when any core source changes.

Numba keys each cached function on its own source file only, but the step
inlines kernels from other files (``contact.py`` into ``step.py``): after an
edit of ``contact.py`` alone, ``run_steps`` would load the code compiled from
the old ``contact.py``, silently. So the core keeps a digest of all its
sources next to the cache; on import, if the digest differs, every cached
kernel is deleted and compiled again on first use (about 15 s). A read-only
install cannot be cached by numba either, so failing to write is ignored.
"""

import hashlib
from pathlib import Path

CORE = Path(__file__).resolve().parent
STAMP = 'core_sources.sha256'
KERNEL_FILES = ('*.nbi', '*.nbc')     # numba's index and data files


def sources_digest(core=CORE):
    """SHA-256 over the names and contents of the core's Python sources."""
    digest = hashlib.sha256()
    for path in sorted(core.glob('*.py')):
        digest.update(path.name.encode() + b'\0' + path.read_bytes())
    return digest.hexdigest()


def drop_stale_kernels(core=CORE):
    """Delete the cached kernels if the sources changed since they were cached; True if so."""
    cache = core / '__pycache__'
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
        cache.mkdir(exist_ok=True)
        (cache / STAMP).write_text(digest)
    except OSError:
        pass
    return True
