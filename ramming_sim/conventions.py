"""The conventions at the ROS boundary in one place: signs, frames, stamps, thrust units.

Inside the core: SI units, x ahead from the initial ice edge, z up from still
water, the pitch angle **bow-up positive** (the paper's sign, as its tables
report pitch), every force **per metre of breadth** (the 2D strip).

At the ROS boundary (REP 103/105): frame ``odom`` with x ahead, y to port, z
up; ``base_link`` at the centre of gravity along the hull; pitch is the
rotation about +y, **bow-down positive**, so minus the core's angle; twists
and wrenches are in ``base_link``; forces and thrust are the **whole ship's**
(N: the core's per-metre values times ``ship.breadth``); stamps are
builtin_interfaces/Time, kept as integer nanoseconds in between.

Every function takes floats; those marked so take numpy arrays too (the logs
convert whole topics), with numpy's functions for arrays and ``math``'s for
floats, so that each caller gets the same bits as before this module.
"""

import math

import numpy as np

NS_PER_S = 1_000_000_000


def stamp_ns(sec, nanosec):
    """Integer nanoseconds of a builtin_interfaces/Time; arrays too (int64)."""
    if isinstance(sec, np.ndarray):
        return sec.astype(np.int64) * NS_PER_S + nanosec.astype(np.int64)
    return int(sec) * NS_PER_S + int(nanosec)


def sec_nanosec(ns):
    """(sec, nanosec) of integer nanoseconds, as a builtin_interfaces/Time holds them."""
    return divmod(int(ns), NS_PER_S)


def seconds(ns):
    """Seconds (float) of integer nanoseconds."""
    return ns * 1e-9


def ros_pitch(core_angle):
    """REP 103 pitch, pitch rate or pitch moment (bow-down positive) of the core's bow-up one.

    Arrays too.
    """
    return -core_angle


def core_pitch(ros_angle):
    """The core's bow-up pitch of a REP 103 (bow-down positive) one; arrays too."""
    return -ros_angle


def rep103_pitch(qx, qy, qz, qw):
    """Pitch (rad, REP 103: about +y, bow-down positive) of any unit quaternion."""
    return math.asin(max(-1.0, min(1.0, 2.0 * (qw * qy - qz * qx))))


def pitch_about_y(qy, qw):
    """Angle (rad) of a rotation about +y given by its quaternion's y and w; arrays too.

    The sim's orientations are such rotations (by the REP 103 pitch).
    """
    if isinstance(qy, np.ndarray):
        return 2.0 * np.arctan2(qy, qw)
    return 2.0 * math.atan2(qy, qw)


def _cos_sin(angle):
    if isinstance(angle, np.ndarray):
        return np.cos(angle), np.sin(angle)
    return math.cos(angle), math.sin(angle)


def to_body(x, z, core_angle):
    """World-frame (x, z) components along the hull axes of a ship at the core's angle."""
    c, s = _cos_sin(core_angle)
    return c * x + s * z, -s * x + c * z


def world_vx(body_vx, body_vz, core_angle):
    """Odom-frame x velocity of a ``base_link`` twist of a ship at the core's angle; arrays too."""
    c, s = _cos_sin(core_angle)
    return c * body_vx - s * body_vz


def whole_ship(per_metre, breadth):
    """A force of the 2D strip (N per m of breadth) as the whole ship's (N)."""
    return per_metre * breadth


def per_metre(whole, breadth):
    """The whole ship's force (N) as the 2D strip's (N per m of breadth)."""
    return whole / breadth
