"""A rosbag2 bag written as ``ros2 bag record -s mcap`` writes it, without rosbag2.

Layout: a directory ``<name>/`` holding ``<name>_0.mcap`` and a Jazzy
``metadata.yaml`` (format version 9). The MCAP has profile ``ros2``, one
``ros2msg`` schema per type with the full definition (:mod:`.schemas`), one
``cdr`` channel per topic whose metadata holds ``offered_qos_profiles`` (YAML)
and ``topic_type_hash``, zstd chunks with message indexes, and at the end the
``rosbag2`` metadata record rosbag2 writes. The file has no user-space buffer,
so every finished chunk reaches the operating system at once: a hard kill loses
only the chunk being filled; small chunks keep that loss small. A failed write
(a full disk) raises :class:`BagWriteError` once, naming the file and how many
messages it holds readable; the file is left as it is, a cut bag the reader
reads up to the failure (the summary and ``metadata.yaml`` cannot be written).
A Ctrl-C (SIGINT) that comes while the writer writes waits for the end of that
write (:class:`InterruptHold`): its KeyboardInterrupt cannot cut a record in
two, so the caller can still close the bag whole, as the campaign does (its
own steps of closing held too, with :attr:`BagWriter.hold`).
"""

from contextlib import contextmanager
import os
import shutil
import signal
import threading

from mcap.writer import CompressionType, Writer
import yaml

from ..user_error import UserError
from .bag_reader import readable_messages
from .schemas import definition, type_hash

#: bytes of messages per chunk: about 0.5 s of the sim's topics, the most a hard kill loses
CHUNK_SIZE = 64 * 1024
#: rosbag2's encoding of an infinite (default) QoS duration
_INFINITE = {'sec': 9223372036, 'nsec': 854775807}
_COMPRESSION = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}


class InterruptHold:
    """``with hold:`` holds SIGINT back to its end (nested: the outermost end), then delivers it.

    Installed for a writer's life, over the handler there was, which gets every
    SIGINT: at once outside a block, else at the block's end. Setting a handler
    is a system call, and a bag takes tens of thousands of writes; so once, not
    per write. In the main thread over a Python handler only: elsewhere Python
    raises no KeyboardInterrupt (no handler of its own, or not in this thread).
    """

    def __init__(self):
        self.depth = 0
        self.held = False
        self.previous = None
        if (threading.current_thread() is threading.main_thread()
                and callable(signal.getsignal(signal.SIGINT))):
            self.previous = signal.signal(signal.SIGINT, self._handle)

    def _handle(self, number, frame):
        if self.depth:
            self.held = True
        else:
            self.previous(number, frame)

    def __enter__(self):
        self.depth += 1

    def __exit__(self, *exception):
        self.depth -= 1
        if self.held and not self.depth:
            self.held = False
            self.previous(signal.SIGINT, None)

    def remove(self):
        """Give the handler back, unless another was set since (that one stays)."""
        if self.previous is not None and signal.getsignal(signal.SIGINT) == self._handle:
            signal.signal(signal.SIGINT, self.previous)


class BagExistsError(FileExistsError):
    """The output bag exists and overwriting was not asked for."""


class BagWriteError(UserError):
    """The bag cannot be created or written (no such directory, read-only, full disk)."""


def _duration(value):
    ns = value.nanoseconds
    return dict(_INFINITE) if ns == 0 else {'sec': ns // 10**9, 'nsec': ns % 10**9}


def qos_dict(qos):
    """An rclpy QoSProfile as one entry of rosbag2's v9 ``offered_qos_profiles``."""
    return {'history': qos.history.name.lower(), 'depth': int(qos.depth),
            'reliability': qos.reliability.name.lower(),
            'durability': qos.durability.name.lower(),
            'deadline': _duration(qos.deadline), 'lifespan': _duration(qos.lifespan),
            'liveliness': qos.liveliness.name.lower(),
            'liveliness_lease_duration': _duration(qos.liveliness_lease_duration),
            'avoid_ros_namespace_conventions': bool(qos.avoid_ros_namespace_conventions)}


def _prepare(path, overwrite):
    """Create the bag directory; an existing one only goes if ``overwrite`` and it is a bag."""
    if os.path.lexists(path):
        if not overwrite:
            raise BagExistsError(f'{path}: exists; refusing to overwrite it')
        entries = os.listdir(path) if os.path.isdir(path) else None
        if entries is None or any(not (e == 'metadata.yaml' or e.endswith('.mcap'))
                                  for e in entries):
            raise BagExistsError(f'{path}: exists and is not a bag; not replacing it')
        shutil.rmtree(path)
    try:
        os.makedirs(path)
    except OSError as error:
        raise BagWriteError(f'{path}: cannot create the bag directory ({error.strerror}); '
                            'give a path in a writable directory') from None


class _DirectFile:
    """A write-only file with no user-space buffer: each write reaches the OS whole."""

    def __init__(self, path):
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        self._position = 0

    def write(self, data):
        view = memoryview(data)
        while view:
            view = view[os.write(self._fd, view):]
        self._position += len(data)
        return len(data)

    def tell(self):
        return self._position

    def close(self):
        os.close(self._fd)


class BagWriter:
    """Write serialized ROS 2 messages to a rosbag2 MCAP bag directory."""

    def __init__(self, path, overwrite=False, chunk_size=CHUNK_SIZE, compression='zstd'):
        self.path = os.path.abspath(path)
        _prepare(self.path, overwrite)
        self.file_name = os.path.basename(self.path.rstrip(os.sep)) + '_0.mcap'
        self.closed = False
        self.failed = None      # the BagWriteError once a write failed
        self.hold = InterruptHold()     # with writer.hold: a Ctrl-C waits for the end
        self._stream = _DirectFile(os.path.join(self.path, self.file_name))
        self._writer = Writer(self._stream, chunk_size=chunk_size,
                              compression=_COMPRESSION[compression])
        with self._guard():
            self._writer.start(profile='ros2', library='ramming_sim rosbag2-mcap writer')
        self._schemas = {}
        self._topics = {}       # name -> [channel id, type, qos list, count]
        self._start = None
        self._end = None

    @contextmanager
    def _guard(self):
        """Turn a failed write into one :class:`BagWriteError`; the file stays as written.

        A Ctrl-C in the block waits for its end: a KeyboardInterrupt in the MCAP
        writer would leave a record half written, or written but not in the
        index that closing writes.
        """
        if self.failed is not None:
            raise self.failed
        try:
            with self.hold:
                yield
        except OSError as error:
            self._stream.close()
            self.closed = True
            self.hold.remove()
            file = os.path.join(self.path, self.file_name)
            self.failed = BagWriteError(
                f'{(error.strerror or str(error)).lower()} writing {error.filename or file}: '
                f'the bag holds the {readable_messages(file)} messages written before')
            raise self.failed from None

    def add_topic(self, topic, type_name, qos_profiles=()):
        """Register ``topic`` of ``type_name`` ('pkg/msg/Type') offered with ``qos_profiles``."""
        if topic in self._topics:
            return
        with self._guard():
            if type_name not in self._schemas:
                self._schemas[type_name] = self._writer.register_schema(
                    type_name, 'ros2msg', definition(type_name).encode())
            profiles = [qos_dict(q) for q in qos_profiles]
            channel = self._writer.register_channel(
                topic, 'cdr', self._schemas[type_name],
                {'offered_qos_profiles': yaml.safe_dump(profiles, sort_keys=False).strip()
                 if profiles else '',
                 'topic_type_hash': type_hash(type_name)})
            self._topics[topic] = [channel, type_name, profiles, 0]

    def write(self, topic, log_time, data, publish_time=None):
        """One serialized message; times in ns (simulated time for this package's bags)."""
        entry = self._topics[topic]
        with self._guard():     # the count and times too: metadata.yaml counts what was written
            entry[3] += 1
            self._writer.add_message(entry[0], log_time=log_time, data=bytes(data),
                                     publish_time=log_time if publish_time is None
                                     else publish_time, sequence=entry[3])
            self._start = log_time if self._start is None else min(self._start, log_time)
            self._end = log_time if self._end is None else max(self._end, log_time)

    def add_metadata(self, name, data):
        """An MCAP metadata record (string keys and values), e.g. the scenario."""
        with self._guard():
            self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def bag_info(self):
        """The ``rosbag2_bagfile_information`` mapping of metadata.yaml."""
        start = self._start or 0
        duration = (self._end or 0) - start
        count = sum(t[3] for t in self._topics.values())
        return {
            'version': 9, 'storage_identifier': 'mcap',
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': count,
            'topics_with_message_count': [
                {'topic_metadata': {'name': name, 'type': t[1], 'serialization_format': 'cdr',
                                    'offered_qos_profiles': t[2],
                                    'type_description_hash': type_hash(t[1])},
                 'message_count': t[3]} for name, t in self._topics.items()],
            'compression_format': '', 'compression_mode': '',
            'relative_file_paths': [self.file_name],
            'files': [{'path': self.file_name,
                       'starting_time': {'nanoseconds_since_epoch': start},
                       'duration': {'nanoseconds': duration}, 'message_count': count}],
            'custom_data': None, 'ros_distro': 'jazzy'}

    def close(self):
        """Finish the MCAP (summary, indexes) and write metadata.yaml. Idempotent; after a
        failed write it does nothing (the file keeps what reached it)."""
        if self.closed:
            return
        info = self.bag_info()
        try:
            with self.hold:        # to metadata.yaml: a Ctrl-C now waits for the bag's end
                with self._guard():
                    self._writer.add_metadata('rosbag2', {
                        'serialized_metadata': yaml.safe_dump(info, sort_keys=False)})
                    self._writer.finish()
                    tmp = os.path.join(self.path, 'metadata.yaml.tmp')
                    with open(tmp, 'w', encoding='utf-8') as stream:
                        yaml.safe_dump({'rosbag2_bagfile_information': info}, stream,
                                       sort_keys=False)
                self._stream.close()
                self.closed = True
                os.replace(tmp, os.path.join(self.path, 'metadata.yaml'))
        finally:
            self.hold.remove()
