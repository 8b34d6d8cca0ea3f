"""Bags as rosbag2 writes them: an offline campaign bag read back by rosbags and mcap_ros2.

The campaign bag (no ROS process) must carry the sim node's topics at their
rates with complete ``ros2msg`` schemas (rosbags checks each against the
type's RIHS01 hash), the Jazzy ``metadata.yaml`` and the scenario record;
the writer refuses to overwrite, and a cut file reads back up to the cut.
"""

import math
import re

from independent_readers import decode_with_mcap_ros2, read_with_rosbags
from mcap.reader import make_reader
import pytest
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64
import yaml

from ramming_sim.core.hull import build_hull
from ramming_sim.logs.bag_reader import Bag, BagError
from ramming_sim.logs.bag_writer import BagExistsError, BagWriter
from ramming_sim.logs.offline import CampaignBagRecorder, absolute
from ramming_sim.logs.scene import SCENARIO_RECORD, hull_from_record, scenario_from_record
from ramming_sim.logs.schemas import definition
from ramming_sim.params import Scenario
from ramming_sim.ros.topics import topic_table

pytestmark = pytest.mark.slow

#: rams limited to 30 s: the paper model's rams run away to the time limit, and the bag's
#: contract does not need the 120 s of each
SCENARIO = Scenario().with_values({'ice.thickness': 4.0, 'ship.resistance_coefficient': 0.0,
                                   'sim.ram_time_limit': 30.0})
THRUST = 40.0e3     # N per m of breadth
RATES = {absolute(t.name): t.rate for t in topic_table() if not t.live_only}


@pytest.fixture(scope='module')
def campaign_bag(tmp_path_factory):
    """(bag directory, campaign) of a two-ram campaign written offline."""
    path = tmp_path_factory.mktemp('bags') / 'campaign'
    recorder = CampaignBagRecorder(str(path), SCENARIO)
    try:
        campaign = recorder.run(SCENARIO, THRUST, 2)
    finally:
        recorder.close()
    return path, campaign


def duration(campaign):
    return sum(r.duration for r in campaign.rams)


def test_layout_and_metadata_yaml(campaign_bag):
    path, campaign = campaign_bag
    assert sorted(p.name for p in path.iterdir()) == ['campaign_0.mcap', 'metadata.yaml']
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['relative_file_paths'] == ['campaign_0.mcap']
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert set(topics) == set(RATES)
    for entry in topics.values():
        meta = entry['topic_metadata']
        assert meta['serialization_format'] == 'cdr'
        assert meta['type_description_hash'].startswith('RIHS01_')
        qos = meta['offered_qos_profiles']
        assert isinstance(qos, list) and qos[0]['reliability'] == 'reliable'
    assert info['message_count'] == sum(t['message_count'] for t in topics.values())
    assert info['duration']['nanoseconds'] == pytest.approx(duration(campaign) * 1e9 - 1e7)


def test_mcap_profile_schemas_and_chunks(campaign_bag):
    path, _ = campaign_bag
    with open(path / 'campaign_0.mcap', 'rb') as stream:
        reader = make_reader(stream)
        header = reader.get_header()
        summary = reader.get_summary()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert header.profile == 'ros2'
    assert summary.chunk_indexes and all(c.compression == 'zstd' for c in summary.chunk_indexes)
    assert 'rosbag2' in metadata and 'serialized_metadata' in metadata['rosbag2']
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        assert channel.message_encoding == 'cdr' and schema.encoding == 'ros2msg'
        assert re.fullmatch(r'\w+/msg/\w+', schema.name)
        assert schema.data.decode() == definition(schema.name)
        assert yaml.safe_load(channel.metadata['offered_qos_profiles'])[0]['depth'] >= 1


def test_every_nested_type_is_defined_once():
    text = definition('visualization_msgs/msg/MarkerArray')
    sections = re.findall(r'^MSG: (\S+)$', text, flags=re.MULTILINE)
    assert len(sections) == len(set(sections))
    assert {'visualization_msgs/Marker', 'std_msgs/Header', 'builtin_interfaces/Time',
            'geometry_msgs/Pose', 'std_msgs/ColorRGBA'} <= set(sections)
    assert all(line == '=' * 80 for line in re.findall(r'^=+$', text, flags=re.MULTILINE))


def test_rosbags_reads_every_channel_with_the_bags_own_definitions(campaign_bag):
    path, campaign = campaign_bag
    last = {}

    def keep_last(topic, timestamp, msg):
        last[topic] = msg

    counts = read_with_rosbags(path, keep_last)
    assert set(counts) == set(RATES)
    total = duration(campaign)
    for topic, rate in RATES.items():
        assert counts[topic] == math.floor(total * rate + 1e-6), topic
    odom = last['/odom']
    assert odom.header.frame_id == 'odom' and odom.child_frame_id == 'base_link'


def test_mcap_ros2_decodes_every_message(campaign_bag):
    path, _ = campaign_bag
    counts = decode_with_mcap_ros2(path / 'campaign_0.mcap')
    stamps = [m.log_time for m in Bag(str(path)).messages(['/odom'])]
    assert all(b - a == 10_000_000 for a, b in zip(stamps, stamps[1:]))
    assert counts['/odom'] == len(stamps)


def test_scenario_record_rebuilds_the_scene(campaign_bag):
    path, _ = campaign_bag
    record = Bag(str(path)).metadata[SCENARIO_RECORD]
    assert scenario_from_record(record) == SCENARIO
    hull = build_hull(SCENARIO.ship, SCENARIO.water)
    assert hull_from_record(record)['stem_waterline'] == hull.stem_waterline.tolist()
    assert hull_from_record(record)['outline'] == hull.outline.tolist()


def test_existing_bag_is_not_overwritten_unless_asked(tmp_path):
    path = tmp_path / 'run'
    BagWriter(str(path)).close()
    with pytest.raises(BagExistsError):
        BagWriter(str(path))
    BagWriter(str(path), overwrite=True).close()
    (tmp_path / 'notabag').mkdir()
    (tmp_path / 'notabag' / 'thesis.tex').write_text('x')
    with pytest.raises(BagExistsError):
        BagWriter(str(tmp_path / 'notabag'), overwrite=True)


def write_numbers(path, count, chunk_size=2048):
    writer = BagWriter(str(path), chunk_size=chunk_size)
    writer.add_topic('/n', 'std_msgs/msg/Float64', [QoSProfile(depth=10)])
    for i in range(count):
        writer.write('/n', i * 10_000_000, serialize_message(Float64(data=float(i))))
    writer.close()
    return path / f'{path.name}_0.mcap'


def test_cut_file_reads_back_up_to_the_cut(tmp_path):
    full = write_numbers(tmp_path / 'run', 2000)
    data = full.read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:len(data) // 2])
    bag = Bag(str(cut))
    assert bag.damage and 'up to the damage' in bag.damage
    values = [m.data for _, _, m in bag.decoded()]
    assert len(values) > 500 and values == [float(i) for i in range(len(values))]


def test_garbage_is_a_clear_error(tmp_path):
    path = tmp_path / 'x.mcap'
    path.write_bytes(b'not a bag at all')
    with pytest.raises(BagError, match='not an MCAP file'):
        Bag(str(path))
    with pytest.raises(BagError, match='no such bag'):
        Bag(str(tmp_path / 'missing'))


def test_a_record_from_before_the_ice_ice_friction_gives_it_the_friction_the_run_used():
    """Until ``ice.ice_friction`` existed, ``ice.friction`` was the ice-ice friction too."""
    older = {n: repr(v) for n, v in SCENARIO.with_values({'ice.friction': 0.3}).flat().items()
             if n != 'ice.ice_friction'}
    assert scenario_from_record(older).ice.ice_friction == 0.3
    newer = dict(older, **{'ice.ice_friction': '0.2'})
    assert scenario_from_record(newer).ice.ice_friction == 0.2
