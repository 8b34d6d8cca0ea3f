"""Model presets: the named sets of modelling choices (``--model``, ``model:`` in a file).

A preset fixes the parameters that decide *how* the physics is modelled (the
readings of docs/model.md), not the scenario (ship, ice, water). Parameters
given explicitly (a scenario file, ``--set``, a flag, ``-p``) override it.
The defaults of :mod:`ramming_sim.params` are the ``paper`` preset.
"""

from .params import ParameterError

#: model name -> {dotted parameter name: value}
PRESETS = {
    'paper': {'ship.contact_width': 0.0, 'ice.capacity_rate': 1.5},
}
DEFAULT_MODEL = 'paper'


def preset(name):
    """The parameter values of the model ``name``; refuses an unknown name."""
    if name not in PRESETS:
        raise ParameterError(f'model = {name!r}: unknown model (known: {", ".join(PRESETS)})')
    return dict(PRESETS[name])
