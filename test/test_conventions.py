"""The conventions at the ROS boundary (ramming_sim/conventions.py): each conversion inverts.

Stamps round-trip exactly, as arrays too; pitch read back from a rotation
about y is the REP 103 (bow-down) pitch, minus the core's bow-up angle;
world and body components convert into each other; the strip's per-metre
forces and the whole ship's differ by the breadth.
"""

import math

import numpy as np
import pytest

from ramming_sim.conventions import (
    core_pitch,
    per_metre,
    pitch_about_y,
    rep103_pitch,
    ros_pitch,
    sec_nanosec,
    seconds,
    stamp_ns,
    to_body,
    whole_ship,
    world_vx,
)

STAMPS = [0, 1, 999_999_999, 1_000_000_000, 1_230_000_000, 2 ** 40 + 7]


def test_stamps_round_trip_exactly_and_arrays_agree_with_floats():
    for ns in STAMPS:
        sec, nanosec = sec_nanosec(ns)
        assert 0 <= nanosec < 1_000_000_000
        assert stamp_ns(sec, nanosec) == ns
    secs = np.array([sec_nanosec(ns)[0] for ns in STAMPS], dtype=np.int32)
    nanos = np.array([sec_nanosec(ns)[1] for ns in STAMPS], dtype=np.uint32)
    together = stamp_ns(secs, nanos)
    assert together.dtype == np.int64 and list(together) == STAMPS
    assert seconds(1_230_000_000) == pytest.approx(1.23, rel=1e-15)


@pytest.mark.parametrize('core_angle', [-0.3, -0.07, 0.0, 0.05, 0.6])
def test_a_bow_up_angle_is_a_negative_rep103_pitch_and_reads_back(core_angle):
    pitch = ros_pitch(core_angle)
    assert pitch == -core_angle and core_pitch(pitch) == core_angle
    qy, qw = math.sin(0.5 * pitch), math.cos(0.5 * pitch)
    assert rep103_pitch(0.0, qy, 0.0, qw) == pytest.approx(pitch, abs=1e-15)
    assert pitch_about_y(qy, qw) == pytest.approx(pitch, abs=1e-15)
    assert pitch_about_y(np.array([qy]), np.array([qw]))[0] == pytest.approx(pitch, abs=1e-15)


def test_body_components_back_to_the_world():
    angle = 0.08
    bx, bz = to_body(3.0, 0.4, angle)
    # bow up: a level velocity has a downward component along the hull's z
    assert to_body(1.0, 0.0, angle)[1] < 0.0
    assert world_vx(bx, bz, angle) == pytest.approx(3.0, abs=1e-14)
    angles = np.array([-0.2, 0.0, angle])
    bxs, bzs = to_body(np.full(3, 3.0), np.full(3, 0.4), angles)
    np.testing.assert_allclose(world_vx(bxs, bzs, angles), 3.0, rtol=0, atol=1e-14)


def test_strip_and_whole_ship_forces_differ_by_the_breadth():
    assert whole_ship(40e3, 28.0) == 1.12e6
    assert per_metre(1.12e6, 28.0) == pytest.approx(40e3, rel=1e-15)
