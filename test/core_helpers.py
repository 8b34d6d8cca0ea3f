"""Shared set-ups for the physics-core tests (no ROS)."""

from ramming_sim.core import Simulator
from ramming_sim.core.model import SHIP
from ramming_sim.params import Scenario


def open_water_simulator(**values):
    """A simulator whose ship rests level, far behind the ice edge, with no damping."""
    settings = {'ship.heave_damping_ratio': 0.0, 'ship.pitch_damping_ratio': 0.0}
    settings.update(values)
    sim = Simulator(Scenario().with_values(settings))
    sim.place_ship_for_ram(speed=0.0, gap=500.0)
    return sim


def ship_state(sim):
    """(x, z, angle, vx, vz, angular rate) of the ship."""
    return (*sim.data.q[SHIP], *sim.data.v[SHIP])
