"""Preloaded by the local pool's forkserver: the compiled kernels, loaded once.

Importing this module loads every kernel Python calls: the native module
(:mod:`~ramming_sim.core.native`), else numba's from its on-disk cache (or
compiles them). The forkserver imports it before forking any worker, so each
worker starts with the kernels in memory instead of loading them again:
worker start-up falls from 0.3 s (interpreter, numpy, the native module; about
a second with numba and its cache) to a fork.
"""

from ..core.precompile import compile_kernels

compile_kernels()
