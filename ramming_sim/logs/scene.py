"""The scenario record of a bag: every parameter and the hull, so tools rebuild the scene.

Stored as the MCAP metadata record :data:`SCENARIO_RECORD` (string keys and
values): each physics parameter under its dotted name (``ice.thickness``) as
``repr`` of the float, which reads back exactly, and the hull geometry of the
core (body frame, origin at the centre of gravity) as JSON under ``hull.*``.
A run on a thickness profile adds the file it named (:data:`PROFILE`) and
the profile's points as JSON (:data:`PROFILE_POINTS`), so the bag describes
its ice without the file. A campaign bag also has the record :data:`CAMPAIGN_RECORD` with the start
time of every ram, so the report splits rams exactly as the campaign did.
"""

import json

from ..core.hull import build_hull
from ..core.profile import ThicknessProfile
from ..node_settings import PROFILE, PROFILE_POINTS
from ..params import Scenario, names

SCENARIO_RECORD = 'ramming_sim/scenario'
CAMPAIGN_RECORD = 'ramming_sim/campaign'
HULL_KEYS = ('outline', 'stem_waterline', 'bow_shoulder', 'cg_hull')


def scenario_record(scenario, hull=None, profile=None):
    """{key: text} of a :class:`Scenario` and its hull (built if not given).

    ``profile``: (file named, :class:`ThicknessProfile`) of a run on one.
    """
    hull = build_hull(scenario.ship, scenario.water) if hull is None else hull
    record = {name: repr(value) for name, value in scenario.flat().items()}
    record.update({f'hull.{k}': json.dumps(getattr(hull, k).tolist()) for k in HULL_KEYS})
    if profile is not None:
        record.update(profile_record(*profile))
    return record


def profile_record(path, profile):
    """{key: text} of the thickness profile a run used: the file named, and its points."""
    return {PROFILE: path,
            PROFILE_POINTS: json.dumps([[float(x), float(h)]
                                        for x, h in zip(profile.x, profile.h)])}


def profile_from_record(record):
    """(file named, :class:`ThicknessProfile`) of a scenario record, or None without one."""
    if PROFILE_POINTS not in record:
        return None
    points = json.loads(record[PROFILE_POINTS])
    return record.get(PROFILE, ''), ThicknessProfile([p[0] for p in points],
                                                     [p[1] for p in points])


#: a parameter that an older record lacks: {its name: the parameter it was then}
#: (until 2026-12-18 ``ice.friction`` was the ice-ice friction too)
FORMERLY = {'ice.ice_friction': 'ice.friction'}


def scenario_from_record(record):
    """The :class:`Scenario` of a scenario record (unknown keys ignored).

    A record written before a parameter was parted from another
    (:data:`FORMERLY`) gives it the value the run used: the other's.
    """
    values = {n: float(record[n]) for n in names() if n in record}
    for name, former in FORMERLY.items():
        if name not in values and former in values:
            values[name] = values[former]
    return Scenario().with_values(values)


def hull_from_record(record):
    """{'outline': [[x, z], ...], 'stem_waterline': [x, z], ...} of a scenario record."""
    return {k: json.loads(record[f'hull.{k}']) for k in HULL_KEYS if f'hull.{k}' in record}


def campaign_record(thrust, ram_starts):
    """{key: text} of a campaign: thrust (N per m of breadth) and ram start stamps (ns)."""
    return {'thrust_per_m': repr(float(thrust)), 'ram_starts_ns': json.dumps(list(ram_starts))}


def ram_starts_from_record(record):
    """The ram start stamps (ns) of a campaign record."""
    return [int(v) for v in json.loads(record['ram_starts_ns'])]
