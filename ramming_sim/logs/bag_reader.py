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
import os

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import yaml

from ..user_error import UserError

#: what this package reads: ``cdr`` channels with ``ros2msg`` schemas (the ros2 profile)
ROS2_ENCODINGS = ('cdr', 'ros2msg')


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
        self._factory, self._decoders = DecoderFactory(), {}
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
        wanted = None if topics is None else set(topics)
        if self._messages is not None:
            for m in self._messages:
                channel = self.channels[m.channel_id]
                if wanted is None or channel.topic in wanted:
                    yield channel, m
            return
        try:
            with open(self.path, 'rb') as stream:
                reader = make_reader(stream)
                for _, channel, m in reader.iter_messages(topics=wanted, log_time_order=True):
                    yield channel, m
        except (McapError, ValueError, EOFError, OSError) as error:
            raise BagError(f'{self.path}: damaged chunk ({type(error).__name__}: {error})'
                           ) from None

    def messages(self, topics=None):
        """:class:`RawMessage` in log-time order, optionally only of ``topics``."""
        for channel, m in self._records(topics):
            yield RawMessage(channel.topic, self._type(channel), m.log_time, m.publish_time,
                             bytes(m.data))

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
        decoder = self._decoders[message.topic]
        if decoder is None:
            raise BagError(f'{self.path}: cannot decode {message.topic} ({message.type_name})')
        try:
            return decoder(message.data)
        except Exception as error:  # the schema or the bytes do not match: bad input
            raise BagError(f'{self.path}: {message.topic} at log time {message.log_time} ns '
                           f'does not decode as {message.type_name} '
                           f'({type(error).__name__}: {error})') from None

    def decoded(self, topics=None):
        """(topic, log_time ns, message object) in log-time order, optionally of ``topics``."""
        for message in self.messages(topics):
            yield message.topic, message.log_time, self.decode(message)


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
