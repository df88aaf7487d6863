"""Oei (1996) chapters 6-7, slips checked by recomputing (issue 13; docs/magnet.md, docs/locate.md):
Table 6.1's 741.9 (740.9), Table 6.2's 1137.8 (1136.8), eq 6.5's sign, eq 6.14's middle line and
section 7.1's βRc = 4.7e8 (4.7e7)."""

import math

import pytest
from scipy.integrate import quad

from axislab.magnet.circuit import INCH, PotCore, circuit_force, force_from_flux, ideal_force, mmf
from axislab.magnet.bh import load_curves

MU0 = 4e-7 * math.pi
# Table 6.1 as printed: current [A]: (μ6 [H/m], μ6/μ0, μ4 [H/m], μ4/μ0).
TABLE_6_1 = {0.50: (2.1436e-3, 1705.8, 7.1359e-4, 567.9), 0.75: (1.5270e-3, 1215.1, 7.9896e-4, 635.8),
             1.00: (1.2694e-3, 1010.2, 9.3108e-4, 741.9), 1.25: (1.0879e-3, 865.7, 1.4374e-3, 1143.9),
             1.50: (9.0235e-4, 718.1, 2.5131e-3, 1999.8), 1.75: (7.9592e-4, 633.4, 4.8630e-3, 3869.8),
             2.00: (6.6566e-4, 529.7, 3.6124e-3, 2874.6), 2.25: (5.5550e-4, 442.1, 2.8274e-3, 2250.0),
             2.50: (5.2341e-4, 416.5, 2.3696e-3, 1885.7), 2.75: (4.2032e-4, 334.5, 2.1048e-3, 1674.9),
             3.00: (3.8513e-4, 306.5, 1.8918e-3, 1505.4)}
# Table 6.2 as printed: current [A]: (μ2 = μ5 [H/m], μ2/μ0).
TABLE_6_2 = {0.50: (1.4286e-3, 1137.8), 0.75: (1.1630e-3, 925.5), 1.00: (1.1003e-3, 875.6),
             1.25: (1.2627e-3, 1004.8), 1.50: (1.7077e-3, 1358.9), 1.75: (2.8294e-3, 2251.6),
             2.00: (2.1390e-3, 1702.2), 2.25: (1.6915e-3, 1346.1), 2.50: (1.4465e-3, 1151.1),
             2.75: (1.2626e-3, 1004.7), 3.00: (1.1385e-3, 906.0)}


def _half_unit(mu):
    """Half a unit in the 5th significant digit of a printed permeability [H/m]."""
    return 0.5 * 10 ** (math.floor(math.log10(mu)) - 4)


def _consistent(mu, relative):
    """Whether the printed μ/μ0 is μ/μ0 rounded to 0.1, for some μ that prints as the table's μ."""
    return abs(relative - mu / MU0) <= _half_unit(mu) / MU0 + 0.05 + 1e-9


def test_table_6_1_relative_permeabilities_and_the_one_misprint():
    bad = [(i, k) for i, row in TABLE_6_1.items() for k, (mu, rel) in (("mu6", row[:2]), ("mu4", row[2:]))
           if not _consistent(mu, rel)]
    assert bad == [(1.0, "mu4")]
    # 9.3108e-4 / μ0 = 740.93: the table prints 741.9, one unit too many in the 4th digit.
    assert round(9.3108e-4 / MU0, 1) == 740.9


def test_table_6_2_is_the_mean_of_table_6_1_and_its_one_misprint():
    for i, (mu2, rel) in TABLE_6_2.items():
        mu6, _, mu4, _ = TABLE_6_1[i]
        # μ2 = μ5 = (μ6 + μ4)/2 (section 6.3), up to the rounding of all three.
        assert abs(mu2 - 0.5 * (mu6 + mu4)) <= _half_unit(mu2) + 0.5 * (_half_unit(mu6) + _half_unit(mu4)), i
    bad = [i for i, (mu2, rel) in TABLE_6_2.items() if not _consistent(mu2, rel)]
    assert bad == [0.5]
    # 1.4286e-3 / μ0 = 1136.84: the table prints 1137.8.
    assert round(1.4286e-3 / MU0, 1) == 1136.8


# The thesis's magnet (section 6.2): 200 turns, A1 = π (1 in)², A2 = π ((3 in)² - (2 in)²), 0.010 in.
N, A1, A2, X = 200, math.pi * INCH**2, math.pi * 5 * INCH**2, 0.010 * INCH


def _inductance(x):
    """Eq 6.23: L(x) = μ0 N² A1 / ((1 + A1/A2) x)."""
    return MU0 * N * N * A1 / ((1 + A1 / A2) * x)


def test_eq_6_5_force_is_minus_dw_dx_at_constant_flux_linkage():
    # From eq 6.6, dW = i dλ - f dx, so f = -∂W/∂x at constant λ (eq 6.5 prints f = dW/dx). With
    # W = λ²/(2L) (eq 6.13) and the gap x as the coordinate, f is negative - the pull closes the gap -
    # and its size is eq 6.24, which is what axislab's forces are.
    i, h = 1.0, 1e-9
    lam = _inductance(X) * i
    energy = lambda x: lam * lam / (2 * _inductance(x))                      # noqa: E731
    f = -(energy(X + h) - energy(X - h)) / (2 * h)
    assert f < 0
    assert -f == pytest.approx(ideal_force(i, N, A1, A2, X), rel=1e-6)
    # The printed sign, f = +∂W/∂x, would push the halves apart, against the text ("in the direction that
    # increases the inductance", i.e. towards x = 0).
    assert (energy(X + h) - energy(X - h)) / (2 * h) > 0
    # The co-energy W' = ½ L i² gives the same force at constant current: f = +∂W'/∂x.
    coenergy = lambda x: 0.5 * _inductance(x) * i * i                          # noqa: E731
    assert (coenergy(X + h) - coenergy(X - h)) / (2 * h) == pytest.approx(f, rel=1e-6)


def test_eq_6_5_holds_for_the_non_linear_circuit():
    # W(Φ, x) = ∫ N i dΦ = ∫ mmf(φ, x) dφ at constant flux; -∂W/∂x is then the air gaps' share only,
    # -Φ²/(2 μ0)(1/A1 + 1/A2): axislab's force_from_flux (with 1018 steel; central difference in x).
    core, steel = PotCore(), load_curves()["1018 steel"]
    phi = circuit_force(core, steel, N, 1.5, X).flux
    energy = lambda x: quad(lambda p: mmf(p, core, steel, x), 0, phi, limit=200)[0]   # noqa: E731
    h = 1e-7
    f = -(energy(X + h) - energy(X - h)) / (2 * h)
    assert f < 0 and -f == pytest.approx(force_from_flux(phi, core), rel=1e-5)


def test_eq_6_14_middle_line_needs_l_squared():
    # d/dx (λ²/(2L)) = -λ²/(2L²) dL/dx: the printed middle line, -λ²/(2L) dL/dx, is off by the factor L
    # (0.334 H here), and only the squared form gives the last line, ½ i² dL/dx.
    i, h = 1.0, 1e-9
    L = _inductance(X)
    lam = L * i
    dl = (_inductance(X + h) - _inductance(X - h)) / (2 * h)
    dw = (lam**2 / (2 * _inductance(X + h)) - lam**2 / (2 * _inductance(X - h))) / (2 * h)
    assert dw == pytest.approx(-lam**2 / (2 * L**2) * dl, rel=1e-6)
    assert -dw == pytest.approx(0.5 * i * i * dl, rel=1e-6)
    assert L == pytest.approx(0.334, abs=0.001)
    assert -lam**2 / (2 * L) * dl == pytest.approx(L * dw, rel=1e-6) and abs(L - 1) > 0.5


def test_section_7_1_beta_rc_is_4_7e7():
    # β ≈ 100 and Rc = 470 kΩ: β Rc = 4.7e7 V/A (a transresistance), not the printed 4.7e8. Full scale,
    # 15 V, is then a photocurrent of 15/4.7e7 = 0.32 µA into the base.
    beta, rc = 100, 470e3
    assert beta * rc == pytest.approx(4.7e7)
    assert 15 / (beta * rc) == pytest.approx(0.319e-6, rel=1e-3)
    # axislab uses neither value: the circuit's gain is the fitted 23 V at full exposure (docs/locate.md);
    # the one place that quoted βRc, the optics module's docstring, now says 4.7e7.
    from axislab.locate import Phototransistor, optics

    assert Phototransistor().gain == pytest.approx(23.0)
    assert "β Rc = 4.7e7" in optics.__doc__ and "β Rc = 4.7e8" not in optics.__doc__
