"""Oei 1996 chapter 5's unlisted errata (issue 13), each recomputed from the thesis's own numbers."""

import numpy as np
import pytest

from axislab.bending import algorithms
from axislab.bending.cell import BendingCell
from axislab.bending.material import MATERIALS
from axislab.bending.measure import ContinuityGauge

# Table 5.1 as printed: bender reading, protractor reading, error (all 90° bends).
BENDER = np.array([65.526, 64.560, 64.560, 64.845, 65.329, 64.384, 65.043, 65.131, 64.472, 65.153])
PROTRACTOR = np.array([66.00, 65.50, 65.50, 65.92, 66.33, 65.25, 66.00, 66.09, 65.42, 66.00])
ERROR = np.array([0.974, 0.940, 0.940, 1.075, 1.001, 0.866, 0.957, 0.959, 0.948, 0.847])


def test_table_5_1_row_1_bender_reading_is_65_026():
    # Rows 2-10: error = protractor − bender to the last digit. Row 1: 66.00 − 65.526 = 0.474, not
    # the printed 0.974; the caption's mean 0.95° and standard deviation 0.064° are those of the
    # printed error column (0.9507, 0.0639), and with 65.526 they would be 0.901° and 0.163°. The
    # bender read 65.026.
    diff = PROTRACTOR - BENDER
    assert np.allclose(diff[1:], ERROR[1:], atol=5e-4)
    assert diff[0] == pytest.approx(0.474, abs=1e-9) and ERROR[0] - diff[0] == pytest.approx(0.5, abs=1e-9)
    assert ERROR.mean() == pytest.approx(0.95, abs=0.001) and ERROR.std(ddof=1) == pytest.approx(0.064, abs=5e-4)
    assert diff.mean() == pytest.approx(0.901, abs=5e-4) and diff.std(ddof=1) == pytest.approx(0.163, abs=5e-4)
    fixed = BENDER.copy()
    fixed[0] = 65.026
    assert np.allclose(PROTRACTOR - fixed, ERROR, atol=5e-4)


def test_table_5_5_first_time_is_2_31_s():
    # Table 5.5's times are cumulative (Tables 5.2-5.3: the time at each step). As printed, 4.31 s then
    # 4.67 s: a whole bend in 0.36 s. Every bend of Tables 5.2-5.3 took 1.65-2.86 s, their first 2.42 s
    # and 2.12 s. With 2.31 s the bends take 2.36, 2.30 and 2.26 s.
    t52 = np.diff([0, 2.42, 5.00, 7.30, 9.45, 11.53, 13.57, 15.60, 17.47, 19.22, 20.87])
    t53 = np.diff([0, 2.12, 4.39, 7.25, 9.56, 11.92, 14.28])
    lo, hi = min(t52.min(), t53.min()), max(t52.max(), t53.max())
    assert (lo, hi) == pytest.approx((1.65, 2.86), abs=1e-9)
    printed = np.diff([4.31, 4.67, 6.97, 9.23])
    assert printed[0] == pytest.approx(0.36) and printed[0] < lo
    fixed = np.diff([0, 2.31, 4.67, 6.97, 9.23])
    assert np.all((fixed >= lo) & (fixed <= hi))
    # axislab's cell (grippers 0.25 s each, the shaped trapezoid, the continuity scan) gives 2.13-2.26 s
    # a bend for the same sequence (docs/bending.md).
    r = algorithms.curvature(BendingCell(MATERIALS["phosphor-bronze"], seed=0), 45.0)
    per_bend = np.diff([0] + [it.elapsed_s for it in r.iterations])
    assert np.all((per_bend > 2.12) & (per_bend < 2.27)) and len(per_bend) == 4


def test_the_sample_length_does_not_enter_axislab():
    # Section 5.4.2 says 0.5" by 1.5" sheets, section 5.5.2 "the same 0.5" by 1.85" samples". axislab
    # cannot say which: its strip is dimensionless (a yield angle and h, fitted to Table 5.5), and the
    # only length is the part inside the grippers, which eq 5.2 cancels: the reading is the same for a
    # gripped length from 3 mm to all of either sample (38.1 mm, 47.0 mm).
    readings = []
    for length in (3e-3, 6e-3, 1.5 * 25.4e-3, 1.85 * 25.4e-3):
        g = ContinuityGauge(segment_length=length, bias=0.0, scatter=0.0, counts_per_revolution=2**31 - 1)
        readings.append(g.measure(30.0, np.random.default_rng(0)).angle)
    assert np.allclose(readings, 30.0, atol=1e-6)
