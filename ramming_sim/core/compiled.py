"""Calling compiled kernels without numba's per-call type dispatch.

A numba dispatcher finds the compiled version for every call by typing all
its arguments; for the NamedTuples of Model and Data that costs some 50 us,
several times the cost of the 20 steps of one 0.01 s sample. The types of a
simulator's arguments never change, so the compiled entry point is looked up
once and called directly. Typing them once costs 1.7 ms, 5 % of an extended
ram, so the lookup is kept per process too, under a key made of what numba's
type of each argument depends on (:func:`layout`), which is 20 times cheaper
to build. The compiled code, and so every result, is the same. Where the
native kernels serve the arguments (:mod:`~ramming_sim.core.native`), the
entry point is theirs, and numba is not imported.
"""

import numpy as np

from . import native

#: {(dispatcher, layout of the arguments): compiled entry point}
_ENTRIES = {}
_INT64 = (-2 ** 63, 2 ** 63)


def layout(value):
    """What numba's type of ``value`` is made of, found without typing it.

    An array: its dtype, dimensions, layout (C if C-contiguous, else F if
    Fortran-contiguous, else A, as numba tells them), writeability and
    alignment (numba's Array type: dtype, ndim, layout, readonly, aligned);
    a tuple (NamedTuples included): its class and its items' layouts; a
    number: the dtype numba types it as (a float and a numpy float64 are both
    float64; an int is an int64 when it fits in one, numba types a larger one
    otherwise); anything else its class. Two values have one numba type if
    and only if they have one layout (the native kernels rely on it).
    """
    if isinstance(value, np.ndarray):
        flags = value.flags
        order = 'C' if flags.c_contiguous else 'F' if flags.f_contiguous else 'A'
        return (np.ndarray, value.dtype, value.ndim, order, flags.writeable, flags.aligned)
    if isinstance(value, tuple):
        return (type(value), tuple(layout(item) for item in value))
    if type(value) is int:
        return ('number', 'int64' if _INT64[0] <= value < _INT64[1] else 'beyond int64')
    if isinstance(value, (bool, float, np.bool_, np.number)):
        return ('number', np.dtype(type(value)).name)   # a name: a dtype equals a class
    return (type(value),)


def entry_point(dispatcher, args):
    """The compiled callable of ``dispatcher`` for arguments of the types of ``args``.

    The native kernel (:func:`~ramming_sim.core.native.kernel`) where one
    serves these arguments, else numba's, compiled if need be.
    """
    key = (dispatcher, layout(args))
    entry = _ENTRIES.get(key)
    if entry is None:
        entry = native.kernel(qualified_name(dispatcher), repr(key[1]))
        if entry is None:
            entry = dispatcher.overloads[numba_signature(dispatcher, args)].entry_point
        _ENTRIES[key] = entry
    return entry


def numba_signature(dispatcher, args):
    """numba's types of ``args``, its kernel for them loaded from its cache or compiled."""
    from numba import typeof
    signature = tuple(typeof(a) for a in args)
    if signature not in dispatcher.overloads:
        dispatcher.compile(signature)
    return signature


def qualified_name(kernel):
    """``module.function`` of a kernel, its module named within the core (as native's EXPORTS)."""
    return f'{kernel.__module__.rpartition(".")[2]}.{kernel.__name__}'
