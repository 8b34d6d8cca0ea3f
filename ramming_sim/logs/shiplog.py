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
from ..control.samples import stamp_ns
from ..core.hull import build_hull
from ..params import Scenario
from .bag_reader import Bag, BagError
from .scene import (
    CAMPAIGN_RECORD,
    SCENARIO_RECORD,
    hull_from_record,
    ram_starts_from_record,
    scenario_from_record,
)

NS = 1_000_000_000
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


def _series(pairs):
    pairs = sorted(pairs)
    return Series(np.array([p[0] for p in pairs], dtype=np.int64),
                  np.array([p[1] for p in pairs], dtype=float))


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
        sx, sz = self.stem
        return self.x + np.cos(self.pitch) * sx - np.sin(self.pitch) * sz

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


def _bow_up(q):
    """Core pitch (bow-up) of an orientation about y (REP 103 pitch is bow-down)."""
    return -2.0 * math.atan2(q.y, q.w)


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


def from_bag(path):
    """A :class:`ShipLog` of a bag directory or .mcap file."""
    bag = Bag(path)
    topics = bag.topics()
    ns = _find_namespace(bag, topics)
    names = {k: ns + k for k in ('odom', 'thrust', 'ice_thickness', 'ice_force',
                                 'ice_force/contact', 'ice_force/friction')}
    bag.check_ros2(names.values())
    odom, scalars, forces = [], {'thrust': [], 'ice_thickness': []}, {}
    topic_of = {v: k for k, v in names.items()}
    for topic, log_time, msg in bag.decoded(list(names.values())):
        key = topic_of[topic]
        if key == 'odom':
            stamp = stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
            p, q, v = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist.linear
            a = _bow_up(q)
            odom.append((stamp, p.x, p.z, a, math.cos(a) * v.x - math.sin(a) * v.z))
        elif key in scalars:
            scalars[key].append((log_time, msg.data))
        else:
            stamp = stamp_ns(msg.header.stamp.sec, msg.header.stamp.nanosec)
            forces.setdefault(key, []).append((stamp, msg.wrench.force.x, msg.wrench.force.z))
    if not odom:
        raise BagError(f'{bag.path}: no {names["odom"]} messages')
    odom.sort()
    t_ns, x, z, pitch, vx = (np.array(c) for c in zip(*odom))
    touching = None
    if 'ice_force' in forces:
        loaded = {s for s, fx, fz in forces['ice_force'] if fx != 0.0 or fz != 0.0}
        touching = np.array([s in loaded for s in t_ns.tolist()])
    record = bag.metadata.get(SCENARIO_RECORD)
    hull = hull_from_record(record) if record else {}
    campaign = bag.metadata.get(CAMPAIGN_RECORD)
    return ShipLog(
        t_ns=t_ns.astype(np.int64), x=x, z=z, pitch=pitch, vx=vx, speed=np.abs(vx),
        thrust=_series(scalars['thrust']), thickness=_series(scalars['ice_thickness']),
        contact_fx=_series([f[:2] for f in forces.get('ice_force/contact', [])]),
        friction_fx=_series([f[:2] for f in forces.get('ice_force/friction', [])]),
        touching=touching,
        scenario=scenario_from_record(record) if record else Scenario(),
        stem=tuple(hull['stem_waterline']) if 'stem_waterline' in hull else None,
        outline=hull.get('outline'),
        ram_starts_ns=ram_starts_from_record(campaign) if campaign else None,
        run_ups_ns=_run_ups(bag, topics),
        plate_thickness=float(record['ice.thickness']) if record else math.nan, bag=bag)
