"""The ram protocol: when a ram ends, where the bow arrived, and a ramming campaign.

:class:`RamEnd` is the one rule that ends a ram; the campaign, the report
(from a log) and the autopilot (from odometry) all feed it samples of time,
x-velocity of the centre of gravity and whether ice touches the ship.
"""

from dataclasses import dataclass, field
import math

from .simulator import Simulator

#: the campaign and the logs sample the ship every 0.01 s, as the monitoring system does
SAMPLE_PERIOD = 0.01


@dataclass
class RamEnd:
    """A ram ends when, after first contact, vx < -speed has lasted ``duration`` s.

    Or at ``time_limit`` s after its start (then ``timed_out``). Feed it
    samples in time order with :meth:`update`; it returns True once ended.
    """

    speed: float = 0.05
    duration: float = 1.0
    time_limit: float = 120.0
    start_time: float = 0.0
    first_contact: float = math.nan
    astern_since: float = math.nan
    ended: bool = False
    timed_out: bool = False

    @classmethod
    def for_scenario(cls, sim_params, start_time=0.0):
        return cls(speed=sim_params.ram_end_speed, duration=sim_params.ram_end_duration,
                   time_limit=sim_params.ram_time_limit, start_time=start_time)

    def update(self, time, vx, touching):
        """Take one sample; True once the ram has ended."""
        if self.ended:
            return True
        if touching and math.isnan(self.first_contact):
            self.first_contact = time
        if not math.isnan(self.first_contact) and vx < -self.speed:
            if math.isnan(self.astern_since):
                self.astern_since = time
            if time - self.astern_since >= self.duration - 1e-9:
                self.ended = True
        else:
            self.astern_since = math.nan
        if not self.ended and time - self.start_time >= self.time_limit - 1e-9:
            self.ended = self.timed_out = True
        return self.ended


def bow_x(pose, stem):
    """World x of the body-frame point ``stem`` for a pose (x, z, bow-up pitch)."""
    x, _, pitch = pose
    return x + math.cos(pitch) * stem[0] - math.sin(pitch) * stem[1]


@dataclass
class RamResult:
    """One ram of a campaign (distances from the initial ice edge, m)."""

    index: int
    arrival_point: float
    penetration: float | None
    max_pitch_deg: float        # bow-up positive, as the paper reports it
    floes_broken: int
    duration: float             # s
    timed_out: bool
    impact_speed: float         # m/s, speed at first contact


@dataclass
class Campaign:
    """Rams of a campaign and the sampled time history of all of them."""

    rams: list = field(default_factory=list)
    history: list = field(default_factory=list)


HISTORY_FIELDS = ('t', 'x', 'z', 'pitch', 'speed', 'contact_fx', 'contact_fz',
                  'friction_fx', 'friction_fz', 'floes')


def run_ram(sim, thrust, index, previous_arrival, history, recorder=None):
    """One ram from the start state to its end (see :class:`RamEnd`).

    ``recorder``, if given, gets ``ram_started(sim, index)`` and then
    ``sample(sim)`` after every sample: a sink for logs, not a control path.
    """
    sim.clear_floes()
    sim.place_ship_for_ram()
    if recorder is not None:
        recorder.ram_started(sim, index)
    steps = max(int(round(SAMPLE_PERIOD / sim.model.dt)), 1)
    start = sim.time
    end = RamEnd.for_scenario(sim.scenario.sim, start)
    arrival = -math.inf
    max_pitch = -math.inf
    breaks = 0
    impact = math.nan
    while True:
        breaks += len(sim.advance(steps, thrust))
        pose, vel, sample = sim.ship_pose, sim.ship_velocity, sim.sample
        arrival = max(arrival, bow_x(pose, sim.hull.stem_waterline))
        max_pitch = max(max_pitch, pose[2])
        if sample.touching and math.isnan(impact):
            impact = vel[0]
        if recorder is not None:
            recorder.sample(sim)
        history.append((sim.time, pose[0], pose[1], pose[2],
                        math.hypot(vel[0], vel[1]), sample.contact[0], sample.contact[1],
                        sample.friction[0], sample.friction[1], sim.floe_count))
        if end.update(sim.time, vel[0], sample.touching):
            break
    penetration = None if previous_arrival is None else arrival - previous_arrival
    return RamResult(index=index, arrival_point=arrival, penetration=penetration,
                     max_pitch_deg=math.degrees(max_pitch), floes_broken=breaks,
                     duration=sim.time - start, timed_out=end.timed_out, impact_speed=impact)


def run_campaign(scenario, thrust, rams, recorder=None):
    """``rams`` consecutive rams at constant ``thrust`` (N per m of breadth)."""
    sim = Simulator(scenario)
    campaign = Campaign()
    previous = None
    for index in range(1, rams + 1):
        result = run_ram(sim, thrust, index, previous, campaign.history, recorder)
        campaign.rams.append(result)
        previous = result.arrival_point
    return campaign
