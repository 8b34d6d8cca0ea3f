"""``python -m ramming_sim.core.precompile``: compile the physics kernels into numba's cache.

Run when the package is installed (``make venv``; setup.py's ``install``,
so ``colcon build``), so that no run starts with numba's compile of the
core (about 15 s). Kernels already cached for the current sources are
only loaded.
"""

import time


def compile_kernels():
    """Load or compile every kernel that Python calls, with the types a run passes them."""
    import numpy as np

    from ..params import Scenario
    from .samples import REC_FIELDS
    from .simulator import Simulator
    sim = Simulator(Scenario())
    sim.clear_floes()
    sim.advance(1, 0.0)
    sim.advance_samples(1, 1, 0.0, np.empty((1, REC_FIELDS)))


if __name__ == '__main__':
    from .kernel_cache import cache_directory
    start = time.perf_counter()
    compile_kernels()
    print(f'ramming_sim: physics kernels ready in {cache_directory()} '
          f'({time.perf_counter() - start:.1f} s)')
