"""The kernels Python calls, compiled ahead of time: a process that can use them loads no numba.

Importing numba and loading the core's kernels from its cache cost about 1 s
of every process that runs the physics, more than a one-ram campaign's rams.
Installing the package (``python -m ramming_sim.core.precompile``) therefore
also compiles the kernels that Python calls (:data:`EXPORTS`) with numba's
ahead-of-time compiler into one extension module beside these sources
(:data:`MODULE`), and records what that code depends on (:data:`RECORD`): the
digest of the core's sources, the machine (CPU model and flags: it is
compiled for this CPU, as numba's JIT compiles; Python; numpy) and the layout
of each kernel's arguments (:func:`~ramming_sim.core.compiled.layout`).

A process uses the module only when the record matches (:data:`NATIVE` is
None otherwise), and a kernel only for arguments of the recorded layout; in
every other case it calls numba's kernels, which are the same code from the
same compiler and give the same results, bit for bit. ``RAMMING_SIM_NATIVE=0``
in the environment makes a process take numba's kernels always.
"""

import hashlib
import importlib
import json
import os
import sys

import numpy as np

from .sources import CORE, sources_digest

#: the extension module's name in this package, and its record beside it
MODULE = '_native_kernels'
RECORD = CORE / (MODULE + '.json')
#: the kernels Python calls, as ``module.function`` of this package
EXPORTS = ('step.run_steps', 'samples.run_samples', 'births.spawn_floe', 'births.retire')
#: the environment variable that, set to 0, keeps a process on numba's kernels
SWITCH = 'RAMMING_SIM_NATIVE'


def machine():
    """What the compiled code depends on besides the sources: CPU, Python and numpy.

    The CPU's model name and instruction-set flags (``/proc/cpuinfo``,
    digested): code compiled for one CPU may use instructions another lacks.
    """
    try:
        with open('/proc/cpuinfo') as info:
            lines = [line for line in info if line.startswith(('model name', 'flags'))][:2]
    except OSError:
        lines = []
    return {'cpu': hashlib.sha256(''.join(lines).encode()).hexdigest(),
            'python': sys.version, 'numpy': np.__version__}


def expected_record(layouts):
    """The record a module built now, from these sources on this machine, carries."""
    return {'digest': sources_digest(), 'machine': machine(), 'layouts': layouts}


def load(record_path=RECORD, module=f'{__package__}.{MODULE}'):
    """(the extension module, {export: layout}) if its record matches, else (None, {})."""
    if os.environ.get(SWITCH, '1') == '0':
        return None, {}
    try:
        record = json.loads(record_path.read_text())
        if {**record, 'layouts': {}} != expected_record({}):
            return None, {}
        return importlib.import_module(module), dict(record['layouts'])
    except (OSError, ValueError, KeyError, TypeError, ImportError):
        return None, {}


NATIVE, LAYOUTS = load()


def kernel(qualified_name, layout_text):
    """The compiled kernel ``module.function`` of this package for arguments of that layout,
    or None (numba's kernel must serve): no module, not an export, another layout."""
    if NATIVE is None or LAYOUTS.get(qualified_name) != layout_text:
        return None
    return getattr(NATIVE, qualified_name.rpartition('.')[2])
