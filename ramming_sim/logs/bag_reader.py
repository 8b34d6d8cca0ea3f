"""Read a rosbag2 MCAP bag (a bag directory or one .mcap), intact or truncated.

An intact file is read through its summary and chunk indexes, in log-time
order. A file without a valid summary (the recorder was killed, the copy was
cut short) is read record by record up to the first damaged one; what was
readable is returned in log-time order and :attr:`Bag.damage` says what was
lost. Messages stay serialized unless decoded with :meth:`Bag.decoded`, which
rebuilds each type from the ``ros2msg`` schema in the file (no ROS needed).
"""

from dataclasses import dataclass
import glob
import heapq
import io
import os
import stat
import struct

from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import yaml

from ..user_error import UserError

#: what this package reads: ``cdr`` channels with ``ros2msg`` schemas (the ros2 profile)
ROS2_ENCODINGS = ('cdr', 'ros2msg')
#: MCAP opcodes and layouts read directly from a chunk (the MCAP specification)
MESSAGE_OPCODE, CHUNK_OPCODE = 0x05, 0x06
_RECORD_HEAD = struct.Struct('<BQ')          # opcode, length
_MESSAGE_HEAD = struct.Struct('<HIQQ')       # channel id, sequence, log time, publish time


class BagError(UserError):
    """A path is not a readable bag; the message is one line for the user."""


@dataclass(frozen=True)
class RawMessage:
    """One serialized message and where it belongs."""

    topic: str
    type_name: str
    log_time: int           # ns
    publish_time: int       # ns
    data: bytes


@dataclass(frozen=True)
class Topic:
    """One channel of a bag."""

    name: str
    type_name: str
    qos_profiles: list      # rosbag2 v9 dicts
    count: int


#: what a path that is neither a directory nor a regular file is: (st_mode test, name)
_SPECIAL_FILES = ((stat.S_ISCHR, 'a character device'), (stat.S_ISBLK, 'a block device'),
                  (stat.S_ISFIFO, 'a FIFO'), (stat.S_ISSOCK, 'a socket'))


def special_file(path):
    """What ``path`` is if it exists and is neither a directory nor a regular file, else None.

    For a message: ``/dev/null`` is 'a character device', not a missing bag.
    """
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return None
    if stat.S_ISDIR(mode) or stat.S_ISREG(mode):
        return None
    return next((name for test, name in _SPECIAL_FILES if test(mode)), 'a special file')


def mcap_path(path):
    """The .mcap file of a bag directory (per its metadata.yaml, else the only one), or path."""
    if os.path.isdir(path):
        meta = os.path.join(path, 'metadata.yaml')
        try:
            with open(meta, encoding='utf-8') as stream:
                info = yaml.safe_load(stream)['rosbag2_bagfile_information']
            return os.path.join(path, info['relative_file_paths'][0])
        except (OSError, yaml.YAMLError, KeyError, IndexError, TypeError):
            files = sorted(glob.glob(os.path.join(path, '*.mcap')))
            if len(files) != 1:
                raise BagError(f'{path}: a bag directory needs one .mcap file, '
                               f'found {len(files)}') from None
            return files[0]
    special = special_file(path)
    if special:
        raise BagError(f'{path}: {special}, neither a bag directory nor an .mcap file')
    if not os.path.isfile(path):
        raise BagError(f'{path}: no such bag or .mcap file')
    return path


class Bag:
    """The topics, metadata records and messages of one bag."""

    def __init__(self, path):
        self.path = mcap_path(path)
        self.damage = None          # None, or why part of the file could not be read
        self.schemas = {}
        self.channels = {}
        self.metadata = {}
        self._messages = None       # set when the file had to be scanned
        self._chunk_indexes = []
        self._factory, self._decoders, self._fast = DecoderFactory(), {}, {}
        try:
            with open(self.path, 'rb') as stream:
                header = stream.read(8)
            if header != b'\x89MCAP0\r\n':
                raise BagError(f'{self.path}: not an MCAP file')
            self._read_summary()
        except BagError:
            raise
        except (McapError, OSError, ValueError, EOFError, KeyError) as error:
            self._scan(error)
        if not self.channels:
            raise BagError(f'{self.path}: no readable channels ({self.damage or "empty"})')

    # --- reading ------------------------------------------------------------------------
    def _read_summary(self):
        with open(self.path, 'rb') as stream:
            reader = make_reader(stream)
            summary = reader.get_summary()
            if summary is None:
                raise McapError('no summary section')
            self.schemas = dict(summary.schemas)
            self.channels = dict(summary.channels)
            self._chunk_indexes = list(summary.chunk_indexes)
            self._counts = dict(summary.statistics.channel_message_counts
                                if summary.statistics else {})
            self.metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}

    def _scan(self, reason):
        """Record by record up to the first damaged record (a truncated or corrupt file)."""
        messages = []
        for record in readable_records(self.path):
            if isinstance(record, Schema):
                self.schemas[record.id] = record
            elif isinstance(record, Channel):
                self.channels[record.id] = record
            elif isinstance(record, Message):
                messages.append(record)
            elif isinstance(record, Metadata):
                self.metadata[record.name] = dict(record.metadata)
            elif isinstance(record, Exception):
                reason = record
        messages = [m for m in messages if m.channel_id in self.channels]
        messages.sort(key=lambda m: m.log_time)
        self._messages = messages
        self._counts = {}
        for m in messages:
            self._counts[m.channel_id] = self._counts.get(m.channel_id, 0) + 1
        self.damage = (f'file has no valid summary ({type(reason).__name__}: {reason}); '
                       f'read {len(messages)} messages up to the damage')

    # --- contents -----------------------------------------------------------------------
    def _type(self, channel):
        schema = self.schemas.get(channel.schema_id)
        return schema.name if schema else ''

    def topics(self):
        """{name: :class:`Topic`} of every channel."""
        out = {}
        for cid, channel in self.channels.items():
            qos = yaml.safe_load(channel.metadata.get('offered_qos_profiles') or '[]') or []
            out[channel.topic] = Topic(channel.topic, self._type(channel), qos,
                                       self._counts.get(cid, 0))
        return out

    def _records(self, topics):
        """(channel, log time, publish time, data) of ``topics`` (all if None), log-time order."""
        wanted = None if topics is None else set(topics)
        if self._messages is not None:
            for m in self._messages:
                channel = self.channels[m.channel_id]
                if wanted is None or channel.topic in wanted:
                    yield channel, m.log_time, m.publish_time, m.data
            return
        try:
            with open(self.path, 'rb') as stream:
                if self._chunk_indexes:
                    yield from self._chunked(stream, wanted)
                    return
                reader = make_reader(stream)
                for _, channel, m in reader.iter_messages(topics=wanted, log_time_order=True):
                    yield channel, m.log_time, m.publish_time, m.data
        except (McapError, ValueError, EOFError, OSError, struct.error) as error:
            raise BagError(f'{self.path}: damaged chunk ({type(error).__name__}: {error})'
                           ) from None

    def _chunked(self, stream, wanted):
        """The messages of the indexed chunks, in the order of ``iter_messages(log_time_order)``.

        That order is (log time, chunk offset, position in the chunk); a chunk is
        opened when its start time comes up. Records are parsed only as far as
        the channel id, so the messages of other topics cost no objects.
        """
        ids = {cid for cid, c in self.channels.items() if wanted is None or c.topic in wanted}
        chunks = sorted(((c.message_start_time, c.chunk_start_offset, c) for c in
                         self._chunk_indexes if _may_hold(c, ids, wanted is None)),
                        key=lambda item: item[:2])
        pending, k = [], 0
        while pending or k < len(chunks):
            if k < len(chunks) and (not pending or chunks[k][:2] <= pending[0][:2]):
                offset = chunks[k][1]
                for item in _chunk_messages(stream, offset, ids):
                    heapq.heappush(pending, item)
                k += 1
                continue
            log_time, _, _, cid, publish_time, data = heapq.heappop(pending)
            yield self.channels[cid], log_time, publish_time, data

    def messages(self, topics=None):
        """:class:`RawMessage` in log-time order, optionally only of ``topics``."""
        for channel, log_time, publish_time, data in self._records(topics):
            yield RawMessage(channel.topic, self._type(channel), log_time, publish_time,
                             bytes(data))

    def check_ros2(self, topics):
        """Refuse, naming the first, ``topics`` whose channel is not cdr with a ros2msg schema."""
        for channel in self.channels.values():
            schema = self.schemas.get(channel.schema_id)
            found = (channel.message_encoding, schema.encoding if schema else 'no')
            if channel.topic in topics and found != ROS2_ENCODINGS:
                raise BagError(f'{self.path}: {channel.topic} is {found[0]!r} with {found[1]!r} '
                               f'schema; a ros2 bag has {ROS2_ENCODINGS[0]!r} channels with '
                               f'{ROS2_ENCODINGS[1]!r} schemas')

    def decode(self, message):
        """The message object of a :class:`RawMessage`, from the bag's schema of its topic."""
        if message.topic not in self._decoders:
            channel = next(c for c in self.channels.values() if c.topic == message.topic)
            self._decoders[message.topic] = self._factory.decoder_for(
                channel.message_encoding, self.schemas.get(channel.schema_id))
            layout = _FAST_LAYOUTS.get(message.type_name)
            self._fast[message.topic] = None if layout is None else _FastDecoder(*layout)
        decoder = self._decoders[message.topic]
        if decoder is None:
            raise BagError(f'{self.path}: cannot decode {message.topic} ({message.type_name})')
        fast = self._fast[message.topic]
        if fast is not None:
            msg = fast.decode(message.data)
            if msg is not None:
                return msg
        try:
            msg = decoder(message.data)
            if fast is not None:
                fast.learn(message.data, msg)
            return msg
        except Exception as error:  # the schema or the bytes do not match: bad input
            raise BagError(f'{self.path}: {message.topic} at log time {message.log_time} ns '
                           f'does not decode as {message.type_name} '
                           f'({type(error).__name__}: {error})') from None

    def fixed_layout(self, message):
        """(fixed-layout decoder or None, the message object): ``message`` decoded.

        The decoder is the one its topic learnt, from this message if it is the
        topic's first (then the object is mcap_ros2's decoding). Only topics of
        the types below (:data:`_FAST_LAYOUTS`) whose first message decoded
        alike both ways have one.
        """
        decoded = self.decode(message)
        fast = self._fast[message.topic]
        return (fast if fast is not None and fast.classes is not None else None), decoded

    def decoded(self, topics=None):
        """(topic, log_time ns, message object) in log-time order, optionally of ``topics``."""
        for message in self.messages(topics):
            yield message.topic, message.log_time, self.decode(message)


# --- decoding the high-rate types without the generic decoder ---------------------------
# mcap_ros2 decodes field by field in Python, about a millisecond for an Odometry; the
# report decodes hundreds of thousands. For the fixed layouts below (a Header, strings,
# then float64s only) the same objects (mcap_ros2's own classes) are built from one
# struct unpack. A topic uses this only once the first message decoded both ways gave
# equal objects with these field names, and a message only if it is little-endian CDR
# of exactly the expected length; anything else goes to mcap_ros2's decoder.

#: (path of the nested message, its fields); a path names the attribute chain from the
#: top message; the float64 fields of the whole message follow each other in this order
_HEADER = (('header', ('stamp', 'frame_id')), ('header.stamp', ('sec', 'nanosec')))
_POINT, _QUATERNION = ('x', 'y', 'z'), ('x', 'y', 'z', 'w')
#: type name: (fields of each nested message, the strings after the header, the float64s)
_FAST_LAYOUTS = {
    'std_msgs/msg/Float64': ((('', ('data',)),), False, (('', 'data'),)),
    'geometry_msgs/msg/WrenchStamped': (
        (('', ('header', 'wrench')), *_HEADER, ('wrench', ('force', 'torque')),
         ('wrench.force', _POINT), ('wrench.torque', _POINT)), True,
        tuple(('wrench.force', f) for f in _POINT) + tuple(('wrench.torque', f) for f in _POINT)),
    'nav_msgs/msg/Odometry': (
        (('', ('header', 'child_frame_id', 'pose', 'twist')), *_HEADER,
         ('pose', ('pose', 'covariance')), ('pose.pose', ('position', 'orientation')),
         ('pose.pose.position', _POINT), ('pose.pose.orientation', _QUATERNION),
         ('twist', ('twist', 'covariance')), ('twist.twist', ('linear', 'angular')),
         ('twist.twist.linear', _POINT), ('twist.twist.angular', _POINT)), True,
        tuple(('pose.pose.position', f) for f in _POINT)
        + tuple(('pose.pose.orientation', f) for f in _QUATERNION)
        + (('pose', 'covariance*36'),) + tuple(('twist.twist.linear', f) for f in _POINT)
        + tuple(('twist.twist.angular', f) for f in _POINT)
        + (('twist', 'covariance*36'),)),
}
_STAMP = struct.Struct('<iI')
_LENGTH = struct.Struct('<I')


def get_field(msg, path):
    """The field at a dotted ``path`` of a message object ('' is the message itself)."""
    for name in filter(None, path.split('.')):
        msg = getattr(msg, name)
    return msg


class _FastDecoder:
    """The decoder of one topic of a :data:`_FAST_LAYOUTS` type (see the comment above it)."""

    def __init__(self, nested, header, doubles):
        self.nested, self.header, self.doubles = nested, header, doubles
        self.classes = None         # {path: mcap_ros2 class}, once learnt
        self.failed = False
        count = sum(36 if f.endswith('*36') else 1 for _, f in doubles)
        self.values = struct.Struct(f'<{count}d')
        self.strings = 1 + ('child_frame_id' in nested[0][1]) if header else 0
        #: (path, field, first value, value count or 0 for a scalar)
        self.fields, k = [], 0
        for path, name in doubles:
            size = 36 if name.endswith('*36') else 0
            self.fields.append((path, name[:-3] if size else name, k, size))
            k += size or 1
        paths = {path for path, _ in nested}
        #: (parent path, field, child path): where each nested message hangs
        self.links = [(path, name, f'{path}.{name}' if path else name) for path, fields in nested
                      for name in fields if (f'{path}.{name}' if path else name) in paths]

    def learn(self, data, msg):
        """Take the classes of ``msg`` (mcap_ros2's decoding of ``data``) if it agrees."""
        if self.classes is not None or self.failed:
            return
        try:
            classes = {}
            for path, fields in self.nested:
                cls = type(get_field(msg, path))
                if tuple(getattr(cls, '__slots__', ())) != fields:
                    raise TypeError(f'{cls} has not the fields {fields}')
                classes[path] = cls
            self.classes = classes
            if self.decode(data) != msg:
                raise TypeError('the two decodings differ')
        except Exception:  # noqa: BLE001 - any mismatch: this topic keeps the generic decoder
            self.classes, self.failed = None, True

    def layout(self, data):
        """(stamp (sec, nanosec) or None, header strings, offset of the first float64,
        spans) of ``data``; spans: the (start, end) byte ranges of the strings' lengths
        and characters, which with the encapsulation id are all that is not a number or
        alignment padding (which CDR leaves undefined: a serializer may write any byte).

        None unless ``data`` is little-endian CDR of exactly this layout's length.
        """
        if data[:2] != b'\x00\x01':
            return None
        try:
            offset, stamp, strings, spans = 4, None, [], []
            if self.header:
                stamp = _STAMP.unpack_from(data, offset)
                offset += 8
                for _ in range(self.strings):
                    offset = 4 + ((offset - 4 + 3) & ~3)
                    (length,) = _LENGTH.unpack_from(data, offset)
                    spans.append((offset, offset + 4 + length))
                    offset += 4
                    strings.append(bytes(data[offset:offset + length - 1]).decode('utf-8')
                                   if length > 1 else '')
                    offset += length
        except (struct.error, UnicodeDecodeError):
            return None
        offset = 4 + ((offset - 4 + 7) & ~7)
        if len(data) != offset + self.values.size:
            return None
        return stamp, strings, offset, spans

    def decode(self, data):
        """The message of ``data``, or None where the generic decoder must decide."""
        found = None if self.classes is None else self.layout(data)
        if found is None:
            return None
        stamp, strings, offset, _ = found
        objects = {path: cls() for path, cls in self.classes.items()}
        if self.header:
            objects['header.stamp'].sec, objects['header.stamp'].nanosec = stamp
            objects['header'].frame_id = strings[0]
            if self.strings > 1:
                objects[''].child_frame_id = strings[1]
        values = self.values.unpack_from(data, offset)
        for path, name, k, size in self.fields:
            setattr(objects[path], name, list(values[k:k + size]) if size else values[k])
        for parent, name, child in self.links:
            setattr(objects[parent], name, objects[child])
        return objects['']


def _may_hold(chunk_index, ids, every):
    """Whether an indexed chunk may hold messages of channels ``ids`` (as mcap's reader)."""
    offsets = chunk_index.message_index_offsets
    return every or not offsets or not ids.isdisjoint(offsets)


def _chunk_messages(stream, offset, ids):
    """[(log time, chunk offset, position, channel id, publish time, data)] of one chunk."""
    stream.seek(offset, io.SEEK_SET)
    opcode, _ = _RECORD_HEAD.unpack(stream.read(_RECORD_HEAD.size))
    if opcode != CHUNK_OPCODE:
        raise McapError(f'no chunk at offset {offset}')
    chunk = Chunk.read(ReadDataStream(stream))
    if chunk.compression == 'zstd':
        import zstandard
        try:
            data = zstandard.decompress(chunk.data, chunk.uncompressed_size)
        except zstandard.ZstdError as error:
            raise McapError(f'zstd: {error}') from None
    elif chunk.compression == 'lz4':
        import lz4.frame
        try:
            data = lz4.frame.decompress(chunk.data)
        except RuntimeError as error:
            raise McapError(f'lz4: {error}') from None
    else:   # as mcap's reader: any other compression is read as none
        data = chunk.data
    view, out, position, end = memoryview(data), [], 0, len(data)
    head, message = _RECORD_HEAD, _MESSAGE_HEAD
    while position < end:
        opcode, length = head.unpack_from(data, position)
        body = position + head.size
        if body + length > end:
            raise McapError(f'record at {position} of the chunk at {offset} runs past its end')
        if opcode == MESSAGE_OPCODE:
            cid, _, log_time, publish_time = message.unpack_from(data, body)
            if cid in ids:
                out.append((log_time, offset, position, cid, publish_time,
                            view[body + message.size:body + length]))
        position = body + length
    return out


def readable_records(path):
    """The records of an MCAP file up to its first damaged one, then the damage (an exception).

    Streaming, so counting what a cut file holds (:func:`readable_messages`)
    keeps nothing in memory.
    """
    try:
        with open(path, 'rb') as stream:
            yield from StreamReader(stream, record_size_limit=1 << 30).records
    except Exception as error:  # any failure to decode a record is damage from here on
        yield error


def readable_messages(path):
    """How many messages of an MCAP file, intact or cut, can be read back."""
    return sum(isinstance(record, Message) for record in readable_records(path))
