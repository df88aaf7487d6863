"""The UBC master/slave contouring controller with its state line (Seethaler 1993)."""

from axislab.contour.axis import ServoAxis
from axislab.contour.limits import CircleLimits, circle_limits, reversal_samples
from axislab.design.ubc_filter import UbcFilter, design_filter

__all__ = ["ServoAxis", "UbcFilter", "design_filter", "CircleLimits", "circle_limits", "reversal_samples"]
