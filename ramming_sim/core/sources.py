"""The core's Python sources and their digest: what compiled kernels are checked against.

numba's cache (:mod:`.kernel_cache`) and the native module (:mod:`.native`)
both hold machine code compiled from these files; either is used only when
the digest of the files matches the one recorded beside it.
"""

import hashlib
from pathlib import Path

CORE = Path(__file__).resolve().parent


def sources_digest(core=CORE):
    """SHA-256 over the names and contents of the core's Python sources."""
    digest = hashlib.sha256()
    for path in sorted(core.glob('*.py')):
        digest.update(path.name.encode() + b'\0' + path.read_bytes())
    return digest.hexdigest()


#: the digest of the sources as this process imported them (the core's first import
#: takes it): what its compiled kernels are compiled from
IMPORTED = sources_digest()
