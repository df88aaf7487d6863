"""Controller design: the UBC slave filter (Seethaler ch. 3)."""

from axislab.design.ubc_filter import UbcFilter, design_filter

__all__ = ["UbcFilter", "design_filter"]
