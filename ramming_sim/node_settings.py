"""The nodes' settings that are not physics, as data (no ROS import): one list per node.

The ``sim`` node declares :data:`NODE_SETTINGS` beside the physics
parameters (:mod:`ramming_sim.ros.node_params`); the batch commands accept
them in a scenario file and leave them alone (:mod:`ramming_sim.cli.scenario_args`).
The ``autopilot`` and ``telegraph`` nodes declare :data:`AUTOPILOT_SETTINGS`
and :data:`TELEGRAPH_SETTINGS`, read at start-up; their executables list
them in ``--help`` without ROS. Every range is a :class:`~ramming_sim.params.Limit`,
turned into a ROS descriptor in one place
(:func:`ramming_sim.ros.node_params.setting_descriptor`).
"""

from dataclasses import dataclass

from .control.autopilot import AutopilotSettings
from .control.telegraph import DEFAULT_THRUST, ORDERS
from .models import DEFAULT_MODEL, PRESETS
from .params import Limit


@dataclass(frozen=True)
class Setting:
    """A node setting that is not physics: default, and limit (None for a boolean or a choice)."""

    default: object
    limit: Limit | None
    description: str = ''
    choices: tuple = ()
    read_only: bool = False     # read at start-up only


#: the sim's parameter naming a thickness profile file, and the read-only parameter it
#: declares with the points read (x0, h0, x1, h1, ...); the same keys in a bag's record
PROFILE, PROFILE_POINTS = 'ice.thickness_profile', 'ice.thickness_profile_points'

NODE_SETTINGS = {
    'model': Setting(DEFAULT_MODEL, None, 'model preset (docs/model.md): the modelling choices '
                     'that are not given explicitly; read-only', choices=tuple(PRESETS)),
    PROFILE: Setting(
        '', None, 'CSV of the ice along the track: "x [m],ice thickness [m]" from the initial '
        'edge, or a monitoring CSV whose EM column is read (docs/model.md, "Ice along the '
        'track"); "" = none (ice.thickness, varied by ice.thickness_sd); read-only',
        read_only=True),
    'publish_rate': Setting(100.0, Limit(0.0, 2000.0, 'Hz',
                                         'rate of odom, pitch, ice_force, thrust and /clock '
                                         'per simulated second')),
    'publish_clock': Setting(True, None, 'publish /clock (the node is the clock source)'),
    'sim.real_time_factor': Setting(1.0, Limit(0.0, 1000.0, '1',
                                               'simulated seconds per wall second; 0 = as '
                                               'fast as possible', low_open=False)),
    'thrust_limit_ahead': Setting(1.6e6, Limit(0.0, 1.0e8, 'N',
                                               'largest thrust ahead, whole ship; commands '
                                               'above are clamped', low_open=False)),
    'thrust_limit_astern': Setting(1.2e6, Limit(0.0, 1.0e8, 'N',
                                                'largest thrust astern (a positive number), '
                                                'whole ship', low_open=False)),
    'thrust_cmd_timeout': Setting(0.0, Limit(0.0, 3600.0, 's',
                                             'simulated seconds without a thrust_cmd after '
                                             'which the thrust drops to zero, with a '
                                             'warning; 0 = the last order holds, as an '
                                             'engine telegraph', low_open=False)),
}


AUTOPILOT_NAME, TELEGRAPH_NAME = 'autopilot', 'telegraph'
RECORDER_NAME, REPLAY_NAME = 'recorder', 'replay'


def _closed(default, description, unit, low, high):
    return Setting(default, Limit(low, high, unit, description, low_open=False))


_PILOT = AutopilotSettings()
#: the autopilot's parameters (doubles unless the default is an int; docs/operation.md)
AUTOPILOT_SETTINGS = {
    'ahead_thrust': _closed(_PILOT.ahead_thrust, 'thrust ordered ahead, whole ship', 'N',
                            0.0, 1.0e8),
    'astern_thrust': _closed(_PILOT.astern_thrust, 'thrust ordered astern (a positive '
                             'number), whole ship', 'N', 0.0, 1.0e8),
    'backing_distance': _closed(_PILOT.backing_distance, 'distance of the bow behind the last '
                                'arrival point (initially the ice edge) at which backing '
                                'stops', 'm', 0.0, 5000.0),
    'rams': _closed(_PILOT.rams, 'rams to run, 0 = until stopped', '1', 0, 100000),
    'stop_speed': _closed(_PILOT.stop_speed, 'a ram ends when the ship moves astern faster '
                          'than this for stop_duration (sim.ram_end_speed)', 'm/s', 0.0, 5.0),
    'stop_duration': _closed(_PILOT.stop_duration, 'see stop_speed (sim.ram_end_duration)',
                             's', 0.0, 60.0),
    'ram_time_limit': _closed(_PILOT.ram_time_limit, 'a ram longer than this after first '
                              'contact ends timed out (sim.ram_time_limit)', 's', 0.0, 3600.0),
    'bow_offset_x': _closed(_PILOT.bow_offset[0], 'stem at the design waterline, x in '
                            'base_link', 'm', -500.0, 500.0),
    'bow_offset_z': _closed(_PILOT.bow_offset[1], 'stem at the design waterline, z in '
                            'base_link', 'm', -100.0, 100.0),
    'odom_timeout': _closed(2.0, 'steady-clock silence of odom after which the node stops the '
                            'ship and exits', 's', 0.1, 3600.0),
    'command_timeout': _closed(1.0, 'steady-clock silence of odom after which no thrust_cmd '
                               'is published until odom comes back', 's', 0.05, 3600.0),
    'command_period': _closed(0.5, 'wall period at which the held thrust command is repeated',
                              's', 0.01, 60.0),
    'progress_period': _closed(2.0, 'wall period of the progress log line', 's', 0.1, 3600.0),
}

#: N, the magnitude a telegraph order may map to
TELEGRAPH_THRUST_RANGE = 1.0e8
#: the telegraph's parameters: its table, an order each (N, ahead positive), and its period
TELEGRAPH_SETTINGS = {
    **{order: _closed(DEFAULT_THRUST[order], f'thrust_cmd for "{order.replace("_", " ")}", '
                      'whole ship, ahead positive', 'N', -TELEGRAPH_THRUST_RANGE,
                      TELEGRAPH_THRUST_RANGE) for order in ORDERS},
    'command_period': _closed(0.5, 'wall period at which the order in force is repeated', 's',
                              0.01, 60.0),
}
