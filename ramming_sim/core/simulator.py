"""The simulator: the compiled step plus floe births and retirements, as events.

:class:`Simulator` owns one :class:`~ramming_sim.core.model.Model` and one
:class:`~ramming_sim.core.model.Data`. :meth:`Simulator.advance` runs the
compiled stages and, when the plate fails, queues the floe birth and the new
edge, then carries on; it returns what happened as events instead of calling
back. Thrust is per metre of breadth (N/m) here, as in the paper.
"""

from dataclasses import dataclass, replace
import math
from typing import NamedTuple

import numpy as np

from .births import retire, spawn_floe
from .compiled import entry_point
from .hull import bow_x
from .ice import crack_distance
from .model import (
    N_OUT,
    OUT_CONTACT_M,
    OUT_CONTACT_WIDTH,
    OUT_CONTACT_X,
    OUT_CRUSH_LENGTH,
    OUT_FLOE_TOUCHING,
    OUT_FRICTION_M,
    OUT_FRICTION_X,
    OUT_PLATE_LOAD,
    OUT_PLATE_TOUCHING,
    OUT_PLATE_VERTICAL,
    OUT_TOUCHING,
    PLATE_BOTTOM,
    PLATE_BREAKING,
    PLATE_DEFLECTION,
    PLATE_EDGE,
    PLATE_THICKNESS,
    PLATE_TOP,
    PLATE_WINDOW_OFFSET,
    SHIP,
    build_model,
    new_data,
    plate_row,
)
from .profile import ThicknessVariation, varied_thickness
from .samples import REC_FLOES, REC_OUT, run_samples
from .seat import window_column
from .step import UNSTABLE, run_steps, unstable_reason

#: the ice parameters an intact plate carries itself (its row: thickness, freeboard, bearing
#: capacity, breaking length; and the along-track variation): :meth:`Simulator.set_ice`
#: applies these to the ice beyond the next crack
PLATE_ICE = ('thickness', 'flexural_strength', 'youngs_modulus', 'edge_capacity_coefficient',
             'thickness_sd', 'thickness_correlation_length', 'thickness_seed')
#: the output columns (x, z, moment) of the contact and the friction load
_CONTACT = slice(OUT_CONTACT_X, OUT_CONTACT_M + 1)
_FRICTION = slice(OUT_FRICTION_X, OUT_FRICTION_M + 1)


class NumericalInstabilityError(RuntimeError):
    """The state left the model's validity (NaN, runaway pitch or speed): results are void."""


@dataclass(frozen=True)
class BreakEvent:
    """Bending failure of the plate (Eq. 4) and the floe it released (Eq. 5)."""

    time: float             # s
    load: float             # N, whole-ship vertical force between the plate and the ship
    capacity: float         # N, the plate edge's capacity for that contact (bearing_capacity)
    contact_width: float    # m, waterline breadth of the bow at the contact
    crack_x: float          # m, new edge
    floe_length: float      # m, breaking length
    floe_id: int


@dataclass(frozen=True)
class Floe:
    """A live floe in the world frame."""

    id: int
    x: float
    z: float
    angle: float    # rad, counter-clockwise in (x, z)
    length: float
    thickness: float
    vx: float
    vz: float


class Sample(NamedTuple):
    """Outputs averaged over the steps of one :meth:`Simulator.advance` call, and its thrust.

    A NamedTuple: one is made per 0.01 s sample, and a frozen dataclass cost
    several times as much to build.
    """

    contact: np.ndarray     # (3,) force x, z (N/m) and pitch moment (N m/m), bow-up positive
    friction: np.ndarray    # (3,)
    plate_vertical: float   # N/m
    plate_load: float       # N, whole-ship vertical force between the plate and the ship
    contact_width: float    # m, waterline breadth of the bow at the plate contact (widest)
    crush_length: float     # m (A_c per m of breadth)
    touching: bool          # ice (plate or floe) touches the ship
    plate_touching: bool
    floe_touching: bool
    thrust: float           # N/m applied (the argument of the call, exactly)


class Simulator:
    """A ship, a plate and its floes, stepped at a fixed dt."""

    def __init__(self, scenario, profile=None, first_floe_id=1):
        """``profile``: a :class:`~ramming_sim.core.profile.ThicknessProfile` of the ice
        along the track, which replaces ``ice.thickness``; else ``ice.thickness_sd`` > 0
        varies the thickness at random about it (:mod:`~ramming_sim.core.profile`).
        ``first_floe_id``: the id of the first floe born (a simulator that replaces
        another goes on from its :attr:`next_floe_id`, so no id is reused)."""
        self.scenario = scenario
        self.model, self.hull = build_model(scenario)
        self.profile = profile
        self._vary(scenario.ice)
        self.data = new_data(scenario, self.model)
        self.data.next_id[0] = first_floe_id
        self._lay_plate()
        self._entries = {}
        self._mean = np.zeros(N_OUT)
        self.sample = self._make_sample(np.zeros(N_OUT), 0.0)
        self.place_ship_for_ram()

    # --- ice along the track ------------------------------------------------------------
    def _vary(self, ice):
        """Take ``ice``'s random variation; the compiled loop stops at breaks if the ice varies."""
        self._ice = ice
        if ice.thickness_sd > 0.0 and self.profile is None:
            self._variation = ThicknessVariation(ice.thickness_sd,
                                                 ice.thickness_correlation_length,
                                                 ice.thickness_seed)
        else:
            self._variation = None
        varies = self.profile is not None or self._variation is not None
        self.model = self.model._replace(stop_at_break=1.0 if varies else 0.0)

    def thickness_at(self, x):
        """Thickness (m) of a plate whose edge is at ``x``: profile, variation or uniform."""
        if self.profile is not None:
            return self.profile.at(x)
        if self._variation is not None:
            return varied_thickness(self._ice.thickness, self._variation, x)
        return self._ice.thickness

    def _ice_at(self, x):
        return replace(self._ice, thickness=self.thickness_at(x))

    def _lay_plate(self):
        """A fresh plate of the local ice at its edge, and the ice beyond its first crack."""
        d = self.data
        edge = float(d.plate[PLATE_EDGE])
        d.plate[:] = plate_row(self._ice_at(edge), self.scenario.water, edge)
        d.columns[:] = d.plate[PLATE_TOP] + self.model.snow_depth
        d.channel[:] = 0.0
        self._lay_next_plate()

    def _lay_next_plate(self):
        """``next_plate``: the ice at the next crack, the static crack distance ahead of the edge

        (the breaking length of Eq. 5, or the cusp at rest: the speed the load
        will have when the plate breaks is not known yet)."""
        d, m = self.data, self.model
        crack = float(d.plate[PLATE_EDGE] + crack_distance.py_func(
            float(d.plate[PLATE_BREAKING]), m.cusp_coefficient, m.cusp_speed_coefficient, 0.0))
        d.next_plate[:] = plate_row(self._ice_at(crack), self.scenario.water, 0.0)

    # --- state set-up -------------------------------------------------------------------
    def place_ship_for_ram(self, speed=None, gap=None):
        """Ship level at design draft, ``gap`` before the current ice edge, at ``speed``.

        The gap is measured from the foremost hull point at the height of the
        ice top (where it first touches a vertical edge) to the edge.
        """
        sim = self.scenario.sim
        speed = sim.initial_speed if speed is None else speed
        gap = sim.start_gap if gap is None else gap
        first_touch = self._hull_x_at_height(self.data.plate[PLATE_TOP])
        self.data.q[SHIP] = (self.data.plate[PLATE_EDGE] - gap - first_touch,
                             self.hull.cg_hull[1], 0.0)
        self.data.v[SHIP] = (speed, 0.0, 0.0)

    def unload_plate(self):
        """The plate as it floats with no load on it: its edge's deflection undone.

        Its top, bottom and crushed columns rise by the deflection (the
        extended model's flexure; a rigid plate has none). A campaign's ram
        starts after the ship's backing run, a minute or more after the last
        load, against the edge's response time of about 1 s.
        """
        plate = self.data.plate
        rise = float(plate[PLATE_DEFLECTION])
        if rise:
            plate[PLATE_TOP] += rise
            plate[PLATE_BOTTOM] += rise
            self.data.columns[:] += rise
            plate[PLATE_DEFLECTION] = 0.0

    def clear_floes(self):
        """Retire every floe (the paper clears the floes of one ram before the next)."""
        for b in range(1, len(self.data.alive)):
            self._call(retire, self.data, b)

    def reset(self):
        """A fresh plate with its edge at x = 0 and the ship at its ram start state.

        Floe ids keep counting, so that a viewer never sees an id reused.
        """
        next_id = self.next_floe_id
        self.data = new_data(self.scenario, self.model)
        self._vary(self.scenario.ice)
        self._lay_plate()
        self.data.next_id[0] = next_id
        self.place_ship_for_ram()

    @property
    def next_floe_id(self):
        """The id the next floe born gets (ids count up and are never reused)."""
        return int(self.data.next_id[0])

    def set_ice(self, ice):
        """The plate's own ice parameters (:data:`PLATE_ICE`) of ``ice``, from the next crack on.

        The other ice parameters (density, crushing strength, frictions,
        restitution, drag, rate effect, cusp, flexure, snow) are constants of
        the model: the floes afloat and the plate being crushed are made of
        them, so they keep the values this simulator was built with.
        """
        self._vary(replace(self.scenario.ice, **{name: getattr(ice, name) for name in PLATE_ICE}))
        self._lay_next_plate()

    def _hull_x_at_height(self, z):
        """Body-frame x of the foremost lower-boundary point at world height ``z``, level ship."""
        z_body = z - self.hull.cg_hull[1]
        best = -np.inf
        lower = self.hull.lower
        for (ax, az), (bx, bz) in zip(lower[:-1], lower[1:]):
            if min(az, bz) <= z_body <= max(az, bz) and az != bz:
                best = max(best, ax + (z_body - az) * (bx - ax) / (bz - az))
        return best

    # --- stepping -----------------------------------------------------------------------
    def _call(self, kernel, *args):
        """``kernel(*args)`` through its compiled entry point, looked up once per simulator
        (:func:`~ramming_sim.core.compiled.entry_point`: a simulator's argument types never
        change)."""
        entry = self._entries.get(kernel)
        if entry is None:
            entry = self._entries[kernel] = entry_point(kernel, args)
        return entry(*args)

    def advance(self, n_steps, thrust):
        """Run ``n_steps`` at ``thrust`` (N per m of breadth); returns the list of events."""
        events = []
        left = int(n_steps)
        thrust = float(thrust)
        total = None            # sums of the outputs over the calls, if more than one
        taken = 0
        while left > 0:
            steps, reason = self._call(run_steps, self.model, self.data, thrust, left, self._mean)
            if steps < left or total is not None:   # a birth or retirement split the run
                total = self._mean * steps if total is None else total + self._mean * steps
            taken += steps
            left -= steps
            events += self._take_events()
            if reason == UNSTABLE:
                d = self.data
                raise NumericalInstabilityError(
                    f'numerical instability at t = {self.time:.4f} s: '
                    f'{unstable_reason(d.q, d.v, d.alive)}; ship x, z, pitch '
                    f'{d.q[SHIP].tolist()}; no results are reported')
        mean = self._mean if total is None else total / max(taken, 1)
        self.sample = self._make_sample(mean, thrust)
        return events

    def advance_samples(self, n_samples, steps, thrust, record):
        """Up to ``n_samples`` samples of ``steps`` steps in one call, each a row of ``record``.

        :func:`~ramming_sim.core.samples.run_samples`: the same states as
        ``n_samples`` calls of :meth:`advance`. Returns (samples recorded,
        break events). Fewer than asked means a sample was cut short (a break
        in ice that varies, a full event buffer, an instability) and the state
        is within it: the caller restores its :meth:`snapshot` and goes on
        with :meth:`advance`. Events are drained and the ice beyond the next
        crack laid as :meth:`advance` does; ``sample`` is the last recorded.
        """
        thrust = float(thrust)
        recorded = self._call(run_samples, self.model, self.data, thrust, int(steps),
                              int(n_samples), self._mean, record)
        events = self._take_events()
        if recorded:
            self.sample = self._make_sample(record[recorded - 1, REC_OUT:REC_FLOES], thrust)
        return recorded, events

    def snapshot(self):
        """A copy of the whole state, for :meth:`restore`."""
        return tuple(array.copy() for array in self.data)

    def restore(self, saved):
        """Back to the state of a :meth:`snapshot` (the arrays keep their identity)."""
        for array, copy in zip(self.data, saved):
            array[...] = copy

    def _take_events(self):
        """The breaks of the last compiled call; after any, the ice beyond the next crack."""
        if not self.data.n_events[0]:
            return []
        events = self._drain_events()
        self._lay_next_plate()
        return events

    def _drain_events(self):
        d = self.data
        rows = d.events[:d.n_events[0]]
        d.n_events[0] = 0
        return [BreakEvent(time=float(t), load=float(f), capacity=float(p),
                           contact_width=float(w), crack_x=float(x), floe_length=float(length),
                           floe_id=int(i))
                for t, f, p, x, length, i, w in rows]

    def _make_sample(self, mean, thrust):
        out = mean.tolist()
        return Sample(mean[_CONTACT].copy(), mean[_FRICTION].copy(), out[OUT_PLATE_VERTICAL],
                      out[OUT_PLATE_LOAD], out[OUT_CONTACT_WIDTH], out[OUT_CRUSH_LENGTH],
                      out[OUT_TOUCHING] > 0.0, out[OUT_PLATE_TOUCHING] > 0.0,
                      out[OUT_FLOE_TOUCHING] > 0.0, thrust)

    # --- floes ------------------------------------------------------------------------
    def add_floe(self, x, z, length, thickness, angle=0.0):
        """A floe at rest at (x, z), rotated by ``angle``; returns its id.

        When every slot is taken the oldest floe is retired first.
        """
        return int(self._call(spawn_floe, self.model, self.data, float(x), float(z),
                              float(length), float(thickness), float(angle)))

    # --- observation --------------------------------------------------------------------
    @property
    def time(self):
        """Simulated time since the last :meth:`reset` (s)."""
        return float(self.data.time[0])

    @property
    def ship_pose(self):
        """(x, z, pitch) of the centre of gravity; pitch in rad, bow-up positive."""
        return tuple(self.data.q[SHIP].tolist())

    @property
    def ship_velocity(self):
        """(vx, vz, pitch rate) in the world frame."""
        return tuple(self.data.v[SHIP].tolist())

    @property
    def bow_x(self):
        """World x of the stem at the design waterline (the 'bow' of the arrival point)."""
        return float(bow_x(self.ship_pose, self.hull.stem_waterline))

    @property
    def plate_edge(self):
        return float(self.data.plate[PLATE_EDGE])

    @property
    def plate_top(self):
        """Height of the intact plate's top above still water (m)."""
        return float(self.data.plate[PLATE_TOP])

    @property
    def plate_bottom(self):
        """Height of the plate's bottom (m, negative: below still water)."""
        return float(self.data.plate[PLATE_BOTTOM])

    @property
    def plate_thickness(self):
        return float(self.data.plate[PLATE_THICKNESS])

    @property
    def seat_window_end(self):
        """World x (m) of the far end of the crushed seat's window of columns.

        The window rolls on with a bow that crushes on without breaking the
        plate (:mod:`~ramming_sim.core.seat`), so it starts ``offset`` columns
        past the edge; the intact plate reaches at least this far.
        """
        d = self.data
        columns = d.plate[PLATE_WINDOW_OFFSET] + d.columns.shape[0]
        return float(d.plate[PLATE_EDGE] + columns * self.model.column_spacing)

    def ice_thickness_at(self, x):
        """Thickness under world x as the EM sensor measures it: snow + ice (m).

        The crushed seat included; 0 in open water and where the bow has
        crushed through (before the seat's window, :mod:`~ramming_sim.core.seat`).
        """
        d = self.data
        edge = d.plate[PLATE_EDGE]
        if x < edge:
            return 0.0
        i = window_column.py_func(x, edge, int(d.plate[PLATE_WINDOW_OFFSET]),
                                  self.model.column_spacing)
        if i < 0:
            return 0.0
        top = d.columns[i] if i < len(d.columns) else d.plate[PLATE_TOP]
        return float(max(top - d.plate[PLATE_BOTTOM], 0.0))

    @property
    def floe_count(self):
        """Number of live floes."""
        return int(np.count_nonzero(self.data.alive[1:]))

    def floes(self):
        """Live floes, oldest first."""
        d = self.data
        alive = np.flatnonzero(d.alive[1:]) + 1
        alive = alive[np.argsort(d.floe_id[alive])]
        return [Floe(int(d.floe_id[b]), *(float(v) for v in d.q[b]), float(d.size[b, 0]),
                     float(d.size[b, 1]), float(d.v[b, 0]), float(d.v[b, 1])) for b in alive]

    def hull_outline_world(self):
        """The hull profile in the world frame, (n, 2)."""
        x, z, pitch = self.ship_pose
        c, s = math.cos(pitch), math.sin(pitch)
        local = self.hull.outline
        return np.column_stack([x + c * local[:, 0] - s * local[:, 1],
                                z + s * local[:, 0] + c * local[:, 1]])
