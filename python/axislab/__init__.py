"""axislab: the drive and control chain of high-performance machine axes.

The compiled core (:mod:`axislab._core`) runs every time-stepped simulation; this package builds models
from physical quantities, designs controllers, computes metrics and draws plots.
"""

from axislab.exceptions import AxislabError, InputError, ScenarioError

__version__ = "0.1.0"
__all__ = ["AxislabError", "InputError", "ScenarioError", "__version__"]
