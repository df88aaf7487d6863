"""The optical hole locator of Oei (1996), ``Oei (1996)`` ch. 7: a backlit casing swept past
a fibre-optic probe and a phototransistor, its holes' edges taken where the signal crosses a threshold.

- :mod:`~axislab.locate.geometry`: the casing (Fig 7.5) and the exact overlap of a spot with its holes;
- :mod:`~axislab.locate.optics`: the probe, the phototransistor circuit, :func:`scan` and
  :func:`autorange`;
- :mod:`~axislab.locate.edges`: the thesis's half-range threshold (section 7.2) and the local-swing
  threshold section 7.3 asks for; widths, centres, separations;
- :mod:`~axislab.locate.study`: Table 7.1 and the study of the methods against the lamp's intensity
  (:func:`intensity_study`, an :class:`IntensityStudy`);
- :mod:`~axislab.locate.scenario`: the ``axislab locate`` TOML file;
- :mod:`~axislab.locate.report`: :func:`locate_report`, what ``axislab locate`` runs.

Units are SI inside (metres, volts); :data:`INCH` converts. ``docs/locate.md`` lists every assumption.

Examples
--------
>>> from axislab.locate import Casing, INCH, intensity_study
>>> st = intensity_study(Casing.thesis(), [1.0, 1.4], seed=1)
>>> [round(r.width / INCH, 3) for r in st.rows if r.hole == 0 and r.axis == "x" and r.method == "half_range"]
[0.042, 0.046]
"""

from axislab.locate.edges import (METHODS, Edge, HoleMeasurement, ScanMeasurement, Separation, find_edges,
                                  measure_holes)
from axislab.locate.geometry import INCH, Casing, Hole, disc_rectangle_overlap, gaussian_rectangle_overlap
from axislab.locate.optics import Phototransistor, Scan, Sensor, autorange, samples, scan
from axislab.locate.report import LocateReport, locate_report
from axislab.locate.study import (STUDY_METHODS, TABLE_7_1, TABLE_7_1_INTENSITIES, IntensitySpread, IntensityStudy,
                                  LocatorSetup, ScanLine, StudyRow, StudySeparation, Table71Comparison,
                                  default_lines, intensity_study)

__all__ = [
    "Casing", "Edge", "Hole", "HoleMeasurement", "INCH", "IntensitySpread", "IntensityStudy", "LocateReport",
    "LocatorSetup", "METHODS", "Phototransistor", "STUDY_METHODS", "Scan", "ScanLine", "ScanMeasurement",
    "Sensor", "Separation", "StudyRow", "StudySeparation", "TABLE_7_1", "TABLE_7_1_INTENSITIES",
    "Table71Comparison", "autorange", "default_lines", "disc_rectangle_overlap", "find_edges",
    "gaussian_rectangle_overlap", "intensity_study", "locate_report", "measure_holes", "samples", "scan",
]
