"""The ramming autopilot as a pure state machine: ship samples in, thrust and phase out.

One cycle, as an icebreaker crew rams:

``backing``
    full astern until the bow is ``backing_distance`` behind the reference
    (the previous ram's arrival point; before the first ram the initial ice
    edge, x = 0), then full ahead, still ``backing``, until the sternway is
    off (vx >= 0): the ship is at rest at the start of its run.
``accelerating``
    full ahead through open water or the channel.
``ramming``
    from the first sample with ice contact in the second half of the run-up
    (:func:`starts_ram`): full ahead while the ship slides
    up and stops; the ram ends by :class:`ramming_sim.core.ram.RamEnd`, fed
    from that first contact on with the odom-frame vx and the contact flag of
    every sample, started at that sample's time.
``done``
    after ``rams`` rams (0 = never): thrust 0.

So ram *n* is the stretch from the first contact after the *n*-th switch to
``accelerating`` to its :class:`RamEnd`: the report recomputes the same
stretches from a bag (odom, ice_force and the recorded ``autopilot/phase``).
The arrival point is the furthest bow x of the ram, penetration the
difference of consecutive arrival points, exactly as in the campaign.
"""

from dataclasses import dataclass
import math

from ..params import SimParams

BACKING = 'backing'
ACCELERATING = 'accelerating'
RAMMING = 'ramming'
DONE = 'done'
PHASES = (BACKING, ACCELERATING, RAMMING, DONE)

_SIM_DEFAULTS = SimParams()


@dataclass(frozen=True)
class AutopilotSettings:
    """Orders and thresholds of the autopilot (SI units, thrusts whole ship).

    The ram-end values default to the scenario's (``sim.ram_end_speed``,
    ``sim.ram_end_duration``, ``sim.ram_time_limit``) so that the autopilot
    and the report end rams alike. ``bow_offset`` is the stem at the design
    waterline in base_link (x forward, z up, m), a ship constant.
    """

    ahead_thrust: float = 1.6e6         # N
    astern_thrust: float = 1.2e6        # N, magnitude
    backing_distance: float = 170.0     # m, bow behind the reference point: 5 m/s impact
    rams: int = 3                       # 0 = until stopped
    stop_speed: float = _SIM_DEFAULTS.ram_end_speed       # m/s astern
    stop_duration: float = _SIM_DEFAULTS.ram_end_duration  # s
    ram_time_limit: float = _SIM_DEFAULTS.ram_time_limit   # s
    bow_offset: tuple = (65.736, 0.7)   # m, Shirase II stem waterline relative to the CG


@dataclass(frozen=True)
class RamSummary:
    """One ram as the autopilot measured it (distances from the initial ice edge)."""

    index: int
    rams: int                   # planned rams, 0 = unlimited
    arrival_point: float        # m
    penetration: float | None   # m, None for the first ram
    max_pitch_deg: float        # deg, bow-up positive
    impact_speed: float         # m/s, odom vx at first contact
    start_time: float           # s, simulated time of the first contact
    duration: float             # s, first contact to ram end
    timed_out: bool

    def line(self):
        """The one-line log summary; :meth:`parse` reads it back."""
        of = f'/{self.rams}' if self.rams else ''
        pen = '-' if self.penetration is None else f'{self.penetration:.3f}'
        flag = ' (timed out)' if self.timed_out else ''
        return (f'ram {self.index}{of}: arrival {self.arrival_point:.3f} m, penetration '
                f'{pen} m, max pitch {self.max_pitch_deg:.3f} deg, impact speed '
                f'{self.impact_speed:.3f} m/s, start {self.start_time:.2f} s, duration '
                f'{self.duration:.2f} s{flag}')

    def values(self):
        """(key, text) pairs of every field, units in the keys: :meth:`from_values` reads them.

        Floats in Python's ``repr`` (they read back exactly; numpy floats too),
        the penetration of a first ram '' (it has none), booleans 'true' or 'false'.
        """
        def text(value):
            return repr(float(value))
        pen = '' if self.penetration is None else text(self.penetration)
        return (('index', str(self.index)), ('rams', str(self.rams)),
                ('arrival_point_m', text(self.arrival_point)), ('penetration_m', pen),
                ('max_pitch_deg', text(self.max_pitch_deg)),
                ('impact_speed_m_s', text(self.impact_speed)),
                ('start_time_s', text(self.start_time)), ('duration_s', text(self.duration)),
                ('timed_out', 'true' if self.timed_out else 'false'))

    @classmethod
    def from_values(cls, pairs):
        """The summary of :meth:`values` pairs; ValueError naming a key missing or unreadable."""
        found = dict(pairs)
        try:
            pen = found['penetration_m']
            return cls(index=int(found['index']), rams=int(found['rams']),
                       arrival_point=float(found['arrival_point_m']),
                       penetration=None if pen == '' else float(pen),
                       max_pitch_deg=float(found['max_pitch_deg']),
                       impact_speed=float(found['impact_speed_m_s']),
                       start_time=float(found['start_time_s']),
                       duration=float(found['duration_s']),
                       timed_out={'true': True, 'false': False}[found['timed_out']])
        except KeyError as error:
            raise ValueError(f'a ram summary without {error.args[0]!r} or with an unreadable '
                             'one') from None


class _Ram:
    """The ram in progress: the core's ledger of its quantities and its end rule.

    The autopilot cannot tell the plate from a floe, so every touch is the
    plate's to the ledger: its impact speed is vx at the ram's first sample.
    """

    def __init__(self, settings, sample):
        from ..core.ledger import RamLedger
        from ..core.ram import RamEnd
        self.end = RamEnd(speed=settings.stop_speed, duration=settings.stop_duration,
                          time_limit=settings.ram_time_limit,
                          stuck_duration=_SIM_DEFAULTS.ram_stuck_duration,
                          start_time=sample.time)
        self.ledger = RamLedger(sample.time)

    def update(self, sample, bow):
        self.ledger.update(sample.time, bow, sample.pitch_up, sample.vx, sample.touching, False)
        return self.end.update(sample.time, sample.vx, sample.touching)


def starts_ram(bow, reference, settings):
    """Whether an ice contact with the bow at ``bow`` (m) starts a ram.

    Contacts in the first half of the run-up, more than half the backing
    distance behind the reference point, are floes brushed in the channel the
    earlier rams left (the paper model leaves many), not the ice edge.
    """
    return bow >= reference - 0.5 * settings.backing_distance


class Autopilot:
    """Feed :meth:`update` with ship samples in time order; read ``phase`` and ``thrust``."""

    def __init__(self, settings=AutopilotSettings()):
        self.settings = settings
        self.phase = BACKING
        self.thrust = -settings.astern_thrust     # N, positive ahead
        self.rams_done = 0
        self.reference = 0.0    # m, arrival point the backing distance counts from
        self.previous_arrival = None
        self._ram = None

    @property
    def current_ram(self):
        """Index of the ram being prepared or run (1-based), or of the last one when done."""
        return self.rams_done if self.phase == DONE else self.rams_done + 1

    def update(self, sample):
        """Take one sample; returns the :class:`RamSummary` of a ram that just ended, or None."""
        # imported here: importing the core loads numba, which the node's --help does not need
        from ..core.hull import bow_x
        s = self.settings
        bow = bow_x((sample.x, 0.0, sample.pitch_up), s.bow_offset)
        if self.phase == BACKING:
            if bow <= self.reference - s.backing_distance:
                self.thrust = s.ahead_thrust
            if self.thrust > 0.0 and sample.vx >= 0.0:
                self.phase = ACCELERATING
        if self.phase == ACCELERATING and sample.touching and starts_ram(bow, self.reference, s):
            self.phase = RAMMING
            self._ram = _Ram(s, sample)
        if self.phase == RAMMING and self._ram.update(sample, bow):
            return self._finish(sample)
        return None

    def _finish(self, sample):
        ram, ledger = self._ram, self._ram.ledger
        self._ram = None
        self.rams_done += 1
        summary = RamSummary(
            index=self.rams_done, rams=self.settings.rams, arrival_point=ledger.arrival,
            penetration=(None if self.previous_arrival is None
                         else ledger.arrival - self.previous_arrival),
            max_pitch_deg=math.degrees(ledger.max_pitch), impact_speed=ledger.impact_speed,
            start_time=ram.end.start_time, duration=sample.time - ram.end.start_time,
            timed_out=ram.end.timed_out)
        self.previous_arrival = self.reference = ledger.arrival
        if self.settings.rams and self.rams_done >= self.settings.rams:
            self.phase = DONE
            self.thrust = 0.0
        else:
            self.phase = BACKING
            self.thrust = -self.settings.astern_thrust
        return summary
