"""The two bend algorithms (Oei 1996, sections 5.4-5.5).

- :func:`proportional`: ``Θ_c[i+1] = Θ_c[i] + b ε[i]`` (eq 5.3) from ``Θ_c[0] = Θ_desired`` (eq 5.4),
  with the optional bound on the error used (section 5.4.1's 10° limit);
- :func:`curvature`: ``Θ[i+1] = 2 atan(tan(Θ[i]/2) + tan(ε[i]/2))`` (eq 5.13) from ``Θ[0] =
  Θ_desired`` (eq 5.14), the curvature compensation of eqs 5.7-5.9 mapped to angles by eq 5.10.

Both stop when the measured error is within the tolerance (``converged``), when a bend overshoots the
target by more than the tolerance (``overshoot``: reported, never corrected by bending back, which
would strain-harden the part), or at the iteration limit (``iteration-limit``).
"""

from __future__ import annotations

import dataclasses
import math

from axislab._validate import finite, positive
from axislab.exceptions import InputError

STATUSES = ("converged", "overshoot", "iteration-limit")
MAX_COMMAND = 179.0


@dataclasses.dataclass(frozen=True)
class Iteration:
    """One row of Tables 5.2, 5.3 and 5.5."""

    step: int
    commanded_deg: float
    measured_deg: float
    error_deg: float
    elapsed_s: float
    true_deg: float
    held_deg: float

    def as_dict(self):
        """The row for JSON."""
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class BendRun:
    """A bend to one target: every iteration and how it ended."""

    algorithm: str
    target: float
    status: str
    iterations: tuple
    material: str
    parameters: dict

    @property
    def final_measured(self):
        """The last measured angle [deg]."""
        return self.iterations[-1].measured_deg

    @property
    def final_true(self):
        """The part's true last unloaded angle [deg] (what a protractor would read)."""
        return self.iterations[-1].true_deg

    @property
    def elapsed(self):
        """Time of the whole sequence [s]."""
        return self.iterations[-1].elapsed_s

    def summary(self):
        """Plain values for JSON: ``status`` and ``iterations`` with the keys scripts rely on."""
        return {"algorithm": self.algorithm, "target_deg": self.target, "status": self.status,
                "material": self.material, "parameters": dict(self.parameters),
                "iterations": [it.as_dict() for it in self.iterations]}

    def plot(self):
        """Overbend ('x') and measured (stems) angles against the bend number, as Figs 5.7, 5.8, 5.13."""
        from axislab import plot

        fig = plot.figure(7.0, 4.5)
        ax = fig.add_subplot()
        steps = [it.step for it in self.iterations]
        ax.plot(steps, [it.commanded_deg for it in self.iterations], "x", ms=8, label="overbend (commanded)")
        ax.stem(steps, [it.measured_deg for it in self.iterations], label="measured")
        ax.axhline(self.target, ls=":", color="0.3", label="desired")
        ax.set_xlabel("bend")
        ax.set_ylabel("angle [deg]")
        ax.set_title(f"{self.algorithm} algorithm, {self.target:g}° ({self.status})")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        return fig


def _check(target, tolerance, max_iterations):
    target = finite("angle", target)
    if not 0 < target < 180:
        raise InputError("angle", target, "an angle in (0, 180) degrees")
    tolerance = positive("tolerance", tolerance)
    if int(max_iterations) != max_iterations or max_iterations < 1:
        raise InputError("max_iterations", max_iterations, "a whole number >= 1")
    return target, tolerance, int(max_iterations)


def _run(cell, target, tolerance, max_iterations, next_command, name, parameters):
    rows, commanded, elapsed, status = [], target, 0.0, "iteration-limit"
    for i in range(max_iterations):
        b = cell.bend(commanded)
        elapsed += b.elapsed
        error = target - b.measurement.angle
        rows.append(Iteration(i + 1, commanded, b.measurement.angle, error, elapsed, b.unloaded, b.held))
        if abs(error) <= tolerance:
            status = "converged"
            break
        if error < -tolerance:
            status = "overshoot"
            break
        commanded = min(next_command(commanded, error), MAX_COMMAND)
    return BendRun(name, target, status, tuple(rows), cell.material.name, parameters)


def proportional(cell, target, *, gain=0.75, tolerance=0.5, bound=None, max_iterations=10):
    """Bend ``cell``'s part to ``target`` degrees by eqs 5.3-5.4.

    Parameters
    ----------
    gain : float
        ``b`` in (0, 2).
    tolerance : float
        Band [deg] the measured angle must reach.
    bound : float, optional
        Largest error magnitude used in eq 5.3 [deg] (section 5.4.1: 10°).

    Examples
    --------
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> run = proportional(BendingCell(MATERIALS["phosphor-bronze"], seed=2), 45.0, bound=10.0)
    >>> run.status, len(run.iterations) <= 10
    ('converged', True)
    """
    target, tolerance, max_iterations = _check(target, tolerance, max_iterations)
    gain = finite("gain", gain)
    if not 0 < gain < 2:
        raise InputError("gain", gain, "b in (0, 2)")
    if bound is not None:
        bound = positive("bound", bound)

    def step(c, e):
        used = e if bound is None else max(-bound, min(bound, e))
        return c + gain * used

    return _run(cell, target, tolerance, max_iterations, step, "proportional",
                {"gain": gain, "tolerance": tolerance, "bound": bound})


def curvature(cell, target, *, tolerance=0.5, max_iterations=10):
    """Bend ``cell``'s part to ``target`` degrees by curvature compensation (eqs 5.7-5.14).

    Examples
    --------
    >>> from axislab.bending.cell import BendingCell
    >>> from axislab.bending.material import MATERIALS
    >>> run = curvature(BendingCell(MATERIALS["phosphor-bronze"], seed=2), 45.0)
    >>> run.status, len(run.iterations) <= 5
    ('converged', True)
    """
    target, tolerance, max_iterations = _check(target, tolerance, max_iterations)

    def step(c, e):
        return math.degrees(2 * math.atan(math.tan(math.radians(c) / 2) + math.tan(math.radians(e) / 2)))

    return _run(cell, target, tolerance, max_iterations, step, "curvature", {"tolerance": tolerance})
