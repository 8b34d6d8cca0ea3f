"""The compiled step: forces, contacts, impulses, integration, failure, births.

:func:`run_steps` runs many steps in one call; breaks come back as rows of
``Data.events`` (the Python :class:`~ramming_sim.core.simulator.Simulator`
turns them into :class:`~ramming_sim.core.simulator.BreakEvent`).
"""

from numba import njit
import numpy as np

from .births import break_plate, retire_far_floes
from .contact import crush_plate, detect_floe_contacts
from .hydro import floe_forces, ship_forces
from .impulse import correct_positions, resolve_contacts
from .model import MAX_EVENTS, OUT_PLATE_VERTICAL, PLATE_BEARING, SHIP

#: :func:`run_steps` stop reasons
DONE, EVENTS_FULL, UNSTABLE = 0, 1, 2
#: |pitch| beyond this leaves the hull model (lower boundary no longer single-valued)
MAX_PITCH = 0.3
#: no body of this model moves faster than this (m/s); a faster one gained energy from
#: nowhere, which only a numerical instability does
MAX_SPEED = 50.0


@njit(cache=True)
def _unstable(d):
    """True when the state is not a physical one: NaN, runaway pitch or runaway speed."""
    q = d.q[SHIP]
    if not (np.isfinite(q[0]) and np.isfinite(q[1]) and abs(q[2]) < MAX_PITCH):
        return True
    for b in range(d.q.shape[0]):
        if d.alive[b] and not (abs(d.v[b, 0]) < MAX_SPEED and abs(d.v[b, 1]) < MAX_SPEED):
            return True
    return False


@njit(cache=True)
def _forces(m, d, thrust, world_hull, forces, corners):
    """Stage 1: every body force, into ``forces`` (B, 3)."""
    forces[:] = 0.0
    fx, fz, mo = ship_forces(m, d.q[SHIP], d.v[SHIP], thrust, world_hull)
    forces[SHIP, 0], forces[SHIP, 1], forces[SHIP, 2] = fx, fz, mo
    for b in range(1, d.q.shape[0]):
        if d.alive[b]:
            fx, fz, mo = floe_forces(m, d.q[b], d.v[b], d.size[b, 0], d.size[b, 1], corners)
            forces[b, 0], forces[b, 1], forces[b, 2] = fx, fz, mo


@njit(cache=True)
def _contacts(m, d, world_hull, hull_box, forces):
    """Stage 2: plate crushing (a force on the ship) and floe circle contacts."""
    d.out[:] = 0.0
    crush_plate(m, d, world_hull)
    for k in range(3):
        forces[SHIP, k] += d.out[k] + d.out[3 + k]
    hull_box[0] = hull_box[2] = np.inf
    hull_box[1] = hull_box[3] = -np.inf
    for i in range(world_hull.shape[0]):
        hull_box[0] = min(hull_box[0], world_hull[i, 0])
        hull_box[1] = max(hull_box[1], world_hull[i, 0])
        hull_box[2] = min(hull_box[2], world_hull[i, 1])
        hull_box[3] = max(hull_box[3], world_hull[i, 1])
    detect_floe_contacts(m, d, world_hull, hull_box)


@njit(cache=True)
def _impulses(m, d, forces):
    """Stage 3: velocities from forces (semi-implicit Euler), then contact impulses."""
    for b in range(d.q.shape[0]):
        if d.alive[b]:
            d.v[b, 0] += m.dt * forces[b, 0] * d.inv_mass[b]
            d.v[b, 1] += m.dt * forces[b, 1] * d.inv_mass[b]
            d.v[b, 2] += m.dt * forces[b, 2] * d.inv_inertia[b]
    resolve_contacts(m, d)


@njit(cache=True)
def _integrate(m, d):
    """Stage 4: positions from the new velocities; floes pushed out of overlaps."""
    for b in range(d.q.shape[0]):
        if d.alive[b]:
            for k in range(3):
                d.q[b, k] += m.dt * d.v[b, k]
    correct_positions(m, d)
    d.time[0] += m.dt


@njit(cache=True)
def _failure(m, d):
    """Stage 5: bending failure when F_z * loaded width exceeds P = 0.518 sigma_f h^2 (Eq. 4)."""
    return d.out[OUT_PLATE_VERTICAL] * m.loaded_width >= d.plate[PLATE_BEARING]


@njit(cache=True)
def step(m, d, thrust, world_hull, hull_box, forces, corners):
    """One time step: the stages in their fixed order, births included.

    Retirements (:func:`~ramming_sim.core.births.retire_far_floes`) run once
    per call of :func:`run_steps`, not per step.
    """
    _forces(m, d, thrust, world_hull, forces, corners)
    _contacts(m, d, world_hull, hull_box, forces)
    _impulses(m, d, forces)
    _integrate(m, d)
    if _failure(m, d):
        break_plate(m, d)


@njit(cache=True)
def run_steps(m, d, thrust, n_steps, mean, bow, peak):
    """Advance up to ``n_steps``; stop early on numerical failure or a full event buffer.

    ``mean`` receives the mean of the step outputs over the steps taken
    (impulses count as peak forces over ``impulse_duration``); ``bow`` is
    the body-frame point whose furthest world x is kept in ``peak[0]``.
    Returns (steps taken, reason).
    """
    world_hull = np.empty_like(m.hull)
    hull_box = np.zeros(4)
    forces = np.zeros((d.q.shape[0], 3))
    corners = np.zeros((4, 2))
    mean[:] = 0.0
    for k in range(n_steps):
        step(m, d, thrust, world_hull, hull_box, forces, corners)
        mean += d.out
        q = d.q[SHIP]
        x_bow = q[0] + np.cos(q[2]) * bow[0] - np.sin(q[2]) * bow[1]
        peak[0] = max(peak[0], x_bow)
        if _unstable(d):
            mean /= k + 1
            return k + 1, UNSTABLE
        if d.n_events[0] == MAX_EVENTS:
            mean /= k + 1
            retire_far_floes(m, d)
            return k + 1, EVENTS_FULL
    mean /= max(n_steps, 1)
    retire_far_floes(m, d)
    return n_steps, DONE
