"""The clamp's electromagnet (Oei 1996, ch. 6): B-H curves, the pot core, its force, coil and design.

- :func:`magnet_report` runs a magnet scenario (``axislab magnet``);
- :func:`ideal_force` (eq 6.24), :func:`thesis_force` (eqs 6.25-6.37), :func:`circuit_force` (the
  non-linear circuit solved directly), :func:`force_from_permeabilities` (eq 6.37 at given μ) and
  :class:`PotCore` live in :mod:`axislab.magnet.circuit`;
- Tables 6.1-6.3 as printed (:func:`thesis_tables`) and the B-H curve Table 6.1 implies
  (:func:`implied_curve`) in :mod:`axislab.magnet.thesis_tables`;
- B-H curves in :mod:`axislab.magnet.bh`, the coil in :mod:`axislab.magnet.coil`, the design search
  (:func:`search`, a :class:`DesignSearch`) in :mod:`axislab.magnet.design`.

Examples
--------
>>> from axislab.magnet import ideal_force, INCH, LBF
>>> round(ideal_force(1.0, 200, 3.14 * INCH**2, 15.71 * INCH**2, 0.010 * INCH) / LBF, 1)
147.8
"""

from axislab.magnet.bh import BHCurve, load_curves
from axislab.magnet.circuit import (INCH, LBF, PotCore, circuit_force, force_from_permeabilities, ideal_force,
                                    thesis_force)
from axislab.magnet.coil import Coil, continuous_duty
from axislab.magnet.design import DesignSearch, search
from axislab.magnet.report import ForceAtCurrent, MagnetReport, magnet_report
from axislab.magnet.thesis_tables import implied_curve, thesis_tables

__all__ = ["BHCurve", "Coil", "DesignSearch", "ForceAtCurrent", "INCH", "LBF", "MagnetReport", "PotCore",
           "circuit_force", "continuous_duty", "force_from_permeabilities", "ideal_force", "implied_curve",
           "load_curves", "magnet_report", "search", "thesis_force", "thesis_tables"]
