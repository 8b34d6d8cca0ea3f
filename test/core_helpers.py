"""Shared set-ups for the physics-core tests (no ROS)."""

from ramming_sim.core import Simulator
from ramming_sim.core.model import SHIP
from ramming_sim.models import preset
from ramming_sim.params import Scenario

#: a ram of validate's 3.0-3.5 m band that crushes on without breaking the plate: soft
#: ice (sigma_c 0.33 MPa) too strong in bending (sigma_f 5 MPa) to break under the bow
SOFT_UNBREAKABLE = {**preset('extended'), 'ice.thickness': 3.294,
                    'ice.compressive_strength': 0.334e6, 'ice.flexural_strength': 5.0e6,
                    'ice.youngs_modulus': 0.5e9, 'sim.initial_speed': 5.68,
                    'ship.resistance_coefficient': 0.0}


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
