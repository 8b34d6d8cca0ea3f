"""Read and write the scenario file in the ROS 2 parameter-file form.

``config/shirase_ii.yaml`` is the single scenario file, read by the ``sim``
node (``--ros-args --params-file``) and by the campaign command alike::

    /**/ramming_sim:
      ros__parameters:
        ice:
          thickness: 4.5

Nested mappings flatten to dotted names exactly as ROS 2 flattens them.
Keys that are ROS-node settings rather than physics (``publish_rate``, ...)
are returned separately so that each reader takes what it knows.
"""

import os

import yaml

from .models import DEFAULT_MODEL, preset
from .params import ParameterError, Scenario, names

NODE_NAME = 'ramming_sim'
DEFAULT_FILE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                            'config', 'shirase_ii.yaml')


def _flatten(mapping, prefix=''):
    flat = {}
    for key, value in mapping.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            flat.update(_flatten(value, f'{name}.'))
        else:
            flat[name] = value
    return flat


def _yaml_problem(error):
    """One line for a YAML error: where (line, column) and what."""
    mark = getattr(error, 'problem_mark', None)
    where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark else ''
    return where + ' '.join(str(getattr(error, 'problem', None) or error).split())


def read_parameters(path):
    """All ``ros__parameters`` of the ``ramming_sim`` node in a file, flattened."""
    section_text = f'a "/**/{NODE_NAME}: ros__parameters:" mapping'
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream) or {}
    except OSError as error:
        raise ParameterError(f'{path}: cannot read the scenario file ({error.strerror}); '
                             f'a scenario file is YAML with {section_text}') from None
    except (yaml.YAMLError, UnicodeDecodeError) as error:
        raise ParameterError(f'{path}: not valid YAML ({_yaml_problem(error)}); the scenario '
                             f'file is {section_text}') from None
    sections = document.items() if isinstance(document, dict) else ()
    for key, section in sections:
        if (str(key).strip('/').split('/')[-1] in (NODE_NAME, '**') and isinstance(section, dict)
                and isinstance(section.get('ros__parameters', {}), dict)):
            try:
                return _flatten(section.get('ros__parameters', {}))
            except RecursionError:
                raise ParameterError(f'{path}: its parameters nest without end (a YAML alias '
                                     'that holds itself)') from None
    raise ParameterError(f'{path}: no "/**/{NODE_NAME}: ros__parameters:" mapping, where a '
                         'scenario file holds its parameters')


def split_parameters(flat):
    """Separate ``{name: value}`` into physics values and the rest."""
    physics = set(names())
    return ({k: v for k, v in flat.items() if k in physics},
            {k: v for k, v in flat.items() if k not in physics})


def load_scenario(path=None, overrides=None, allowed_extra=(), model=None, parameters=None):
    """A :class:`Scenario` from a model preset, a scenario file and dotted overrides.

    The preset is ``model``, else the file's ``model:`` key, else the default
    (:mod:`ramming_sim.models`); the file's values and then ``overrides``
    take precedence over it. Keys that are neither physics parameters, nor
    ``model``, nor in ``allowed_extra`` are refused, naming the key.
    ``parameters``: the file's, already read (:func:`read_parameters` of
    ``path``), so that it is not read again.
    """
    flat = dict(read_parameters(path or DEFAULT_FILE) if parameters is None else parameters)
    file_model = flat.pop('model', None)
    physics, extra = split_parameters(flat)
    unknown = sorted(set(extra) - set(allowed_extra))
    if unknown:
        raise ParameterError(f'{unknown[0]}: unknown parameter in {path or DEFAULT_FILE}')
    values = preset(model or file_model or DEFAULT_MODEL)
    values.update(physics)
    values.update(overrides or {})
    return Scenario().with_values(values)
