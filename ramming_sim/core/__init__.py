"""The physics core: the 2D ramming model of Sawamura, pure numpy and numba, no ROS.

The kernels Python calls come compiled ahead of time where they can
(:mod:`.native`), and otherwise from numba.
"""

from .ice import bearing_force, breaking_length, characteristic_length, freeboard, snow_load
from .kernel_cache import prepare
from .native import NATIVE
from .simulator import BreakEvent, Floe, NumericalInstabilityError, Sample, Simulator
from .step import run_steps

if NATIVE is None:
    prepare(run_steps)

__all__ = ['BreakEvent', 'Floe', 'NumericalInstabilityError', 'Sample', 'Simulator',
           'bearing_force', 'breaking_length', 'characteristic_length', 'freeboard', 'snow_load']
