"""A voyage in-process: the autopilot's ramming cycle driving the physics core in varying ice.

:class:`Voyage` is what ``sim`` + ``autopilot`` do over DDS, without the
messages: every publish period (0.01 s, the node's 100 Hz) the core advances
at the pilot's thrust, and the very :class:`~ramming_sim.control.autopilot.Autopilot`
the ``autopilot`` node runs takes the sample the node would have received
(:func:`~ramming_sim.control.samples.simulator_sample`). The command applies
from the next period on (over DDS it arrives a little later). The autopilot's
default orders, 1.6 MN ahead and 1.2 MN astern, are the node's default thrust
limits, so the node would not clamp them either.

**Ice from ram to ram.** The sea is one continuous plate: the ship, its
channel and the floes in it carry on from one ram to the next (a new
Simulator per ram would put the ship back at the edge and wipe the channel).
When a ram ends, the ice of the next one is drawn (:func:`draw_ice`) and
becomes the plate beyond the next crack (:meth:`Simulator.set_ice`, as the sim
node applies ``ice.*`` parameters): a ram first meets the edge its
predecessor left and breaks into its own ice from its first failure on. The
draw varies what the intact plate carries ahead of the edge (thickness, hence
freeboard; flexural strength, hence the bearing capacity P; Young's modulus,
hence the breaking length). Density, compressive strength, friction,
restitution and drag are constants of the run's model (the floes already
afloat are made of them) and stay as the scenario sets them.
"""

from dataclasses import replace

from ..conventions import per_metre
from ..core import Simulator
from ..core.ram import SAMPLE_PERIOD
from .autopilot import Autopilot, AutopilotSettings
from .samples import simulator_sample

#: ice field -> (low, high) of the uniform draw per ram: thickness over the README's sweep
#: range (3-5 m, the Table 3 bands up to 5 m); sigma_f and E within 20 % of Table 2's
ICE_SPREADS = {
    'thickness': (3.0, 5.0),                # m
    'flexural_strength': (0.4e6, 0.6e6),    # Pa
    'youngs_modulus': (0.24e9, 0.36e9),     # Pa
}


def draw_ice(rng, ice):
    """``ice`` with the fields of :data:`ICE_SPREADS` drawn from ``rng`` (numpy Generator)."""
    return replace(ice, **{name: float(rng.uniform(low, high))
                           for name, (low, high) in ICE_SPREADS.items()})


class Voyage:
    """A ship ramming on under the autopilot, ram after ram (``rams = 0``: until stopped)."""

    def __init__(self, scenario, rng, settings=AutopilotSettings(rams=0)):
        self.rng = rng
        self.ice = scenario.ice
        self.breadth = scenario.ship.breadth
        self.sim = Simulator(replace(scenario, ice=draw_ice(rng, scenario.ice)))
        self.pilot = Autopilot(settings)
        self.steps = max(int(round(SAMPLE_PERIOD / scenario.sim.dt)), 1)
        self.floes_born = 0     # one per bending failure (BreakEvent)

    def sail(self):
        """One publish period; the :class:`RamSummary` of a ram that just ended, or None."""
        breaks = self.sim.advance(self.steps, per_metre(self.pilot.thrust, self.breadth))
        self.floes_born += len(breaks)
        summary = self.pilot.update(simulator_sample(self.sim))
        if summary is not None:
            self.sim.set_ice(draw_ice(self.rng, self.ice))
        return summary

    @property
    def floes_retired(self):
        """Floes born and no longer alive: drifted out of range or evicted for a newer one."""
        return self.floes_born - self.sim.floe_count
