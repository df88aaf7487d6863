"""The pot-core electromagnet's magnetic circuit and force (Oei 1996, sections 6.1-6.4).

Geometry (Figs 6.4, 6.6): a centre core of radius ``r1``, a winding space out to ``r2``, an outer ring
out to ``r3``, of depth (core and ring length) ``depth``, closed by a bottom disc of the pot and the top
disc across the gap ``x``. The sections of eq 6.29: 1 the gap over the core (area ``A1 = π r1²``),
3 the gap over the ring (``A2 = π (r3² − r2²)``), 6 the core and 4 the ring (length ``depth``), and 2, 5
the two discs, which carry the flux radially.

Three forces:

- :func:`ideal_force`: eq 6.24, infinitely permeable iron: ``f = ½ i² μ0 N² A1 / ((1 + A1/A2) x²)``;
- :func:`thesis_force`: the thesis's method. Find the core's and the ring's permeabilities
  ``μ6``, ``μ4`` from eqs 6.27-6.28 and the B-H curve (6.25-6.26), take ``μ2 = μ5`` as their mean
  (Table 6.2), sum the reluctances (6.33) and use eq 6.37. Like the thesis, it reads ``μ`` as the
  curve's *slope* by default (``permeability="differential"``); ``"secant"`` uses ``B/H``, which is what
  ``B = μH`` in eqs 6.25-6.31 requires;
- :func:`circuit_force`: the non-linear circuit solved directly. It finds the flux ``Φ`` that satisfies
  Ampère's law ``N i = Σ H_j(B_j) l_j`` with each section's ``H`` from the B-H curve (and the discs'
  radial path integrated, ``B(r) = Φ/(2π r t)``) by a scipy root finder. The force is then
  ``f = Φ²/(2 μ0) (1/A1 + 1/A2)``, the same expression as eq 6.37 written in the flux.

Every force is the magnitude of the pull that closes the gap. With the gap ``x`` as the coordinate the
force on the top disc is ``f = −∂W/∂x`` at constant flux linkage (from eq 6.6, ``dW = i dλ − f dx``)
``= ½ i² dL/dx``, negative since ``dL/dx < 0`` (eq 6.23): it pulls towards ``x = 0``. Eq 6.5 prints
``f = dW/dx`` and eq 6.14's middle line ``−λ²/(2 L) dL/dx`` (for ``−λ²/(2 L²) dL/dx``); eqs 6.24 and
6.37 print the magnitude (docs/magnet.md).
"""

from __future__ import annotations

import dataclasses
import math
import warnings

from scipy.integrate import IntegrationWarning, quad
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
    # A densely tabulated curve (Table 6.1's, thesis_tables) has a kink at every point: quad then warns
    # of round-off at its default 1.5e-8 tolerance although the integral is good to about 1e-9
    # (tests/test_oei_ch6_bh.py checks it against a 400001-point trapezoid).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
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


#: The readings of the discs' radial reluctance (sections 2 and 5) that :func:`disc_reluctance` takes. The
#: printed eq 6.33 (and Fig 6.12) has ``R2 = 1/(μ 2π t1)``, whose numerator is a length the thesis never
#: names; each reading below is one way to make it a reluctance. ``r_m = (r2 + r3)/2`` is the ring's mean
#: radius. docs/magnet.md sets each beside Table 6.3.
DISC_READINGS = {
    "log": "ln(r_m / (r1/2)) / (2π μ t): radial flow between the core's and the ring's mean radii (default)",
    "log_rim": "ln(r_m / r1) / (2π μ t): radial flow from the core's rim to the ring's mean radius",
    "log_full": "ln(r3 / r1) / (2π μ t): from the core's rim to the outer rim",
    "log_window": "ln(r2 / r1) / (2π μ t): across the winding window only",
    "printed_m": "1 m / (2π μ t), the printed 1/(μ 2π t1) with its 1 read in metres",
    "printed_in": "1 in / (2π μ t), the printed 1/(μ 2π t1) with its 1 read in inches",
    "rim_area": "(r_m − r1/2) / (2π r1 t μ): the radial path over the core's rim area",
    "core_area": "(r_m − r1/2) / (μ A1): the radial path over the core's area",
    "none": "0: the discs left out",
}


def disc_reluctance(core, mu, thickness, reading="log"):
    """The radial reluctance [A/Wb] of one disc of ``thickness`` [m] at permeability ``mu`` (eq 6.33's R2, R5).

    Parameters
    ----------
    core : PotCore
    mu : float
        The disc's permeability [H/m] (the thesis's ``μ2 = μ5``, Table 6.2).
    thickness : float
        ``t`` [m] (``core.top_thickness`` or ``core.bottom_thickness``).
    reading : str
        A key of :data:`DISC_READINGS`: how to read the printed ``R2 = 1/(μ 2π t1)``.

    Examples
    --------
    >>> import math
    >>> r = disc_reluctance(PotCore(), 1000 * 4e-7 * math.pi, 0.0254)
    >>> round(r * 1000 * 4e-7 * math.pi * 2 * math.pi * 0.0254 / math.log(5), 12)   # ln(2.5 in / 0.5 in)
    1.0
    """
    check_core(core)
    mu = positive("mu", mu)
    t = _within("thickness", positive("thickness", thickness), *LENGTH_RANGE, "m")
    if reading not in DISC_READINGS:
        raise InputError("disc", reading, "one of " + ", ".join(DISC_READINGS))
    r1, r2, r3 = core.core_radius, core.core_radius + core.winding_width, core.outer_radius
    r_m = 0.5 * (r2 + r3)
    g = {"log": lambda: math.log(r_m / (0.5 * r1)) / (2 * math.pi * t),
         "log_rim": lambda: math.log(r_m / r1) / (2 * math.pi * t),
         "log_full": lambda: math.log(r3 / r1) / (2 * math.pi * t),
         "log_window": lambda: math.log(r2 / r1) / (2 * math.pi * t),
         "printed_m": lambda: 1.0 / (2 * math.pi * t),
         "printed_in": lambda: INCH / (2 * math.pi * t),
         "rim_area": lambda: (r_m - 0.5 * r1) / (2 * math.pi * r1 * t),
         "core_area": lambda: (r_m - 0.5 * r1) / core.core_area,
         "none": lambda: 0.0}[reading]()
    return g / mu


def gap_flux_densities(core, turns, current, gap, mu6, mu4):
    """``(B6, B4)`` [T]: eqs 6.25-6.28, the core's and the ring's flux density at permeabilities ``μ6``, ``μ4``.

    ``B6 = μ0 H1`` with ``H1`` from eq 6.27 (``μ = μ6``) and ``B4 = μ0 H3`` with ``H3`` from eq 6.28
    (``μ = μ4``), as printed: ``H1 = N i / ((1 + A1/A2) x + μ0/μ (2 l + (1 + A1/A2) t2))``, with both
    ``l`` and ``t2`` read as the depth (the thesis's "roughly 1 in").

    Examples
    --------
    >>> import math
    >>> mu0 = 4e-7 * math.pi
    >>> b6, b4 = gap_flux_densities(PotCore(), 200, 0.5, 0.010 * INCH, 1705.8 * mu0, 567.9 * mu0)
    >>> round(b6, 3), round(b4, 4)      # Table 6.1's first row puts the core at 0.357 T, the ring at 0.067 T
    (0.357, 0.0668)
    """
    check_core(core)
    n, i, x = _turns(turns), _current(current), _gap(gap)
    mu6, mu4 = positive("mu6", mu6), positive("mu4", mu4)
    a1, a2 = core.core_area, core.ring_area
    length, t2 = core.depth, core.depth
    h1 = n * i / ((1 + a1 / a2) * x + MU0 / mu6 * (2 * length + (1 + a1 / a2) * t2))
    h3 = n * i / ((1 + a2 / a1) * x + MU0 / mu4 * (2 * length + (1 + a2 / a1) * t2))
    return MU0 * h1, MU0 * h3


def reluctance(core, gap, mu6, mu4, mu2, disc="log"):
    """The circuit's reluctance [A/Wb], eq 6.33: ``R1 + ... + R6`` with ``μ6``, ``μ4`` and ``μ2 = μ5``.

    ``x/(μ0 A1) + t2/(μ6 A1) + x/(μ0 A2) + t2/(μ4 A2)`` plus the two discs (:func:`disc_reluctance`,
    ``reading=disc``).

    Examples
    --------
    >>> r = reluctance(PotCore(), 0.010 * INCH, 1e9, 1e9, 1e9)     # iron of near-infinite permeability
    >>> a = PotCore()
    >>> round(r / (0.010 * INCH / (4e-7 * 3.141592653589793) * (1 / a.core_area + 1 / a.ring_area)), 6)
    1.0
    """
    check_core(core)
    x = _gap(gap)
    mu6, mu4, mu2 = positive("mu6", mu6), positive("mu4", mu4), positive("mu2", mu2)
    a1, a2, t2 = core.core_area, core.ring_area, core.depth
    return (x / (MU0 * a1) + t2 / (mu6 * a1) + x / (MU0 * a2) + t2 / (mu4 * a2)
            + disc_reluctance(core, mu2, core.top_thickness, disc)
            + disc_reluctance(core, mu2, core.bottom_thickness, disc))


def force_from_permeabilities(core, turns, current, gap, mu6, mu4, mu2=None, disc="log"):
    """Eq 6.37 [N] at given permeabilities: ``f = ½ i² N²/(μ0 R²) (A1 + A2)/(A1 A2)``, ``R`` from eq 6.33.

    This is the last step of the thesis's method on its own: give it Table 6.1's ``μ6``, ``μ4`` (and
    ``μ2 = μ5`` of Table 6.2; by default their mean, as the thesis takes it) to set the result beside
    Table 6.3.

    Parameters
    ----------
    core : PotCore
    turns : int
    current : float
        [A].
    gap : float
        [m].
    mu6, mu4, mu2 : float
        The core's, the ring's and the discs' permeabilities [H/m]; ``mu2`` ``None``: ``(μ6 + μ4)/2``.
    disc : str
        The reading of the discs' reluctance (:data:`DISC_READINGS`).

    Examples
    --------
    >>> import math
    >>> mu0 = 4e-7 * math.pi
    >>> f = force_from_permeabilities(PotCore(), 200, 1.0, 0.010 * INCH, 1010.2 * mu0, 740.9 * mu0)
    >>> round(f / LBF, 1)          # Table 6.1's 1 A row; Table 6.3 prints 94.6
    93.4
    """
    n, i, x = _turns(turns), _current(current), _gap(gap)
    mu6, mu4 = positive("mu6", mu6), positive("mu4", mu4)
    mu2 = 0.5 * (mu6 + mu4) if mu2 is None else mu2
    R = reluctance(core, x, mu6, mu4, mu2, disc)
    a1, a2 = core.core_area, core.ring_area
    return 0.5 * i * i * n * n / (MU0 * R * R) * (a1 + a2) / (a1 * a2)


def thesis_force(core, curve, turns, current, gap, *, permeability="differential", disc="log", iterations=200,
                 tol=1e-6):
    """The thesis's method (sections 6.3-6.4); returns a :class:`CircuitSolution` with ``μ2..μ6``.

    ``μ6`` is the permeability at which the curve gives back the guess: ``μ(B6(μ6)) = μ6`` with
    ``B6 = μ0 H1`` from eq 6.27 (:func:`gap_flux_densities`), and ``μ4`` likewise with ``B4 = μ0 H3``
    from eq 6.28 (eqs 6.25-6.26). Section 6.3 iterates guesses until "the difference between the
    guessed and the estimated permeabilities diminishes"; here each is a bracketed root (scipy's
    ``brentq``) of ``ln μ(B(μ)) − ln μ``, which a plain or damped fixed-point iteration does not reach
    where the curve is steep (Table 6.1's implied curve above 2.5 A). ``μ2 = μ5`` is their mean
    (Table 6.2). The force is eq 6.37 with the reluctances of eq 6.33 (:func:`force_from_permeabilities`),
    the discs' radial reluctance read as ``disc`` (default ``ln(r_out/r_in)/(2π μ t)``,
    :data:`DISC_READINGS`).

    Parameters
    ----------
    core : PotCore
    curve : BHCurve
    turns : int
    current : float
        [A].
    gap : float
        [m].
    permeability : str
        ``"differential"`` (the curve's slope, the thesis's reading) or ``"secant"`` (``B/H``).
    disc : str
        A key of :data:`DISC_READINGS`.
    iterations : int
        The root finder's iterations allowed per section; ``converged`` is False when either ran out.
    tol : float
        The tolerance on ``ln μ`` (a relative tolerance on ``μ``).

    Examples
    --------
    >>> from axislab.magnet.thesis_tables import implied_curve
    >>> s = thesis_force(PotCore(), implied_curve(), 200, 1.75, 0.010 * INCH)
    >>> round(s.permeabilities["mu4"] / MU0)        # Table 6.1: 3869.8
    3870
    """
    n, i, x = _check(core, curve, turns, current, gap)
    if permeability not in ("differential", "secant"):
        raise InputError("permeability", permeability, "'differential' (the thesis's) or 'secant'")
    if disc not in DISC_READINGS:
        raise InputError("disc", disc, "one of " + ", ".join(DISC_READINGS))
    iterations = whole("iterations", iterations, 1, 100_000)
    tol = positive("tol", tol)
    mu_of = curve.differential_permeability if permeability == "differential" else curve.secant_permeability
    a1, a2 = core.core_area, core.ring_area
    mu6 = mu4 = float(curve.initial_permeability())
    done, used = True, 0
    if n * i > 0:
        # No section is more permeable than the curve's steepest secant (PCHIP keeps within 3x of it).
        b, h = curve.B, curve.H
        top = 10 * max(max((b[k + 1] - b[k]) / (h[k + 1] - h[k]) for k in range(len(b) - 1)), MU0)
        roots = []
        for k in (0, 1):
            def mismatch(u, k=k):
                m = math.exp(u)
                return math.log(float(mu_of(gap_flux_densities(core, n, i, x, m, m)[k]))) - u
            lo, hi = math.log(MU0), math.log(top)
            if mismatch(lo) <= 0:       # saturated at the guess μ0 already
                roots.append((MU0, True, 1))
                continue
            u, r = brentq(mismatch, lo, hi, xtol=tol, rtol=1e-15, maxiter=iterations, full_output=True,
                          disp=False)
            roots.append((math.exp(u), r.converged, r.iterations))
        (mu6, ok6, it6), (mu4, ok4, it4) = roots
        done, used = ok6 and ok4, it6 + it4
    mu2 = 0.5 * (mu6 + mu4)
    f = force_from_permeabilities(core, n, i, x, mu6, mu4, mu2, disc)
    phi = n * i / reluctance(core, x, mu6, mu4, mu2, disc)
    return CircuitSolution(i, phi, f, phi / a1, phi / a2, f"thesis ({permeability})",
                           {"mu6": mu6, "mu4": mu4, "mu2": mu2, "mu5": mu2}, converged=done, iterations=used)
