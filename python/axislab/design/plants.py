"""Plant models of a servo axis: DC servo, rigid servo, compliant arm, velocity servo, and Oei's fits.

Oei (1996), chapter 2: the DC servo ``Θ/T = 1/(s(Js + b))`` (eqs 2.1-2.2); the
bender arm coupled to the motor by a torsional spring ``k_c`` with a spring ``k_t`` to ground (eqs 2.3-2.8,
2.14); its rigid limit ``1/(J_T s² + b_T s + k_t)`` (eqs 2.9-2.10); the characteristic polynomial (eq 2.11)
and its three cases of section 2.3 (eqs 2.12-2.13); the voltage-to-angle, voltage-to-velocity and
current-to-tachometer transfer functions ``P``, ``P'``, ``P''`` (eqs 2.15-2.17); the frequency-response fit
(eq 2.18) and the complete model with the last pole from the steady-state error (eq 2.24).

Pasch (1984), chapter 4: the analog velocity servo "behaves much like a second
order plant with a natural frequency of 3 Hz and a 0.2 damping ratio".

All quantities are SI: inertia kg m², damping N m s/rad, stiffness N m/rad, frequencies rad/s.
"""

import math
from dataclasses import dataclass, replace

import control
import numpy as np

from axislab import _validate as v
from axislab.exceptions import InputError

__all__ = ["DcServo", "RigidServo", "CompliantArm", "PoleCase", "section_2_3_cases", "VelocityServo",
           "oei_bender_plant", "oei_tachometer_fit"]


def _check(obj, rules):
    # Frozen dataclasses: store the validated float back with object.__setattr__.
    for name, rule in rules.items():
        object.__setattr__(obj, name, rule(name, getattr(obj, name)))


class _Polynomial:
    """Shared ``tf``/``poles`` for plants given by a numerator and a denominator polynomial in s."""

    def _num_den(self):
        raise NotImplementedError

    def tf(self):
        """The transfer function as a python-control ``TransferFunction``."""
        num, den = self._num_den()
        return control.tf(num, den)

    def poles(self):
        """Poles [rad/s], the roots of the denominator (numpy array)."""
        return np.roots(self._num_den()[1])


@dataclass(frozen=True)
class DcServo(_Polynomial):
    """Torque-driven DC servo ``Θ/T = 1/(s(J s + b))`` (Oei eqs 2.1-2.2).

    Parameters
    ----------
    inertia : float
        Rotor inertia ``J_m`` [kg m²], > 0.
    damping : float
        Viscous damping ``b_m`` [N m s/rad], >= 0.

    Examples
    --------
    >>> servo = DcServo(inertia=2e-4, damping=1e-3)
    >>> sorted(servo.poles().real.round(6).tolist())  # s = 0 and -b/J
    [-5.0, 0.0]
    >>> servo.tf().den[0][0].tolist()
    [0.0002, 0.001, 0.0]
    """

    inertia: float
    damping: float

    def __post_init__(self):
        _check(self, {"inertia": v.positive, "damping": v.non_negative})

    def _num_den(self):
        return [1.0], [self.inertia, self.damping, 0.0]

    def ss(self):
        """State space with states ``(θ, ω)``, input torque, output angle.

        Examples
        --------
        >>> DcServo(inertia=2e-4, damping=1e-3).ss().A.tolist()
        [[0.0, 1.0], [0.0, -5.0]]
        """
        J, b = self.inertia, self.damping
        return control.ss([[0.0, 1.0], [0.0, -b / J]], [[0.0], [1.0 / J]], [[1.0, 0.0]], [[0.0]])


@dataclass(frozen=True)
class RigidServo(_Polynomial):
    """Motor and infinitely rigid load lumped: ``Θ/T = 1/(J_T s² + b_T s + k_t)`` (Oei eqs 2.9-2.10).

    With ``stiffness = 0`` it is the DC servo of eq 2.2, with its free integrator.

    Parameters
    ----------
    inertia : float
        Total inertia ``J_T`` [kg m²], > 0.
    damping : float
        Total damping ``b_T`` [N m s/rad], >= 0.
    stiffness : float, optional
        Spring to ground ``k_t`` [N m/rad], >= 0.

    Examples
    --------
    Poles at ``(-b_T ± √(b_T² - 4 J_T k_t))/(2 J_T)``:

    >>> RigidServo(inertia=1.0, damping=3.0, stiffness=2.0).poles().tolist()
    [-2.0, -1.0]
    """

    inertia: float
    damping: float
    stiffness: float = 0.0

    def __post_init__(self):
        _check(self, {"inertia": v.positive, "damping": v.non_negative, "stiffness": v.non_negative})

    def _num_den(self):
        return [1.0], [self.inertia, self.damping, self.stiffness]

    def ss(self):
        """State space with states ``(θ, ω)``, input torque, output angle.

        Examples
        --------
        >>> RigidServo(inertia=2.0, damping=4.0, stiffness=8.0).ss().A.tolist()
        [[0.0, 1.0], [-4.0, -2.0]]
        """
        J, b, k = self.inertia, self.damping, self.stiffness
        return control.ss([[0.0, 1.0], [-k / J, -b / J]], [[0.0], [1.0 / J]], [[1.0, 0.0]], [[0.0]])


@dataclass(frozen=True)
class CompliantArm(_Polynomial):
    """DC servo driving a load through a torsional spring, with amplifier, motor constant and tachometer.

    Motor ``J_m, b_m``; load ``J_l, b_l``; coupling spring ``k_c``; load spring to ground ``k_t``
    (eqs 2.3-2.8); current amplifier gain ``A``, motor torque constant ``M``, tachometer gain ``τ``
    (section 2.4).

    Parameters
    ----------
    motor_inertia, load_inertia : float
        ``J_m``, ``J_l`` [kg m²], > 0.
    motor_damping, load_damping : float
        ``b_m``, ``b_l`` [N m s/rad], >= 0.
    coupling_stiffness : float
        ``k_c`` [N m/rad], > 0.
    load_stiffness : float, optional
        ``k_t`` [N m/rad], >= 0.
    amplifier_gain : float, optional
        ``A`` [A/V], > 0.
    motor_constant : float, optional
        ``M`` [N m/A], > 0.
    tachometer_gain : float, optional
        ``τ`` [V s/rad], > 0.

    Examples
    --------
    >>> arm = CompliantArm(5e-4, 2e-3, 2e-2, 1e-2, 33.0, load_stiffness=1e-3)
    >>> np.sort_complex(arm.poles()).round(4).tolist()
    [(-1.9573-260.0882j), (-1.9573+260.0882j), (-0.4847+0j), (-0.1006+0j)]
    >>> arm.zeros().round(3).tolist()  # (-b_l ± √(b_l² - 4 J_l (k_c + k_t)))/(2 J_l), eq 2.14
    [(-0.25+40.62j), (-0.25-40.62j)]
    """

    motor_inertia: float
    motor_damping: float
    load_inertia: float
    load_damping: float
    coupling_stiffness: float
    load_stiffness: float = 0.0
    amplifier_gain: float = 1.0
    motor_constant: float = 1.0
    tachometer_gain: float = 1.0

    def __post_init__(self):
        _check(self, {"motor_inertia": v.positive, "motor_damping": v.non_negative, "load_inertia": v.positive,
                      "load_damping": v.non_negative, "coupling_stiffness": v.positive,
                      "load_stiffness": v.non_negative, "amplifier_gain": v.positive,
                      "motor_constant": v.positive, "tachometer_gain": v.positive})

    def _load_polynomial(self):
        # J_l s² + b_l s + (k_c + k_t): denominator of H_Θ (eq 2.5), numerator of H_m (eq 2.8).
        return [self.load_inertia, self.load_damping, self.coupling_stiffness + self.load_stiffness]

    def characteristic_polynomial(self):
        """Coefficients of eq 2.11, highest power first (numpy array of 5).

        ``J_m J_l s⁴ + (J_m b_l + J_l b_m) s³ + (b_m b_l + J_m(k_c + k_t) + J_l k_c) s²
        + (b_m(k_c + k_t) + b_l k_c) s + k_c k_t``, the expansion of eq 2.8's denominator
        ``(J_m s² + b_m s + k_c)(J_l s² + b_l s + k_c + k_t) - k_c²``.

        Examples
        --------
        >>> CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0).characteristic_polynomial().tolist()
        [2.0, 0.0, 9.0, 0.0, 0.0]
        """
        Jm, bm, Jl, bl = self.motor_inertia, self.motor_damping, self.load_inertia, self.load_damping
        kc, kt = self.coupling_stiffness, self.load_stiffness
        # Term by term as eq 2.11 rather than expanding eq 2.8: the constant k_c(k_c + k_t) - k_c² would
        # lose digits by cancellation when k_t << k_c, and it decides the slow pole of case 3.
        return np.array([Jm * Jl, Jm * bl + Jl * bm, bm * bl + Jm * (kc + kt) + Jl * kc,
                         bm * (kc + kt) + bl * kc, kc * kt])

    def _num_den(self):
        AM = self.amplifier_gain * self.motor_constant
        return [AM * c for c in self._load_polynomial()], self.characteristic_polynomial()

    def torque_to_motor(self):
        """``H_m(s) = Θ_m/T`` (eqs 2.8, 2.14).

        Examples
        --------
        >>> arm = CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0)
        >>> arm.torque_to_motor().num[0][0].tolist()
        [2.0, 0.0, 3.0]
        """
        return control.tf(self._load_polynomial(), self.characteristic_polynomial())

    def torque_to_load(self):
        """``Θ_l/T = H_m H_Θ = k_c / (eq 2.11)`` (eqs 2.5, 2.8), with the common factor cancelled.

        Examples
        --------
        >>> CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0).torque_to_load().num[0][0].tolist()
        [3.0]
        """
        # H_Θ's denominator is H_m's numerator, so the product is k_c over eq 2.11 exactly.
        return control.tf([self.coupling_stiffness], self.characteristic_polynomial())

    def tf(self):
        """``P(s) = Θ_m/V = A M H_m(s)`` (eq 2.15), voltage to motor angle.

        Examples
        --------
        >>> CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0, amplifier_gain=2.0).tf().num[0][0].tolist()
        [4.0, 0.0, 6.0]
        """
        return super().tf()

    def velocity_tf(self):
        """``P'(s) = A M s H_m(s)`` (eq 2.16), voltage to motor velocity.

        Examples
        --------
        >>> CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0).velocity_tf().num[0][0].tolist()
        [2.0, 0.0, 3.0, 0.0]
        """
        num, den = self._num_den()
        return control.tf(list(num) + [0.0], den)

    def tachometer_tf(self):
        """``P''(s) = τ M s H_m(s)`` (eq 2.17), motor current to tachometer voltage (no amplifier).

        Examples
        --------
        >>> arm = CompliantArm(1.0, 0.0, 2.0, 0.0, 3.0, tachometer_gain=0.5, motor_constant=2.0)
        >>> arm.tachometer_tf().num[0][0].tolist()
        [2.0, 0.0, 3.0, 0.0]
        """
        tm = self.tachometer_gain * self.motor_constant
        return control.tf([tm * c for c in self._load_polynomial()] + [0.0], self.characteristic_polynomial())

    def zeros(self):
        """Zeros of ``H_m`` and ``P`` [rad/s]: roots of ``J_l s² + b_l s + (k_c + k_t)`` (eq 2.14).

        ``P'`` and ``P''`` have a further zero at the origin (the differentiator).

        Examples
        --------
        >>> CompliantArm(1.0, 0.0, 1.0, 3.0, 1.0, load_stiffness=1.0).zeros().tolist()
        [-2.0, -1.0]
        """
        return np.roots(self._load_polynomial())

    def poles(self):
        """Poles [rad/s]: roots of eq 2.11.

        Examples
        --------
        >>> p = CompliantArm(1.0, 0.0, 1.0, 0.0, 2.0).poles()   # eq 2.12: 0, 0, ±j√(k_c(J_m+J_l)/(J_m J_l))
        >>> np.abs(p).round(9).tolist()
        [2.0, 2.0, 0.0, 0.0]
        """
        return np.roots(self.characteristic_polynomial())

    def ss(self, *, load_angle=False):
        """State space: states ``(θ_m, ω_m, θ_l, ω_l)``, input voltage ``V``.

        From eq 2.6 ``J_m ω̇_m = A M V - b_m ω_m - k_c(θ_m - θ_l)`` and eq 2.3
        ``J_l ω̇_l = k_c(θ_m - θ_l) - b_l ω_l - k_t θ_l``.

        Parameters
        ----------
        load_angle : bool, optional
            Also output ``θ_l`` (second output); by default the only output is ``θ_m``.

        Examples
        --------
        >>> arm = CompliantArm(5e-4, 2e-3, 2e-2, 1e-2, 33.0)
        >>> arm.ss(load_angle=True).C.tolist()
        [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
        """
        Jm, bm, Jl, bl = self.motor_inertia, self.motor_damping, self.load_inertia, self.load_damping
        kc, kt = self.coupling_stiffness, self.load_stiffness
        A = [[0.0, 1.0, 0.0, 0.0],
             [-kc / Jm, -bm / Jm, kc / Jm, 0.0],
             [0.0, 0.0, 0.0, 1.0],
             [kc / Jl, 0.0, -(kc + kt) / Jl, -bl / Jl]]
        B = [[0.0], [self.amplifier_gain * self.motor_constant / Jm], [0.0], [0.0]]
        C = [[1.0, 0.0, 0.0, 0.0]] + ([[0.0, 0.0, 1.0, 0.0]] if load_angle else [])
        return control.ss(A, B, C, np.zeros((len(C), 1)))


@dataclass(frozen=True, eq=False)
class PoleCase:
    """Pole locations of one case of Oei section 2.3.

    Attributes
    ----------
    case : int
        1, 2 or 3.
    conditions : str
        The parameters zeroed for this case.
    arm : CompliantArm
        The arm with those parameters zeroed.
    poles : numpy.ndarray
        Roots of eq 2.11 for that arm [rad/s].
    description : str
        Counts of poles at the origin, on the imaginary axis, negative real and complex, computed from
        ``poles``.

    Examples
    --------
    >>> case1 = section_2_3_cases(CompliantArm(1.0, 0.1, 1.0, 0.1, 2.0))[0]
    >>> case1.conditions, case1.description
    ('b_m = b_l = k_t = 0', '2 at the origin; 2 on the imaginary axis at ±2j')
    """

    case: int
    conditions: str
    arm: CompliantArm
    poles: np.ndarray
    description: str


def _describe(poles):
    """One line counting poles at the origin, on the jω axis, on the real axis and in complex pairs."""
    tol = 1e-9 * max(1.0, float(np.max(np.abs(poles), initial=0.0)))
    origin = [p for p in poles if abs(p) <= tol]
    rest = [p for p in poles if abs(p) > tol]
    imag = [p for p in rest if abs(p.real) <= tol and p.imag > 0]
    real = [p.real for p in rest if abs(p.imag) <= tol]
    cplx = [p for p in rest if abs(p.real) > tol and p.imag > tol]
    parts = []
    if origin:
        parts.append(f"{len(origin)} at the origin")
    for p in imag:
        parts.append(f"2 on the imaginary axis at ±{p.imag:.6g}j")
    if real:
        neg = sorted(r for r in real if r < 0)
        pos = sorted(r for r in real if r > 0)
        if neg:
            parts.append(f"{len(neg)} negative real at " + ", ".join(f"{r:.6g}" for r in neg))
        if pos:
            parts.append(f"{len(pos)} positive real at " + ", ".join(f"{r:.6g}" for r in pos))
    for p in cplx:
        wn = abs(p)
        parts.append(f"a complex pair at {p.real:.6g} ± {p.imag:.6g}j (ωn = {wn:.6g} rad/s, "
                     f"ζ = {-p.real / wn:.3g})")
    return "; ".join(parts)


def section_2_3_cases(arm):
    """Compute the pole locations of Oei's three cases (section 2.3) for an arm.

    Case 1: ``b_m = b_l = k_t = 0``: eq 2.12, a double pole at the origin and ``±j√(k_c(J_m + J_l)/(J_m J_l))``.
    Case 2: ``k_t = 0`` with the arm's dampings: eq 2.13, a pole at the origin, a negative real pole and a
    lightly damped complex pair. Case 3: the arm as given: eq 2.11.

    Parameters
    ----------
    arm : CompliantArm

    Returns
    -------
    list of PoleCase
        Cases 1, 2, 3 in order.

    Examples
    --------
    >>> arm = CompliantArm(5e-4, 2e-3, 2e-2, 1e-2, 33.0, load_stiffness=1e-3)
    >>> for c in section_2_3_cases(arm):
    ...     print(c.case, c.description)
    1 2 at the origin; 2 on the imaginary axis at ±260.096j
    2 1 at the origin; 1 negative real at -0.585368;
      a complex pair at -1.95732 ± 260.088j (ωn = 260.096 rad/s, ζ = 0.00753)
    3 2 negative real at -0.484735, -0.100634;
      a complex pair at -1.95732 ± 260.088j (ωn = 260.096 rad/s, ζ = 0.00753)
    """
    if not isinstance(arm, CompliantArm):
        raise InputError("arm", arm, "a CompliantArm")
    variants = [(1, "b_m = b_l = k_t = 0", replace(arm, motor_damping=0.0, load_damping=0.0, load_stiffness=0.0)),
                (2, "k_t = 0", replace(arm, load_stiffness=0.0)), (3, "as given", arm)]
    out = []
    for case, conditions, a in variants:
        # np.roots strips trailing zero coefficients and returns exact zeros for them, so the origin
        # poles of cases 1 and 2 come out as exact 0, not as round-off.
        p = a.poles()
        out.append(PoleCase(case, conditions, a, p, _describe(p)))
    return out


@dataclass(frozen=True)
class VelocityServo(_Polynomial):
    """Pasch's analog velocity loop as a second-order plant ``g ωn²/(s² + 2ζωn s + ωn²)``.

    Pasch ch. 4 (Pasch 1984, Figs 19-20): natural frequency 3 Hz, damping ratio 0.2.

    Parameters
    ----------
    natural_frequency : float, optional
        ``ωn`` [rad/s], > 0; default ``2π·3``.
    damping_ratio : float, optional
        ``ζ``, >= 0; default 0.2.
    gain : float, optional
        Steady-state velocity per unit command, > 0.

    Examples
    --------
    >>> servo = VelocityServo()
    >>> p = servo.poles()
    >>> round(float(abs(p[0])) / (2 * math.pi), 6), round(float(-p[0].real / abs(p[0])), 6)
    (3.0, 0.2)
    """

    natural_frequency: float = 2 * math.pi * 3.0
    damping_ratio: float = 0.2
    gain: float = 1.0

    def __post_init__(self):
        _check(self, {"natural_frequency": v.positive, "damping_ratio": v.non_negative, "gain": v.positive})

    def _num_den(self):
        wn, z = self.natural_frequency, self.damping_ratio
        return [self.gain * wn * wn], [1.0, 2 * z * wn, wn * wn]

    def position_tf(self):
        """Command to position: the velocity loop followed by an integrator.

        Examples
        --------
        >>> VelocityServo(natural_frequency=2.0, damping_ratio=0.5).position_tf().den[0][0].tolist()
        [1.0, 2.0, 4.0, 0.0]
        """
        num, den = self._num_den()
        return control.tf(num, list(den) + [0.0])

    def ss(self):
        """State space with states ``(velocity, acceleration)``, output velocity.

        Examples
        --------
        >>> VelocityServo(natural_frequency=2.0, damping_ratio=0.5, gain=3.0).ss().B.tolist()
        [[0.0], [12.0]]
        """
        wn, z = self.natural_frequency, self.damping_ratio
        return control.ss([[0.0, 1.0], [-wn * wn, -2 * z * wn]], [[0.0], [self.gain * wn * wn]],
                          [[1.0, 0.0]], [[0.0]])


def oei_bender_plant():
    """Oei's complete bender model (eq 2.24), voltage to motor angle.

    ``7 (s + 30 ± 100j) / ((s + 0.245)(s + 3)(s + 55 ± 260j))``; the pole at -0.245 rad/s comes from
    the steady-state error of the proportional loop (eqs 2.19-2.23).

    Examples
    --------
    >>> P = oei_bender_plant()
    >>> P.num[0][0].tolist()
    [7.0, 420.0, 76300.0]
    >>> np.sort(P.poles().real).round(3).tolist()
    [-55.0, -55.0, -3.0, -0.245]
    """
    return control.zpk([-30 + 100j, -30 - 100j], [-0.245, -3.0, -55 + 260j, -55 - 260j], 7.0)


def oei_tachometer_fit():
    """Oei's frequency-response fit of ``P''(s)`` (eq 2.18).

    ``7 (s + 30 ± 100j) / ((s + 3)(s + 55 ± 260j))``; the differentiator's zero at the origin and the
    slow pole (-0.245, found later) lie below the measured band and cancel there.

    Examples
    --------
    >>> oei_tachometer_fit().den[0][0].round(1).tolist()
    [1.0, 113.0, 70955.0, 211875.0]
    """
    return control.zpk([-30 + 100j, -30 - 100j], [-3.0, -55 + 260j, -55 - 260j], 7.0)
