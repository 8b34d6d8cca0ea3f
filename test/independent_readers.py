"""Bags read back by readers that share no code with ours: rosbags and mcap_ros2.

Both rebuild every type from the ``ros2msg`` schemas in the file (rosbags
without its default typestore), so a bag they decode has complete schemas.
"""

from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader


def read_with_rosbags(path, visit):
    """Decode every message of the bag at ``path``; ``visit(topic, log time ns, message)``.

    Returns {topic: message count} as the bag's connections state it.
    """
    with AnyReader([Path(path)]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        for connection, timestamp, raw in reader.messages():
            visit(connection.topic, timestamp, reader.deserialize(raw, connection.msgtype))
    return counts


def decode_with_mcap_ros2(mcap_file):
    """{topic: messages decoded} of one .mcap file, every message decoded."""
    factory = DecoderFactory()
    counts = {}
    with open(mcap_file, 'rb') as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            factory.decoder_for(channel.message_encoding, schema)(message.data)
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts
