"""Messages of the ``sim`` node built from a :class:`~ramming_sim.core.Simulator`: pure functions.

Each builder takes the simulator (after :meth:`Simulator.advance`) and the
stamp in integer nanoseconds of simulated time, and returns a message object;
none needs a node or ``rclpy.init``, so offline bag writers reuse them.
:func:`build` ``(topic_name, sim, stamp_ns)`` dispatches on the names of
:func:`ramming_sim.ros.topics.topic_table` (all but ``diagnostics``, whose
content is wall-clock statistics of a live node: :func:`diagnostics`).

Conventions (REP 103/105), converted from the core's 2D ones by
:mod:`ramming_sim.conventions`:

- frame ``odom`` (:data:`ODOM_FRAME`): x ahead from the initial ice edge,
  y to port, z up from still water; child ``base_link`` (:data:`BASE_FRAME`)
  at the centre of gravity, x forward, z up along the hull.
- pitch is the rotation about +y, bow-down positive: minus the core's bow-up
  angle. Orientation quaternions are rotations about y by that pitch.
- twist and ice wrenches are in ``base_link``; forces are the whole ship's
  (the core's per-metre values times ``ship.breadth``), in N and N m, and
  ``torque.y`` is the bow-down moment about the centre of gravity.
"""

import math

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Quaternion, Vector3, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import ColorRGBA, Float64, Header
from visualization_msgs.msg import Marker, MarkerArray

from ..conventions import ros_pitch, sec_nanosec, to_body, whole_ship
from ..core import freeboard, snow_load
from .topics import CLOCK_TOPIC

ODOM_FRAME = 'odom'
BASE_FRAME = 'base_link'
HULL_LINE_WIDTH = 0.3       # m, width of the hull outline in a viewer
FLOE_COLOUR = ColorRGBA(r=0.75, g=0.9, b=1.0, a=0.9)
PLATE_COLOUR = ColorRGBA(r=0.9, g=0.95, b=1.0, a=0.9)
HULL_COLOUR = ColorRGBA(r=0.8, g=0.1, b=0.1, a=1.0)


def stamp(ns):
    """builtin_interfaces/Time of ``ns`` nanoseconds of simulated time."""
    sec, nanosec = sec_nanosec(ns)
    return Time(sec=sec, nanosec=nanosec)


def header(ns, frame=ODOM_FRAME):
    return Header(stamp=stamp(ns), frame_id=frame)


def quaternion_about_y(angle):
    """Rotation by ``angle`` rad about +y."""
    return Quaternion(x=0.0, y=math.sin(0.5 * angle), z=0.0, w=math.cos(0.5 * angle))


def _world_pose(x, z, core_angle, pose):
    pose.position = Point(x=x, y=0.0, z=z)
    pose.orientation = quaternion_about_y(ros_pitch(core_angle))
    return pose


def odometry(sim, ns):
    """nav_msgs/Odometry of the centre of gravity: pose in ``odom``, twist in ``base_link``."""
    x, z, angle = sim.ship_pose
    vx, vz, rate = sim.ship_velocity
    msg = Odometry(header=header(ns), child_frame_id=BASE_FRAME)
    _world_pose(x, z, angle, msg.pose.pose)
    bx, bz = to_body(vx, vz, angle)
    msg.twist.twist.linear = Vector3(x=bx, y=0.0, z=bz)
    msg.twist.twist.angular = Vector3(x=0.0, y=ros_pitch(rate), z=0.0)
    return msg


def pitch(sim, ns):
    """std_msgs/Float64: pitch in rad, bow-down positive."""
    return Float64(data=ros_pitch(sim.ship_pose[2]))


def wrench(per_metre, breadth, core_angle, ns):
    """WrenchStamped in ``base_link`` of a core (fx, fz, bow-up moment) per metre of breadth."""
    fx, fz = to_body(whole_ship(per_metre[0], breadth), whole_ship(per_metre[1], breadth),
                     core_angle)
    msg = WrenchStamped(header=header(ns, BASE_FRAME))
    msg.wrench.force = Vector3(x=fx, y=0.0, z=fz)
    msg.wrench.torque = Vector3(x=0.0, y=ros_pitch(whole_ship(per_metre[2], breadth)), z=0.0)
    return msg


def _ice_wrench(sim, ns, per_metre):
    return wrench(per_metre, sim.scenario.ship.breadth, sim.ship_pose[2], ns)


def ice_force(sim, ns):
    """Total ice load on the ship (contact plus friction), mean over the last advance."""
    return _ice_wrench(sim, ns, sim.sample.contact + sim.sample.friction)


def ice_contact(sim, ns):
    """Normal (contact) part of the ice load."""
    return _ice_wrench(sim, ns, sim.sample.contact)


def ice_friction(sim, ns):
    """Friction part of the ice load."""
    return _ice_wrench(sim, ns, sim.sample.friction)


def thrust(sim, ns):
    """std_msgs/Float64: whole-ship thrust in N the core applied over the last advance."""
    return Float64(data=whole_ship(sim.sample.thrust, sim.scenario.ship.breadth))


def bow_shoulder_x(sim):
    """World x (m) of the bow shoulder, where the electromagnetic ice sensor looks."""
    x, z, angle = sim.ship_pose
    bx, bz = sim.hull.bow_shoulder
    return x + math.cos(angle) * bx - math.sin(angle) * bz


def ice_thickness(sim, ns):
    """std_msgs/Float64: ice thickness in m under the bow shoulder (0 in open water)."""
    return Float64(data=sim.ice_thickness_at(bow_shoulder_x(sim)))


def _cube(ns_name, marker_id, ns, x, z, angle, length, breadth, thickness, colour):
    marker = Marker(header=header(ns), ns=ns_name, id=marker_id, type=Marker.CUBE,
                    action=Marker.ADD, color=colour)
    _world_pose(x, z, angle, marker.pose)
    marker.scale = Vector3(x=length, y=breadth, z=thickness)
    return marker


def floes(sim, ns):
    """MarkerArray in ``odom``: DELETEALL, one CUBE per live floe (id = floe id), plate, hull.

    Floes are length x ship breadth x thickness; the intact plate is drawn
    from its edge to the far end of the crushed seat's window
    (``sim.plate_window`` long, rolled on with a bow that crushes on),
    floating at equilibrium.
    """
    breadth = sim.scenario.ship.breadth
    markers = [Marker(header=header(ns), action=Marker.DELETEALL)]
    markers += [_cube('floes', f.id, ns, f.x, f.z, f.angle, f.length, breadth, f.thickness,
                      FLOE_COLOUR) for f in sim.floes()]
    h = sim.plate_thickness
    length = sim.seat_window_end - sim.plate_edge
    ice = sim.scenario.ice
    top = freeboard(h, ice.density, sim.scenario.water.density, snow_load(ice))
    markers.append(_cube('plate', 0, ns, sim.plate_edge + 0.5 * length, top - 0.5 * h, 0.0,
                         length, breadth, h, PLATE_COLOUR))
    hull = Marker(header=header(ns), ns='hull', id=0, type=Marker.LINE_STRIP,
                  action=Marker.ADD, color=HULL_COLOUR)
    hull.pose.orientation.w = 1.0
    hull.scale.x = HULL_LINE_WIDTH
    outline = sim.hull_outline_world()
    hull.points = [Point(x=float(px), y=0.0, z=float(pz)) for px, pz in outline]
    hull.points.append(hull.points[0])
    markers.append(hull)
    return MarkerArray(markers=markers)


def clock(ns):
    """rosgraph_msgs/Clock at ``ns`` nanoseconds of simulated time."""
    return Clock(clock=stamp(ns))


def diagnostics(ns, values, level=DiagnosticStatus.OK, message='running'):
    """DiagnosticArray with one status of the simulator; ``values`` maps key to value."""
    status = DiagnosticStatus(level=level, name='ramming_sim: simulator', message=message,
                              hardware_id='ramming_sim',
                              values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    return DiagnosticArray(header=header(ns, ''), status=[status])


BUILDERS = {
    CLOCK_TOPIC: lambda sim, ns: clock(ns),
    'odom': odometry,
    'pitch': pitch,
    'ice_force': ice_force,
    'ice_force/contact': ice_contact,
    'ice_force/friction': ice_friction,
    'thrust': thrust,
    'ice_thickness': ice_thickness,
    'floes': floes,
}


def build(name, sim, ns):
    """The message of topic ``name`` for the simulator's current state, stamped ``ns``."""
    return BUILDERS[name](sim, ns)


def build_serialized(name, sim, ns):
    """:func:`build`'s message as the CDR bytes a publisher sends (rclpy's serializer)."""
    return serialize_message(build(name, sim, ns))
