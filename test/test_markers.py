"""The floes MarkerArray of the sim node, built from a simulator (no ROS process)."""

from core_helpers import SOFT_UNBREAKABLE
import pytest
from visualization_msgs.msg import Marker

from ramming_sim.core import Simulator
from ramming_sim.core.ram import campaign_steps
from ramming_sim.params import Scenario
from ramming_sim.ros.messages import floes

WINDOW = 30.0   # m of crushed-seat columns


def _plate(sim):
    (plate,) = [m for m in floes(sim, 0).markers if m.ns == 'plate']
    return plate


def test_the_plate_is_drawn_from_its_edge_to_the_rolled_windows_end():
    sim = Simulator(Scenario().with_values({**SOFT_UNBREAKABLE, 'sim.plate_window': WINDOW}))
    spacing = sim.model.column_spacing
    plate = _plate(sim)
    assert plate.type == Marker.CUBE
    # at the start the window begins at the edge: the plate is drawn over it
    assert plate.pose.position.x - 0.5 * plate.scale.x == pytest.approx(sim.plate_edge)
    assert plate.scale.x == pytest.approx(sim.data.columns.shape[0] * spacing)
    assert plate.scale.x >= WINDOW
    # two rams crush on past the window's length without breaking the plate
    for _ in campaign_steps(sim, 44.3e3, 2):
        pass
    assert sim.floe_count == 0 and sim.bow_x > sim.plate_edge + WINDOW
    plate = _plate(sim)
    assert plate.pose.position.x - 0.5 * plate.scale.x == pytest.approx(sim.plate_edge)
    # the drawn plate reaches past the bow (the window's length from the edge falls
    # short of it), to the end of the rolled window
    far_end = plate.pose.position.x + 0.5 * plate.scale.x
    assert far_end == pytest.approx(sim.seat_window_end)
    assert far_end > sim.bow_x
    assert plate.scale.z == pytest.approx(sim.plate_thickness)
