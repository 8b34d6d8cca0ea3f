"""``python -m ramming_sim.core.precompile``: compile the physics kernels before the first run.

Run when the package is installed (``make venv``; setup.py's ``install``,
so ``colcon build``), so that no run starts with numba's compile of the
core (a minute or two): the kernels Python calls go into numba's cache (kernels
already cached for the current sources are only loaded), and into the
native module that spares a run numba altogether (:mod:`.native`; numba's
ahead-of-time compiler, about 2 min). Where the native module cannot be
built (no C compiler, a read-only install), numba's kernels serve.
"""

import os
import shutil
import sys
import tempfile
import time
import warnings


def compile_kernels():
    """Load every kernel that Python calls, with the types a run passes them (the native
    ones, else numba's from its cache, compiled if need be), for this process's simulators."""
    from .compiled import entry_point
    for kernel, args in kernel_arguments().items():
        entry_point(kernel, args)


def kernel_arguments():
    """{kernel: arguments of the types a simulator passes it} for each kernel Python calls.

    As :class:`~ramming_sim.core.simulator.Simulator` calls them (a test
    checks that a run takes every one from the native module).
    """
    import numpy as np

    from ..params import Scenario
    from .births import retire, spawn_floe
    from .samples import REC_FIELDS, run_samples
    from .simulator import Simulator
    from .step import run_steps
    sim = Simulator(Scenario())
    m, d, mean = sim.model, sim.data, sim._mean
    return {run_steps: (m, d, 0.0, 1, mean),
            run_samples: (m, d, 0.0, 1, 1, mean, np.empty((1, REC_FIELDS))),
            spawn_floe: (m, d, 0.0, 0.0, 1.0, 1.0, 0.0),
            retire: (d, 1)}


def numba_signatures(arguments):
    """numba's kernels for ``arguments`` (loaded from its cache, else compiled): their types."""
    from .compiled import numba_signature
    return {kernel: numba_signature(kernel, args) for kernel, args in arguments.items()}


def build_native(arguments, signatures):
    """Compile the native module of :mod:`.native` beside the core's sources, with its record;
    its path, or None when the module this process runs on is up to date.

    The record goes last, written only over a complete module; until then no
    process takes the module (its old record is removed first).
    """
    import json

    from . import native
    from .compiled import layout, qualified_name
    from .native import CORE, MODULE, RECORD, expected_record
    layouts = {qualified_name(kernel): repr(layout(args)) for kernel, args in arguments.items()}
    if native.NATIVE is not None and native.LAYOUTS == layouts:
        return None                              # this process runs on it: up to date
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')          # pycc's pending deprecation
        from numba.pycc import CC
    record = expected_record(layouts)            # of the sources compiled from here on
    RECORD.unlink(missing_ok=True)
    build = tempfile.mkdtemp(prefix=MODULE, dir=CORE)
    try:
        cc = CC(MODULE)
        cc.output_dir = build
        cc.target_cpu = 'host'                   # as numba's JIT: the same code
        for kernel, signature in signatures.items():
            overload = kernel.overloads[signature]
            cc.export(kernel.__name__, overload.signature.return_type(*signature))(
                kernel.py_func)
        cc.compile()
        (built,) = (name for name in os.listdir(build) if name.startswith(MODULE + '.'))
        os.replace(os.path.join(build, built), CORE / built)
        RECORD.write_text(json.dumps(record))
        return CORE / built
    finally:
        shutil.rmtree(build, ignore_errors=True)


def main():
    from .kernel_cache import cache_directory
    from .step import run_steps
    start = time.perf_counter()
    arguments = kernel_arguments()
    signatures = numba_signatures(arguments)
    print(f'ramming_sim: physics kernels ready in {cache_directory(run_steps)} '
          f'({time.perf_counter() - start:.1f} s)', flush=True)
    start = time.perf_counter()
    try:
        module = build_native(arguments, signatures)
    except Exception as error:               # an optional speed-up: numba's kernels serve
        print(f'ramming_sim: native kernels not built ({type(error).__name__}: {error}); '
              'runs load numba', file=sys.stderr)
        return
    if module is None:
        print('ramming_sim: native kernels up to date')
    else:
        print(f'ramming_sim: native kernels built: {module} '
              f'({time.perf_counter() - start:.1f} s)')


if __name__ == '__main__':
    main()
