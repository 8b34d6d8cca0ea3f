"""Preloaded by the local pool's forkserver: the compiled kernels, loaded once.

Importing this module loads every kernel from numba's on-disk cache (or
compiles it). The forkserver imports it before forking any worker, so each
worker starts with the kernels in memory instead of loading them again:
worker start-up falls from about a second (interpreter, numpy, numba,
cache) to a fork.
"""

from ..core.precompile import compile_kernels

compile_kernels()
