"""The physics core: the 2D ramming model of Sawamura, pure numpy and numba, no ROS."""

from .ice import bearing_force, breaking_length, characteristic_length, freeboard, snow_load
from .kernel_cache import announce_compiles, cache_directory, drop_stale_kernels
from .simulator import BreakEvent, Floe, NumericalInstabilityError, Sample, Simulator

# numba loads cached kernels at their first call, not at import: this runs before that
drop_stale_kernels(cache_directory())
announce_compiles()

__all__ = ['BreakEvent', 'Floe', 'NumericalInstabilityError', 'Sample', 'Simulator',
           'bearing_force', 'breaking_length', 'characteristic_length', 'freeboard', 'snow_load']
