"""Collision response by instantaneous impulses (Eq. 6) with Coulomb friction."""

from .contact import add_ship_load
from .geometry import cross, point_velocity
from .jit import njit
from .model import (
    OUT_FLOE_TOUCHING,
    OUT_TOUCHING,
    PLATE,
    SHIP,
)


@njit(cache=True, inline='always')
def effective_inverse_mass(inv_mass_a, inv_mass_b, inv_inertia_a, inv_inertia_b, ra_x_d,
                           rb_x_d):
    """1/m_a + 1/m_b + (r_a x d)^2 / I_a + (r_b x d)^2 / I_b along a unit direction d, Eq. 6.

    The denominator of Baraff's impulse in 2D; ``ra_x_d`` is the scalar cross
    product of the lever arm of body a with d. Eq. 6 as printed pairs each
    inverse inertia with the other body's lever arm: a typo.
    ``inv_mass_a`` and ``inv_mass_b`` are the inverse masses along d
    (:func:`along`): the ship's differ in x and z by its added masses.
    """
    return inv_mass_a + inv_mass_b + inv_inertia_a * ra_x_d ** 2 + inv_inertia_b * rb_x_d ** 2


@njit(cache=True, inline='always')
def impulse_magnitude(v_rel, restitution, k):
    """j = -(1 + e) v_rel / k, Eq. 6, with k of :func:`effective_inverse_mass` along n."""
    return -(1.0 + restitution) * v_rel / k


@njit(cache=True, inline='always')
def along(inv_mass_x, inv_mass_z, dz):
    """Inverse mass along a unit direction whose z component is ``dz``: dx^2 / m_x + dz^2 / m_z.

    Written so that a body of one mass (a floe) gets that mass exactly.
    """
    return inv_mass_x + (inv_mass_z - inv_mass_x) * dz * dz


@njit(cache=True, inline='always')
def _apply(v, body, jx, jz, rx, rz, inv_mass_x, inv_mass_z, inv_inertia):
    """Add an impulse (jx, jz) at lever arm (rx, rz) to a body (never the plate, which is fixed).

    Callers test for the plate: a branch here, around the use of ``v``,
    would cost the compiled code a reference count of ``v`` per impulse.
    """
    v[body, 0] += jx * inv_mass_x
    v[body, 1] += jz * inv_mass_z
    v[body, 2] += cross(rx, rz, jx, jz) * inv_inertia


@njit(cache=True, inline='always')
def _relative_velocity(v, a, b, rax, raz, rbx, rbz):
    """Velocity of the contact point on body a relative to the one on body b."""
    vx, vz = point_velocity(v, a, rax, raz)
    if b >= 0:
        ux, uz = point_velocity(v, b, rbx, rbz)
        vx -= ux
        vz -= uz
    return vx, vz


@njit(cache=True, inline='always')
def _lever_arms(q, inv_mass, inv_inertia, contacts, k):
    """Bodies, lever arms and the inverse masses (x, z) and inertia of body b of contact ``k``.

    The contact rows are indexed in place throughout this module: a row
    taken out as a view would cost the compiled code a reference count.
    """
    a, b = int(contacts[k, 0]), int(contacts[k, 1])
    px, pz = contacts[k, 2], contacts[k, 3]
    rax, raz = px - q[a, 0], pz - q[a, 1]
    if b == PLATE:
        return a, b, rax, raz, 0.0, 0.0, 0.0, 0.0, 0.0
    return (a, b, rax, raz, px - q[b, 0], pz - q[b, 1], inv_mass[b, 0], inv_mass[b, 1],
            inv_inertia[b])


@njit(cache=True, inline='always')
def _prepare(m, q, v, inv_mass, inv_inertia, contacts, n):
    """Target normal speed of each contact (restitution of the approach, Eq. 6) and its
    effective inverse masses along the normal and the tangent.

    Bodies that overlap beyond the slop separate at up to ``separation_speed``,
    by impulses, so that pushing a floe out of the hull costs the ship momentum.
    The lever arms do not change within a step, so neither do the effective
    masses (:func:`effective_inverse_mass`) that every pass of :func:`_sweeps` divides by.
    """
    for k in range(n):
        a, b, rax, raz, rbx, rbz, inv_mbx, inv_mbz, inv_ib = _lever_arms(
            q, inv_mass, inv_inertia, contacts, k)
        nx, nz = contacts[k, 4], contacts[k, 5]
        vx, vz = _relative_velocity(v, a, b, rax, raz, rbx, rbz)
        v_n = vx * nx + vz * nz
        bias = min(m.position_correction * max(contacts[k, 6] - m.penetration_slop, 0.0) / m.dt,
                   m.separation_speed)
        contacts[k, 7] = contacts[k, 8] = 0.0
        contacts[k, 9] = max(-m.restitution * v_n if v_n < 0.0 else 0.0, bias)
        inv_max, inv_maz = inv_mass[a, 0], inv_mass[a, 1]
        tx, tz = -nz, nx
        contacts[k, 10] = effective_inverse_mass(along(inv_max, inv_maz, nz),
                                                 along(inv_mbx, inv_mbz, nz), inv_inertia[a],
                                                 inv_ib, cross(rax, raz, nx, nz),
                                                 cross(rbx, rbz, nx, nz))
        contacts[k, 11] = effective_inverse_mass(along(inv_max, inv_maz, tz),
                                                 along(inv_mbx, inv_mbz, tz), inv_inertia[a],
                                                 inv_ib, cross(rax, raz, tx, tz),
                                                 cross(rbx, rbz, tx, tz))


@njit(cache=True, inline='always')
def _sweeps(friction, hull_friction, passes, q, v, inv_mass, inv_inertia, contacts, n):
    """``passes`` passes of normal and friction impulses over the contacts (accumulated, clamped).

    Friction is ``hull_friction`` on the ship's contacts, ``friction`` (ice on
    ice) on the others. All passes in one call: each inlined call takes its
    own references to the arrays.
    """
    for _ in range(passes):
        for k in range(n):
            a, b, rax, raz, rbx, rbz, inv_mbx, inv_mbz, inv_ib = _lever_arms(
                q, inv_mass, inv_inertia, contacts, k)
            inv_max, inv_maz = inv_mass[a, 0], inv_mass[a, 1]
            nx, nz = contacts[k, 4], contacts[k, 5]
            vx, vz = _relative_velocity(v, a, b, rax, raz, rbx, rbz)
            j_step = impulse_magnitude(vx * nx + vz * nz - contacts[k, 9], 0.0, contacts[k, 10])
            j_total = max(contacts[k, 7] + j_step, 0.0)
            j = j_total - contacts[k, 7]
            contacts[k, 7] = j_total
            _apply(v, a, j * nx, j * nz, rax, raz, inv_max, inv_maz, inv_inertia[a])
            if b >= 0:
                _apply(v, b, -j * nx, -j * nz, rbx, rbz, inv_mbx, inv_mbz, inv_ib)
            tx, tz = -nz, nx
            vx, vz = _relative_velocity(v, a, b, rax, raz, rbx, rbz)
            limit = (hull_friction if b == SHIP else friction) * contacts[k, 7]
            jt_total = min(max(contacts[k, 8] - (vx * tx + vz * tz) / contacts[k, 11], -limit),
                           limit)
            jt = jt_total - contacts[k, 8]
            contacts[k, 8] = jt_total
            _apply(v, a, jt * tx, jt * tz, rax, raz, inv_max, inv_maz, inv_inertia[a])
            if b >= 0:
                _apply(v, b, -jt * tx, -jt * tz, rbx, rbz, inv_mbx, inv_mbz, inv_ib)


@njit(cache=True, inline='always')
def _record_on_ship(impulse_duration, q, contacts, n, out):
    """Impulses on the ship as peak forces over ``impulse_duration`` (contact and friction)."""
    for k in range(n):
        if int(contacts[k, 1]) != SHIP:
            continue
        rx, rz = contacts[k, 2] - q[SHIP, 0], contacts[k, 3] - q[SHIP, 1]
        f = -1.0 / impulse_duration
        j_n, j_t = contacts[k, 7], contacts[k, 8]
        nx, nz = contacts[k, 4], contacts[k, 5]
        jnx, jnz = f * j_n * nx, f * j_n * nz
        jtx, jtz = -f * j_t * nz, f * j_t * nx
        add_ship_load(out, rx, rz, jnx, jnz, jtx, jtz)
        out[OUT_TOUCHING] = 1.0
        out[OUT_FLOE_TOUCHING] = 1.0


@njit(cache=True, inline='always')
def apply_impulses(m, q, v, inv_mass, inv_inertia, contacts, n, out):
    """Normal impulses (Eq. 6) with Coulomb friction, over the first ``n`` contacts, iterated.

    One pass of sequential impulses cannot stop a floe jammed between the
    hull and the plate: the ship's impulse sees the floe alone. So the
    contacts are swept ``impulse_iterations`` times, accumulating each
    contact's impulse (kept >= 0, friction within f_i times it) towards the
    target normal speed set by :func:`_prepare`. The arrays are those of
    :class:`~ramming_sim.core.model.Data`, passed one by one because the
    compiled step pays a reference count per array for every Data it hands on.
    """
    _prepare(m, q, v, inv_mass, inv_inertia, contacts, n)
    _sweeps(m.friction, m.hull_friction, m.impulse_iterations, q, v, inv_mass, inv_inertia,
            contacts, n)
    _record_on_ship(m.impulse_duration, q, contacts, n, out)


@njit(cache=True)
def resolve_contacts(m, d):
    """:func:`apply_impulses` on the contacts of a :class:`~ramming_sim.core.model.Data`."""
    apply_impulses(m, d.q, d.v, d.inv_mass, d.inv_inertia, d.contacts, d.n_contacts[0], d.out)


@njit(cache=True, inline='always')
def correct_positions(m, q, inv_mass, contacts, n):
    """Push floes out of what they penetrate (not a force: a projection of positions).

    Impulses stop approach but cannot undo an overlap (a floe is born inside
    the crushed seat, buoyancy keeps pressing a submerged floe up). A fixed
    fraction of the depth beyond a small slop is removed per step, shared by
    the inverse masses of two floes; the ship and the plate are not moved,
    and floe-ship overlaps are left to the separation speed of the impulses.
    """
    for k in range(n):
        a, b = int(contacts[k, 0]), int(contacts[k, 1])
        if b == SHIP:
            continue
        excess = contacts[k, 6] - m.penetration_slop
        if excess <= 0.0:
            continue
        shift = m.position_correction * excess
        if b >= 1:
            share_a = inv_mass[a, 0] / (inv_mass[a, 0] + inv_mass[b, 0])
            q[b, 0] -= shift * (1.0 - share_a) * contacts[k, 4]
            q[b, 1] -= shift * (1.0 - share_a) * contacts[k, 5]
            shift *= share_a
        q[a, 0] += shift * contacts[k, 4]
        q[a, 1] += shift * contacts[k, 5]
