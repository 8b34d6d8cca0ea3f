"""Whole topics as numpy columns: a report reads hundreds of thousands of messages.

:func:`read_columns` takes, in one pass over a :class:`~ramming_sim.logs.bag_reader.Bag`,
the named fields of each topic as arrays in log-time order. A topic whose
messages all have the fixed layout its type has in the bag reader
(little-endian CDR of one length with the same header strings, as the sim
writes them: its frame ids never change) is cut out of one byte matrix, each
field a column at its byte offset, and its first message must decode to the
same values through mcap_ros2's decoder. Any other topic is decoded message
by message, to the same arrays. A demo bag of 537 simulated s (270 000 such
messages) loads as a :class:`~ramming_sim.logs.shiplog.ShipLog` in 2.7 s, against
5.4 s decoding them into objects; most of what is left is walking the chunks.
"""

import math

import numpy as np

from .bag_reader import get_field

#: the stamp of a Header, which leads the message body (CDR offsets after the 4-byte
#: encapsulation header): field: (numpy type, byte offset)
_STAMP_FIELDS = {'header.stamp.sec': ('<i4', 4), 'header.stamp.nanosec': ('<u4', 8)}
_ENCAPSULATION_ID = slice(0, 2)


def read_columns(bag, fields):
    """{topic: {field: array, 'log_time': int64 ns}} for ``fields``: {topic: dotted paths}.

    A topic with no message gets empty arrays.
    """
    raw = {topic: [] for topic in fields}
    for message in bag.messages(list(fields)):
        raw[message.topic].append(message)
    out = {}
    for topic, names in fields.items():
        messages = raw[topic]
        columns = _fixed(bag, messages, names)
        if columns is None:
            objects = [bag.decode(m) for m in messages]
            columns = {name: np.array([get_field(o, name) for o in objects]) for name in names}
        columns['log_time'] = np.array([m.log_time for m in messages], dtype=np.int64)
        out[topic] = columns
    return out


def _offsets(fast, start):
    """{field: (numpy type, byte offset)} of a fixed layout whose float64s start at ``start``."""
    offsets = dict(_STAMP_FIELDS) if fast.header else {}
    for path, name, k, size in fast.fields:
        if not size:
            offsets[f'{path}.{name}' if path else name] = ('<f8', start + 8 * k)
    return offsets


def _same(a, b):
    return a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))


def _fixed(bag, messages, names):
    """The columns of ``names`` cut from the messages' bytes, or None where that is not sure."""
    if not messages:
        return {name: np.zeros(0) for name in names}
    first = messages[0]
    fast, reference = bag.fixed_layout(first)
    found = None if fast is None else fast.layout(first.data)
    if found is None:
        return None
    offsets = _offsets(fast, found[2])
    size = len(first.data)
    if not set(names) <= offsets.keys() or any(len(m.data) != size for m in messages):
        return None
    matrix = np.frombuffer(b''.join(m.data for m in messages),
                           dtype=np.uint8).reshape(len(messages), size)
    # what must be alike in every message: the encapsulation id and the strings (not the
    # stamp, which varies, nor the alignment padding, whose bytes CDR leaves undefined)
    constant = np.zeros(found[2], dtype=bool)
    constant[_ENCAPSULATION_ID] = True
    for start, end in found[3]:
        constant[start:end] = True
    if not (matrix[:, :found[2]][:, constant] == matrix[0, :found[2]][constant]).all():
        return None
    columns = {}
    for name in names:
        kind, offset = offsets[name]
        width = np.dtype(kind).itemsize
        columns[name] = matrix[:, offset:offset + width].copy().view(kind).ravel()
    if not all(_same(columns[name][0].item(), get_field(reference, name)) for name in names):
        return None
    return columns
