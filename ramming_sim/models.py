"""Model presets: the named sets of modelling choices (``--model``, ``model:`` in a file).

A preset fixes the parameters that decide *how* the physics is modelled (the
readings of docs/model.md), not the scenario (ship, ice, water). Parameters
given explicitly (a scenario file, ``--set``, a flag, ``-p``) override it.
The defaults of :mod:`ramming_sim.params` are the ``paper`` preset.
"""

from .params import ParameterError

#: model name -> {dotted parameter name: value}
PRESETS = {
    'paper': {'ship.contact_width': 0.0, 'ice.capacity_rate': 1.5,
              'ship.flank_crushing': 0.0, 'ice.edge_capacity_coefficient': 0.0,
              'ice.plate_flexure': 0.0, 'ice.cusp_coefficient': 0.0,
              'sim.ice_column_spacing': 0.05},
    # beyond the paper (docs/model.md, "The extended model"): the 3D bow's loads, its
    # flared sides crushing the ice beside the stem, the wedge-failure capacity of the
    # straight plate edge with the cusp that law breaks off (Su et al. 2010), and the
    # plate's flexure before failure; every value from the literature or derived, none
    # fitted. Its loads vary smoothly along the bow, so 0.4 m columns give the rams of
    # 0.05 m ones (docs/model.md, "Column spacing") at an eighth of the cost
    'extended': {'ship.contact_width': 1.0, 'ice.capacity_rate': 1.5,
                 'ship.flank_crushing': 1.0, 'ice.edge_capacity_coefficient': 3.1,
                 'ice.plate_flexure': 1.0, 'ice.cusp_coefficient': 0.3,
                 'sim.ice_column_spacing': 0.4},
}
DEFAULT_MODEL = 'paper'


def preset(name):
    """The parameter values of the model ``name``; refuses an unknown name."""
    if name not in PRESETS:
        raise ParameterError(f'model = {name!r}: unknown model (known: {", ".join(PRESETS)})')
    return dict(PRESETS[name])
