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

The other nodes (autopilot, telegraph, recorder, replay) describe their
parameters as :class:`~ramming_sim.node_settings.Setting` tables too:
:func:`check_setting` is the one check of a value against its setting (type,
range, finiteness, choices), :func:`declare_settings` declares a table
refusing unknown names, and :class:`CheckedParameters` refuses a bad
``set_parameters`` request with that same one-line reason before rclpy's own
checks (whose reasons do not name the parameter, or not what is allowed).
"""

import os

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)

from ..models import DEFAULT_MODEL, preset
from ..node_settings import NODE_SETTINGS, Setting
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
    return setting_descriptor(name, sim_settings()[name])


def setting_descriptor(name, setting, read_only=False):
    """The ParameterDescriptor of a :class:`Setting`: what is allowed in words, and the range.

    A choice (the sim's ``model``) is always read-only, as a setting that says so.
    """
    lim = setting.limit
    text = setting.description or (lim.description if lim else '')
    read_only = read_only or bool(setting.choices) or setting.read_only
    if lim is None:
        if setting.choices:
            text = f'{text}; one of {", ".join(setting.choices)}'
        return ParameterDescriptor(name=name, read_only=read_only, description=text)
    text = f'{text} [{lim.unit}], range {lim.text()}'
    if _is_integer(setting):
        return ParameterDescriptor(name=name, read_only=read_only, description=text,
                                   integer_range=[IntegerRange(from_value=int(lim.low),
                                                               to_value=int(lim.high), step=1)])
    return ParameterDescriptor(
        name=name, read_only=read_only, description=text,
        floating_point_range=[FloatingPointRange(from_value=lim.low, to_value=lim.high,
                                                 step=0.0)])


def sim_settings():
    """Every parameter of the sim node as a :class:`Setting`: physics, then the node's own."""
    physics = {n: Setting(v, limit_of(n)) for n, v in Scenario().flat().items()}
    return {**physics, **NODE_SETTINGS}


def _is_integer(setting):
    return isinstance(setting.default, int) and not isinstance(setting.default, bool)


def check_setting(name, setting, value):
    """``value`` if it is allowed by ``setting`` (an integer for a double: that float).

    Otherwise :class:`ParameterError`, one line naming ``name`` and what is
    allowed: the type and range, true or false, or the choices.
    """
    default, lim = setting.default, setting.limit
    if setting.choices:
        if value not in setting.choices:
            raise ParameterError(f'{name} = {value!r}: expected one of '
                                 f'{", ".join(setting.choices)}')
        return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ParameterError(f'{name}: expected true or false, got {value!r}')
        return value
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ParameterError(f'{name}: expected a string, got {value!r}')
        return value
    if isinstance(default, (list, tuple)):
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise ParameterError(f'{name}: expected a list of strings, got {value!r}')
        return list(value)
    integer = _is_integer(setting)
    number = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not number:
        raise ParameterError(f'{name}: expected {"an integer" if integer else "a number"} in '
                             f'{lim.text_with_unit()}, got {value!r}')
    return lim.check(value if integer else float(value), name)


def unknown_reason(name, node_name, settings):
    """One line for a parameter name the node does not have, with the names it has."""
    if not settings:
        known = 'it has none'
    elif len(settings) > 20:
        known = 'see docs/ros_interface.md'
    else:
        known = f'its parameters: {", ".join(settings)}'
    return f'{name}: unknown parameter of node {node_name} ({known})'


def declare_settings(node, settings, read_only=False):
    """Declare ``settings`` ({name: Setting}) on ``node``; their ``{name: value}``.

    The node must have been created with
    ``automatically_declare_parameters_from_overrides=True``, so that every
    name given (``--params-file``, ``-p``) is seen. Raises
    :class:`ParameterError` for an unknown name, a wrong type, a value out
    of range or not finite. ``read_only``: the node reads them at start-up only.
    """
    given = {n: p.value for n, p in node.get_parameters_by_prefix('').items()}
    unknown = unknown_names(given, settings)
    if unknown:
        raise ParameterError(unknown_reason(unknown[0], node.get_name(), settings))
    values = {n: check_setting(n, s, given.get(n, s.default)) for n, s in settings.items()}
    for name, setting in settings.items():
        if name in given:
            node.undeclare_parameter(name)
        node.declare_parameter(name, values[name], setting_descriptor(name, setting, read_only),
                               ignore_override=True)
    node.parameter_settings = settings
    return values


class CheckedParameters:
    """Mixin before rclpy's ``Node``: a set_parameters request checked by :func:`check_setting`.

    A request naming an unknown parameter, a wrong type or a value out of
    range is refused with the reason :func:`check_setting` gives (logged as
    ``parameter change refused: ...``); so is a read-only one, saying it is
    read at start-up. The rest goes on to rclpy and the node's callbacks.
    ``parameter_settings`` is set by :func:`declare_settings`.
    """

    parameter_settings = {}

    def parameter_refusal(self, name, value):
        """The one-line reason to refuse ``name = value``, or None."""
        if name in ROS_OWN or name.startswith(ROS_OWN_PREFIXES):
            return None
        settings = self.parameter_settings
        if name not in settings:
            return unknown_reason(name, self.get_name(), settings)
        try:
            check_setting(name, settings[name], value)
        except ParameterError as error:
            return str(error)
        if self.describe_parameter(name).read_only:
            return (f'{name} is read at start-up only (--ros-args -p {name}:=VALUE or a '
                    '--params-file); not changed')
        return None

    def set_parameters_atomically(self, parameter_list):
        for parameter in parameter_list:
            reason = self.parameter_refusal(parameter.name, parameter.value)
            if reason is not None:
                self.get_logger().warning(f'parameter change refused: {reason}')
                return SetParametersResult(successful=False, reason=reason)
        return super().set_parameters_atomically(parameter_list)


def is_double(name):
    return limit(name) is not None


def coerce(name, value):
    """An integer given for a double becomes a float; other types are left to :func:`validate`."""
    if is_double(name) and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def validate(values):
    """Check every node parameter in ``values``; return the :class:`Scenario` they make."""
    values = {n: check_setting(n, s, values[n]) for n, s in sim_settings().items()}
    scenario = Scenario().with_values({k: values[k] for k in names()})
    if values['publish_rate'] * scenario.sim.dt > 1.0:
        raise ParameterError(f'publish_rate = {values["publish_rate"]:g} Hz is above the step '
                             f'rate 1/sim.dt = {1.0 / scenario.sim.dt:g} Hz')
    return scenario


def unknown_names(given, settings=None):
    """Names in ``given`` that are neither parameters (``settings``, else the sim's) nor ROS's."""
    known = set(all_names() if settings is None else settings) | set(ROS_OWN)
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
        raise ParameterError(unknown_reason(unknown[0], NODE_NAME, all_names()))
    values = defaults()
    model = given.get('model', DEFAULT_MODEL)
    values.update(preset(model) if isinstance(model, str) else {})
    values.update({n: coerce(n, v) for n, v in given.items() if n in values})
    scenario = validate(values)
    for name in all_names():
        if name in given:
            node.undeclare_parameter(name)
        node.declare_parameter(name, values[name], descriptor(name), ignore_override=True)
    node.parameter_settings = sim_settings()
    return values, scenario
