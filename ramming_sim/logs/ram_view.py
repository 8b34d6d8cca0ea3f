"""One ram as the paper's Figs. 6-8 show it: :class:`RamView`, from a campaign or from a bag.

A view holds the ram's samples against time since its start (speed, pitch,
contact and friction force along the ship's x axis, whole ship), its events
(:class:`~ramming_sim.core.ledger.RamEvent`) and its scene every 0.1 s
(:class:`~ramming_sim.core.ram.Frame`), so :mod:`ramming_sim.logs.ram_figures`
draws the same figures from either source.

- :func:`campaign_views`: exact: the campaign's history, its ledger's events
  and the frames it kept (``run_campaign(..., keep_frames=True)``);
- :func:`log_views`: a bag split into rams by :func:`ramming_sim.logs.report.rams`.
  Frames come from the 10 Hz ``floes`` markers (floe and plate CUBEs; the pose
  of the ship from ``odom`` at the marker's stamp; the plate has no crushed
  seat, its top is level). The events come from the core's
  :class:`~ramming_sim.core.ledger.RamLedger` fed with the log's samples; a bag
  does not say what touches the ship, so the feed is derived: a nonzero
  ``ice_force`` is a touch; a floe id new to the ram in the markers (not
  alive at its start) is a bending failure at that marker's stamp (up to 0.1 s
  after the core's); a touch while the stem is within ``PLATE_REACH`` behind the current plate
  edge, or ahead of it, is the plate touching, any other touch a floe.
"""

from dataclasses import dataclass
import math
import struct

import numpy as np

from ..conventions import stamp_ns, to_body, whole_ship
from ..core.hull import build_hull
from ..core.ledger import RamLedger
from ..core.ram import SAMPLE_PERIOD, Frame
from .shiplog import CUBE, NS

#: m: a touch with the stem this close behind the plate edge (or ahead of it) is the plate's
PLATE_REACH = 2.0


@dataclass
class RamView:
    """One ram: samples against time since its start, events, frames and the hull."""

    index: int
    t: np.ndarray               # s since the ram's start
    speed: np.ndarray           # m/s
    pitch: np.ndarray           # rad, bow-up positive
    contact_fx: np.ndarray      # N, whole ship, along the ship's x axis
    friction_fx: np.ndarray     # N, whole ship, along the ship's x axis
    events: list                # RamEvent, in time order
    frames: list                # Frame, every 0.1 s (empty if none were kept)
    outline: np.ndarray         # hull outline, body frame (origin at the centre of gravity)


def _along_ship(fx, fz, pitch, breadth):
    """Whole-ship force along the ship's x axis from world components per metre of breadth."""
    return whole_ship(to_body(fx, fz, pitch)[0], breadth)


def campaign_views(campaign, scenario):
    """A :class:`RamView` per ram of a :class:`~ramming_sim.core.ram.Campaign`."""
    outline = build_hull(scenario.ship, scenario.water).outline
    columns = np.array(campaign.history, dtype=float).T
    t, _, _, pitch, speed, cfx, cfz, ffx, ffz, _ = columns
    views, first = [], 0
    for k, ram in enumerate(campaign.rams):
        rows = slice(first, first + int(round(ram.duration / SAMPLE_PERIOD)))
        first = rows.stop
        start = t[rows][-1] - ram.duration
        breadth = scenario.ship.breadth
        views.append(RamView(
            index=ram.index, t=t[rows] - start, speed=speed[rows], pitch=pitch[rows],
            contact_fx=_along_ship(cfx[rows], cfz[rows], pitch[rows], breadth),
            friction_fx=_along_ship(ffx[rows], ffz[rows], pitch[rows], breadth),
            events=list(ram.events), frames=campaign.frames[k] if campaign.frames else [],
            outline=np.asarray(outline)))
    return views


#: the floes topic's type, and what :func:`_peek` reads of its CDR bytes: the count of
#: markers and the stamp of the first (offsets 4 and 8: the encapsulation header first)
MARKER_ARRAY = 'visualization_msgs/msg/MarkerArray'
_PEEK = struct.Struct('<IiI')


class _PeekMismatchError(Exception):
    """A decoded MarkerArray is not what its bytes were read as: decode them all."""


def _peek(message):
    """(markers, stamp ns of the first) of a little-endian MarkerArray's bytes, or None."""
    data = message.data
    if message.type_name != MARKER_ARRAY or data[:2] != b'\x00\x01' or len(data) < 16:
        return None
    count, sec, nanosec = _PEEK.unpack_from(data, 4)
    return count, stamp_ns(sec, nanosec)


class _Markers:
    """The log's non-empty ``floes`` MarkerArrays in stamp order, decoded when asked for.

    Decoding a MarkerArray is the costly part of reading a bag; the frames of
    the rams need only the arrays within them. The stamps (of the first marker)
    are read from the bytes; each array decoded must agree (else _PeekMismatchError).
    With ``lazy`` False, or bytes not read as expected, every array is decoded.
    """

    def __init__(self, log, lazy=True):
        topic = log.floes_topic()
        self.bag = log.bag
        raw = [] if topic is None else list(log.bag.messages([topic]))
        peeked = [_peek(m) for m in raw] if lazy else [None]
        if None in peeked:
            pairs = []
            for message in raw:
                msg = self.bag.decode(message)
                if msg.markers:
                    stamp = msg.markers[0].header.stamp
                    pairs.append((stamp_ns(stamp.sec, stamp.nanosec), msg))
            self.items = sorted(pairs, key=lambda pair: pair[0])
        else:
            self.items = sorted(((stamp, m) for (count, stamp), m in zip(peeked, raw) if count),
                                key=lambda pair: pair[0])
        self.stamps = np.array([s for s, _ in self.items], dtype=np.int64)

    def __getitem__(self, i):
        """(stamp ns, decoded MarkerArray) of the i-th array."""
        stamp, msg = self.items[i]
        if not hasattr(msg, 'markers'):
            msg = self.bag.decode(msg)
            first = msg.markers[0].header.stamp if msg.markers else None
            if first is None or stamp_ns(first.sec, first.nanosec) != stamp:
                raise _PeekMismatchError(f'MarkerArray at log time {self.items[i][1].log_time}')
            self.items[i] = stamp, msg
        return stamp, msg


def _pitch_of(marker):
    q = marker.pose.orientation
    return -2.0 * math.atan2(q.y, q.w)


def _frame(log, start_ns, stamp, msg):
    """(stamp, :class:`Frame`, floe ids) of one ``floes`` MarkerArray; the ship from ``odom``."""
    i = min(int(np.searchsorted(log.t_ns, stamp)), len(log.t_ns) - 1)
    cubes = [m for m in msg.markers if m.type == CUBE]
    floes = tuple((m.pose.position.x, m.pose.position.z, _pitch_of(m), m.scale.x, m.scale.z)
                  for m in cubes if m.ns == 'floes')
    ids = frozenset(m.id for m in cubes if m.ns == 'floes')
    plate = next(m for m in cubes if m.ns == 'plate')
    edge = plate.pose.position.x - 0.5 * plate.scale.x
    top = plate.pose.position.z + 0.5 * plate.scale.z
    frame = Frame(t_s=(stamp - start_ns) / NS, pose=(log.x[i], log.z[i], log.pitch[i]),
                  plate_edge=edge, plate_top=top, plate_bottom=top - plate.scale.z,
                  seat=((edge, top), (edge + plate.scale.x, top)), floes=floes)
    return stamp, frame, ids


def _on_samples(series, t_ns):
    """A logged force series at the ship-state stamps (zero where the log has none)."""
    if series is None or not len(series.t_ns):
        return np.zeros(len(t_ns))
    return np.interp(t_ns, series.t_ns, series.values)


def _events(log, ram, frames):
    """The ram's events: a :class:`RamLedger` fed with the log (see the module docstring).

    ``frames`` are the ram's (stamp, Frame, floe ids) in stamp order.
    """
    bow = log.bow_x()
    ledger = RamLedger(ram.start_ns / NS)
    # the floes alive when the ram starts (a live bag's channel) are not its failures
    seen = set(frames[0][2]) if frames else set()
    k, edge = 0, frames[0][1].plate_edge if frames else math.inf
    for i in range(ram.first, ram.last + 1):
        failures = []
        while k < len(frames) and frames[k][0] <= log.t_ns[i]:
            stamp, frame, ids = frames[k]
            if ids - seen:
                failures.append(stamp / NS)
            seen |= ids
            edge, k = frame.plate_edge, k + 1
        touching = bool(log.touching[i])
        plate = touching and bow[i] >= edge - PLATE_REACH
        ledger.update(log.t_ns[i] / NS, bow[i], log.pitch[i], log.vx[i], plate,
                      touching and not plate, failures)
    return ledger.close(log.t_ns[ram.last] / NS, bow[ram.last])


def log_views(log, ram_list):
    """A :class:`RamView` per ram of a bag's :class:`~ramming_sim.logs.shiplog.ShipLog`.

    ``ram_list`` is :func:`ramming_sim.logs.report.rams` of the log. A log
    without ice loads (a monitoring CSV) has no events to derive: no views.
    """
    if log.touching is None:
        return []
    try:
        return _views(log, ram_list, _Markers(log))
    except _PeekMismatchError:
        return _views(log, ram_list, _Markers(log, lazy=False))


def _views(log, ram_list, markers):
    views = []
    for ram in ram_list:
        samples = slice(ram.first, ram.last + 1)
        end_ns = int(log.t_ns[ram.last])
        lo, hi = np.searchsorted(markers.stamps, [ram.start_ns, end_ns], side='right')
        frames = [_frame(log, ram.start_ns, *markers[i]) for i in range(lo, hi)]
        t_ns = log.t_ns[samples]
        views.append(RamView(
            index=ram.index, t=(t_ns - ram.start_ns) / NS, speed=log.speed[samples],
            pitch=log.pitch[samples], contact_fx=_on_samples(log.contact_fx, t_ns),
            friction_fx=_on_samples(log.friction_fx, t_ns), events=_events(log, ram, frames),
            frames=[f for _, f, _ in frames], outline=np.asarray(log.outline, dtype=float)))
    return views
