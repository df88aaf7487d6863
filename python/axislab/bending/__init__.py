"""The bending cell (Oei 1996, ch. 4.3-5): the strip, the measurement, the arm and the algorithms.

:func:`bend_report` bends parts (``axislab bend``), :func:`moves_report` studies the arm's moves
(``axislab bend --moves``). The pieces: :mod:`~axislab.bending.material` (springback),
:mod:`~axislab.bending.measure` (continuity), :mod:`~axislab.bending.arm` (the arm under the card's
PD filter), :mod:`~axislab.bending.cell`, :mod:`~axislab.bending.algorithms` (eqs 5.3-5.14 and the
learning algorithm, which fits :mod:`~axislab.bending.springback_fit`), :mod:`~axislab.bending.batch`
(Table 5.4), :mod:`~axislab.bending.comparison` (the three algorithms over batches),
:mod:`~axislab.bending.studies` and :mod:`~axislab.bending.scenario`.
"""

from axislab._lazy import lazy_exports

_EXPORTS = {
    "bend_report": "axislab.bending.report", "moves_report": "axislab.bending.report",
    "BendReport": "axislab.bending.report", "MovesReport": "axislab.bending.report",
    "ArmLoop": "axislab.bending.report",
    "BendRun": "axislab.bending.algorithms", "Iteration": "axislab.bending.algorithms",
    "proportional": "axislab.bending.algorithms", "curvature": "axislab.bending.algorithms",
    "learning": "axislab.bending.algorithms", "compare_algorithms": "axislab.bending.comparison",
    "AlgorithmComparison": "axislab.bending.comparison",
    "BatchStatistics": "axislab.bending.batch", "run_batch": "axislab.bending.batch",
    "ArmMove": "axislab.bending.arm", "BenderArm": "axislab.bending.arm",
    "BendingCell": "axislab.bending.cell", "Material": "axislab.bending.material",
    "MATERIALS": "axislab.bending.material", "ContinuityGauge": "axislab.bending.measure",
    "ContinuityReading": "axislab.bending.measure", "SinusoidResponse": "axislab.bending.studies",
    "BendScenario": "axislab.bending.scenario", "default_scenario": "axislab.bending.scenario",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
