"""``njit`` for the core's kernels: numba's, or, when the native kernels serve, made at first use.

With the kernels compiled ahead of time (:mod:`~ramming_sim.core.native`) a
run calls them and needs no numba at all; importing it would cost most of
the run's start-up. So then ``njit`` leaves each kernel a :class:`Deferred`:
the Python function, which numba compiles (or loads from its cache) only
when Python first calls the kernel or asks its dispatcher anything (tests,
benchmarks). Its ``py_func`` needs no numba. A kernel that numba compiles
and that uses a Deferred one sees its dispatcher (:func:`_use_numba`).
Without native kernels ``njit`` is numba's own.
"""

import functools

from . import native

_numba_ready = False


def _use_numba(dispatcher):
    """Once, when the first of the core's dispatchers (``dispatcher``) is made: the core's
    stale-cache check, and numba told to type a Deferred as its dispatcher."""
    global _numba_ready
    if _numba_ready:
        return
    _numba_ready = True
    from numba.extending import typeof_impl

    from .kernel_cache import prepare

    @typeof_impl.register(Deferred)
    def _typeof_deferred(value, context):
        return typeof_impl(value.dispatcher, context)

    prepare(dispatcher)


class Deferred:
    """A kernel whose numba dispatcher is made when Python first uses it."""

    def __init__(self, py_func, options):
        functools.update_wrapper(self, py_func)
        self.py_func = py_func
        self._options = options
        self._dispatcher = None

    @property
    def dispatcher(self):
        """numba's dispatcher of this kernel (numba imported, the cache checked, at the first)."""
        if self._dispatcher is None:
            from numba import njit as numba_njit

            from .kernel_cache import stamp_with_digest
            stamp_with_digest()
            self._dispatcher = numba_njit(**self._options)(self.py_func)
            _use_numba(self._dispatcher)
        return self._dispatcher

    def __call__(self, *args):
        return self.dispatcher(*args)

    def __getattr__(self, name):
        if name.startswith('__') or name in ('_options', '_dispatcher'):
            raise AttributeError(name)      # not yet set: a copy being made, say
        return getattr(self.dispatcher, name)


if native.NATIVE is None:
    from numba import njit

    from .kernel_cache import stamp_with_digest
    stamp_with_digest()
else:
    def njit(**options):
        """A decorator that makes a :class:`Deferred` kernel with numba's ``options``."""
        return lambda py_func: Deferred(py_func, options)
