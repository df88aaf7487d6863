"""Plant models: Oei's DC servo and compliant arm (Oei 1996, eqs 2.1-2.24, section 2.3) and
Pasch's velocity servo (Pasch 1984, ch. 4)."""

import dataclasses
import math

import control
import numpy as np
import pytest

from axislab.design.plants import (
    CompliantArm,
    DcServo,
    RigidServo,
    VelocityServo,
    oei_bender_plant,
    oei_tachometer_fit,
    section_2_3_cases,
)
from axislab.exceptions import InputError

# An example arm: light motor, heavy load, stiff coupling, a weak spring to ground (the docs use it too).
ARM = dict(motor_inertia=5e-4, motor_damping=2e-3, load_inertia=2e-2, load_damping=1e-2,
           coupling_stiffness=33.0, load_stiffness=1e-3)


@pytest.fixture
def arm():
    return CompliantArm(**ARM, amplifier_gain=1.5, motor_constant=0.3, tachometer_gain=0.05)


def freq_resp(sys, w):
    return np.array([complex(sys(1j * x)) for x in w])


W = np.array([0.01, 0.3, 3.0, 40.0, 255.0, 1e3, 1e4])


def test_dc_servo_eq_2_2():
    J, b = 2e-4, 1e-3
    s = DcServo(J, b)
    # eq 2.2: Θ/T = 1/(s(Js + b)), poles at s = 0 and -b/J: roots of J s² + b s (np.roots drops the zero
    # constant exactly), a few ulps.
    assert np.sort(s.poles()).tolist() == pytest.approx([-b / J, 0.0], rel=1e-14, abs=0)
    assert s.tf().den[0][0].tolist() == [J, b, 0.0]
    # The state space at jω: a 2×2 solve whose condition number is at most (b/J)/ω = 500 at 0.01 rad/s, so
    # ~1e-13 (measured 3e-16).
    np.testing.assert_allclose(freq_resp(s.ss(), W), 1 / (1j * W * (J * 1j * W + b)), rtol=1e-12)


@pytest.mark.parametrize("J,b,k", [(1.0, 3.0, 2.0), (0.5, 0.1, 20.0), (2.0, 0.0, 8.0), (1e-3, 0.2, 0.0)])
def test_rigid_servo_poles_eq_2_10(J, b, k):
    # eq 2.10 and the text below it: s = (-b_T ± √(b_T² - 4 J_T k_t))/(2 J_T). The quadratic formula against
    # the companion matrix's eigenvalues: neither case cancels (b² - 4Jk is far from 0), a few ulps of |s|
    # (measured 9e-16); atol for the root at 0 when k_t = 0.
    r = np.sqrt(complex(b * b - 4 * J * k))
    expected = np.sort_complex(np.array([(-b + r) / (2 * J), (-b - r) / (2 * J)]))
    got = np.sort_complex(RigidServo(J, b, k).poles().astype(complex))
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    # A 2×2 solve at jω, condition number at most |pole|/ω = 2e4 (k_t = 0, 0.01 rad/s): ≤ 5e-12.
    np.testing.assert_allclose(freq_resp(RigidServo(J, b, k).ss(), W), 1 / (J * (1j * W) ** 2 + b * 1j * W + k),
                               rtol=1e-11)


def test_rigid_servo_without_stiffness_is_the_dc_servo():
    # k_t = 0: eq 2.10 reduces to eq 2.2, with the free integrator.
    r, d = RigidServo(2e-4, 1e-3), DcServo(2e-4, 1e-3)
    assert 0.0 in r.poles().tolist()
    # The same coefficients [J, b, 0] evaluated the same way: equal to the bit.
    np.testing.assert_array_equal(freq_resp(r.tf(), W), freq_resp(d.tf(), W))


def test_characteristic_polynomial_eq_2_11_is_the_expanded_eq_2_8(arm):
    # eq 2.11 coded term by term, against (J_m s² + b_m s + k_c)(J_l s² + b_l s + k_c + k_t) - k_c².
    a = ARM
    kc = a["coupling_stiffness"]
    prod = np.polymul([a["motor_inertia"], a["motor_damping"], kc],
                      [a["load_inertia"], a["load_damping"], kc + a["load_stiffness"]])
    prod[-1] -= kc * kc      # k_c(k_c + k_t) - k_c² cancels to k_c k_t: a few digits are lost here
    # 1089.033 - 1089 = 0.033 carries the rounding of 1089.033 (~5e-13): 1.5e-11 relative; the other
    # coefficients a few ulps. rtol 1e-10.
    np.testing.assert_allclose(arm.characteristic_polynomial(), prod, rtol=1e-10)


def test_compliant_arm_tf_equals_the_state_space_model(arm):
    # Independent path: the 4-state model of eqs 2.3 and 2.6 converted by python-control.
    # ss2tf forms the numerator as a difference of two characteristic polynomials of the 4-state model (entries
    # up to 6.6e4), which loses digits by the ratio of their size to the numerator's: measured 3e-12; rtol 1e-8.
    from_ss = control.ss2tf(arm.ss())
    np.testing.assert_allclose(freq_resp(from_ss, W), freq_resp(arm.tf(), W), rtol=1e-8)
    # Eigenvalues of A against the roots of eq 2.11: distinct, the slowest (-0.10, -0.48) 5x apart, so both
    # well conditioned (measured 3e-14 relative): rtol 1e-11.
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(arm.ss().A)), np.sort_complex(arm.poles()),
                               rtol=1e-11)


def test_compliant_arm_transfer_functions_eqs_2_5_to_2_17(arm):
    AM, tau = 1.5 * 0.3, 0.05
    s = 1j * W
    Hm = freq_resp(arm.torque_to_motor(), W)
    # eq 2.5: H_Θ = k_c/(J_l s² + b_l s + k_c + k_t); Θ_l/T = H_m H_Θ.
    Htheta = ARM["coupling_stiffness"] / (ARM["load_inertia"] * s ** 2 + ARM["load_damping"] * s
                                          + ARM["coupling_stiffness"] + ARM["load_stiffness"])
    # The same polynomials, scaled or multiplied: a few ulps of each evaluation (measured 2e-15), rtol 1e-12.
    np.testing.assert_allclose(freq_resp(arm.torque_to_load(), W), Hm * Htheta, rtol=1e-12)
    np.testing.assert_allclose(freq_resp(arm.tf(), W), AM * Hm, rtol=1e-12)               # eq 2.15
    np.testing.assert_allclose(freq_resp(arm.velocity_tf(), W), AM * s * Hm, rtol=1e-12)  # eq 2.16
    np.testing.assert_allclose(freq_resp(arm.tachometer_tf(), W), tau * 0.3 * s * Hm, rtol=1e-12)  # eq 2.17
    # The load-angle output of the state-space model is A M H_m H_Θ.
    load = arm.ss(load_angle=True)
    got = np.array([complex(np.asarray(load(1j * x))[1, 0]) for x in W])
    # A 4×4 solve at jω, condition number up to ~1e4 near the 260 rad/s pair and 0.01 rad/s: measured 3e-12.
    np.testing.assert_allclose(got, AM * Hm * Htheta, rtol=1e-9)


def test_compliant_arm_zeros_eq_2_14(arm):
    Jl, bl, k = ARM["load_inertia"], ARM["load_damping"], ARM["coupling_stiffness"] + ARM["load_stiffness"]
    r = np.sqrt(complex(bl * bl - 4 * Jl * k))
    # The quadratic formula against np.roots of the same quadratic: a complex pair far from a double root.
    np.testing.assert_allclose(np.sort_complex(arm.zeros()), np.sort_complex([(-bl - r) / (2 * Jl),
                                                                              (-bl + r) / (2 * Jl)]), rtol=1e-12)


def test_section_2_3_case_1_eq_2_12(arm):
    c1 = section_2_3_cases(arm)[0]
    Jm, Jl, kc = ARM["motor_inertia"], ARM["load_inertia"], ARM["coupling_stiffness"]
    wr = math.sqrt(kc * (Jm + Jl) / (Jm * Jl))          # eq 2.12: s = ±j √(k_c (J_m + J_l)/(J_m J_l))
    p = np.sort_complex(c1.poles.astype(complex))
    # s²(J_m J_l s² + k_c (J_m + J_l)): np.roots takes the two trailing zero coefficients as exact roots at 0;
    # the other two are ±j wr to a few ulps, with a real part of rounding size only (|Re| ~ eps wr).
    assert np.count_nonzero(np.abs(p) < 1e-9) == 2
    imag = p[np.abs(p) > 1e-9]
    np.testing.assert_allclose(np.abs(imag.real), 0.0, atol=1e-12 * wr)
    np.testing.assert_allclose(np.sort(imag.imag), [-wr, wr], rtol=1e-12)
    assert "2 at the origin" in c1.description and "2 on the imaginary axis" in c1.description
    assert c1.arm.motor_damping == c1.arm.load_damping == c1.arm.load_stiffness == 0.0


def test_section_2_3_case_2_eq_2_13(arm):
    c2 = section_2_3_cases(arm)[1]
    a = ARM
    Jm, bm, Jl, bl, kc = (a[k] for k in ("motor_inertia", "motor_damping", "load_inertia", "load_damping",
                                         "coupling_stiffness"))
    # eq 2.13 written out independently of eq 2.11.
    eq_2_13 = [Jm * Jl, Jm * bl + Jl * bm, bm * bl + Jm * kc + Jl * kc, kc * (bm + bl), 0.0]
    # The same polynomial from two orderings of the sums (a few ulps per coefficient); its roots are distinct
    # (0, -0.585, -1.96 ± 260j) and move by about that much: rtol 1e-12, atol for the root at 0.
    np.testing.assert_allclose(np.sort_complex(c2.poles), np.sort_complex(np.roots(eq_2_13)), rtol=1e-12,
                               atol=1e-12)
    p = c2.poles.astype(complex)
    assert np.count_nonzero(np.abs(p) < 1e-9) == 1                       # one pole still at the origin
    real = p[(np.abs(p.imag) < 1e-9) & (np.abs(p) > 1e-9)]
    assert len(real) == 1 and real[0].real < 0                             # a negative real pole
    pair = p[p.imag > 1e-9]
    assert len(pair) == 1 and -pair[0].real / abs(pair[0]) < 0.05         # lightly damped pair
    assert "1 at the origin" in c2.description and "1 negative real" in c2.description


def test_section_2_3_case_3_eq_2_11(arm):
    c3 = section_2_3_cases(arm)[2]
    p = c3.poles.astype(complex)
    # k_t small and non-zero: the origin pole becomes a negative real pole.
    assert np.all(p.real < 0)
    assert np.count_nonzero(np.abs(p.imag) < 1e-9) == 2
    assert "2 negative real" in c3.description and "complex pair" in c3.description
    assert c3.arm is arm


def test_velocity_servo_pasch_ch4():
    # "a second order plant with a natural frequency of 3Hz and a 0.2 damping ratio".
    vs = VelocityServo()
    p = vs.poles()
    # Roots of s² + 2ζωn s + ωn², a well-separated complex pair: a few ulps.
    np.testing.assert_allclose(np.abs(p), 2 * math.pi * 3, rtol=1e-12)
    np.testing.assert_allclose(-p.real / np.abs(p), 0.2, rtol=1e-12)
    # g ωn²/ωn²: the same product and quotient, a few ulps.
    assert vs.tf().dcgain() == pytest.approx(1.0, rel=1e-14)
    assert VelocityServo(gain=4.0).tf().dcgain() == pytest.approx(4.0, rel=1e-14)
    np.testing.assert_allclose(freq_resp(vs.position_tf(), W), freq_resp(vs.tf(), W) / (1j * W), rtol=1e-12)
    # A 2×2 solve at jω with condition number up to ωn/ω ≈ 2e3 (0.01 rad/s): measured 4e-14; rtol 1e-11.
    np.testing.assert_allclose(freq_resp(vs.ss(), W), freq_resp(vs.tf(), W), rtol=1e-11)


def test_oei_bender_plant_eq_2_24_and_fit_eq_2_18():
    P = oei_bender_plant()
    # Roots of the products of eq 2.24's factors, distinct and well separated: a few ulps of |root| (measured
    # 2e-16 relative; the pair's 4e-14 is 1.5e-16 of 265): rel 1e-12.
    assert np.sort_complex(P.zeros()) == pytest.approx(np.sort_complex([-30 - 100j, -30 + 100j]), rel=1e-12)
    assert np.sort_complex(P.poles()) == pytest.approx(np.sort_complex([-55 - 260j, -55 + 260j, -3, -0.245]),
                                                       rel=1e-12)
    # eq 2.22's constants: 7 (30² + 100²) = 76300 and 3 (55² + 260²) = 211875, products of integers (exact in
    # floating point) but for 0.245, whose product is rounded differently in the two orders: a few ulps.
    assert P.num[0][0][-1] == 76300.0
    assert P.den[0][0][-1] == pytest.approx(0.245 * 211875.0, rel=1e-15)
    F = oei_tachometer_fit()
    assert F.den[0][0][-1] == 211875.0
    assert F.num[0][0][0] == 7.0
    # Above the slow pole, eq 2.18 is s P(s) (the differentiator's zero cancels the -0.245 pole).
    w = np.array([300.0, 1000.0, 3000.0])       # |s/(s + 0.245) - 1| < 1e-3 there
    np.testing.assert_allclose(freq_resp(F, w), 1j * w * freq_resp(P, w), rtol=1e-3)


@pytest.mark.parametrize("cls,kwargs,field", [
    (DcServo, dict(inertia=-1.0, damping=1.0), "inertia"),
    (DcServo, dict(inertia=1.0, damping=-0.1), "damping"),
    (DcServo, dict(inertia=0.0, damping=1.0), "inertia"),
    (RigidServo, dict(inertia=1.0, damping=1.0, stiffness=-2.0), "stiffness"),
    (RigidServo, dict(inertia=float("nan"), damping=1.0), "inertia"),
    (CompliantArm, {**ARM, "load_damping": -1e-3}, "load_damping"),
    (CompliantArm, {**ARM, "motor_inertia": -5e-4}, "motor_inertia"),
    (CompliantArm, {**ARM, "coupling_stiffness": 0.0}, "coupling_stiffness"),
    (CompliantArm, {**ARM, "amplifier_gain": "big"}, "amplifier_gain"),
    (VelocityServo, dict(damping_ratio=-0.2), "damping_ratio"),
    (VelocityServo, dict(natural_frequency=0.0), "natural_frequency"),
])
def test_bad_inputs_name_the_field(cls, kwargs, field):
    with pytest.raises(InputError) as e:
        cls(**kwargs)
    assert e.value.key == field
    assert field in str(e.value)


def test_plants_are_frozen_and_section_2_3_needs_an_arm():
    with pytest.raises(dataclasses.FrozenInstanceError):
        DcServo(1.0, 1.0).inertia = 2.0
    with pytest.raises(InputError):
        section_2_3_cases(DcServo(1.0, 1.0))
    assert isinstance(CompliantArm(**{**ARM, "motor_inertia": 1}).motor_inertia, float)
