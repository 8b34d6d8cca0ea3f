"""The physics core: the 2D ramming model of Sawamura, pure numpy and numba, no ROS."""

from .ice import bearing_force, breaking_length, characteristic_length, freeboard
from .simulator import BreakEvent, Floe, NumericalInstabilityError, Sample, Simulator

__all__ = ['BreakEvent', 'Floe', 'NumericalInstabilityError', 'Sample', 'Simulator',
           'bearing_force', 'breaking_length', 'characteristic_length', 'freeboard']
