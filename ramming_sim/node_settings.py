"""The settings of the ``sim`` node that are not physics, as data (no ROS import).

The node declares them beside the physics parameters
(:mod:`ramming_sim.ros.node_params`); the batch commands accept them in a
scenario file and leave them alone (:mod:`ramming_sim.cli.scenario_args`).
"""

from dataclasses import dataclass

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


NODE_SETTINGS = {
    'model': Setting(DEFAULT_MODEL, None, 'model preset (docs/model.md): the modelling choices '
                     'that are not given explicitly; read-only', choices=tuple(PRESETS)),
    'ice.thickness_profile': Setting(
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
