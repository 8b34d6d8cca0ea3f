"""The ship's time history, from a bag or from a ship-monitoring CSV.

:class:`ShipLog` is what the export and the report work on: the 100 Hz ship
state (from ``odom``), the thrust, the ice loads, the 1 Hz ice thickness, the
bow point (from the scenario record, else Shirase II's default hull) and
where rams begin: the ram start times of a campaign bag, or the times the
autopilot's recorded phase switched to ``accelerating`` in a live bag.
Angles follow the physics core (bow-up positive, rad); the conversions from
REP 103 happen here only.
"""

from dataclasses import dataclass, field
import math

import numpy as np

from ..control.autopilot import ACCELERATING
from ..conventions import NS_PER_S as NS
from ..conventions import core_pitch, pitch_about_y, stamp_ns, world_vx
from ..core.hull import bow_x, build_hull
from ..params import Scenario
from .bag_columns import read_columns
from .bag_reader import Bag, BagError
from .scene import (
    CAMPAIGN_RECORD,
    SCENARIO_RECORD,
    hull_from_record,
    profile_from_record,
    ram_starts_from_record,
    scenario_from_record,
)

#: the fields the log takes of each topic (dotted paths of the ROS messages)
_STAMP_FIELDS = ('header.stamp.sec', 'header.stamp.nanosec')
_ODOM_FIELDS = ('pose.pose.position.x', 'pose.pose.position.z', 'pose.pose.orientation.y',
                'pose.pose.orientation.w', 'twist.twist.linear.x', 'twist.twist.linear.z')
_FORCE_FIELDS = ('wrench.force.x', 'wrench.force.z')
#: visualization_msgs/Marker type of a box (the decoded messages carry no constants)
CUBE = 1


@dataclass
class Series:
    """Samples of one quantity: stamps (ns) and values."""

    t_ns: np.ndarray
    values: np.ndarray

    @property
    def t(self):
        return self.t_ns / NS

    def between(self, start_ns, end_ns):
        """Values with start < t <= end."""
        return self.values[(self.t_ns > start_ns) & (self.t_ns <= end_ns)]


def _series(t_ns, values):
    """A :class:`Series` in time order (equal times by value)."""
    order = np.lexsort((values, t_ns))
    return Series(np.asarray(t_ns, dtype=np.int64)[order], np.asarray(values, dtype=float)[order])


@dataclass
class ShipLog:
    """Ship state samples and the other logged quantities of one run."""

    t_ns: np.ndarray            # stamps of the ship state samples
    x: np.ndarray               # m, centre of gravity along track
    z: np.ndarray               # m, centre of gravity above still water
    pitch: np.ndarray           # rad, bow-up positive
    vx: np.ndarray              # m/s, along track (world frame)
    speed: np.ndarray           # m/s, speed over ground
    thrust: Series              # N, whole ship
    thickness: Series           # m, electromagnetic sensor
    contact_fx: Series = None   # N, base_link x, whole ship (absent in a CSV)
    friction_fx: Series = None
    touching: np.ndarray = None  # bool per sample, None if the log has no ice loads
    scenario: Scenario = field(default_factory=Scenario)
    stem: tuple = None          # (x, z) body frame of the bow point
    outline: list = None        # hull outline, body frame
    ram_starts_ns: list = None  # campaign bags: the start stamp of every ram
    run_ups_ns: list = None     # live bags: when the autopilot switched to accelerating
    plate_thickness: float = math.nan  # m, of the scenario record: if the sensor reads no ice
    has_record: bool = False    # whether ``scenario`` is the bag's record (else the default)
    profile: tuple = None       # (file named, ThicknessProfile) of a run on a thickness profile
    bag: Bag = None             # for the scene (floe markers), if read from a bag

    def __post_init__(self):
        if self.stem is None or self.outline is None:
            hull = build_hull(self.scenario.ship, self.scenario.water)
            self.stem = tuple(hull.stem_waterline) if self.stem is None else self.stem
            self.outline = hull.outline.tolist() if self.outline is None else self.outline

    @property
    def t(self):
        return self.t_ns / NS

    def bow_x(self):
        """World x of the bow point at every sample (the arrival-point definition)."""
        return bow_x((self.x, self.z, self.pitch), self.stem)

    def floes_topic(self):
        """The name of the bag's ``floes`` MarkerArray topic, or None (no bag, no topic)."""
        if self.bag is None:
            return None
        return next((n for n in self.bag.topics() if n.endswith('floes')), None)


def _find_namespace(bag, topics):
    """The namespace of the sim's topics: the prefix of the Odometry topic ending in odom."""
    for name, topic in topics.items():
        if name.endswith('odom') and topic.type_name == 'nav_msgs/msg/Odometry':
            return name[:-len('odom')]
    raise BagError(f'{bag.path}: no nav_msgs/msg/Odometry topic named .../odom (the bag has '
                   f'{", ".join(sorted(topics)) or "no topics"}); a bag of the sim is needed')


def _run_ups(bag, topics):
    """Log times (ns) at which an autopilot ``.../phase`` topic became ``accelerating``."""
    name = next((n for n, t in topics.items()
                 if n.endswith('/phase') and t.type_name == 'std_msgs/msg/String'), None)
    if name is None:
        return None
    times, previous = [], None
    for _, log_time, msg in bag.decoded([name]):
        if msg.data == ACCELERATING and previous != ACCELERATING:
            times.append(log_time)
        previous = msg.data
    return times


def _stamps(columns):
    """ns of the Header stamps of a topic's columns."""
    return stamp_ns(columns['header.stamp.sec'], columns['header.stamp.nanosec'])


def from_bag(path):
    """A :class:`ShipLog` of a bag directory or .mcap file."""
    bag = Bag(path)
    topics = bag.topics()
    ns = _find_namespace(bag, topics)
    names = {k: ns + k for k in ('odom', 'thrust', 'ice_thickness', 'ice_force',
                                 'ice_force/contact', 'ice_force/friction')}
    bag.check_ros2(names.values())
    fields = {names['odom']: _STAMP_FIELDS + _ODOM_FIELDS,
              names['thrust']: ('data',), names['ice_thickness']: ('data',)}
    fields.update({names[k]: _STAMP_FIELDS + _FORCE_FIELDS
                   for k in ('ice_force', 'ice_force/contact', 'ice_force/friction')})
    read = read_columns(bag, fields)
    columns = {key: read[topic] for key, topic in names.items()}
    odom = columns['odom']
    if not len(odom['log_time']):
        raise BagError(f'{bag.path}: no {names["odom"]} messages')
    pitch = core_pitch(pitch_about_y(odom['pose.pose.orientation.y'],
                                     odom['pose.pose.orientation.w']))
    vx = world_vx(odom['twist.twist.linear.x'], odom['twist.twist.linear.z'], pitch)
    x, z = odom['pose.pose.position.x'], odom['pose.pose.position.z']
    t_ns = _stamps(odom)
    order = np.lexsort((vx, pitch, z, x, t_ns))
    t_ns, x, z, pitch, vx = (a[order] for a in (t_ns, x, z, pitch, vx))
    load = columns['ice_force']
    touching = None
    if len(load['log_time']):
        loaded = _stamps(load)[(load['wrench.force.x'] != 0.0) | (load['wrench.force.z'] != 0.0)]
        touching = np.isin(t_ns, loaded)
    record = bag.metadata.get(SCENARIO_RECORD)
    hull = hull_from_record(record) if record else {}
    campaign = bag.metadata.get(CAMPAIGN_RECORD)
    return ShipLog(
        t_ns=t_ns, x=x, z=z, pitch=pitch, vx=vx, speed=np.abs(vx),
        thrust=_series(columns['thrust']['log_time'], columns['thrust']['data']),
        thickness=_series(columns['ice_thickness']['log_time'],
                          columns['ice_thickness']['data']),
        contact_fx=_series(_stamps(columns['ice_force/contact']),
                           columns['ice_force/contact']['wrench.force.x']),
        friction_fx=_series(_stamps(columns['ice_force/friction']),
                            columns['ice_force/friction']['wrench.force.x']),
        touching=touching,
        scenario=scenario_from_record(record) if record else Scenario(),
        stem=tuple(hull['stem_waterline']) if 'stem_waterline' in hull else None,
        outline=hull.get('outline'),
        ram_starts_ns=ram_starts_from_record(campaign) if campaign else None,
        run_ups_ns=_run_ups(bag, topics),
        plate_thickness=float(record['ice.thickness']) if record else math.nan, bag=bag,
        has_record=bool(record), profile=profile_from_record(record) if record else None)
