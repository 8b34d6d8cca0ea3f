"""Calling compiled kernels without numba's per-call type dispatch.

A numba dispatcher finds the compiled version for every call by typing all
its arguments; for the NamedTuples of Model and Data that costs some 50 us,
several times the cost of the 20 steps of one 0.01 s sample. The types of a
simulator's arguments never change, so the compiled entry point is looked up
once and called directly. The compiled code, and so every result, is the same.
"""

from numba import typeof


def entry_point(dispatcher, args):
    """The compiled callable of ``dispatcher`` for arguments of the types of ``args``."""
    signature = tuple(typeof(a) for a in args)
    if signature not in dispatcher.overloads:
        dispatcher.compile(signature)
    return dispatcher.overloads[signature].entry_point
