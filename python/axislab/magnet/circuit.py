"""The pot-core electromagnet's magnetic circuit and force (Oei 1996, sections 6.1-6.4).

Geometry (Figs 6.4, 6.6): a centre core of radius ``r1``, a winding space out to ``r2``, an outer ring
out to ``r3``, of depth (core and ring length) ``depth``, closed by a bottom disc of the pot and the top
disc across the gap ``x``. The sections of eq 6.29: 1 the gap over the core (area ``A1 = π r1²``),
3 the gap over the ring (``A2 = π (r3² − r2²)``), 6 the core and 4 the ring (length ``depth``), and 2, 5
the two discs, which carry the flux radially.

Three forces:

- :func:`ideal_force`: eq 6.24, infinitely permeable iron: ``f = ½ i² μ0 N² A1 / ((1 + A1/A2) x²)``;
- :func:`thesis_force`: the thesis's method. Iterate the core's and the ring's permeabilities
  ``μ6``, ``μ4`` on eqs 6.27-6.28 against the B-H curve (6.25-6.26), take ``μ2 = μ5`` as their mean
  (Table 6.2), sum the reluctances (6.33) and use eq 6.37. Like the thesis, it reads ``μ`` as the
  curve's *slope* by default (``permeability="differential"``); ``"secant"`` uses ``B/H``, which is what
  ``B = μH`` in eqs 6.25-6.31 requires;
- :func:`circuit_force`: the non-linear circuit solved directly. It finds the flux ``Φ`` that satisfies
  Ampère's law ``N i = Σ H_j(B_j) l_j`` with each section's ``H`` from the B-H curve (and the discs'
  radial path integrated, ``B(r) = Φ/(2π r t)``) by a scipy root finder. The force is then
  ``f = Φ²/(2 μ0) (1/A1 + 1/A2)``, the same expression as eq 6.37 written in the flux.
"""

from __future__ import annotations

import dataclasses
import math

from scipy.integrate import quad
from scipy.optimize import brentq

from axislab.exceptions import InputError
from axislab.magnet.bh import MU0, BHCurve
from axislab._validate import finite, non_negative, positive, whole
from axislab.units import INCH, LBF  # noqa: F401 (LBF re-exported: axislab.magnet.LBF)


#: The ranges the magnet's functions take: lengths of the core [m], the gap [m], the areas [m²], the turns
#: and the current [A]. Outside them the model is not a clamp's magnet any more (and floats overflow).
LENGTH_RANGE = (1e-6, 10.0)
GAP_RANGE = (1e-7, 0.1)
AREA_RANGE = (1e-12, 100.0)
MAX_TURNS = 10**7
MAX_CURRENT = 1e5


def _within(key, value, low, high, unit):
    if not low <= value <= high:
        raise InputError(key, value, f"a value in [{low:g}, {high:g}] {unit}")
    return value


def _turns(turns):
    return whole("turns", turns, 1, MAX_TURNS)


def _current(current):
    return _within("current", non_negative("current", current), 0.0, MAX_CURRENT, "A")


def _gap(gap):
    return _within("gap", positive("gap", gap), *GAP_RANGE, "m")


def check_core(core):
    """``core`` if it is a :class:`PotCore`, else InputError naming ``core``."""
    if not isinstance(core, PotCore):
        raise InputError("core", core, "an axislab.magnet PotCore")
    return core


def check_curve(curve):
    """``curve`` if it is a :class:`~axislab.magnet.bh.BHCurve`, else InputError naming ``curve``."""
    if not isinstance(curve, BHCurve):
        raise InputError("curve", curve, "an axislab.magnet BHCurve (load_curves()['1018 steel'])")
    return curve


def ideal_force(current, turns, core_area, ring_area, gap):
    """Eq 6.24: the force [N] with infinitely permeable iron, in SI units.

    Parameters
    ----------
    current : float
        Magnetizing current ``i`` [A], ≥ 0.
    turns : int
        ``N`` > 0.
    core_area, ring_area : float
        ``A1`` and ``A2`` [m²].
    gap : float
        ``x`` [m] > 0.

    Examples
    --------
    >>> # Section 6.2: 200 turns, A1 = 3.14 in², A2 = 15.71 in², x = 0.010 in, 1 A: "150 pounds".
    >>> f = ideal_force(1.0, 200, 3.14 * INCH**2, 15.71 * INCH**2, 0.010 * INCH)
    >>> round(f / LBF, 1)
    147.8
    """
    i = _current(current)
    turns = positive("turns", turns)
    _within("turns", turns, 0.0, MAX_TURNS, "turns")
    a1 = _within("core_area", positive("core_area", core_area), *AREA_RANGE, "m²")
    a2 = _within("ring_area", positive("ring_area", ring_area), *AREA_RANGE, "m²")
    x = _gap(gap)
    return 0.5 * i * i * MU0 * turns**2 * a1 / ((1 + a1 / a2) * x * x)


@dataclasses.dataclass(frozen=True)
class PotCore:
    """The magnet's dimensions (Fig 6.6) [m].

    The thesis gives the core radius and the ring width (1 in each, "a 1 in gap for the windings") and
    says the depth and the discs are "roughly 1 in"; those are the defaults.
    """

    core_radius: float = 1.0 * INCH
    winding_width: float = 1.0 * INCH
    ring_width: float = 1.0 * INCH
    depth: float = 1.0 * INCH
    bottom_thickness: float = 1.0 * INCH
    top_thickness: float = 1.0 * INCH
    envelope_diameter: float = 6.0 * INCH

    def __post_init__(self):
        for k in ("core_radius", "winding_width", "ring_width", "depth", "bottom_thickness", "top_thickness",
                  "envelope_diameter"):
            object.__setattr__(self, k, _within(k, positive(k, getattr(self, k)), *LENGTH_RANGE, "m"))
        if 2 * self.outer_radius > self.envelope_diameter * (1 + 1e-12):
            raise InputError("core_radius + winding_width + ring_width", self.outer_radius,
                             f"an outer radius within the {self.envelope_diameter / INCH:g} in envelope "
                             f"({self.envelope_diameter / 2:.4g} m)")

    @property
    def outer_radius(self):
        """``r3`` [m]."""
        return self.core_radius + self.winding_width + self.ring_width

    @property
    def core_area(self):
        """``A1 = π r1²`` [m²]."""
        return math.pi * self.core_radius**2

    @property
    def ring_area(self):
        """``A2 = π (r3² − r2²)`` [m²]."""
        r2 = self.core_radius + self.winding_width
        return math.pi * (self.outer_radius**2 - r2**2)

    @property
    def winding_area(self):
        """The winding window's cross-section [m²]."""
        return self.winding_width * self.depth

    @property
    def radial_path(self):
        """``(r_in, r_out)`` of the discs' radial flux path: the core's and the ring's mean radii."""
        r2 = self.core_radius + self.winding_width
        return 0.5 * self.core_radius, 0.5 * (r2 + self.outer_radius)


def _check(core, curve, turns, current, gap):
    check_core(core)
    check_curve(curve)
    return _turns(turns), _current(current), _gap(gap)


def force_from_flux(flux, core, gap=None):
    """``f = Φ²/(2 μ0) (1/A1 + 1/A2)`` [N]: eq 6.37 written in the flux (both gap faces pull)."""
    flux = _flux(flux)
    return flux * flux / (2 * MU0) * (1 / check_core(core).core_area + 1 / core.ring_area)


def _flux(flux):
    return finite("flux", flux)


def _disc_mmf(flux, curve, t, r_in, r_out):
    """∫ H(B(r)) dr across a disc of thickness ``t`` carrying ``flux`` radially."""
    return quad(lambda r: float(curve.field(flux / (2 * math.pi * r * t))), r_in, r_out, limit=200)[0]


def mmf(flux, core, curve, gap):
    """``Σ H_j l_j`` [A-turns] around the circuit for a flux ``Φ`` [Wb] (eq 6.29, sections 1-6)."""
    check_curve(curve)
    return _mmf(_flux(flux), check_core(core), curve, _gap(gap))


def _mmf(flux, core, curve, gap):
    a1, a2 = core.core_area, core.ring_area
    r_in, r_out = core.radial_path
    air = flux * gap / MU0 * (1 / a1 + 1 / a2)
    iron = core.depth * (float(curve.field(flux / a1)) + float(curve.field(flux / a2)))
    discs = _disc_mmf(flux, curve, core.bottom_thickness, r_in, r_out) + \
        _disc_mmf(flux, curve, core.top_thickness, r_in, r_out)
    return air + iron + discs


@dataclasses.dataclass(frozen=True)
class CircuitSolution:
    """The flux [Wb], the force [N] and the core's and the ring's flux density [T] at a current [A].

    ``converged`` is False when the thesis's permeability iteration ran out of iterations before its
    tolerance (its force is then that of the last iterate); the direct solution always converges.
    """

    current: float
    flux: float
    force: float
    core_flux_density: float
    ring_flux_density: float
    method: str
    permeabilities: dict
    converged: bool = True
    iterations: int = 0


def circuit_force(core, curve, turns, current, gap):
    """Solve ``N i = Σ H_j(B_j) l_j`` for the flux by a root finder; return a :class:`CircuitSolution`.

    Examples
    --------
    >>> from axislab.magnet.bh import load_curves
    >>> s = circuit_force(PotCore(), load_curves()["1018 steel"], 200, 1.0, 0.010 * INCH)
    >>> 0 < s.force < ideal_force(1.0, 200, PotCore().core_area, PotCore().ring_area, 0.010 * INCH)
    True
    """
    n, i, x = _check(core, curve, turns, current, gap)
    ni = n * i
    if ni == 0:
        return CircuitSolution(i, 0.0, 0.0, 0.0, 0.0, "circuit", {})
    # The air-gap-only flux bounds the answer from above; the iron only adds reluctance.
    upper = ni / (x / MU0 * (1 / core.core_area + 1 / core.ring_area))
    phi = brentq(lambda p: _mmf(p, core, curve, x) - ni, 0.0, upper, xtol=1e-15, rtol=1e-12)
    return CircuitSolution(i, phi, force_from_flux(phi, core), phi / core.core_area, phi / core.ring_area,
                           "circuit", {})


def thesis_force(core, curve, turns, current, gap, *, permeability="differential", iterations=200, tol=1e-6):
    """The thesis's method (sections 6.3-6.4); returns a :class:`CircuitSolution` with ``μ2..μ6``.

    ``μ6`` and ``μ4`` are iterated (damped fixed point) so that ``B6 = μ0 H1`` from eq 6.27 and
    ``B4 = μ0 H3`` from eq 6.28 give back the guessed permeability on the curve (eqs 6.25-6.26).
    ``μ2 = μ5`` is their mean (Table 6.2). The force is eq 6.37 with the reluctances of eq 6.33, the
    discs' radial reluctance taken as ``ln(r_out/r_in)/(2π μ t)``.
    """
    n, i, x = _check(core, curve, turns, current, gap)
    if permeability not in ("differential", "secant"):
        raise InputError("permeability", permeability, "'differential' (the thesis's) or 'secant'")
    iterations = whole("iterations", iterations, 1, 100_000)
    tol = positive("tol", tol)
    ni_zero = n * i == 0
    mu_of = curve.differential_permeability if permeability == "differential" else curve.secant_permeability
    a1, a2 = core.core_area, core.ring_area
    length, t2 = core.depth, core.depth

    def fields(mu6, mu4):
        # eq 6.27 and 6.28 (as printed, with "l" the discs' path and t2 the core's length).
        h1 = n * i / ((1 + a1 / a2) * x + MU0 / mu6 * (2 * length + (1 + a1 / a2) * t2))
        h3 = n * i / ((1 + a2 / a1) * x + MU0 / mu4 * (2 * length + (1 + a2 / a1) * t2))
        return MU0 * h1, MU0 * h3

    mu6 = mu4 = float(curve.initial_permeability())
    done, used = ni_zero, 0
    while not done and used < iterations:
        used += 1
        b6, b4 = fields(mu6, mu4)
        new6, new4 = float(mu_of(b6)), float(mu_of(b4))
        # Damped in the logarithm: the permeability spans decades near saturation.
        mu6n, mu4n = math.sqrt(mu6 * new6), math.sqrt(mu4 * new4)
        done = abs(mu6n / mu6 - 1) < tol and abs(mu4n / mu4 - 1) < tol
        mu6, mu4 = mu6n, mu4n
    mu2 = 0.5 * (mu6 + mu4)
    r_in, r_out = core.radial_path
    disc = math.log(r_out / r_in) / (2 * math.pi * mu2)
    R = (x / (MU0 * a1) + t2 / (mu6 * a1) + disc / core.top_thickness + x / (MU0 * a2) + t2 / (mu4 * a2)
         + disc / core.bottom_thickness)
    # eq 6.37: f = ½ i² N²/(μ0 R²) (A1 + A2)/(A1 A2).
    f = 0.5 * i * i * n * n / (MU0 * R * R) * (a1 + a2) / (a1 * a2)
    phi = n * i / R
    return CircuitSolution(i, phi, f, phi / a1, phi / a2, f"thesis ({permeability})",
                           {"mu6": mu6, "mu4": mu4, "mu2": mu2, "mu5": mu2}, converged=done, iterations=used)
