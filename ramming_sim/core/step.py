"""The compiled step: forces, contacts, impulses, integration, failure or flexure, births.

Without a failure the plate flexes, and the crushed seat's window of columns
rolls on with the bow (:func:`~ramming_sim.core.seat.roll_window`).

:func:`run_steps` runs many steps in one call; breaks come back as rows of
``Data.events`` (the Python :class:`~ramming_sim.core.simulator.Simulator`
turns them into :class:`~ramming_sim.core.simulator.BreakEvent`).

The stages are inlined into :func:`run_steps` and take the arrays of
:class:`~ramming_sim.core.model.Data` they use rather than ``Data`` itself.
Compiled code increments and decrements the reference count of every array
of a tuple it passes on (atomic operations, some 40 for the 20 arrays of
``Data``); at about ten such calls per step that was half the cost of a step.
``Data`` is handed on only to rare work: floe contacts (when there are floes)
and births.
"""

import numpy as np

from .births import break_plate, retire_far_floes
from .contact import crush_plate
from .floe_contacts import detect_floe_contacts, floe_contact_buffers
from .hydro import floe_forces, ship_forces
from .ice import bearing_capacity, edge_response_time
from .impulse import apply_impulses, correct_positions
from .jit import njit
from .model import (
    MAX_EVENTS,
    OUT_CAPACITY,
    OUT_CONTACT_WIDTH,
    OUT_NORMAL_SPEED,
    OUT_PLATE_LOAD,
    PLATE_BEARING,
    PLATE_BOTTOM,
    PLATE_BREAKING,
    PLATE_DEFLECTION,
    PLATE_SPREAD,
    PLATE_THICKNESS,
    PLATE_TOP,
    SHIP,
)
from .plate_edge import edge_stiffness
from .seat import roll_window

#: :func:`run_steps` stop reasons
DONE, EVENTS_FULL, UNSTABLE, BROKE = 0, 1, 2, 3
#: |pitch| beyond this leaves the hull model (lower boundary no longer single-valued)
MAX_PITCH = 0.3
#: no body of this model moves faster than this (m/s): a faster one gained energy from
#: nowhere (a numerical instability), or is a ship far too light for its thrust
MAX_SPEED = 50.0


#: :func:`limit_crossed`: none, or the one the state crossed first
PHYSICAL, NOT_A_NUMBER, PITCH_LIMIT, SPEED_LIMIT = 0, 1, 2, 3


@njit(cache=True, inline='always')
def limit_crossed(q, v, alive):
    """(limit, body): PHYSICAL, or the first limit of a physical state that the state has
    crossed: the ship's position not a number, a runaway pitch, a body (``body``) at a
    runaway speed."""
    if not (np.isfinite(q[SHIP, 0]) and np.isfinite(q[SHIP, 1]) and np.isfinite(q[SHIP, 2])):
        return NOT_A_NUMBER, SHIP
    if not abs(q[SHIP, 2]) < MAX_PITCH:
        return PITCH_LIMIT, SHIP
    for b in range(q.shape[0]):
        if alive[b] and not (abs(v[b, 0]) < MAX_SPEED and abs(v[b, 1]) < MAX_SPEED):
            return SPEED_LIMIT, b
    return PHYSICAL, SHIP


def unstable_reason(q, v, alive):
    """The limit :func:`limit_crossed` finds, in words (for the error raised): its own
    Python function, so that no numba is needed for it."""
    limit, body = limit_crossed.py_func(q, v, alive)
    if limit == NOT_A_NUMBER:
        return "the ship's position is not a number"
    if limit == PITCH_LIMIT:
        return (f'pitch {np.degrees(q[SHIP, 2]):.1f} deg: beyond '
                f'{np.degrees(MAX_PITCH):.1f} deg the hull model does not hold')
    speed = max(abs(v[body, 0]), abs(v[body, 1]))
    return (f"{'the ship' if body == SHIP else f'floe {body}'} moves at {speed:.1f} m/s (no "
            f'body of this model reaches {MAX_SPEED:g} m/s: energy from nowhere, or a ship '
            'far too light for its thrust)')


@njit(cache=True, inline='always')
def _forces(m, q, v, alive, size, thrust, world_hull, forces, corners, turn):
    """Stage 1: every body force, into ``forces`` (B, 3).

    The cosine and sine of each live floe's angle go into ``turn`` (B, 2) on
    the way: the floe forces and the floe contacts of the step both need them.
    """
    forces[:] = 0.0
    fx, fz, mo = ship_forces(m, q[SHIP], v[SHIP], thrust, world_hull)
    forces[SHIP, 0], forces[SHIP, 1], forces[SHIP, 2] = fx, fz, mo
    for b in range(1, q.shape[0]):
        if alive[b]:
            turn[b, 0], turn[b, 1] = np.cos(q[b, 2]), np.sin(q[b, 2])
            fx, fz, mo = floe_forces(m, q[b], v[b], size[b, 0], size[b, 1], turn[b, 0],
                                     turn[b, 1], corners)
            forces[b, 0], forces[b, 1], forces[b, 2] = fx, fz, mo


@njit(cache=True, inline='always')
def _contacts(m, q, v, plate, columns, channel, out, world_hull, forces):
    """Stage 2: plate crushing, a force on the ship (the floe contacts follow it)."""
    out[:] = 0.0
    crush_plate(m, q, v, plate, columns, channel, world_hull, out)
    for k in range(3):
        forces[SHIP, k] += out[k] + out[3 + k]


@njit(cache=True, inline='always')
def _impulses(m, q, v, alive, inv_mass, inv_inertia, forces, contacts, n_contacts, out):
    """Stage 3: velocities from forces (semi-implicit Euler), then contact impulses."""
    for b in range(q.shape[0]):
        if alive[b]:
            v[b, 0] += m.dt * forces[b, 0] * inv_mass[b, 0]
            v[b, 1] += m.dt * forces[b, 1] * inv_mass[b, 1]
            v[b, 2] += m.dt * forces[b, 2] * inv_inertia[b]
    if n_contacts:
        apply_impulses(m, q, v, inv_mass, inv_inertia, contacts, n_contacts, out)


@njit(cache=True, inline='always')
def _integrate(m, q, v, alive, inv_mass, contacts, n_contacts, time):
    """Stage 4: positions from the new velocities; floes pushed out of overlaps."""
    for b in range(q.shape[0]):
        if alive[b]:
            for k in range(3):
                q[b, k] += m.dt * v[b, k]
    if n_contacts:
        correct_positions(m, q, inv_mass, contacts, n_contacts)
    time[0] += m.dt


@njit(cache=True, inline='always')
def _failure(m, out, plate):
    """Stage 5: bending failure when the plate's load reaches its capacity (Eq. 4, spread).

    The load is the vertical force the ship feels from the plate, whole
    (``OUT_PLATE_LOAD``); the capacity (``OUT_CAPACITY``) is the plate
    edge's (Kashteljan's P = 0.518 sigma_f h^2 spread over the waterline
    breadth at the contact, or the wedge law), times the rate factor:
    :func:`~ramming_sim.core.ice.bearing_capacity`.
    """
    load = out[OUT_PLATE_LOAD]
    if load <= 0.0:
        return False
    out[OUT_CAPACITY] = bearing_capacity(plate[PLATE_BEARING], plate[PLATE_SPREAD],
                                         out[OUT_CONTACT_WIDTH], out[OUT_NORMAL_SPEED],
                                         m.capacity_rate)
    return load >= out[OUT_CAPACITY]


@njit(cache=True, inline='always')
def _flexure(m, out, plate, columns):
    """Stage 5, when the plate holds: its edge deflects under the load (extended model).

    The deflection follows load / stiffness
    (:func:`~ramming_sim.core.plate_edge.edge_stiffness`) as a first-order lag
    with the edge's response time
    (:func:`~ramming_sim.core.ice.edge_response_time`): the plate and the
    water under it have mass, so the edge cannot sink as fast as the load
    rises. The plate's top, bottom and crushed columns move down with it, so
    crushing, floe contacts and births see the deflected plate.
    """
    if m.plate_flexure <= 0.0:
        return
    stiffness = edge_stiffness(plate[PLATE_BREAKING], out[OUT_CONTACT_WIDTH],
                               m.water_density, m.gravity, m.edge_compliance)
    lag = edge_response_time(plate[PLATE_BREAKING], plate[PLATE_THICKNESS], m.ice_density,
                             m.water_density, m.gravity)
    target = max(out[OUT_PLATE_LOAD], 0.0) / stiffness
    change = (target - plate[PLATE_DEFLECTION]) * min(m.dt / lag, 1.0)
    if change == 0.0:
        return
    plate[PLATE_DEFLECTION] += change
    plate[PLATE_TOP] -= change
    plate[PLATE_BOTTOM] -= change
    columns -= change


@njit(cache=True)
def run_steps(m, d, thrust, n_steps, mean):
    """Advance up to ``n_steps``; stop early on numerical failure or a full event buffer.

    Each step runs the stages in their fixed order, births included; with
    ``stop_at_break`` it returns after a break, so that the caller can set
    the ice beyond the next crack (a thickness profile). Retirements
    (:func:`~ramming_sim.core.births.retire_far_floes`) run once per call,
    not per step. ``mean`` receives the mean of the step
    outputs over the steps taken (impulses count as peak forces over
    ``impulse_duration``).
    Returns (steps taken, reason).
    """
    world_hull = np.empty_like(m.hull)
    forces = np.zeros((d.q.shape[0], 3))
    corners = np.zeros((4, 2))
    turn = np.zeros((d.q.shape[0], 2))
    buffers = floe_contact_buffers(d.q.shape[0], m.hull.shape[0])
    mean[:] = 0.0
    for k in range(n_steps):
        _forces(m, d.q, d.v, d.alive, d.size, thrust, world_hull, forces, corners, turn)
        _contacts(m, d.q, d.v, d.plate, d.columns, d.channel, d.out, world_hull, forces)
        d.n_contacts[0] = 0
        if d.alive[1:].any():
            detect_floe_contacts(m, d, world_hull, turn, buffers)
        _impulses(m, d.q, d.v, d.alive, d.inv_mass, d.inv_inertia, forces, d.contacts,
                  d.n_contacts[0], d.out)
        _integrate(m, d.q, d.v, d.alive, d.inv_mass, d.contacts, d.n_contacts[0], d.time)
        broke = _failure(m, d.out, d.plate)
        if broke:
            break_plate(m, d)
        else:
            _flexure(m, d.out, d.plate, d.columns)
            roll_window(m, d.plate, d.columns, d.channel, world_hull[world_hull.shape[0] - 1, 0])
        mean += d.out
        if limit_crossed(d.q, d.v, d.alive)[0] != PHYSICAL:
            mean /= k + 1
            return k + 1, UNSTABLE
        stop_here = broke and m.stop_at_break > 0.0
        if stop_here or d.n_events[0] == MAX_EVENTS:
            mean /= k + 1
            retire_far_floes(m, d)
            return k + 1, BROKE if stop_here else EVENTS_FULL
    mean /= max(n_steps, 1)
    retire_far_floes(m, d)
    return n_steps, DONE
