"""Tables 6.1-6.3 of Oei (1996) and the B-H curve that Table 6.1 implies.

Table 6.1 gives, for each current, the core's and the ring's permeabilities ``μ6`` and ``μ4`` at which
the thesis's iteration stopped. At that point eqs 6.25-6.28 put the core at ``B6 = μ0 H1(μ6)`` and the
ring at ``B4 = μ0 H3(μ4)`` (:func:`~axislab.magnet.circuit.gap_flux_densities`), and the curve's slope
there is the tabulated permeability ("the permeability is the slope of this curve", section 6.3). So
the table gives 22 points ``(B, dB/dH)`` of the thesis's curve (its Fig 6.10, whose numbers the text
does not give). :func:`implied_curve` integrates ``dH = dB/μ(B)`` through them:

- ``μ(B)`` is a monotone cubic (PCHIP) through the points, smooth at each, so the curve's slope there
  is the tabulated value whichever side it is read from;
- below the lowest point (0.067 T, the ring at 0.5 A, 567.9 μ0) it continues on the straight line of
  its slope there, down to about 470 μ0 at B = 0;
- above the highest (1.323 T, the core at 3 A) the curve takes the shipped 1018 curve's increments of
  ``H``, so it saturates as mild steel does. The tables say nothing about the curve there.

The curve reproduces Tables 6.1-6.2 through :func:`~axislab.magnet.circuit.thesis_force`, but it is
not a physical one: its slope has two maxima (0.28 T and 0.385 T), because the core at 0.5 A
(1705.8 μ0) lies below the ring at 2.5 A (1885.7 μ0) at a lower flux density. No curve whose slope
rises to one peak and then falls can give both (docs/magnet.md).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import importlib.resources
import io
import math

import numpy as np
from scipy.integrate import cumulative_trapezoid

from axislab.magnet.bh import MU0, BHCurve, _read
from axislab.magnet.circuit import PotCore, gap_flux_densities
from axislab.units import INCH

#: The name the implied curve has in :func:`~axislab.magnet.bh.load_curves`.
CURVE_NAME = "Oei 1996 Table 6.1"
#: The largest step [T] between the implied curve's tabulated points.
STEP = 5e-4


@dataclasses.dataclass(frozen=True)
class ThesisRow:
    """One current of Tables 6.1-6.3 as printed: permeabilities [H/m], their printed ``μ/μ0``, the force [lbf]."""

    current: float
    mu6: float
    mu6_relative: float
    mu4: float
    mu4_relative: float
    mu2: float
    mu2_relative: float
    force_lbf: float


@functools.lru_cache(maxsize=1)
def thesis_tables():
    """Tables 6.1, 6.2 and 6.3 as printed (``axislab/data/oei-1996-tables-6.csv``), one row per current.

    Examples
    --------
    >>> rows = thesis_tables()
    >>> len(rows), rows[5].current, rows[5].mu4_relative, rows[5].force_lbf
    (11, 1.75, 3869.8, 256.7)
    """
    text = importlib.resources.files("axislab").joinpath("data/oei-1996-tables-6.csv").read_text(encoding="utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    reader = csv.DictReader(io.StringIO("\n".join(lines)))
    return tuple(ThesisRow(float(r["current_A"]), float(r["mu6_H_m"]), float(r["mu6_relative"]), float(r["mu4_H_m"]),
                           float(r["mu4_relative"]), float(r["mu2_H_m"]), float(r["mu2_relative"]),
                           float(r["force_lbf"])) for r in reader)


def implied_points(core=None, turns=200, gap=0.010 * INCH):
    """The points ``(B [T], μ [H/m], section, current [A])`` that Table 6.1 puts on the curve, sorted by ``B``.

    ``section`` is ``"core"`` (``B6``, ``μ6``) or ``"ring"`` (``B4``, ``μ4``); ``B`` from eqs 6.25-6.28
    with the thesis's geometry (the default :class:`~axislab.magnet.circuit.PotCore`, 200 turns,
    0.010 in).

    Examples
    --------
    >>> p = implied_points()
    >>> [(round(b, 3), round(m / MU0), s, i) for b, m, s, i in p[7:10]]
    [(0.35, 2250, 'ring', 2.25), (0.357, 1706, 'core', 0.5), (0.385, 1886, 'ring', 2.5)]
    """
    core = PotCore() if core is None else core
    out = []
    for r in thesis_tables():
        b6, b4 = gap_flux_densities(core, turns, r.current, gap, r.mu6, r.mu4)
        out += [(b6, r.mu6, "core", r.current), (b4, r.mu4, "ring", r.current)]
    return sorted(out)


def _slope_of_b(nodes_b, nodes_mu):
    """``μ(B)``: a monotone cubic (PCHIP) through the nodes, so smooth at each (and flat at a peak), and
    below the first node the straight line of its end slope (kept above half the first value)."""
    from scipy.interpolate import PchipInterpolator

    p = PchipInterpolator(nodes_b, nodes_mu, extrapolate=False)
    b0, m0, d0 = nodes_b[0], nodes_mu[0], float(p.derivative()(nodes_b[0]))

    def mu(b):
        b = np.asarray(b, float)
        below = np.maximum(m0 + d0 * (b - b0), 0.5 * m0)
        return np.where(b < b0, below, p(np.clip(b, b0, nodes_b[-1])))
    return mu


@functools.lru_cache(maxsize=1)
def implied_curve():
    """The B-H curve whose slope is Table 6.1's permeability at the points eqs 6.25-6.28 give (see module).

    Returns
    -------
    BHCurve
        Named :data:`CURVE_NAME`; tabulated at most :data:`STEP` apart up to 1.323 T, then along the
        1018 curve's increments of ``H`` to its last point (2.43 T).

    Examples
    --------
    >>> c = implied_curve()
    >>> round(float(c.differential_permeability(implied_points()[0][0]) / MU0), 1)   # the ring at 0.5 A
    567.9
    """
    pts = implied_points()
    nb = [p[0] for p in pts]
    nm = [p[1] for p in pts]
    if np.any(np.diff(nb) <= 0):    # two sections at one flux density: no curve through both
        raise AssertionError("Table 6.1's points do not have distinct flux densities")
    mu = _slope_of_b(nb, nm)
    grid = [0.0]
    for ba, bb in zip([0.0] + nb[:-1], nb):
        k = max(1, math.ceil((bb - ba) / STEP))
        grid += list(np.linspace(ba, bb, k + 1)[1:])
    # H = ∫ dB/μ(B), by the trapezoid on a grid 50 times finer (its error is below 1e-7 relative).
    fine = np.unique(np.concatenate([np.linspace(ga, gb, 51) for ga, gb in zip(grid[:-1], grid[1:])]))
    h_fine = cumulative_trapezoid(1.0 / mu(fine), fine, initial=0.0)
    h = list(np.interp(grid, fine, h_fine))
    # Above the tables: the shipped mild steel's increments of H (its PCHIP, sampled every 0.01 T).
    text = importlib.resources.files("axislab").joinpath("data/bh-curves.csv").read_text(encoding="utf-8")
    steel = _read(text, "axislab/data/bh-curves.csv")["1018 steel"]
    top_b, top_h = grid[-1], h[-1]
    above = np.append(np.arange(top_b + 0.01, steel.B[-1], 0.01), steel.B[-1])
    h0 = float(steel.field(top_b))
    grid += list(above)
    h += [top_h + float(steel.field(b)) - h0 for b in above]
    return BHCurve(CURVE_NAME, tuple(grid), tuple(h))
