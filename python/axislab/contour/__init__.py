"""The UBC master/slave contouring controller with its state line (Seethaler 1993).

:func:`contour_report` runs a scenario (``axislab contour``); :func:`compare_report` a comparison
(``axislab compare``); :func:`sweep_report` a scenario's ``[sweep]`` (``axislab sweep``). The model objects are in :mod:`~axislab.contour.machine`,
:mod:`~axislab.contour.axis` and :mod:`~axislab.contour.paths`.
"""

from axislab._lazy import lazy_exports

_EXPORTS = {
    "ServoAxis": "axislab.contour.axis",
    "UbcFilter": "axislab.design.ubc_filter", "design_filter": "axislab.design.ubc_filter",
    "CircleLimits": "axislab.contour.limits", "circle_limits": "axislab.contour.limits",
    "reversal_samples": "axislab.contour.limits",
    "contour_report": "axislab.contour.report", "ContourReport": "axislab.contour.report",
    "compare_report": "axislab.contour.compare",
    "sweep_report": "axislab.contour.sweep",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
