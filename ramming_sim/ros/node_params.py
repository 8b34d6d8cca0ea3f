"""Parameters of the ``sim`` node: declaration with descriptors and validation.

The node's parameters are every physics parameter of
:mod:`ramming_sim.params` (dotted names, doubles) plus the node settings of
:data:`~ramming_sim.node_settings.NODE_SETTINGS`. :func:`validate` checks a full
``{name: value}`` set
and returns the :class:`~ramming_sim.params.Scenario` (raising
:class:`~ramming_sim.params.ParameterError` with a one-line reason);
:func:`declare` declares everything on a node created with
``automatically_declare_parameters_from_overrides=True``, refusing unknown
names and accepting integers where doubles are declared.
"""

import os

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor

from ..models import DEFAULT_MODEL, preset
from ..node_settings import NODE_SETTINGS
from ..params import ParameterError, Scenario, limit_of, names
from ..scenario_file import DEFAULT_FILE, NODE_NAME

#: parameters rclpy declares for every node; left to rclpy
ROS_OWN = ('use_sim_time', 'start_type_description_service')
ROS_OWN_PREFIXES = ('qos_overrides.',)


def default_scenario_file():
    """The scenario file read before the user's ``--params-file`` (checkout or install share)."""
    if os.path.isfile(DEFAULT_FILE):
        return DEFAULT_FILE
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory(NODE_NAME), 'config', 'shirase_ii.yaml')


def limit(name):
    """The :class:`Limit` of any node parameter (None for a boolean setting)."""
    return NODE_SETTINGS[name].limit if name in NODE_SETTINGS else limit_of(name)


def all_names():
    return names() + list(NODE_SETTINGS)


def defaults():
    """Every node parameter's built-in default (before any scenario file)."""
    values = Scenario().flat()
    values.update({k: s.default for k, s in NODE_SETTINGS.items()})
    return values


def descriptor(name):
    """ParameterDescriptor with the unit and range in the description and a float range."""
    lim = limit(name)
    if lim is None:
        setting = NODE_SETTINGS[name]
        if setting.choices:
            return ParameterDescriptor(
                name=name, read_only=True,
                description=f'{setting.description}; one of {", ".join(setting.choices)}')
        return ParameterDescriptor(name=name, description=setting.description)
    return ParameterDescriptor(
        name=name, description=f'{lim.description} [{lim.unit}], range {lim.text()}',
        floating_point_range=[FloatingPointRange(from_value=lim.low, to_value=lim.high,
                                                 step=0.0)])


def is_double(name):
    return limit(name) is not None


def coerce(name, value):
    """An integer given for a double becomes a float; other types are left to :func:`validate`."""
    if is_double(name) and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def validate(values):
    """Check every node parameter in ``values``; return the :class:`Scenario` they make."""
    for name, setting in NODE_SETTINGS.items():
        value = values[name]
        if setting.choices:
            if value not in setting.choices:
                raise ParameterError(f'{name} = {value!r}: expected one of '
                                     f'{", ".join(setting.choices)}')
        elif setting.limit is None:
            if not isinstance(value, bool):
                raise ParameterError(f'{name}: expected true or false, got {value!r}')
        elif isinstance(value, bool) or not isinstance(value, float):
            raise ParameterError(f'{name}: expected a number, got {value!r}')
        elif not setting.limit.admits(value):
            raise ParameterError(
                f'{name} = {value!r} is outside the allowed range {setting.limit.text()} '
                f'{setting.limit.unit} ({setting.limit.description})')
    physics = {k: values[k] for k in names()}
    bad = [k for k, v in physics.items() if isinstance(v, (bool, str)) or v is None]
    if bad:
        raise ParameterError(f'{bad[0]}: expected a number, got {physics[bad[0]]!r}')
    scenario = Scenario().with_values(physics)
    if values['publish_rate'] * scenario.sim.dt > 1.0:
        raise ParameterError(f'publish_rate = {values["publish_rate"]:g} Hz is above the step '
                             f'rate 1/sim.dt = {1.0 / scenario.sim.dt:g} Hz')
    return scenario


def unknown_names(given):
    """Names in ``given`` that are neither node parameters nor rclpy's own."""
    known = set(all_names()) | set(ROS_OWN)
    return sorted(n for n in given if n not in known and not n.startswith(ROS_OWN_PREFIXES))


def declare(node):
    """Declare every node parameter with its descriptor; return ``(values, scenario)``.

    The node must have declared its overrides automatically, so that the
    given names and raw values (from every ``--params-file`` and ``-p``) are
    visible through public API. Raises :class:`ParameterError` for an
    unknown name, a wrong type or a value out of range.
    """
    given = {n: p.value for n, p in node.get_parameters_by_prefix('').items()}
    unknown = unknown_names(given)
    if unknown:
        raise ParameterError(f'{unknown[0]}: unknown parameter of node {NODE_NAME} '
                             f'(see docs/ros_interface.md)')
    values = defaults()
    model = given.get('model', DEFAULT_MODEL)
    values.update(preset(model) if isinstance(model, str) else {})
    values.update({n: coerce(n, v) for n, v in given.items() if n in values})
    scenario = validate(values)
    for name in all_names():
        if name in given:
            node.undeclare_parameter(name)
        node.declare_parameter(name, values[name], descriptor(name), ignore_override=True)
    return values, scenario
