"""Floe circle contacts: the outline tests that skip work never drop a contact.

:func:`~ramming_sim.core.floe_contacts.detect_floe_contacts` tests a floe's circles
against the hull, the plate or another floe only when a test on the outlines
leaves a contact possible. Here every circle of every floe is tested by an
independent numpy version of the paper's circle detection, on floes thrown at
random around the bow, the keel and the ice edge, and the merged contacts
must be the same.
"""

import numpy as np
import pytest

from ramming_sim.core import Simulator
from ramming_sim.core.floe_contacts import (
    HULL_DEPTH_LIMIT,
    detect_floe_contacts,
    floe_contact_buffers,
)
from ramming_sim.core.geometry import to_world
from ramming_sim.core.model import PLATE, PLATE_BOTTOM, PLATE_EDGE, PLATE_TOP, SHIP
from ramming_sim.params import Scenario


def _circles(d, b):
    """World centres of floe ``b``'s circles, (n, 2)."""
    local = d.circles[b, :d.n_circles[b]]
    c, s = np.cos(d.q[b, 2]), np.sin(d.q[b, 2])
    return np.column_stack([d.q[b, 0] + c * local[:, 0] - s * local[:, 1],
                            d.q[b, 1] + s * local[:, 0] + c * local[:, 1]])


def _merged(points, depth, normals):
    """The depth-weighted contact point and normal of the penetrating circles, or None."""
    inside = depth > 0.0
    if not inside.any():
        return None
    w = depth[inside]
    point = (points[inside] * w[:, None]).sum(axis=0) / w.sum()
    normal = (normals[inside] * w[:, None]).sum(axis=0)
    return point, normal / np.hypot(*normal), w.max()


def _against_box(d, a, b, sign):
    """Circles of floe ``a`` inside floe ``b``'s box: points, depths, normals out of b."""
    points = _circles(d, a)
    c, s = np.cos(d.q[b, 2]), np.sin(d.q[b, 2])
    rel = points - d.q[b, :2]
    local = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    gap = np.abs(local) - 0.5 * d.size[b]
    along_x = gap[:, 0] > gap[:, 1]
    dist = np.where(along_x, gap[:, 0], gap[:, 1])
    side = np.where(local >= 0.0, 1.0, -1.0)
    nl = np.column_stack([np.where(along_x, side[:, 0], 0.0), np.where(along_x, 0.0, side[:, 1])])
    normals = np.column_stack([c * nl[:, 0] - s * nl[:, 1], s * nl[:, 0] + c * nl[:, 1]])
    return points, d.circle_radius[a] - dist, sign * normals


def _expected_contacts(sim, world_hull):
    """Every merged contact of every live floe, each circle tested (a, b, point, normal, depth)."""
    m, d = sim.model, sim.data
    x = world_hull[:, 0]
    tangent = np.diff(world_hull, axis=0)
    hull_normals = np.column_stack([tangent[:, 1], -tangent[:, 0]])
    hull_normals /= np.hypot(hull_normals[:, 0], hull_normals[:, 1])[:, None]
    edge, top, bottom = d.plate[PLATE_EDGE], d.plate[PLATE_TOP], d.plate[PLATE_BOTTOM]
    live = [b for b in range(1, d.q.shape[0]) if d.alive[b]]
    found = []
    for a in live:
        r = d.circle_radius[a]
        points = _circles(d, a)
        segment = np.minimum(np.searchsorted(x[1:], points[:, 0], side='left'), len(x) - 2)
        normals = hull_normals[segment]
        dist = np.einsum('ij,ij->i', points - world_hull[segment], normals)
        dist[(points[:, 0] < x[0]) | (points[:, 0] > x[-1])] = 1e9
        depth = np.where(dist > -HULL_DEPTH_LIMIT, r - dist, 0.0)
        found.append((a, SHIP, _merged(points, depth, normals)))
        column = ((points[:, 0] - edge) / m.column_spacing).astype(int)
        inside = (column >= 0) & (column < d.columns.shape[0])
        tops = np.where(inside, d.columns[np.clip(column, 0, d.columns.shape[0] - 1)],
                        top + m.snow_depth)
        faces = np.column_stack([edge - points[:, 0], bottom - points[:, 1],
                                 points[:, 1] - tops])
        nearest = np.where((faces[:, 0] >= faces[:, 1]) & (faces[:, 0] >= faces[:, 2]), 0,
                           np.where(faces[:, 1] >= faces[:, 2], 1, 2))
        plate_normals = np.array([(-1.0, 0.0), (0.0, -1.0), (0.0, 1.0)])[nearest]
        # a column crushed through is open water
        depth = np.where(tops > bottom, r - faces.max(axis=1), 0.0)
        found.append((a, PLATE, _merged(points, depth, plate_normals)))
        for b in (b for b in live if b > a):
            pa, da, na = _against_box(d, a, b, 1.0)
            pb, db, nb = _against_box(d, b, a, -1.0)
            found.append((a, b, _merged(np.vstack([pa, pb]), np.concatenate([da, db]),
                                        np.vstack([na, nb]))))
    return [(a, b, *merged) for a, b, merged in found if merged is not None]


def _scatter_floes(sim, world_hull, rng):
    """Three to five floes at random about the bow, under the keel and at the ice edge."""
    bow, keel = sim.bow_x, world_hull[:, 1].min()
    edge = sim.data.plate[PLATE_EDGE]
    for _ in range(rng.integers(3, 6)):
        place = rng.integers(3)
        x = (edge + rng.uniform(-15.0, 5.0) if place == 0 else
             bow + rng.uniform(-60.0, 0.0) if place == 1 else bow + rng.uniform(-8.0, 8.0))
        z = (rng.uniform(-8.0, 1.0) if place == 0 else
             keel + rng.uniform(-3.0, 1.0) if place == 1 else rng.uniform(-8.0, 2.0))
        sim.add_floe(x, z, rng.uniform(6.0, 30.0), rng.uniform(1.0, 5.0),
                     rng.uniform(-0.6, 0.6))


#: the plates the floes are scattered about: bare and fresh; under 0.5 m of snow; with its
#: first 12 m crushed through (open water over a seat a bow has cut)
PLATES = ('bare', 'snow', 'seat crushed through')


@pytest.mark.parametrize('plate', PLATES)
@pytest.mark.parametrize('seed', range(3))
def test_floe_contacts_are_those_of_testing_every_circle(seed, plate):
    rng = np.random.default_rng(seed)
    snow = {'ice.snow_thickness': 0.5} if plate == 'snow' else {}
    sim = Simulator(Scenario().with_values({'ice.thickness': 4.0, **snow}))
    if plate == 'seat crushed through':
        sim.data.columns[:int(12.0 / sim.model.column_spacing)] = sim.data.plate[PLATE_BOTTOM]
    sim.place_ship_for_ram(speed=0.0, gap=-2.0)
    world_hull = np.empty_like(sim.model.hull)
    to_world(sim.data.q[SHIP], sim.model.hull, world_hull)
    compared = 0
    for _ in range(40):
        sim.data.alive[1:] = False
        _scatter_floes(sim, world_hull, rng)
        sim.data.n_contacts[0] = 0
        turn = np.column_stack([np.cos(sim.data.q[:, 2]), np.sin(sim.data.q[:, 2])])
        detect_floe_contacts(sim.model, sim.data, world_hull, turn,
                             floe_contact_buffers(sim.data.q.shape[0], world_hull.shape[0]))
        got = sim.data.contacts[:sim.data.n_contacts[0]]
        expected = _expected_contacts(sim, world_hull)
        assert len(got) == len(expected)
        for row, (a, b, point, normal, deepest) in zip(got, expected):
            assert (int(row[0]), int(row[1])) == (a, b)
            assert row[2:4] == pytest.approx(point, abs=1e-9)
            assert row[4:6] == pytest.approx(normal, abs=1e-9)
            assert row[6] == pytest.approx(deepest, abs=1e-12)
        compared += len(expected)
    assert compared >= 40, 'the scattered floes should touch something'
